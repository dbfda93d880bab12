#include "lidar_active_slam/exploration/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::exploration {

std::string FollowerConfig::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(max_linear_speed) || max_linear_speed > 1.8 + 1e-9) {
    return common::badValue("max_linear_speed", max_linear_speed,
                            "must be in (0, 1.8] m/s (the policy's limit)");
  }
  if (!positive(max_angular_speed) || max_angular_speed > 1.0471975512 + 1e-9) {
    return common::badValue("max_angular_speed", max_angular_speed,
                            "must be in (0, pi/3] rad/s (the policy's limit)");
  }
  if (!positive(lookahead_distance)) {
    return common::badValue("lookahead_distance", lookahead_distance, "must be > 0 m");
  }
  if (!positive(rotate_in_place_angle) || rotate_in_place_angle > 3.2) {
    return common::badValue("rotate_in_place_angle", rotate_in_place_angle,
                            "must be in (0, pi] rad");
  }
  if (!positive(heading_gain)) return common::badValue("heading_gain", heading_gain, "must be > 0");
  if (!positive(goal_tolerance)) {
    return common::badValue("goal_tolerance", goal_tolerance, "must be > 0 m");
  }
  if (!positive(slow_distance)) {
    return common::badValue("slow_distance", slow_distance, "must be > 0 m");
  }
  if (!positive(slow_distance_side)) {
    return common::badValue("slow_distance_side", slow_distance_side, "must be > 0 m");
  }
  if (!positive(slow_distance_side_people)) {
    return common::badValue("slow_distance_side_people", slow_distance_side_people,
                            "must be > 0 m");
  }
  if (!std::isfinite(side_band) || side_band < 0.0) {
    return common::badValue("side_band", side_band, "must be >= 0 m");
  }
  if (!std::isfinite(min_speed) || min_speed < 0.0 || min_speed > max_linear_speed) {
    return common::badValue("min_speed", min_speed, "must be in [0, max_linear_speed] m/s");
  }
  if (!positive(body_length)) return common::badValue("body_length", body_length, "must be > 0 m");
  if (!positive(body_width)) return common::badValue("body_width", body_width, "must be > 0 m");
  if (!std::isfinite(safety_margin) || safety_margin < 0.0 || safety_margin > 1.0) {
    return common::badValue("safety_margin", safety_margin, "must be in [0, 1] m");
  }
  if (!positive(deceleration)) {
    return common::badValue("deceleration", deceleration, "must be > 0 m/s^2");
  }
  if (!std::isfinite(reaction_time) || reaction_time < 0.0) {
    return common::badValue("reaction_time", reaction_time, "must be >= 0 s");
  }
  if (!positive(path_check_distance)) {
    return common::badValue("path_check_distance", path_check_distance, "must be > 0 m");
  }
  if (!std::isfinite(person_speed) || person_speed < 0.0 || person_speed > 3.0) {
    return common::badValue("person_speed", person_speed, "must be in [0, 3] m/s");
  }
  if (!std::isfinite(path_clearance) || path_clearance < 0.0) {
    return common::badValue("path_clearance", path_clearance, "must be >= 0 m");
  }
  return "";
}

PathFollower::PathFollower(const FollowerConfig& config) : config_(config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument(why);
}

void PathFollower::setPath(const std::vector<Point2>& path) {
  path_ = path;
  progress_ = 0;
}

void PathFollower::clear() {
  path_.clear();
  progress_ = 0;
  straight_way_out_ = 0;
}

namespace {
constexpr double kHalfPi = 1.5707963267948966;
}  // namespace

double PathFollower::clearance(const Obstacles& obstacles) const {
  const double hx = 0.5 * config_.body_length;
  const double hy = 0.5 * config_.body_width;
  double best = std::numeric_limits<double>::infinity();
  for (const Point2& p : obstacles.scan) best = std::min(best, outlineDistance(p.x, p.y, hx, hy));
  const double half_cell = 0.5 * obstacles.cell_size;
  for (const Point2& p : obstacles.map_cells) {
    best = std::min(best, std::max(0.0, outlineDistance(p.x, p.y, hx, hy) - half_cell));
  }
  return best;
}

