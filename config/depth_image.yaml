# depth_image_node: cylindrical projection of the LiDAR scan (paper eq. 1). Angles in radians.
input_topic: /velodyne_points
output_topic: /active_slam/depth_image
view_topic: /active_slam/depth_image_view   # mono8 picture for rviz (near bright, no return black); "" = off
view_near_range: 0.4    # m drawn white
view_far_range: 20.0    # m and beyond drawn dark grey
view_row_scale: 4       # rows repeated so the 16-row image is not a thin line
input_silence_warning: 3.0  # s without a cloud before the node warns (naming the topic)
height: 16              # rows; one per VLP-16 beam
width: 256              # columns over 360 deg
fov_up: 0.261799387799  # elevation of the highest beam (+15 deg)
fov_down: -0.261799387799  # elevation of the lowest beam (-15 deg)
min_range: 0.4          # m, closer returns are ignored
max_range: 80.0         # m, farther returns are ignored
no_return_value: 80.0   # m written where no return fell (nothing closer than max_range)
row_source: auto        # auto | ring | elevation
scan_period: 0.1        # s per revolution, for azimuth-derived point times
clockwise: true         # spin direction seen from above, for azimuth-derived point times
# De-skew of the raw sweep before encoding (lio::deskewWithImu): the gyro integrated over the sweep
# and the odometry's velocity move every point to the LiDAR frame at the sweep's end, on arrival.
# A sweep the IMU does not cover is encoded as it came (a warning says so).
deskew: imu             # imu | none (the cloud is already de-skewed, e.g. /lio/cloud_deskewed)
imu_topic: /imu/data
odometry_topic: ""      # nav_msgs/Odometry for the translation (launch files: /lio/odometry); "" = rotation only
odometry_max_age: 0.5   # s; an older velocity is not used
max_imu_gap: 0.05       # s; readings further apart, or the newest this much before the sweep's end: no de-skew
imu_buffer: 1.0         # s of IMU readings kept
lidar_in_imu_x: 0.0     # the LiDAR in the IMU frame (as config/lio.yaml)
lidar_in_imu_y: 0.0
lidar_in_imu_z: 0.17
lidar_in_imu_roll: 0.0
lidar_in_imu_pitch: 0.0
lidar_in_imu_yaw: 0.0
imu_in_base_roll: 0.0   # the IMU in base_link, to turn the odometry's velocity
imu_in_base_pitch: 0.0
imu_in_base_yaw: 0.0
