# efficient_masked.yaml with the compact_masked card's anti_stall rules (the stop pair only when
# nothing else is allowed, a masked choice keeps the previous turn: run masked_seed1f stalled
# standing still, seed1d's weights on the card swing left-right on the spot) and people walking in
# the corridors of the training worlds (0, 1 or 2 per world in turn; the held-out evaluation
# worlds have none): env-4's collisions were with its walking people. Reward: Table I's (no cost
# of standing still: the acting rule already keeps the robot from it). 4000 steps of
# frontier-teacher demonstrations at the start (its turns on the spot map to the stop action's
# linear 0 m/s now). Meant to fine-tune an earlier compact-card run (README "Training the
# policy").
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
pedestrians: 2
log_interval: 200
