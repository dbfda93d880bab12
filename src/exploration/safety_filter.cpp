#include "lidar_active_slam/exploration/safety_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::exploration {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// Below this a speed is no motion (m/s or rad/s).
constexpr double kStill = 1e-3;

/// What stopping a command takes: its speed (m/s, or rad/s on the spot), the drive's braking,
/// the reaction time and how fast an obstacle may close in meanwhile (none for a turn on the spot).
struct Braking {
  double speed = 0.0;
  double deceleration = 1.0;
  double closing = 0.0;
  double reaction = 0.0;
  /// reaction v + v^2 / (2 a) + closing (reaction + v / a).
  double stopping(double v) const {
    return reaction * v + v * v / (2.0 * deceleration) + closing * (reaction + v / deceleration);
  }
  /// The fastest speed that stops within `free` (SafetyFilter::maxSpeed).
  double fastest(double free) const {
    return SafetyFilter::maxSpeed(free, deceleration, reaction, closing);
  }
};

Braking brakingOf(const SafetyFilterConfig& c, bool turning_on_spot, double linear,
                  double angular) {
  Braking b;
  b.speed = turning_on_spot ? std::abs(angular) : std::abs(linear);
  b.deceleration = turning_on_spot ? c.angular_deceleration : c.linear_deceleration;
  b.closing = turning_on_spot ? 0.0 : c.obstacle_speed;
  b.reaction = c.reaction_time;
  return b;
}
constexpr double kPi = 3.14159265358979323846;

bool positive(double value) { return std::isfinite(value) && value > 0.0; }
bool nonNegative(double value) { return std::isfinite(value) && value >= 0.0; }

std::string format(const char* pattern, double a, double b, double c) {
  char text[160];
  std::snprintf(text, sizeof(text), pattern, a, b, c);
  return text;
}

}  // namespace

std::string SafetyFilterConfig::validate() const {
  using common::badValue;
  if (!positive(footprint_front))
    return badValue("footprint_front", footprint_front, "must be > 0");
  if (!positive(footprint_rear)) return badValue("footprint_rear", footprint_rear, "must be > 0");
  if (!positive(footprint_left)) return badValue("footprint_left", footprint_left, "must be > 0");
  if (!positive(footprint_right)) {
    return badValue("footprint_right", footprint_right, "must be > 0");
  }
  if (!nonNegative(stop_margin)) return badValue("stop_margin", stop_margin, "must be >= 0");
  if (!positive(linear_deceleration)) {
    return badValue("linear_deceleration", linear_deceleration, "must be > 0 m/s^2");
  }
  if (!positive(angular_deceleration)) {
    return badValue("angular_deceleration", angular_deceleration, "must be > 0 rad/s^2");
  }
  if (!nonNegative(reaction_time)) return badValue("reaction_time", reaction_time, "must be >= 0");
  if (!nonNegative(obstacle_speed)) {
    return badValue("obstacle_speed", obstacle_speed, "must be >= 0");
  }
  if (!std::isfinite(min_obstacle_height)) {
    return badValue("min_obstacle_height", min_obstacle_height, "must be finite");
  }
  if (!std::isfinite(max_obstacle_height) || max_obstacle_height <= min_obstacle_height) {
    return badValue("max_obstacle_height", max_obstacle_height,
                    "must be finite and above min_obstacle_height");
  }
  if (!std::isfinite(base_link_height)) {
    return badValue("base_link_height", base_link_height, "must be finite");
  }
  if (!std::isfinite(sensor_offset_x)) {
    return badValue("sensor_offset_x", sensor_offset_x, "must be finite");
  }
  if (!std::isfinite(sensor_offset_y)) {
    return badValue("sensor_offset_y", sensor_offset_y, "must be finite");
  }
  if (!std::isfinite(sensor_offset_z)) {
    return badValue("sensor_offset_z", sensor_offset_z, "must be finite");
  }
  if (!positive(path_step) || path_step > 0.5) {
    return badValue("path_step", path_step, "must be in (0, 0.5] m");
  }
  return "";
}

SafetyFilter::SafetyFilter(const SafetyFilterConfig& config) : config_(config) {
  const std::string why = config_.validate();
  if (!why.empty()) throw std::invalid_argument("safety filter: " + why);
}

double SafetyFilter::depthInside(double x, double y, double grow) const {
  return std::min(std::min(config_.footprint_front + grow - x, x + config_.footprint_rear + grow),
                  std::min(config_.footprint_left + grow - y, y + config_.footprint_right + grow));
}

