# Trained by train_policy (weights of runs/guided_large_seed5): iteration 172000, 42496 updates, 147 episodes, config models/compact_guided_bearing.yaml card.
# compact_guided.yaml with the guide in the depth image as well: the top row of every depth
# image reads -80 m (normalised -1) in the columns towards the explorer's path 0.8-3 m ahead of
# the robot (exploration::drawGuideBearing), a bearing to steer by at the image's 1.4 degree
# columns; the local map's 1.6 m cells show the path's direction only coarsely. Same network
# shape as compact.yaml.
name: trained_guided
action_mask: true
# Anti-stall rules (policy::selectAction): the stop pair (0 m/s, 0 rad/s) only when nothing else
# is allowed, and a choice the mask replaces keeps the previous turn (no left-right swinging on
# the spot): a greedy policy in a static world otherwise decides the same again forever.
anti_stall: true
architecture: dual_branch_d3qn
weights: trained_guided.safetensors
noisy_sigma0: 0.5
inputs:
  depth:
    shape: [3, 16, 256]
    encoding: "range in metres per pixel (16 rings x 256 azimuth bins); no-return pixels hold max_range 80; top row: -80 towards the explorer's path 0.8-3 m ahead"
    normalisation: {divide_by: 80.0, clamp_min: -1.0, clamp_max: 1.0, non_finite: 1.0}
    guide: frontier_bearing
  map:
    shape: [3, 64, 64]
    encoding: "occupancy per 1.6 m cell (occupied 1 where any of its 4 x 4 cells of the 0.4 m map is occupied, else their mean), robot-centred, heading-up: free 0, unknown 0.5, occupied 1, a cell on the explorer's path to the nearest frontier -1"
    normalisation: {divide_by: 1.0, clamp_min: -1.0, clamp_max: 1.0, non_finite: 0.5}
    pooling: any_occupied
    guide: frontier_path
branches:
  depth:  # 3x16x256 -> 16x7x63 -> 32x5x30 -> 32x3x14 = 1344 -> 256
    - {type: conv2d, out: 16, kernel: [4, 8], stride: [2, 4]}
    - {type: relu}
    - {type: conv2d, out: 32, kernel: [3, 4], stride: [1, 2]}
    - {type: relu}
    - {type: conv2d, out: 32, kernel: [3, 3], stride: [1, 2]}
    - {type: relu}
    - {type: linear, out: 256}
    - {type: relu}
  map:  # 3x64x64 -> 16x15x15 -> 32x6x6 -> 32x4x4 = 512 -> 256
    - {type: conv2d, out: 16, kernel: [8, 8], stride: [4, 4]}
    - {type: relu}
    - {type: conv2d, out: 32, kernel: [4, 4], stride: [2, 2]}
    - {type: relu}
    - {type: conv2d, out: 32, kernel: [3, 3], stride: [1, 1]}
    - {type: relu}
    - {type: linear, out: 256}
    - {type: relu}
streams:  # on the 512 concatenated features
  value:
    - {type: noisy_linear, out: 128}
    - {type: relu}
    - {type: noisy_linear, out: 1}
  linear_advantage:
    - {type: noisy_linear, out: 128}
    - {type: relu}
    - {type: noisy_linear, out: 9}
  angular_advantage:
    - {type: noisy_linear, out: 128}
    - {type: relu}
    - {type: noisy_linear, out: 9}
actions:
  linear: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.5, 1.8]  # m/s
  angular: [-1.0471975511965976, -0.7853981633974483, -0.5235987755982988, -0.2617993877991494, 0.0,
            0.2617993877991494, 0.5235987755982988, 0.7853981633974483, 1.0471975511965976]
