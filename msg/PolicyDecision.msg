# One decision of the D3QN policy (paper eq. 3 and 7). Published by policy_node.
std_msgs/Header header
float32[9] linear_q          # Q1 for the 9 linear-velocity actions
float32[9] angular_q         # Q2 for the 9 angular-velocity actions
uint8 linear_index           # chosen linear action
uint8 angular_index          # chosen angular action
float64 chosen_linear_velocity   # m/s, the action table's value at linear_index
float64 chosen_angular_velocity  # rad/s, the action table's value at angular_index
float64 linear_velocity      # m/s executed: sent on /cmd_vel (capped when max_linear_speed > 0)
float64 angular_velocity     # rad/s executed: sent on /cmd_vel
bool speed_capped            # the safety cap lowered the chosen linear velocity
bool kept_previous_turn      # beta-consistency (eq. 7) kept the previous angular action
float64 inference_time_ms    # forward pass wall time
# Latency, wall clock of the policy_node's host (header.stamp is the scan's stamp, carried from the
# cloud through the depth image): when the depth image that caused this decision arrived, and when
# the /cmd_vel it caused was published. latency_probe_node joins them with the scan's arrival.
time input_received
time cmd_vel_published