void SafetyFilter::setScan(const common::LidarScan& scan) {
  xy_.clear();
  xy_.reserve(scan.points.size());
  for (const common::LidarPoint& p : scan.points) {
    const double x = double{p.x} + config_.sensor_offset_x;
    const double y = double{p.y} + config_.sensor_offset_y;
    const double height = double{p.z} + config_.sensor_offset_z + config_.base_link_height;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(height)) continue;
    if (height < config_.min_obstacle_height || height > config_.max_obstacle_height) continue;
    if (depthInside(x, y, 0.0) > 0.0) continue;  // the robot's own body
    xy_.push_back(static_cast<float>(x));
    xy_.push_back(static_cast<float>(y));
  }
}

void SafetyFilter::setObstacles(std::vector<float> xy) {
  if (xy.size() % 2 != 0) throw std::invalid_argument("safety filter: odd obstacle coordinates");
  xy_.clear();
  for (std::size_t i = 0; i < xy.size(); i += 2) {
    if (!std::isfinite(xy[i]) || !std::isfinite(xy[i + 1])) continue;
    if (depthInside(xy[i], xy[i + 1], 0.0) > 0.0) continue;
    xy_.push_back(xy[i]);
    xy_.push_back(xy[i + 1]);
  }
}

double SafetyFilter::freeTravel(double linear, double angular, double horizon) const {
  const bool turning_on_spot = std::abs(linear) < kStill;
  if ((turning_on_spot && std::abs(angular) < kStill) || !(horizon > 0.0)) return kInfinity;
  const double margin = config_.stop_margin;
  // The farthest corner of the grown footprint from base_link.
  const double corner =
      std::hypot(std::max(config_.footprint_front, config_.footprint_rear) + margin,
                 std::max(config_.footprint_left, config_.footprint_right) + margin);
  // Steps along the path: path_step of arc, or the angle that moves the farthest corner that far.
  const double step = turning_on_spot ? config_.path_step / corner : config_.path_step;
  // A bounded path however far the horizon: a 1e300 m/s command's path did not fit in a vector.
  horizon = std::min(horizon, turning_on_spot ? 2.0 * kPi + step : kMaxPathHorizon);
  const auto steps = static_cast<int>(std::ceil(horizon / step));
  const double curvature = turning_on_spot ? 0.0 : angular / linear;
  const double direction = linear < 0.0 ? -1.0 : 1.0;
  const double spin = angular < 0.0 ? -1.0 : 1.0;
  // Nothing farther than this from base_link can meet the footprint within the horizon.
  const double reach = (turning_on_spot ? 0.0 : horizon) + corner + config_.path_step;

  // The poses along the path do not depend on the point: computed once, not once per point
  // (the trigonometry dominated with a full 29k-point scan).
  struct PathPose {
    double x, y, c, sn;
  };
  std::vector<PathPose> poses(static_cast<std::size_t>(steps) + 1);
  for (int k = 1; k <= steps; ++k) {
    const double s = std::min(k * step, horizon);
    double x = 0.0;
    double y = 0.0;
    double heading = 0.0;
    if (turning_on_spot) {
      heading = spin * s;
    } else {
      const double u = direction * s;  // signed distance along the heading
      heading = curvature * u;
      if (std::abs(curvature) < 1e-9) {
        x = u;
        y = 0.5 * curvature * u * u;
      } else {
        x = std::sin(heading) / curvature;
        y = (1.0 - std::cos(heading)) / curvature;
      }
    }
    poses[static_cast<std::size_t>(k)] = {x, y, std::cos(heading), std::sin(heading)};
  }

  int first_blocked = steps + 1;
  for (std::size_t i = 0; i + 1 < xy_.size(); i += 2) {
    const double px = xy_[i];
    const double py = xy_[i + 1];
    if (px * px + py * py > reach * reach) continue;
    // Every pose of the path keeps base_link on the arc's circle (radius |1/curvature| about
    // (0, 1/curvature); a straight path: the x axis), so the grown footprint, within `corner` of
    // base_link, never leaves the band of that width around it: a point outside cannot block.
    if (!turning_on_spot) {
      if (std::abs(curvature) < 1e-9) {
        if (std::abs(py) > corner + 1e-6) continue;
      } else {
        const double radius = 1.0 / curvature;
        if (std::abs(std::hypot(px, py - radius) - std::abs(radius)) > corner + 1e-6) continue;
      }
    }
    // A point counts only where the motion takes the grown footprint deeper onto it than it is
    // now, so that something just behind does not hold the robot up when it drives away.
    const double depth_now = depthInside(px, py, margin);
    for (int k = 1; k < first_blocked; ++k) {
      const PathPose& pose = poses[static_cast<std::size_t>(k)];
      const double dx = px - pose.x;
      const double dy = py - pose.y;
      const double depth =
          depthInside(pose.c * dx + pose.sn * dy, -pose.sn * dx + pose.c * dy, margin);
      if (depth > 0.0 && depth > depth_now + 1e-9) {
        first_blocked = k;
        break;
      }
    }
  }
  if (first_blocked > steps) return kInfinity;
  // The last pose checked free before the first blocked one.
  return (first_blocked - 1) * step;
}

