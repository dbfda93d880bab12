#include "lidar_active_slam/exploration/moving_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::exploration {

namespace {

struct Cluster {
  Point2 centroid;
  double extent = 0.0;
  double unmapped_fraction = 0.0;
  bool foreground = false;
  std::vector<int> points;
};

/// Angle (rad) within which a neighbouring return borders a cluster: 3 of scanObstacles()'s
/// half-degree bins.
constexpr double kBorderAngle = 3.0 * 3.14159265358979323846 / 360.0;
/// m nearer than the cluster's end that a bordering return must be to occlude it.
constexpr double kOccluderStep = 0.1;

/// Whether return `other` (robot frame) borders `end` in angle and is nearer: `end` is then the
/// edge of a surface seen past an occluder.
bool occludes(const Point2& other, const Point2& end) {
  const double da = std::remainder(std::atan2(other.y, other.x) - std::atan2(end.y, end.x),
                                   2.0 * 3.14159265358979323846);
  return std::fabs(da) <= kBorderAngle &&
         std::hypot(other.x, other.y) < std::hypot(end.x, end.y) - kOccluderStep;
}

}  // namespace

std::string PersonAvoidanceConfig::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(cluster_gap)) return common::badValue("cluster_gap", cluster_gap, "must be > 0 m");
  if (!positive(max_extent)) return common::badValue("max_extent", max_extent, "must be > 0 m");
  if (!positive(gate)) return common::badValue("gate", gate, "must be > 0 m");
  if (!positive(track_timeout)) {
    return common::badValue("track_timeout", track_timeout, "must be > 0 s");
  }
  if (confirm_scans < 1) return common::badValue("confirm_scans", confirm_scans, "must be >= 1");
  if (!std::isfinite(moving_speed) || moving_speed < 0.0) {
    return common::badValue("moving_speed", moving_speed, "must be >= 0 m/s");
  }
  if (!positive(moving_distance)) {
    return common::badValue("moving_distance", moving_distance, "must be > 0 m");
  }
  if (!std::isfinite(person_radius) || person_radius < 0.0) {
    return common::badValue("person_radius", person_radius, "must be >= 0 m");
  }
  if (!positive(horizon) || horizon > 10.0) {
    return common::badValue("horizon", horizon, "must be in (0, 10] s");
  }
  if (!std::isfinite(clearance) || clearance < 0.0) {
    return common::badValue("clearance", clearance, "must be >= 0 m");
  }
  if (!positive(velocity_smoothing) || velocity_smoothing > 1.0) {
    return common::badValue("velocity_smoothing", velocity_smoothing, "must be in (0, 1]");
  }
  if (!positive(slow_speed)) return common::badValue("slow_speed", slow_speed, "must be > 0 m/s");
  if (!std::isfinite(slow_radius) || slow_radius < 0.0) {
    return common::badValue("slow_radius", slow_radius, "must be >= 0 m");
  }
  if (!std::isfinite(people_memory) || people_memory < 0.0) {
    return common::badValue("people_memory", people_memory, "must be >= 0 s");
  }
  if (people_confirm_scans < 1 || people_confirm_scans > 1000) {
    return common::badValue("people_confirm_scans", people_confirm_scans, "must be in [1, 1000]");
  }
  if (!(dodge_min_safety_scale >= 0.0 && dodge_min_safety_scale <= 1.0)) {
    return common::badValue("dodge_min_safety_scale", dodge_min_safety_scale, "must be in [0, 1]");
  }
  return "";
}

MovingObstacleTracker::MovingObstacleTracker(const PersonAvoidanceConfig& config)
    : config_(config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument(why);
}

void MovingObstacleTracker::reset() {
  tracks_.clear();
  point_moving_.clear();
  last_time_ = -1.0;
}

