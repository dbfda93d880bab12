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
max_linear_speed: 0.0    # m/s safety cap on the linear action, >= 0; 0: none (the card's full table)
linear_precision: fp32   # fp32 | int8 storage of the branches' Linear layers
max_input_age: 0.15      # s; a depth image or local map older than this stops the robot, > 0
watchdog_rate: 50.0      # Hz of the check that sends zero velocity while inputs are missing, > 0
warn_period: 2.0         # s between repeated warnings of why the robot stopped, >= 0
input_silence_warning: 3.0  # s without depth images, local maps or scans before the node names the topic

# Safety filter (beyond the paper; on on the robot, off in evaluations): limits each command so the
# robot can stop, braking at the deceleration, before the margin around its footprint reaches what
# the latest scan shows in its swept path. A scan older than max_scan_age stops the robot.
cloud_topic: /velodyne_points        # sensor_msgs/PointCloud2 in the LiDAR frame
max_scan_age: 0.3                    # s
safety_enabled: true
safety_footprint_front: 0.305        # m from base_link (Scout-mini 0.61 x 0.58 m)
safety_footprint_rear: 0.305
safety_footprint_left: 0.29
safety_footprint_right: 0.29
safety_stop_margin: 0.15             # m; an obstacle this close in the swept path stops the robot dead
safety_linear_deceleration: 1.0      # m/s^2 of the drive's braking
safety_angular_deceleration: 2.0     # rad/s^2
safety_reaction_time: 0.15           # s before braking starts (a decision period + latency)
safety_obstacle_speed: 0.7           # m/s an obstacle (a walking person) may close in meanwhile
safety_min_obstacle_height: 0.1      # m above the ground; lower returns are ground
safety_max_obstacle_height: 1.0      # m; higher returns are overhangs the robot passes under
safety_base_link_height: 0.0         # m, base_link above the ground
safety_sensor_offset_x: 0.0          # m, LiDAR origin in base_link
safety_sensor_offset_y: 0.0
safety_sensor_offset_z: 0.3
safety_path_step: 0.02               # m between checked poses along the path
# The safety action mask (README "Training the policy"): card | on | off; card: as the model card's
# action_mask says. Obstacles: the local map's occupied cells and the latest scan on cloud_topic.
action_mask: card
action_mask_map_resolution: 0.4      # m per local-map cell (occupancy_node's local map), > 0
# With safety_enabled, the mask (any card's) also leaves out the actions the safety filter would
# stop or slow below action_mask_safety_min_scale of themselves, so that the policy chooses among
# commands that will be driven.
action_mask_follows_safety: true
action_mask_safety_min_scale: 0.5    # in [0, 1]
# The guide of a guided card (inputs.map.guide: frontier_path, models/compact_guided.yaml, and/or
# inputs.depth.guide: frontier_bearing, models/compact_guided_bearing.yaml; other cards subscribe
# to neither topic): frontier_node (drive: false) plans to the nearest frontier and its plan is
# drawn into every local map around the latest pose (both in one frame, e.g. odom), and/or its
# bearing from the LiDAR (the pose plus safety_sensor_offset_x/y) into every depth image's top row.
guide_topic: /frontier_node/plan     # nav_msgs/Path (frontier_node's ~plan)
odometry_topic: /lio/odometry        # nav_msgs/Odometry of base_link (frontier_node's)
max_guide_age: 2.0                   # s; an older plan is not drawn, > 0
max_guide_pose_age: 0.5              # s; an older pose is not drawn (looser than max_input_age), > 0
# A guided card only (beyond the paper): people walking in the scan (cloud_topic) are tracked
# with the odometry and the local map; every command is slowed near them and replaced by a step
# out of their way when one would come too near.
people_guard: true
# A guided card only (beyond the paper): when the odometry has not moved stall_distance m in
# stall_window s under the policy, frontier_node's own command (its ~advice) drives for
# stall_takeover s; advice older than max_advice_age is not driven.
stall_fallback: true
stall_window: 15.0                   # s, > 0
stall_distance: 0.5                  # m, > 0
stall_takeover: 10.0                 # s, > 0
advice_topic: /frontier_node/advice  # geometry_msgs/TwistStamped (frontier_node's ~advice, drive: false)
max_advice_age: 0.3                  # s, > 0
