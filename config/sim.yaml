# sim_node: the Bullet/Embree simulator of a Scout-mini with a VLP-16 and an IMU. SI units, radians.
# World: sdf (Gazebo .world / model.sdf), map (map_server YAML + image) or procedural.
world_type: procedural
world_file: ""            # the .world or map .yaml for sdf / map
model_path: ""            # dir1:dir2 for model:// URIs, like GAZEBO_MODEL_PATH
wall_height: 2.5          # m, walls extruded from a map
pedestrians_file: ""      # YAML of people; "" = <world_file stem>.pedestrians.yaml when present
procedural_size_x: 40.0   # m, 20 .. 400
procedural_size_y: 40.0   # m
procedural_seed: 1
procedural_open_fraction: 0.3   # share of open areas among the blocks
procedural_room_clutter: 0.04   # obstacles per m^2 in rooms
procedural_open_clutter: 0.06   # obstacles per m^2 in open areas
procedural_pedestrians: 0       # people walking corridors (0.7 m/s)
procedural_ramps: 0             # gentle round hills driven over (chassis_motion gives height, roll, pitch)
procedural_ramp_height: 0.2     # m (over a 3 m smootherstep run)
add_ground_plane: true    # add z = 0 when the world has no plane
# Episode
use_world_start: true     # start where the world says (procedural: a free corridor pose)
start_x: 0.0
start_y: 0.0
start_yaw: 0.0
seed: 1                   # noise seed; the same seed, world and commands repeat bit for bit
real_time_factor: 1.0     # sim seconds per wall second; 0 = as fast as possible
physics_rate: 200.0       # Hz; collisions are checked every step
odom_rate: 50.0           # Hz of /ground_truth/odom (divides physics_rate)
publish_tf: false         # broadcast world_frame -> base_frame (ground truth) on /tf at odom_rate
ground_truth_stem: ""     # when set, each reset writes <stem>_occupancy/_explorable map_server maps and sets /sim/explorable_area (m^2)
cylinder_segments: 32     # facets of cylinders in the ray-cast scene
# Scout-mini drive
max_linear_speed: 2.0         # m/s
max_angular_speed: 2.5        # rad/s
max_linear_acceleration: 2.0  # m/s^2
max_angular_acceleration: 4.0  # rad/s^2
max_wheel_speed: 3.0          # m/s per track
track_width: 0.49             # m
skid_factor: 1.5              # ICR expansion of skid steering
command_timeout: 0.5          # s without /cmd_vel before the robot stops
# VLP-16
lidar_rings: 16
lidar_lowest_elevation: -0.261799387799   # ring 0, -15 deg
lidar_highest_elevation: 0.261799387799   # +15 deg
lidar_firings_per_revolution: 1800        # 0.2 deg at 10 Hz
lidar_rate: 10.0              # Hz (divides physics_rate)
lidar_min_range: 0.4          # m
lidar_max_range: 80.0         # m (the paper's setting; the VLP-16 reaches 100 m)
lidar_range_noise_stddev: 0.01  # m
lidar_mount_x: 0.0            # m, velodyne in base_link (see urdf/scout_mini.urdf)
lidar_mount_y: 0.0
lidar_mount_z: 0.32
lidar_body_occlusion: false   # the chassis blocks the beams that meet it (the lowest rings)
# Chassis motion beyond the planar drive (off: the robot drives on z = 0, level)
chassis_motion: false
chassis_vibration_roll: 0.0   # rad, amplitude at chassis_vibration_speed and above
chassis_vibration_pitch: 0.0  # rad
chassis_vibration_heave: 0.0  # m
chassis_vibration_speed: 1.0  # m/s
chassis_bump_spacing: 0.0     # m between bumps on the floor (0 = none; else >= 4 bump radii)
chassis_bump_height: 0.02     # m
chassis_bump_radius: 0.15     # m
# IMU (MEMS densities, Kalibr convention)
imu_rate: 200.0                     # Hz (divides physics_rate)
imu_accel_noise_density: 2.0e-3     # m/s^2/sqrt(Hz)
imu_gyro_noise_density: 1.7e-4      # rad/s/sqrt(Hz)
imu_accel_bias_random_walk: 3.0e-3  # m/s^3/sqrt(Hz)
imu_gyro_bias_random_walk: 2.0e-5   # rad/s^2/sqrt(Hz)
imu_accel_bias_initial_stddev: 0.05  # m/s^2
imu_gyro_bias_initial_stddev: 2.0e-3  # rad/s
imu_gravity: 9.80665
imu_mount_x: 0.0              # m, imu_link in base_link
imu_mount_y: 0.0
imu_mount_z: 0.15
imu_mount_roll: 0.0
imu_mount_pitch: 0.0
imu_mount_yaw: 0.0
# Frames
world_frame: world
base_frame: base_link
lidar_frame: velodyne
imu_frame: imu_link