void MovingObstacleTracker::update(double time, const Pose2D& pose,
                                   const std::vector<Point2>& points,
                                   const std::vector<std::uint8_t>& unmapped, double range) {
  const double c = std::cos(pose.yaw);
  const double s = std::sin(pose.yaw);
  std::vector<Point2> world(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    world[i] = {pose.x + c * points[i].x - s * points[i].y,
                pose.y + s * points[i].x + c * points[i].y};
  }
  // Scan segmentation: neighbours in angular order closer than cluster_gap are one object.
  std::vector<std::vector<int>> groups;
  const double gap2 = config_.cluster_gap * config_.cluster_gap;
  const auto near = [&](std::size_t a, std::size_t b) {
    const double dx = world[a].x - world[b].x;
    const double dy = world[a].y - world[b].y;
    return dx * dx + dy * dy <= gap2;
  };
  for (std::size_t i = 0; i < world.size(); ++i) {
    if (groups.empty() || !near(i - 1, i)) groups.emplace_back();
    groups.back().push_back(static_cast<int>(i));
  }
  if (groups.size() > 1 && near(world.size() - 1, 0)) {  // the scan's seam
    groups.front().insert(groups.front().end(), groups.back().begin(), groups.back().end());
    groups.pop_back();
  }
  const double edge = range - 0.25;
  std::vector<Cluster> clusters;
  for (const std::vector<int>& group : groups) {
    if (group.size() < 2) continue;
    Cluster cluster;
    int free = 0;
    bool cut = false;
    for (const int i : group) {
      cluster.centroid.x += world[static_cast<std::size_t>(i)].x;
      cluster.centroid.y += world[static_cast<std::size_t>(i)].y;
      const Point2& p = points[static_cast<std::size_t>(i)];
      cut = cut || p.x * p.x + p.y * p.y > edge * edge;
      free += i < static_cast<int>(unmapped.size()) && unmapped[static_cast<std::size_t>(i)] != 0;
    }
    if (cut) continue;
    cluster.centroid.x /= static_cast<double>(group.size());
    cluster.centroid.y /= static_cast<double>(group.size());
    for (const int i : group) {
      cluster.extent = std::max(
          cluster.extent, std::hypot(world[static_cast<std::size_t>(i)].x - cluster.centroid.x,
                                     world[static_cast<std::size_t>(i)].y - cluster.centroid.y));
    }
    if (2.0 * cluster.extent > config_.max_extent) continue;
    cluster.unmapped_fraction = static_cast<double>(free) / static_cast<double>(group.size());
    // The returns just outside the cluster (in angular order): a nearer one bordering it is an
    // occluder, and the cluster may be the visible piece of something behind.
    if (group.size() < points.size()) {
      const std::size_t n = points.size();
      auto first = static_cast<std::size_t>(group.front());
      auto last = static_cast<std::size_t>(group.back());
      for (std::size_t k = 0; k + 1 < group.size(); ++k) {  // a group across the seam
        if (group[k + 1] != group[k] + 1) {
          first = static_cast<std::size_t>(group[k + 1]);
          last = static_cast<std::size_t>(group[k]);
        }
      }
      cluster.foreground = !occludes(points[(first + n - 1) % n], points[first]) &&
                           !occludes(points[(last + 1) % n], points[last]);
    } else {
      cluster.foreground = true;
    }
    cluster.points = group;
    clusters.push_back(std::move(cluster));
  }
  const double dt = last_time_ < 0.0 ? 0.0 : time - last_time_;
  last_time_ = time;
  pose_ = pose;
  // Greedy nearest-neighbour association against each track's prediction.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const MovingObstacle& track = tracks_[t];
    const double px = track.position.x + track.velocity.x * dt;
    const double py = track.position.y + track.velocity.y * dt;
    for (std::size_t k = 0; k < clusters.size(); ++k) {
      const double d = std::hypot(clusters[k].centroid.x - px, clusters[k].centroid.y - py);
      if (d <= config_.gate) pairs.emplace_back(d, t, k);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(clusters.size(), -1);
  std::vector<std::uint8_t> track_used(tracks_.size(), 0);
  for (const auto& [d, t, k] : pairs) {
    if (track_used[t] != 0 || track_of[k] >= 0) continue;
    track_used[t] = 1;
    track_of[k] = static_cast<int>(t);
  }
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    const Cluster& cluster = clusters[k];
    if (track_of[k] < 0) {
      MovingObstacle track;
      track.id = next_id_++;
      track.position = cluster.centroid;
      track.first_position = cluster.centroid;
      track.extent = cluster.extent;
      track.unmapped_fraction = cluster.unmapped_fraction;
      track.foreground = cluster.foreground;
      track.hits = 1;
      track.last_seen = time;
      track_of[k] = static_cast<int>(tracks_.size());
      tracks_.push_back(track);
      track_used.push_back(1);
      continue;
    }
    MovingObstacle& track = tracks_[static_cast<std::size_t>(track_of[k])];
    const double since = time - track.last_seen;
    if (since > 1e-6) {
      const double a = track.hits == 1 ? 1.0 : config_.velocity_smoothing;
      track.velocity.x =
          (1.0 - a) * track.velocity.x + a * (cluster.centroid.x - track.position.x) / since;
      track.velocity.y =
          (1.0 - a) * track.velocity.y + a * (cluster.centroid.y - track.position.y) / since;
    }
    track.position = cluster.centroid;
    track.extent = cluster.extent;
    track.unmapped_fraction = cluster.unmapped_fraction;
    track.foreground = cluster.foreground;
    ++track.hits;
    track.last_seen = time;
  }
  // Forget what has not been seen for a while; keep the cluster -> track link valid.
  std::vector<int> renumber(tracks_.size(), -1);
  std::vector<MovingObstacle> kept;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    if (time - tracks_[t].last_seen > config_.track_timeout) continue;
    renumber[t] = static_cast<int>(kept.size());
    kept.push_back(tracks_[t]);
  }
  tracks_ = std::move(kept);
  point_moving_.assign(points.size(), 0);
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    const int t = renumber[static_cast<std::size_t>(track_of[k])];
    if (t < 0) continue;
    const MovingObstacle& track = tracks_[static_cast<std::size_t>(t)];
    if (!isMoving(track)) continue;
    for (const int i : clusters[k].points) point_moving_[static_cast<std::size_t>(i)] = 1;
  }
}

