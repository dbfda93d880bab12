# One decision of the D3QN policy (paper eq. 3 and 7). Published by policy_node.
std_msgs/Header header
float32[9] linear_q          # Q1 for the 9 linear-velocity actions
float32[9] angular_q         # Q2 for the 9 angular-velocity actions
uint8 linear_index           # chosen linear action
uint8 angular_index          # chosen angular action
float64 linear_velocity      # m/s sent on /cmd_vel (after the speed cap)
float64 angular_velocity     # rad/s sent on /cmd_vel
bool kept_previous_turn      # beta-consistency (eq. 7) kept the previous angular action
float64 inference_time_ms    # forward pass wall time