bool SafetyFilter::keepsAtLeast(double linear, double angular, double min_scale) const {
  if (!config_.enabled) return true;
  const bool turning_on_spot = std::abs(linear) < kStill;
  if (turning_on_spot && std::abs(angular) < kStill) return true;
  if (!std::isfinite(linear) || !std::isfinite(angular)) return false;
  const Braking braking = brakingOf(config_, turning_on_spot, linear, angular);
  const double speed = braking.speed;
  const double full = braking.stopping(speed);
  if (!turning_on_spot && !(full + config_.path_step <= kMaxPathHorizon)) {
    const SafeCommand safe = limit(linear, angular);
    return !safe.stopped && !(safe.limited && safe.scale < min_scale);
  }
  // limit() keeps at least min_scale of the command exactly when the free travel fits the
  // stopping distance of min_scale x speed (maxSpeed grows with the room): look that far only.
  const double slow = std::max(min_scale * speed, kStill);
  const double need = braking.stopping(slow);
  const double free = freeTravel(linear, angular, std::min(need, full) + config_.path_step);
  if (!(free < kInfinity)) return true;
  const double allowed = braking.fastest(free);
  if (speed <= allowed) return true;
  const double scale = allowed < kStill ? 0.0 : allowed / speed;
  return scale > 0.0 && scale >= min_scale;
}

double SafetyFilter::maxSpeed(double free, double deceleration, double reaction, double closing) {
  if (!(free < kInfinity)) return kInfinity;
  // reaction v + v^2 / (2 a) + closing (reaction + v / a) = free, the positive root.
  const double b = reaction + closing / deceleration;
  const double c = closing * reaction - free;
  if (c >= 0.0) return 0.0;
  return deceleration * (-b + std::sqrt(b * b - 2.0 * c / deceleration));
}

SafeCommand SafetyFilter::limit(double linear, double angular) const {
  SafeCommand out;
  out.linear = linear;
  out.angular = angular;
  out.free_travel = kInfinity;
  if (!config_.enabled) return out;
  if (!std::isfinite(linear) || !std::isfinite(angular)) {
    out.linear = out.angular = 0.0;
    out.scale = 0.0;
    out.limited = out.stopped = true;
    out.reason = "the command is not a number";
    return out;
  }
  const bool turning_on_spot = std::abs(linear) < kStill;
  if (turning_on_spot && std::abs(angular) < kStill) return out;

  const Braking braking = brakingOf(config_, turning_on_spot, linear, angular);
  const double speed = braking.speed;
  const double stopping = braking.stopping(speed);
  // Along a path the filter looks no farther than kMaxPathHorizon: free that far is room for
  // that far only, and a faster command is slowed to what stops within it.
  const bool beyond_horizon =
      !turning_on_spot && !(stopping + config_.path_step <= kMaxPathHorizon);
  out.free_travel = freeTravel(linear, angular, stopping + config_.path_step);
  const bool free_to_horizon = beyond_horizon && !(out.free_travel < kInfinity);
  if (free_to_horizon) out.free_travel = kMaxPathHorizon;
  const double allowed = braking.fastest(out.free_travel);
  if (speed <= allowed) return out;

  const char* unit = turning_on_spot ? "rad" : "m";
  out.limited = true;
  if (free_to_horizon) {
    out.scale = allowed / speed;
    out.linear = linear * out.scale;
    out.angular = angular * out.scale;
    out.reason = format(
        "slowed from %.3g to %.2f m/s: the filter looks no farther than %.0f m "
        "along the path",
        speed, allowed, kMaxPathHorizon);
    return out;
  }
  out.scale = allowed < kStill ? 0.0 : allowed / speed;
  out.linear = linear * out.scale;
  out.angular = angular * out.scale;
  if (out.scale == 0.0) {
    out.stopped = true;
    out.reason = format(turning_on_spot
                            ? "stopped: an obstacle in the turn, %.2f rad free beyond the %.2f m "
                              "margin (%.2f rad/s commanded)"
                            : "stopped: an obstacle in the swept path, %.2f m free beyond the "
                              "%.2f m margin (%.2f m/s commanded)",
                        out.free_travel, config_.stop_margin, speed);
  } else {
    out.reason =
        format("slowed from %.2f to %.2f: an obstacle %.2f ", speed, allowed, out.free_travel) +
        unit + " along the path";
  }
  return out;
}

}  // namespace lidar_active_slam::exploration