bool MovingObstacleTracker::isMoving(const MovingObstacle& track) const {
  if (track.hits < config_.confirm_scans) return false;
  if (std::hypot(track.velocity.x, track.velocity.y) <= config_.moving_speed) return false;
  // Mostly unexplained by the map, or mapped but walked far (the map keeps a person's trail).
  if (track.unmapped_fraction >= 1.0 / 3.0 ||
      std::hypot(track.position.x - track.first_position.x,
                 track.position.y - track.first_position.y) >= config_.moving_distance) {
    return true;
  }
  // Mapped, but in front of everything around it and coming at the robot: a person on their
  // own trail walking towards it (env-4: tracked from 4 m, they hit it before walking 1.5 m).
  // A farther surface's piece that seems to slide is bordered by its occluder, so it is not
  // in the foreground.
  const double dx = pose_.x - track.position.x;
  const double dy = pose_.y - track.position.y;
  const double d = std::hypot(dx, dy);
  const double closing = d > 1e-6 ? (track.velocity.x * dx + track.velocity.y * dy) / d : 0.0;
  return track.foreground && closing > config_.moving_speed;
}

std::vector<MovingObstacle> MovingObstacleTracker::moving() const {
  std::vector<MovingObstacle> out;
  for (const MovingObstacle& track : tracks_) {
    if (track.last_seen >= last_time_ - 1e-9 && isMoving(track)) out.push_back(track);
  }
  return out;
}

