# The variant that fits two shared CPU cores (one thread of them): the compact card, 3-step
# returns, 4 environment steps per update in 4 environments, batch 32 (twice the updates per
# second of 64), a shorter target sync, PER b annealed to 1, beta-consistency, a curriculum of
# small procedural worlds, and (when train_policy is given a teacher) frontier-planner
# demonstrations with a DQfD large-margin loss. No RND: its extra passes cost about a third of the
# update time, and the dense map reward (eq. 13) already pays for new area.
model_card: models/compact.yaml
iterations: 200000
batch_size: 32
n_step: 3
steps_per_update: 4
phase_updates: 8
learning_starts: 2000
learning_rate: 2.0e-4
target_sync_updates: 300
replay_capacity: 60000
per_beta_final: 1.0
beta_consistency: true
rnd: false
environments: 4
threads: 1
demonstration_steps: 10000
curriculum_world_sizes: [16.0, 20.0, 24.0]
curriculum_until: [40000, 100000]
log_interval: 200
