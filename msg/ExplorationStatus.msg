# How far exploration has come (paper eq. 12-13). Published by occupancy_node.
std_msgs/Header header
float64 explored_area        # m^2 of cells that are known (free or occupied)
float64 explorable_area      # m^2 the world offers (ground truth or configured)
float64 explored_ratio       # rho = explored_area / explorable_area, in [0, 1]
float64 map_entropy          # H(m), unknown cells count one unit each
float64 trajectory_length    # m driven since the start of the run
float64 elapsed              # s since the start of the run
