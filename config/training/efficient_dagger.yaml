# efficient_antistall.yaml with the frontier teacher advising on every step the agent takes
# (DAgger): the agent still acts (noisy online network, safety mask, anti-stall), and the DQfD
# margin loss pulls its Q values towards the teacher's action in the agent's own states, next to
# the double-DQN TD loss of eq. 10. antistall_seed1g (4/10 on the held-out 22 m worlds) failed in
# traps and dead ends the teacher never visits in its own demonstrations; advice in those states
# is what plain demonstrations cannot give. A quarter of the episodes after the first 4000
# demonstration steps are the teacher's own (so demonstrations stay in the replay). Both cores:
# actors on one, learner on the other. Meant to fine-tune antistall_seed1g (README "Training the
# policy"). Advice only where the teacher follows a path driving forwards (its stops,
# recoveries and turns on the spot are not advice: with them, runs dagger_seed1i and 1j learned
# to spin on the spot). Episodes
# of 1000 steps (100 s) instead of Table I's 500: the traps come late, when most of a world is
# known and the frontiers left are behind the robot, and half the teacher's explorations of a
# 22 m world take longer than 50 s.
model_card: models/compact_masked.yaml
iterations: 400000
batch_size: 32
episode_steps: 1000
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
threads: 2
demonstration_steps: 4000
demonstration_episode_fraction: 0.25
teacher_labels: true
curriculum_world_sizes: [22.0]
pedestrians: 2
log_interval: 200
