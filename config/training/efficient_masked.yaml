# The efficient config at 22 m (efficient_22m_continue.yaml) on the compact_masked card: a stop
# action (linear 0 m/s), "any_occupied" map pooling and the safety action mask while acting, with
# 4000 steps of frontier-teacher demonstrations (DQfD margin loss) at the start of the run. Meant
# to fine-tune the weights of an earlier compact-card run (same network shape): run
# masked_seed1f resumed from efficient_seed1d (README "Training the policy").
model_card: models/compact_masked.yaml
iterations: 400000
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
demonstration_steps: 4000
curriculum_world_sizes: [22.0]
log_interval: 200
