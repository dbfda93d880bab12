#pragma once

#include <string>
#include <vector>

namespace lidar_active_slam::exploration {

/// One pose of a trajectory in the TUM RGB-D format ("t x y z qx qy qz qw", seconds, metres),
/// which evo, the TUM scripts and most SLAM evaluations read.
struct TumPose {
  double time = 0.0;
  double x = 0.0, y = 0.0, z = 0.0;
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;
};

/// Collects poses in time order; non-finite poses, non-unit quaternions and poses older than the
/// last are refused (false), so the file is always readable by the evaluation tools.
class TumTrajectory {
 public:
  bool add(const TumPose& pose);
  const std::vector<TumPose>& poses() const { return poses_; }
  /// Writes one line per pose with a comment header; throws std::runtime_error naming the file.
  void write(const std::string& path) const;

 private:
  std::vector<TumPose> poses_;
};

/// Reads a TUM file (comments and blank lines skipped); throws std::runtime_error naming the file
/// and line of anything else that is not eight numbers.
std::vector<TumPose> readTum(const std::string& path);

}  // namespace lidar_active_slam::exploration
