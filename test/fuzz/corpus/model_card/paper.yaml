# The dual-branch D3QN of the paper (Fig. 2) with the size table of DESIGN.md.
# About 63 M weights (250 MB): not committed. Generate them (seeded NoisyNet initialisation) with
#   init_model --card models/paper.yaml --seed 1 --out build/models/paper.safetensors
name: paper
architecture: dual_branch_d3qn
weights: paper.safetensors
noisy_sigma0: 0.5
inputs:
  depth:
    shape: [3, 16, 256]  # the last 3 depth images, newest first
    encoding: "range in metres per pixel (16 rings x 256 azimuth bins); no-return pixels hold max_range 80"
    normalisation: {divide_by: 80.0, clamp_min: 0.0, clamp_max: 1.0, non_finite: 1.0}
  map:
    shape: [3, 256, 256]  # the last 3 local maps, newest first
    encoding: "occupancy probability per 0.4 m cell, robot-centred, heading-up: free 0, unknown 0.5, occupied 1"
    normalisation: {divide_by: 1.0, clamp_min: 0.0, clamp_max: 1.0, non_finite: 0.5}
branches:
  depth:  # 3x16x256 -> 32x7x63 -> 64x5x30 -> 64x3x28 = 5376 -> 1024
    - {type: conv2d, out: 32, kernel: [4, 8], stride: [2, 4]}
    - {type: relu}
    - {type: conv2d, out: 64, kernel: [3, 4], stride: [1, 2]}
    - {type: relu}
    - {type: conv2d, out: 64, kernel: [3, 3], stride: [1, 1]}
    - {type: relu}
    - {type: linear, out: 1024}
    - {type: relu}
  map:  # 3x256x256 -> 32x63x63 -> 64x30x30 -> 64x28x28 = 50176 -> 1024
    - {type: conv2d, out: 32, kernel: [8, 8], stride: [4, 4]}
    - {type: relu}
    - {type: conv2d, out: 64, kernel: [4, 4], stride: [2, 2]}
    - {type: relu}
    - {type: conv2d, out: 64, kernel: [3, 3], stride: [1, 1]}
    - {type: relu}
    - {type: linear, out: 1024}
    - {type: relu}
streams:  # on the 2048 concatenated features
  value:
    - {type: noisy_linear, out: 512}
    - {type: relu}
    - {type: noisy_linear, out: 1}
  linear_advantage:
    - {type: noisy_linear, out: 512}
    - {type: relu}
    - {type: noisy_linear, out: 9}
  angular_advantage:
    - {type: noisy_linear, out: 512}
    - {type: relu}
    - {type: noisy_linear, out: 9}
actions:
  linear: [0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.5, 1.8]  # m/s
  # rad/s: -pi/3, -pi/4, -pi/6, -pi/12, 0, pi/12, pi/6, pi/4, pi/3
  angular: [-1.0471975511965976, -0.7853981633974483, -0.5235987755982988, -0.2617993877991494, 0.0,
            0.2617993877991494, 0.5235987755982988, 0.7853981633974483, 1.0471975511965976]