PathFollower::Clearances PathFollower::clearances(const Obstacles& obstacles) const {
  const double hx = 0.5 * config_.body_length;
  const double hy = 0.5 * config_.body_width;
  const double band = hy + config_.side_band;
  Clearances best{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  const auto visit = [&](const Point2& p, double shrink) {
    if (p.x > hx && std::fabs(p.y) <= band) {
      best.ahead = std::min(best.ahead, std::max(0.0, p.x - hx - shrink));
    } else {
      best.side = std::min(best.side, std::max(0.0, outlineDistance(p.x, p.y, hx, hy) - shrink));
    }
  };
  for (const Point2& p : obstacles.scan) visit(p, 0.0);
  for (const Point2& p : obstacles.map_cells) visit(p, 0.5 * obstacles.cell_size);
  return best;
}

double PathFollower::clearanceSpeed(const Obstacles& obstacles) const {
  const Clearances c = clearances(obstacles);
  const double scale = std::min(
      std::clamp(c.ahead / config_.slow_distance, 0.0, 1.0),
      std::clamp(
          c.side / (among_people_ ? config_.slow_distance_side_people : config_.slow_distance_side),
          0.0, 1.0));
  return std::max(config_.min_speed, scale * config_.max_linear_speed);
}

bool PathFollower::safe(double linear, double angular, const Obstacles& obstacles,
                        double floor) const {
  const double hx = 0.5 * config_.body_length;
  const double hy = 0.5 * config_.body_width;
  const double horizon =
      std::max({0.5, std::fabs(linear) / config_.deceleration + config_.reaction_time,
                std::fabs(angular) / 4.0 + config_.reaction_time});
  const double reach = (std::fabs(linear) + config_.person_speed) * horizon + std::hypot(hx, hy) +
                       config_.safety_margin + obstacles.cell_size;
  const double reach2 = reach * reach;
  const double half_cell = 0.5 * obstacles.cell_size;
  // The nearest obstacle to the outline at a pose along the arc: as things stand (`still`), and
  // with what the map does not explain (perhaps a person) walking towards the robot (`grown`).
  struct Nearest {
    double still;
    double grown;
  };
  const auto nearest = [&](double px, double py, double yaw, double t) {
    const double c = std::cos(yaw);
    const double s = std::sin(yaw);
    Nearest best{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    const auto visit = [&](const std::vector<Point2>& points, double shrink, double growth) {
      for (const Point2& p : points) {
        if (p.x * p.x + p.y * p.y > reach2) continue;
        const double dx = p.x - px;
        const double dy = p.y - py;
        const double d =
            std::max(0.0, outlineDistance(c * dx + s * dy, -s * dx + c * dy, hx, hy) - shrink);
        best.still = std::min(best.still, d);
        best.grown = std::min(best.grown, std::max(0.0, d - growth));
      }
    };
    visit(obstacles.scan, 0.0, 0.0);
    visit(obstacles.map_cells, half_cell, 0.0);
    visit(obstacles.unmapped, 0.0, config_.person_speed * t);
    return best;
  };
  const Nearest start = nearest(0.0, 0.0, 0.0, 0.0);
  constexpr double kDt = 0.1;
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  for (double t = kDt; t <= horizon + 1e-9; t += kDt) {
    x += linear * kDt * std::cos(yaw + 0.5 * angular * kDt);
    y += linear * kDt * std::sin(yaw + 0.5 * angular * kDt);
    yaw += angular * kDt;
    const Nearest d = nearest(x, y, yaw, t);
    // Whether the motion itself brings the body nearer is judged on things as they stand: the
    // walking margin alone would shrink every distance and forbid even driving away (a robot
    // beside an unmapped obstacle was wedged for good that way).
    if (floor >= 0.0) {
      if (d.still < floor && d.still < start.still - 1e-3) return false;
    } else if (d.grown <= config_.safety_margin && d.still < start.still - 1e-3) {
      return false;
    }
  }
  return true;
}

double PathFollower::safeFraction(double linear, double angular, const Obstacles& obstacles) const {
  for (const double f : {1.0, 0.5, 0.25}) {
    if (safe(f * linear, f * angular, obstacles)) return f;
  }
  return 0.0;
}

FollowCommand PathFollower::follow(const Pose2D& pose, const Obstacles& obstacles) {
  FollowCommand out;
  if (path_.empty()) return out;
  const double c = std::cos(pose.yaw);
  const double s = std::sin(pose.yaw);
  const auto toBody = [&](const Point2& p) {
    const double dx = p.x - pose.x;
    const double dy = p.y - pose.y;
    return Point2{c * dx + s * dy, -s * dx + c * dy};
  };
  const Point2& end = path_.back();
  if (std::hypot(end.x - pose.x, end.y - pose.y) <= config_.goal_tolerance) {
    out.status = FollowStatus::kArrived;
    return out;
  }
  // Progress: the nearest segment from the current one on (a few ahead).
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_segment = progress_;
  Point2 projection = path_[progress_];
  for (std::size_t i = progress_; i + 1 < path_.size() && i < progress_ + 20; ++i) {
    const Point2& a = path_[i];
    const Point2& b = path_[i + 1];
    const double vx = b.x - a.x;
    const double vy = b.y - a.y;
    const double len2 = vx * vx + vy * vy;
    const double t =
        len2 > 0.0 ? std::clamp(((pose.x - a.x) * vx + (pose.y - a.y) * vy) / len2, 0.0, 1.0) : 0.0;
    const Point2 q{a.x + t * vx, a.y + t * vy};
    const double d = std::hypot(q.x - pose.x, q.y - pose.y);
    if (d < best) {
      best = d;
      best_segment = i;
      projection = q;
    }
  }
  if (path_.size() == 1) projection = path_[0];
  progress_ = best_segment;
  // Walk the path from the projection: the lookahead point, and the scan check of the stretch
  // ahead (a person or a new obstacle on it blocks the path within this scan).
  const double lookahead_distance =
      std::min(config_.lookahead_distance, 0.5 + 0.4 * std::fabs(last_linear_));
  Point2 lookahead = path_.back();
  bool have_lookahead = false;
  double walked = 0.0;
  Point2 from = projection;
  const double clear2 = config_.path_clearance * config_.path_clearance;
  for (std::size_t i = best_segment + 1; i < path_.size() && walked < config_.path_check_distance;
       ++i) {
    const Point2& to = path_[i];
    const double seg = std::hypot(to.x - from.x, to.y - from.y);
    if (!have_lookahead && walked + seg >= lookahead_distance) {
      const double t = seg > 0.0 ? (lookahead_distance - walked) / seg : 0.0;
      lookahead = {from.x + t * (to.x - from.x), from.y + t * (to.y - from.y)};
      have_lookahead = true;
    }
    const Point2 a = toBody(from);
    const Point2 b = toBody(to);
    const double vx = b.x - a.x;
    const double vy = b.y - a.y;
    const double len2 = vx * vx + vy * vy;
    for (const Point2& p : obstacles.unmapped) {
      const double t =
          len2 > 0.0 ? std::clamp(((p.x - a.x) * vx + (p.y - a.y) * vy) / len2, 0.0, 1.0) : 0.0;
      const double dx = a.x + t * vx - p.x;
      const double dy = a.y + t * vy - p.y;
      if (dx * dx + dy * dy <= clear2) {
        out.status = FollowStatus::kBlocked;
        out.reason = "the scan shows an obstacle on the path";
        return out;
      }
    }
    walked += seg;
    from = to;
  }
  const Point2 target = toBody(lookahead);
  const double alpha = std::atan2(target.y, target.x);
  out.status = FollowStatus::kFollowing;
  double v = 0.0;
  double w = 0.0;
  if (std::fabs(alpha) > config_.rotate_in_place_angle) {
    w = std::clamp(config_.heading_gain * alpha, -config_.max_angular_speed,
                   config_.max_angular_speed);
  } else {
    v = clearanceSpeed(obstacles) * (1.0 - 0.6 * std::fabs(alpha) / config_.rotate_in_place_angle);
    const double distance = std::max(std::hypot(target.x, target.y), 1e-3);
    const double curvature = 2.0 * std::sin(alpha) / distance;
    w = v * curvature;
    if (std::fabs(w) > config_.max_angular_speed) {
      v = config_.max_angular_speed / std::fabs(curvature);
      w = std::copysign(config_.max_angular_speed, w);
    }
    // Slow down for the end of the path.
    const double to_end = std::hypot(end.x - pose.x, end.y - pose.y);
    v = std::min(v, std::max(config_.min_speed, std::sqrt(2.0 * config_.deceleration * to_end)));
  }
  // The command, slower versions of it, then ways out for a robot too near something to turn on
  // the spot: an arc forward, straight on along what it is beside, straight back, back while
  // turning the other way. Straight on comes before straight back while the path lies ahead: a
  // robot grazing a wall it cannot turn away from (the rear corners swing out in any turn) drives
  // on along it to where it can turn, instead of backing along it into a dead end (env-1).
  // The way out straight on or back, once taken, is kept while it stays safe: a path square to
  // the body would otherwise flip it every scan (env-1: 2 cm either way at 10 Hz for 200 s).
  const double turn = w >= 0.0 ? 1.0 : -1.0;
  const bool ahead = straight_way_out_ != 0 ? straight_way_out_ > 0 : std::fabs(alpha) <= kHalfPi;
  const double on = ahead ? 0.2 : -0.2;
  const double candidates[][2] = {{v, w},
                                  {0.5 * v, 0.5 * w},
                                  {0.25 * v, 0.25 * w},
                                  {0.0, w},
                                  {0.2, turn * config_.max_angular_speed},
                                  {on, 0.0},
                                  {-on, 0.0},
                                  {-0.15, -turn * 0.5}};
  for (std::size_t k = 0; k < std::size(candidates); ++k) {
    const auto& candidate = candidates[k];
    if (candidate[0] == 0.0 && candidate[1] == 0.0) continue;
    if (safe(candidate[0], candidate[1], obstacles)) {
      out.linear = candidate[0];
      out.angular = candidate[1];
      last_linear_ = out.linear;
      straight_way_out_ = k == 5 || k == 6 ? (candidate[0] > 0.0 ? 1 : -1) : 0;
      return out;
    }
  }
  straight_way_out_ = 0;
  // Wedged: creep out, keeping a hard floor of clearance.
  const double creep[][2] = {{-0.1, 0.0}, {0.1, 0.0},   {0.0, 0.3}, {0.0, -0.3},
                             {-0.1, 0.3}, {-0.1, -0.3}, {0.1, 0.3}, {0.1, -0.3}};
  for (const auto& candidate : creep) {
    if (safe(candidate[0], candidate[1], obstacles, 0.3 * config_.safety_margin)) {
      out.linear = candidate[0];
      out.angular = candidate[1];
      last_linear_ = out.linear;
      return out;
    }
  }
  char text[160];
  std::snprintf(text, sizeof(text),
                "every command along the path would touch an obstacle (v %.2f, w %.2f, "
                "clearance %.2f m)",
                v, w, clearance(obstacles));
  out.status = FollowStatus::kBlocked;
  out.reason = text;
  last_linear_ = 0.0;
  return out;
}

}  // namespace lidar_active_slam::exploration
