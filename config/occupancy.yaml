# occupancy_node: global 2D occupancy grid, the policy's local map (paper III-C), exploration
# figures (eq. 12-13) and a 3D OctoMap. Lengths in metres, angles in radians, periods in seconds.
cloud_topic: /lio/cloud_registered   # scan already in map_frame (pose_source odometry)
odometry_topic: /lio/odometry        # robot (base_frame) pose for each scan
pose_source: odometry                # odometry | tf (cloud in its sensor frame, poses from TF)
map_frame: odom                      # frame of the maps; the registered cloud's frame
base_frame: base_link
map_topic: /map
local_map_topic: /active_slam/local_map            # 32FC1: free 0.0, unknown 0.5, occupied 1.0
local_map_grid_topic: /active_slam/local_map_grid  # the same as an OccupancyGrid for rviz
exploration_topic: /active_slam/exploration
octomap_cloud_topic: /active_slam/octomap_occupied
map_publish_period: 1.0        # /map is rate-limited (it grows with the site)
octomap_publish_period: 2.0
max_odometry_age: 0.1          # odometry must be this close to the cloud stamp
tf_timeout: 0.1
sensor_offset_x: 0.0           # LiDAR origin in base_frame (odometry mode)
sensor_offset_y: 0.0
sensor_offset_z: 0.3
map_save_path: occupancy_map.yaml  # map_server YAML (+ .pgm beside it); relative: ~/.ros
octomap_save_path: occupancy_map.bt
save_on_shutdown: true
autosave_period: 10.0          # s (wall) between saves of the 2D map while mapping; 0 = none
resume_after_respawn: true     # restarted by roslaunch (respawn): reload the last saved 2D map
explorable_area_param: /sim/explorable_area  # ground truth from the simulator, if it sets it
episode_reset_topic: /sim/episode_reset  # the simulator's reset (std_msgs/Header): maps restart
explorable_map: ""             # or a ground-truth map_server YAML: its free area is explorable
explorable_area: 40000.0       # m^2 otherwise (200 m x 200 m); <= 0: unknown (rho stays 0)

# 2D grid (log-odds, clamped)
resolution: 0.2
hit_probability: 0.7
miss_probability: 0.4
min_probability: 0.12
max_probability: 0.97
occupied_threshold: 0.6        # p >= this: occupied
free_threshold: 0.45           # p <= this: free; in between: unknown

# 3D -> 2D projection
min_range: 0.5                 # closer returns are the robot itself
max_range: 80.0                # farther returns are dropped (VLP-16 range in the paper)
ground_tolerance: 0.10         # up to this above the local ground: ground (marks free); the
                               # obstacle band of common/height_band.hpp (robot clearance)
obstacle_max_height: 0.40      # up to this: obstacle (marks occupied); higher: overhead, and a
                               # beam clears cells only below it (the robot with its LiDAR)
ground_cell_size: 1.0          # cells of the local-ground (lowest return) estimate
max_ground_slope: 0.015        # local ground within +-slope * distance of the robot's ground
ray_merge_angle: 0.001         # returns of one firing share a free ray; 0: a ray per return
protected_tail_fraction: 0.2   # a ray's last 20 % (at least protected_tail_min) does not clear
protected_tail_min: 0.4        # cells already occupied: grazing rays would erode thin walls
max_coordinate: 1000000.0      # poses beyond are refused
base_link_height: 0.0          # base_frame origin above the ground under the wheels

# Local map (paper: 256 x 256 at 0.4 m, robot-centred, heading-up)
local_map_size: 256
local_map_resolution: 0.4

# OctoMap
octomap_enabled: true
octomap_resolution: 0.2
octomap_max_range: 15.0       # ~0.2 s an insertion at 15 m, ~1 s at 30 m (0.2 m voxels)
octomap_hit_probability: 0.7
octomap_miss_probability: 0.4
octomap_every_n_scans: 5       # one scan in 5 goes to the OctoMap
octomap_background: true       # insert in a worker thread (latest scan wins) so /map and the
                               # local map never wait for it

# Pose-jump guard
max_pose_jump: 2.0             # m between consecutive scans
max_pose_rotation_jump: 1.0    # rad between consecutive scans
pose_jump_confirm_scans: 3     # consistent scans after a jump that make it a re-localisation

# Cloud conversion (shared with depth_image_node), for clouds without per-point times
scan_period: 0.1               # s per revolution, for azimuth-derived point times
clockwise: true                # spin direction seen from above, for azimuth-derived point times
