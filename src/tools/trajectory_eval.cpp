// trajectory_eval --estimate A.tum --reference B.tum [--segment METRES]: ATE after Umeyama
// alignment, RPE over segments, final height error; one JSON line on stdout.
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "lidar_active_slam/lio/trajectory.hpp"

int main(int argc, char** argv) {
  std::string estimate, reference;
  double segment = 10.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--estimate" && has_value) {
      estimate = argv[++i];
    } else if (arg == "--reference" && has_value) {
      reference = argv[++i];
    } else if (arg == "--segment" && has_value) {
      segment = std::stod(argv[++i]);
    } else {
      std::cerr << "usage: trajectory_eval --estimate A.tum --reference B.tum [--segment 10]\n";
      return 2;
    }
  }
  if (estimate.empty() || reference.empty() || !(segment > 0.0)) {
    std::cerr << "trajectory_eval: --estimate and --reference are required (segment > 0)\n";
    return 2;
  }
  try {
    namespace lio = lidar_active_slam::lio;
    const lio::TrajectoryErrors e =
        lio::evaluateTrajectory(lio::readTum(estimate), lio::readTum(reference), segment);
    nlohmann::json out;
    out["ate_rmse_m"] = e.ate_rmse_m;
    out["ate_rmse_percent_of_path"] = e.ate_rmse_percent_of_path;
    out["rpe_trans_percent"] = e.rpe_trans_percent;
    out["rpe_rot_deg_per_m"] = e.rpe_rot_deg_per_m;
    out["final_height_error_m"] = e.final_height_error_m;
    out["final_height_error_6dof_start_m"] = e.final_height_error_6dof_start_m;
    out["matched_poses"] = e.matched_poses;
    out["path_length_m"] = e.path_length_m;
    std::cout << out.dump() << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "trajectory_eval: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