PredictedEncounter predictEncounter(double linear, double angular, const Pose2D& pose,
                                    const std::vector<MovingObstacle>& people,
                                    const PersonAvoidanceConfig& config,
                                    const FollowerConfig& body) {
  const double hx = 0.5 * body.body_length;
  const double hy = 0.5 * body.body_width;
  constexpr double kDt = 0.1;
  PredictedEncounter out;
  out.clearance = std::numeric_limits<double>::infinity();
  double x = pose.x;
  double y = pose.y;
  double yaw = pose.yaw;
  for (double t = 0.0; t <= config.horizon + 1e-9; t += kDt) {
    const double c = std::cos(yaw);
    const double s = std::sin(yaw);
    for (const MovingObstacle& person : people) {
      const double dx = person.position.x + person.velocity.x * t - x;
      const double dy = person.position.y + person.velocity.y * t - y;
      const double d = outlineDistance(c * dx + s * dy, -s * dx + c * dy, hx, hy);
      out.clearance = std::min(out.clearance, std::max(0.0, d - config.person_radius));
    }
    if (out.clearance <= 0.0) {
      out.contact_time = t;
      return out;
    }
    x += linear * kDt * std::cos(yaw + 0.5 * angular * kDt);
    y += linear * kDt * std::sin(yaw + 0.5 * angular * kDt);
    yaw += angular * kDt;
  }
  return out;
}

double predictedClearance(double linear, double angular, const Pose2D& pose,
                          const std::vector<MovingObstacle>& people,
                          const PersonAvoidanceConfig& config, const FollowerConfig& body) {
  return predictEncounter(linear, angular, pose, people, config, body).clearance;
}

DodgeCommand dodgePeople(double linear, double angular, const Pose2D& pose,
                         const std::vector<MovingObstacle>& people, const Obstacles& statics,
                         const PathFollower& follower, const PersonAvoidanceConfig& config,
                         const CommandCheck& allowed) {
  DodgeCommand out;
  out.linear = linear;
  out.angular = angular;
  const FollowerConfig& body = follower.config();
  const PredictedEncounter wanted = predictEncounter(linear, angular, pose, people, config, body);
  out.clearance = wanted.clearance;
  out.contact_time = wanted.contact_time;
  if (people.empty() || out.clearance >= config.clearance) return out;
  const double vmax = body.max_linear_speed;
  const double wmax = body.max_angular_speed;
  // Reversing up to 0.9 m/s outruns a person walking at 0.7 m/s.
  const double speeds[] = {vmax, 0.6 * vmax, 0.3 * vmax, 0.15 * vmax, 0.0, -0.3, -0.6, -0.9};
  const double turns[] = {0.0, 0.5 * wmax, -0.5 * wmax, wmax, -wmax};
  // Keeping the people farther counts up to a little beyond the clearance; past that, the
  // command nearest the wanted one wins.
  const double cap = config.clearance + 0.3;
  double best_score = -std::numeric_limits<double>::infinity();
  bool found = false;
  const auto consider = [&](double v, double w) {
    if (!follower.safe(v, w, statics) || (allowed && !allowed(v, w))) return;
    const PredictedEncounter e = predictEncounter(v, w, pose, people, config, body);
    const double deviation = std::fabs(v - linear) / vmax + 0.5 * std::fabs(w - angular) / wmax;
    // Any command that touches no one beats every one that does; of those that do, the later
    // the touch the better.
    const double merit = std::isfinite(e.contact_time) ? e.contact_time - config.horizon - 1.0
                                                       : std::min(e.clearance, cap);
    const double score = merit - 0.05 * deviation;
    if (score > best_score) {
      best_score = score;
      out.linear = v;
      out.angular = w;
      out.clearance = e.clearance;
      out.contact_time = e.contact_time;
      found = true;
    }
  };
  consider(linear, angular);
  for (const double v : speeds) {
    for (const double w : turns) consider(v, w);
  }
  if (!found) {
    out.linear = linear;
    out.angular = angular;
    return out;
  }
  out.dodged = out.linear != linear || out.angular != angular;
  return out;
}

}  // namespace lidar_active_slam::exploration
