# The evaluation worlds (paper Fig. 5). Written by `eval_worlds_tool worlds`; never train on them.
# explorable_area_m2: ground truth at 0.2 m (the grid of ExplorationEnv) from start, the denominator of rho.
env-1:
  file: env-1.world
  description: "mixed buildings, walls and open ground, 85 x 64 m"
  size_m: [85, 64]
  start: [-13.8707, 0, -2.72881]
  explorable_area_m2: 4196.44
  paper_explorable_area_m2: 4146
  people: 0
env-2:
  file: env-2.world
  description: "large and sparse, 160 x 120 m"
  size_m: [160, 120]
  start: [7.40228, 0, -0.935806]
  explorable_area_m2: 18055
  paper_explorable_area_m2: 18215
  people: 0
env-3:
  file: env-3.world
  description: "cluttered, 200 x 182 m"
  size_m: [200, 182]
  start: [4.24413, 0, 2.46068]
  explorable_area_m2: 4612.44
  paper_explorable_area_m2: 4582
  people: 0
env-4:
  file: env-4.world
  description: "small, people walking at 0.7 m/s, 22 x 22 m"
  size_m: [22, 22]
  start: [3.00356, 0, -1.4042]
  explorable_area_m2: 349.32
  paper_explorable_area_m2: 351
  people: 3
