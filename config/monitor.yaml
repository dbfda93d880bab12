# monitor_node: records one exploration run into output_dir (run.csv, run.json, map.png,
# explored_vs_length.png, trajectory.tum and, with a ground-truth topic, ground_truth.tum).
exploration_topic: /active_slam/exploration  # lidar_active_slam/ExplorationStatus
odometry_topic: /lio/odometry                # nav_msgs/Odometry of the robot
collision_topic: /sim/collision              # std_msgs/String from the simulator; "" = none
map_topic: /map                              # nav_msgs/OccupancyGrid drawn into map.png
ground_truth_topic: ""                       # nav_msgs/Odometry written to ground_truth.tum; "" = none
input_silence_warning: 3.0                   # s without an input before the node names the topic
output_dir: active_slam_run                  # relative paths are below the node's cwd (~/.ros)
duration: 0.0                                # s after the first reading; 0 = until shutdown
stop_on_success: false                       # end the run when rho reaches success_ratio
success_ratio: 0.9                           # rho of a complete exploration (paper eq. 11)
min_pose_spacing: 0.05                       # m between stored path points
