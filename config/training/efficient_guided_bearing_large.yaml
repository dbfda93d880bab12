# efficient_guided_bearing.yaml on larger worlds: 30 m, then 40 m from iteration 120000, with
# 1500-step episodes, started from the shipped trained_guided (guided_bearing_seed4's end). The
# shipped model explores 22 m worlds but not env-1 or make demo's 30 m world (README).
# efficient_guided.yaml on the bearing card (models/compact_guided_bearing.yaml: the explorer's
# path in the local map and its bearing 0.8-3 m ahead in the depth image's top row), started
# from run guided_seed3's weights at iteration 170496 (the same network shape): guided_seed3
# learned to use the map's path only slowly (greedy rho 0.70 -> 0.82 in 170k iterations).
# The guided card (models/compact_guided.yaml): the nearest-frontier explorer's path to its goal
# is drawn into every local map, and the frontier teacher advises on the agent's own steps
# (DAgger, the DQfD margin loss on its action, next to the double-DQN TD loss of eq. 10). The
# three DAgger runs on the plain card (dagger_seed1i-k) could not learn the advice: the teacher's
# choices depend on a path the network could not see, so imitating them taught turning on the
# spot. With the path in the input the advice is a function of the observation. Starts from
# antistall_seed1g's weights (the same network shape); the first 10000 steps are the teacher's
# own episodes, 40 % of the later ones too. Advice while the teacher follows its path, turns on
# the spot included (FrontierTeacher::lastActIsAdvice on a guided card). Episodes of 1000 steps.
# Evaluations every 4000 iterations (not 2000) to save a quarter of the run's time.
model_card: models/compact_guided_bearing.yaml
initial_weights: runs/guided_bearing_seed4/online.safetensors
iterations: 400000
batch_size: 32
episode_steps: 1500
n_step: 3
steps_per_update: 4
phase_updates: 8
learning_starts: 2000
learning_rate: 1.0e-4
# Adam with Table I's epsilon (1e-8), not the trainer default's 1.5e-4: with small gradients
# the large epsilon divides the step by up to 10 (run guided_seed2, epsilon 1.5e-4: the margin
# loss fell from 1.05 to 0.67 of its 0.8 margin in 9500 updates).
adam_epsilon: 1.0e-8
target_sync_updates: 300
replay_capacity: 60000
per_beta_final: 1.0
beta_consistency: true
rnd: false
environments: 4
threads: 2
demonstration_steps: 10000
demonstration_episode_fraction: 0.4
teacher_labels: true
curriculum_world_sizes: [30.0, 40.0]
curriculum_until: [120000]
pedestrians: 2
log_interval: 200
evaluation_interval: 4000
# The margin loss four times its default weight: imitation of the advised action dominates the
# TD loss (run guided_seed1 at weight 1 learned to circle at full turn in 136k iterations).
margin_weight: 4.0
