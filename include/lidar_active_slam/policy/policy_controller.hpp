#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_active_slam/policy/policy.hpp"

namespace lidar_active_slam::policy {

/// What the robot is told to do: a velocity, or stop with the reason.
struct DriveCommand {
  bool publish = false;  ///< false: nothing to send now (inputs fresh, next depth image decides)
  bool stop = true;      ///< zero velocity
  std::string stop_reason;
  Decision decision;  ///< valid when decision.ok
  double linear = 0.0;
  double angular = 0.0;
};

/// The policy behind the "never drive blind" rule: one decision per depth image (10 Hz, the LiDAR
/// rate) when the local map is fresh; zero velocity with the reason for missing, stale or
/// malformed inputs, for a failed decision and when time goes backwards. Times are seconds on one
/// clock (the node's).
class PolicyController {
 public:
  PolicyController(Policy* policy, double max_input_age);

  /// Stores the map; a malformed one is refused (the reason returned, "" when accepted).
  std::string onLocalMap(const Frame& map, double now);
  /// Decides on this depth image; `allowed`: the safety action mask (Policy::decide), empty for
  /// none.
  DriveCommand onDepthImage(const Frame& depth, double now,
                            const std::vector<std::uint8_t>& allowed = {});
  /// Called by a timer: a zero command while depth images are missing or stale.
  DriveCommand onTimer(double now);

 private:
  DriveCommand stop(const std::string& reason);
  /// When `now` is before the latest input (time went backwards), forgets every input and returns
  /// why; "" otherwise.
  std::string resetIfTimeWentBack(double now);
  /// Clears the stacks after a gap, so old frames never mix with new ones.
  void forgetAfterGap();

  Policy* policy_;
  double max_input_age_;
  double last_depth_ = -1.0;
  double last_map_ = -1.0;
  std::string map_error_;
  bool gap_ = false;
};

/// Empty, or a sentence naming a bad max_input_age.
std::string validateMaxInputAge(double max_input_age);

}  // namespace lidar_active_slam::policy
