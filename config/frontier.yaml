# frontier_node: nearest-frontier exploration (the paper's baseline, done well). explore_lite's
# names where they mean the same. Lengths in metres, times in seconds, speeds in m/s and rad/s.
map_topic: /map                    # nav_msgs/OccupancyGrid (occupancy_node)
odometry_topic: /lio/odometry      # nav_msgs/Odometry of base_link, in the map's frame
cloud_topic: /velodyne_points      # sensor_msgs/PointCloud2 in the LiDAR's frame
cmd_vel_topic: /cmd_vel
plan_topic: ~plan                  # nav_msgs/Path of the current plan (latched)
drive: true                        # false: guide only (policy_node's guided card): plan, publish the plan every decision, never /cmd_vel
sensor_offset_x: 0.0               # LiDAR frame in base_link (axes aligned)
sensor_offset_y: 0.0
sensor_offset_z: 0.32
control_rate: 10.0                 # Hz of /cmd_vel
max_input_age: 0.15                # an older pose (scan: plus a scan period), or no map, stops the robot
watchdog_rate: 50.0                # Hz of the stale-input check: zero within 0.2 s of the last input
occupied_threshold: 60             # /map percent at and above which a cell is occupied
warn_period: 2.0

# Planning (explore_lite names)
planner_frequency: 2.0             # Hz of replanning, and whenever the goal stops being a frontier
min_frontier_size: 0.6             # m of frontier; smaller clusters are ignored
min_unknown_area: 4.0              # m^2; a frontier onto a smaller enclosed unknown pocket (inside a box) is none
potential_scale: 1.0               # weight of the path length (m)
gain_scale: 0.0                    # weight of the frontier size (m); 0: plain nearest frontier
progress_timeout: 20.0             # s without progress: blacklist the goal (progress: progress_distance
progress_distance: 0.5             #   nearer the goal's region than ever, or progress_area m^2 more map;
progress_area: 2.0                 #   a goal switch alone is none)
unknown_cost: 2.0                  # a step through unknown space costs this many free steps; 0: never
min_goal_distance: 0.6             # m of path; nearer frontier cells are not goals
blacklist_radius: 1.0              # m around a blacklisted goal
goal_hysteresis: 2.0               # a frontier away from the current goal must be this many times nearer (1: none)
goal_commit_radius: 3.0            # m around the current goal that counts as its region

# Costmap from the Scout-mini's footprint
robot_radius: 0.40                 # cells nearer an obstacle are lethal (half width 0.29, half diagonal 0.42)
inflation_radius: 1.2              # the extra cost falls to zero here
inflation_cost: 60.0               # cost added at robot_radius (a free step costs 10)

# Path following (the policy's limits: 1.8 m/s, pi/3 rad/s)
max_linear_speed: 1.8
max_angular_speed: 1.0471975512
lookahead_distance: 1.2            # at full speed (0.5 m + 0.4 s x speed)
rotate_in_place_angle: 0.9         # rad; larger heading errors turn on the spot
heading_gain: 1.5
goal_tolerance: 0.4
slow_distance: 1.5                 # clearance ahead (in the band driving straight sweeps) below which the speed falls
slow_distance_side: 0.5            # clearance beside or diagonally ahead below which the speed falls (1.5: env-3 corridors at 0.49 m/s)
slow_distance_side_people: 1.5     # the same within people_memory s of a person seen (they step out of doors)
side_band: 0.15                    # m beyond the body's half width that still counts as ahead
min_speed: 0.25
body_length: 0.612
body_width: 0.580
safety_margin: 0.04                # around the body in the swept check of each command
deceleration: 1.5                  # assumed when braking (the drive does 2 m/s^2)
reaction_time: 0.3
path_check_distance: 3.0           # path ahead checked against the latest scan
path_clearance: 0.25               # a return this near the path blocks it (a person, a new obstacle)
person_speed: 0.7                  # returns the map does not explain may walk towards the robot this fast
obstacle_min_height: 0.10          # returns between these heights above the ground can touch the body
obstacle_max_height: 0.40          # (the body's band, and the mapper's: what the checks see, the map gets)
obstacle_range: 4.0

# Getting unstuck
stuck_timeout: 5.0                 # s without moving stuck_distance: recover
stuck_distance: 0.25
blocked_timeout: 6.0               # s blocked on one goal: blacklist it
blacklist_retries: 2               # times the blacklist is forgiven when every frontier left is on it
unreachable_patience: 15.0         # s with frontiers left but none reachable before done (recovering meanwhile)
recovery_rotate_time: 3.0          # turn on the spot ...
recovery_backoff_time: 1.5         # ... then back off
recovery_backoff_speed: 0.2

# People (they walk their routes and do not avoid the robot): small clusters of returns are
# tracked; one predicted to come nearer than avoid_clearance within avoid_horizon gets the robot
# out of its way (forward, aside or back, whichever keeps it farthest and passes the swept check).
avoid_people: true
person_radius: 0.35                # m around a tracked cluster's centre
moving_speed: 0.25                 # m/s above which a tracked cluster is moving
moving_distance: 1.5               # m a cluster the map explains (a person's old trail) must walk to be moving
avoid_horizon: 3.0                 # s of constant-velocity prediction
avoid_clearance: 0.5               # m wanted between the body and a person
avoid_slow_speed: 0.5              # m/s at most while a person is within avoid_slow_radius (dodges excepted)
avoid_slow_radius: 4.0             # m
people_memory: 120.0               # s after the last person seen that the follower drives as among people
people_confirm_scans: 8            # scans a moving track must have been seen to count for people_memory
avoid_dodge_min_safety_scale: 0.5  # with the safety filter on: no way out it would slow below this fraction

# The safety filter (beyond the paper) on every command: on on the robot, off in evaluate unless
# --safety-filter on. It reads the scan band above (obstacle_min_height .. obstacle_max_height);
# the names are safety_filter_node's with the prefix safety_ (config/safety_filter.yaml explains them).
safety_enabled: true
safety_stop_margin: 0.15
safety_linear_deceleration: 1.0
safety_angular_deceleration: 2.0
safety_reaction_time: 0.15
safety_obstacle_speed: 0.7
