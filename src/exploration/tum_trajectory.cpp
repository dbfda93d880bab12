#include "lidar_active_slam/exploration/tum_trajectory.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lidar_active_slam::exploration {

bool TumTrajectory::add(const TumPose& p) {
  for (double v : {p.time, p.x, p.y, p.z, p.qx, p.qy, p.qz, p.qw}) {
    if (!std::isfinite(v)) return false;
  }
  const double norm = std::sqrt(p.qx * p.qx + p.qy * p.qy + p.qz * p.qz + p.qw * p.qw);
  if (std::fabs(norm - 1.0) > 1e-3) return false;
  if (!poses_.empty() && p.time <= poses_.back().time) return false;
  poses_.push_back(p);
  return true;
}

void TumTrajectory::write(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write the trajectory " + path);
  out << "# timestamp tx ty tz qx qy qz qw\n";
  char line[256];
  for (const TumPose& p : poses_) {
    std::snprintf(line, sizeof(line), "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.time, p.x, p.y,
                  p.z, p.qx, p.qy, p.qz, p.qw);
    out << line;
  }
  if (!out) throw std::runtime_error("error writing the trajectory " + path);
}

std::vector<TumPose> readTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the trajectory " + path);
  std::vector<TumPose> poses;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    TumPose p;
    std::string extra;
    if (!(fields >> p.time >> p.x >> p.y >> p.z >> p.qx >> p.qy >> p.qz >> p.qw) ||
        (fields >> extra)) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": not 't x y z qx qy qz qw'");
    }
    poses.push_back(p);
  }
  return poses;
}

}  // namespace lidar_active_slam::exploration
