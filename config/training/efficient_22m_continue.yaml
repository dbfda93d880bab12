# The efficient config (efficient.yaml) continued at one world size, 22 m (the evaluation size),
# without demonstrations: how run efficient_seed1d went on from efficient_seed1b (README "Training
# the policy"). Everything else as efficient.yaml.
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
demonstration_steps: 0
curriculum_world_sizes: [22.0]
log_interval: 200
