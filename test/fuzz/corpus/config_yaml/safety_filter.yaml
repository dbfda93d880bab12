# safety_filter_node: between any planner and the base (beyond the paper). The planner publishes
# on input_topic; the base listens on output_topic. Lengths in metres, times in seconds.
input_topic: /cmd_vel_raw     # geometry_msgs/Twist from the planner
output_topic: /cmd_vel        # geometry_msgs/Twist to the base
cloud_topic: /velodyne_points # sensor_msgs/PointCloud2 in the LiDAR frame
max_scan_age: 0.3             # an older scan (or none) stops the robot
max_command_age: 0.5          # a planner quiet this long while the robot moves gets it stopped
enabled: true
footprint_front: 0.305        # from base_link (Scout-mini 0.61 x 0.58 m)
footprint_rear: 0.305
footprint_left: 0.29
footprint_right: 0.29
stop_margin: 0.15             # an obstacle this close in the swept path stops the robot dead
linear_deceleration: 1.0      # m/s^2 of the drive's braking
angular_deceleration: 2.0     # rad/s^2
reaction_time: 0.15           # before braking starts
obstacle_speed: 0.7           # m/s an obstacle (a walking person) may close in meanwhile
min_obstacle_height: 0.1      # above the ground; lower returns are ground
max_obstacle_height: 1.0      # higher returns are overhangs the robot passes under
base_link_height: 0.0
sensor_offset_x: 0.0          # LiDAR origin in base_link
sensor_offset_y: 0.0
sensor_offset_z: 0.3
path_step: 0.02               # between checked poses along the path
