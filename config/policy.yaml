# policy_node: the dual-branch D3QN policy (paper sections III-B and III-D).
# model_card is set by launch/policy.launch to the package's models/ folder (an absolute path).
depth_topic: /active_slam/depth_image   # sensor_msgs/Image 32FC1, 16 x 256, metres
map_topic: /active_slam/local_map       # sensor_msgs/Image 32FC1, 256 x 256, free 0 / unknown 0.5 / occupied 1
cmd_vel_topic: /cmd_vel                 # geometry_msgs/Twist
decision_topic: /active_slam/decision   # lidar_active_slam/PolicyDecision
weights: ""              # safetensors path; empty: the card's weights file beside the card
beta: 0.05               # eq. 7 beta-consistency threshold, [0, 1] (end of the training schedule)
noisy: false             # true: act with fresh NoisyNet noise each decision; false: mean weights
noise_seed: 1            # seed of that noise
max_linear_speed: 0.8    # m/s cap on the linear action (the paper's cap among people), > 0
linear_precision: fp32   # fp32 | int8 storage of the branches' Linear layers
max_input_age: 0.5       # s; a depth image or local map older than this stops the robot, > 0
watchdog_rate: 10.0      # Hz of the check that sends zero velocity while inputs are missing, > 0
warn_period: 2.0         # s between repeated warnings of why the robot stopped, >= 0
