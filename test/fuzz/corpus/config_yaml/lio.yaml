# lio_node: SE2LIO-style LiDAR-inertial odometry (paper sec. III). Lengths in metres, angles in
# radians, times in seconds. The estimated body frame is the IMU's.
cloud_topic: /velodyne_points
imu_topic: /imu/data             # "" = LiDAR-only (constant-velocity prediction)
reset_topic: /sim/episode_reset  # std_msgs/Header from sim_node: restart on every episode
odom_frame: odom
base_frame: base_link
publish_tf: true                 # odom -> base_link
map_publish_period: 2.0          # /lio/map (the local map) is throttled
path_max_poses: 20000
imu_wait: 0.1                    # a sweep waits this long for IMU readings past its end
map_save_path: lio_map.pcd       # ~save_map (std_srvs/Trigger) writes the global map here
trajectory_path: ""              # TUM file written on shutdown when set
# Preprocessing
min_range: 1.0                   # blind zone: the robot's own body
max_range: 80.0
scan_period: 0.1                 # for azimuth-derived point times
clockwise: true
rings: 16                        # for elevation-derived rings (clouds without a ring field)
lowest_elevation: -0.261799387799
highest_elevation: 0.261799387799
plane_voxel_size: 0.5
edge_voxel_size: 0.3
# LOAM features
sectors: 6
edges_per_sector: 4
edge_curvature: 1.0
plane_curvature: 0.1
all_points_planar: true          # every downsampled point may give a plane (as FAST-LIO)
# Extrinsics (urdf/scout_mini.urdf: velodyne at z 0.32, imu_link at z 0.15 in base_link)
lidar_in_imu_x: 0.0
lidar_in_imu_y: 0.0
lidar_in_imu_z: 0.17
lidar_in_imu_roll: 0.0
lidar_in_imu_pitch: 0.0
lidar_in_imu_yaw: 0.0
imu_in_base_x: 0.0
imu_in_base_y: 0.0
imu_in_base_z: 0.15
imu_in_base_roll: 0.0
imu_in_base_pitch: 0.0
imu_in_base_yaw: 0.0
# IMU noise (Kalibr densities; the simulator's values)
use_imu: true
accel_noise_density: 2.0e-3
gyro_noise_density: 1.7e-4
accel_bias_random_walk: 3.0e-3
gyro_bias_random_walk: 2.0e-5
gravity: 9.80665
max_imu_gap: 0.05                # longer without readings: the IMU dropped out
init_duration: 0.5               # rest averaged for gravity and gyro bias
init_max_gyro: 0.05
init_max_accel_stddev: 0.3
reintegrate_accel_bias: 0.1
reintegrate_gyro_bias: 0.01
# Sliding window
window_size: 4
prior_velocity_sigma: 0.05       # soft prior on the oldest frame's velocity and biases
prior_accel_bias_sigma: 0.02
prior_gyro_bias_sigma: 0.002
old_frame_matches: 300          # LiDAR residuals kept per older frame of the window
solver_iterations: 4
association_rounds: 2
huber_loss: 0.1
max_plane_distance: 1.0
max_plane_residual: 0.5
plane_thickness: 0.1
neighbours: 5
lidar_sigma: 0.05
ground_constraint: true
ground_height_sigma: 0.02        # per frame
ground_tilt_sigma: 0.02          # per frame
degeneracy_eigenvalue: 50.0
# Recovery
max_speed: 5.0
max_accel_bias: 1.0
max_gyro_bias: 0.2
# Local map
map_voxel_size: 1.0
map_points_per_voxel: 20
map_radius: 100.0
global_map_voxel_size: 0.2
