#include "lidar_active_slam/exploration/frontier_explorer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/common/fast_math.hpp"
#include "lidar_active_slam/exploration/people_guard.hpp"

namespace lidar_active_slam::exploration {

namespace {

constexpr double kPi = 3.14159265358979323846;

double distance(const Point2& a, double x, double y) { return std::hypot(a.x - x, a.y - y); }

/// Appends to a decision's note: a blacklisting and the replan after it both get logged.
void addNote(ExplorerDecision* out, const std::string& text) {
  out->note += out->note.empty() ? text : "; " + text;
}

}  // namespace

const char* toString(ExplorerState state) {
  switch (state) {
    case ExplorerState::kIdle:
      return "idle";
    case ExplorerState::kFollowing:
      return "following";
    case ExplorerState::kBlocked:
      return "blocked";
    case ExplorerState::kRecovering:
      return "recovering";
    case ExplorerState::kDone:
      return "done";
  }
  return "?";
}

std::string FrontierExplorerConfig::validate() const {
  std::string why = costmap.validate();
  if (why.empty()) why = planner.validate();
  if (why.empty()) why = follower.validate();
  if (why.empty()) why = avoidance.validate();
  if (why.empty() && !safety.validate().empty()) why = "safety_" + safety.validate();
  if (!why.empty()) return why;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(planner_frequency) || planner_frequency > 50.0) {
    return common::badValue("planner_frequency", planner_frequency, "must be in (0, 50] Hz");
  }
  if (!positive(progress_timeout)) {
    return common::badValue("progress_timeout", progress_timeout, "must be > 0 s");
  }
  if (!positive(progress_distance)) {
    return common::badValue("progress_distance", progress_distance, "must be > 0 m");
  }
  if (!positive(progress_area)) {
    return common::badValue("progress_area", progress_area, "must be > 0 m^2");
  }
  if (!positive(stuck_timeout)) {
    return common::badValue("stuck_timeout", stuck_timeout, "must be > 0 s");
  }
  if (!positive(stuck_distance)) {
    return common::badValue("stuck_distance", stuck_distance, "must be > 0 m");
  }
  if (!positive(blocked_timeout)) {
    return common::badValue("blocked_timeout", blocked_timeout, "must be > 0 s");
  }
  if (blacklist_retries < 0 || blacklist_retries > 100) {
    return common::badValue("blacklist_retries", blacklist_retries, "must be in [0, 100]");
  }
  if (!std::isfinite(unreachable_patience) || unreachable_patience < 0.0) {
    return common::badValue("unreachable_patience", unreachable_patience, "must be >= 0 s");
  }
  if (!std::isfinite(recovery_rotate_time) || recovery_rotate_time < 0.0) {
    return common::badValue("recovery_rotate_time", recovery_rotate_time, "must be >= 0 s");
  }
  if (!std::isfinite(recovery_backoff_time) || recovery_backoff_time < 0.0) {
    return common::badValue("recovery_backoff_time", recovery_backoff_time, "must be >= 0 s");
  }
  if (!std::isfinite(recovery_backoff_speed) || recovery_backoff_speed < 0.0 ||
      recovery_backoff_speed > follower.max_linear_speed) {
    return common::badValue("recovery_backoff_speed", recovery_backoff_speed,
                            "must be in [0, max_linear_speed] m/s");
  }
  if (!std::isfinite(obstacle_min_height) || !std::isfinite(obstacle_max_height) ||
      obstacle_max_height <= obstacle_min_height) {
    return common::badValue("obstacle_max_height", obstacle_max_height,
                            "must be above obstacle_min_height");
  }
  if (!positive(obstacle_range)) {
    return common::badValue("obstacle_range", obstacle_range, "must be > 0 m");
  }
  return "";
}

std::vector<Point2> scanObstacles(const std::vector<common::LidarPoint>& points, double mount_x,
                                  double mount_y, double mount_z,
                                  const FrontierExplorerConfig& config) {
  constexpr int kBins = 720;
  std::vector<float> nearest(kBins, -1.0F);
  std::vector<Point2> best(kBins);
  const double range2 = config.obstacle_range * config.obstacle_range;
  for (const common::LidarPoint& p : points) {
    const double z = p.z + mount_z;
    if (!(z >= config.obstacle_min_height && z <= config.obstacle_max_height)) continue;
    const double x = p.x + mount_x;
    const double y = p.y + mount_y;
    const double r2 = x * x + y * y;
    if (!(r2 <= range2)) continue;
    int bin =
        static_cast<int>((common::fastAtan2(static_cast<float>(y), static_cast<float>(x)) + kPi) /
                         (2.0 * kPi) * kBins);
    bin = std::clamp(bin, 0, kBins - 1);
    if (nearest[static_cast<std::size_t>(bin)] < 0.0F ||
        r2 < nearest[static_cast<std::size_t>(bin)]) {
      nearest[static_cast<std::size_t>(bin)] = static_cast<float>(r2);
      best[static_cast<std::size_t>(bin)] = {x, y};
    }
  }
  std::vector<Point2> out;
  for (int i = 0; i < kBins; ++i) {
    if (nearest[static_cast<std::size_t>(i)] >= 0.0F)
      out.push_back(best[static_cast<std::size_t>(i)]);
  }
  return out;
}

FrontierExplorer::FrontierExplorer(const FrontierExplorerConfig& config)
    : config_(config),
      follower_(config.follower),
      tracker_(config.avoidance),
      safety_(config.safety) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument(why);
}

void FrontierExplorer::reset() {
  follower_.clear();
  plan_ = PlannedPath{};
  blacklist_.clear();
  state_ = ExplorerState::kIdle;
  last_plan_ = -1e18;
  force_plan_ = true;
  blocked_since_ = -1.0;
  failed_plans_ = 0;
  unreachable_since_ = -1.0;
  blacklist_rounds_ = 0;
  started_ = false;
  goal_regions_.clear();
  region_ = 0;
  tracker_.reset();
  dodging_ = false;
  last_person_seen_ = -1e18;
  follower_.setAmongPeople(false);
}

void FrontierExplorer::setBounds(double min_x, double min_y, double max_x, double max_y) {
  FrontierPlannerConfig planner = config_.planner;
  planner.bounds_min_x = min_x;
  planner.bounds_min_y = min_y;
  planner.bounds_max_x = max_x;
  planner.bounds_max_y = max_y;
  const std::string why = planner.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  config_.planner = planner;
}

bool FrontierExplorer::planDue(double now) const {
  if (state_ == ExplorerState::kRecovering) return false;
  return force_plan_ || now - last_plan_ >= 1.0 / config_.planner_frequency;
}

bool FrontierExplorer::goalStillFrontier(const PlanningGrid& grid) {
  if (!plan_.found) return false;
  const mapping::CellIndex g = grid.cellOf(plan_.goal.x, plan_.goal.y);
  std::vector<int>& cells = goal_frontier_cells_;
  cells.clear();
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (grid.contains(g.x + dx, g.y + dy) && grid.frontier(grid.indexOf(g.x + dx, g.y + dy))) {
        cells.push_back(grid.indexOf(g.x + dx, g.y + dy));
      }
    }
  }
  if (cells.empty()) return false;
  // A goal whose unknown side has since turned out to be a small enclosed pocket is none.
  const int max_cells = maxPocketCells(config_.planner, grid.resolution());
  return max_cells <= 0 || !enclosedUnknownPocket(grid, cells, max_cells, &workspace_);
}

void FrontierExplorer::collectMapObstacles(const Pose2D& pose, const PlanningGrid& grid) {
  obstacles_.map_cells.clear();
  obstacles_.cell_size = grid.resolution();
  const double r = config_.obstacle_range;
  const mapping::CellIndex lo = grid.cellOf(pose.x - r, pose.y - r);
  const mapping::CellIndex hi = grid.cellOf(pose.x + r, pose.y + r);
  const double c = std::cos(pose.yaw);
  const double s = std::sin(pose.yaw);
  for (std::int32_t y = std::max(lo.y, grid.originY());
       y <= std::min(hi.y, grid.originY() + grid.height() - 1); ++y) {
    for (std::int32_t x = std::max(lo.x, grid.originX());
         x <= std::min(hi.x, grid.originX() + grid.width() - 1); ++x) {
      if (grid.state(grid.indexOf(x, y)) != PlanningGrid::kOccupied) continue;
      const Point2 p = grid.centreOf(x, y);
      const double dx = p.x - pose.x;
      const double dy = p.y - pose.y;
      obstacles_.map_cells.push_back({c * dx + s * dy, -s * dx + c * dy});
    }
  }
}

void FrontierExplorer::blacklistGoal(const std::string& why, ExplorerDecision* out) {
  if (plan_.found) {
    blacklist_.push_back(plan_.goal);
    char where[64];
    std::snprintf(where, sizeof(where), "(%.1f, %.1f)", plan_.goal.x, plan_.goal.y);
    addNote(out, "blacklisted the goal " + std::string(where) + " (" + why + ")");
  }
  progress_time_ = last_decision_;  // the next goal gets a whole progress_timeout
  follower_.clear();
  plan_ = PlannedPath{};
  force_plan_ = true;
  blocked_since_ = -1.0;
}

void FrontierExplorer::startRecovery(double now, ExplorerDecision* out) {
  state_ = ExplorerState::kRecovering;
  recovery_start_ = now;
  recovery_turn_ = -recovery_turn_;  // alternate the direction between recoveries
  out->note += out->note.empty() ? "recovering" : "; recovering";
}

void FrontierExplorer::recover(double now, ExplorerDecision* out) {
  const double t = now - recovery_start_;
  out->state = ExplorerState::kRecovering;
  if (t < config_.recovery_rotate_time) {
    const double w = recovery_turn_ * config_.follower.max_angular_speed;
    if (follower_.safe(0.0, w, obstacles_)) {
      out->angular = w;
      return;
    }
    if (follower_.safe(0.0, -w, obstacles_)) {
      recovery_turn_ = -recovery_turn_;
      out->angular = -w;
      return;
    }
    recovery_start_ = now - config_.recovery_rotate_time;  // cannot turn: back off at once
  } else if (t < config_.recovery_rotate_time + config_.recovery_backoff_time) {
    const double v = -config_.recovery_backoff_speed;
    if (follower_.safe(v, 0.0, obstacles_)) {
      out->linear = v;
      return;
    }
  }
  state_ = ExplorerState::kIdle;
  force_plan_ = true;
  anchor_time_ = now;
}

std::size_t FrontierExplorer::knownNear(const PlanningGrid& grid, const Point2& goal) const {
  const double r = std::max(2.0, config_.planner.goal_commit_radius);
  const mapping::CellIndex lo = grid.cellOf(goal.x - r, goal.y - r);
  const mapping::CellIndex hi = grid.cellOf(goal.x + r, goal.y + r);
  std::size_t known = 0;
  for (std::int32_t y = std::max(lo.y, grid.originY());
       y <= std::min(hi.y, grid.originY() + grid.height() - 1); ++y) {
    for (std::int32_t x = std::max(lo.x, grid.originX());
         x <= std::min(hi.x, grid.originX() + grid.width() - 1); ++x) {
      known += grid.state(grid.indexOf(x, y)) != PlanningGrid::kUnknown ? 1 : 0;
    }
  }
  return known;
}

void FrontierExplorer::trackGoal(const PlanningGrid& grid, const Pose2D& pose, bool new_goal) {
  const double d = distance(plan_.goal, pose.x, pose.y);
  if (!new_goal && region_ < goal_regions_.size()) return;
  // The region of a goal seen before keeps the nearest the robot got to it: returning to it is
  // no progress.
  const double r = std::max(1.0, config_.planner.goal_commit_radius);
  for (std::size_t i = 0; i < goal_regions_.size(); ++i) {
    if (distance(goal_regions_[i].goal, plan_.goal.x, plan_.goal.y) <= r) {
      goal_regions_[i].best = std::min(goal_regions_[i].best, d);
      region_ = i;
      progress_best_ = goal_regions_[i].best;
      return;
    }
  }
  constexpr std::size_t kRegions = 32;
  if (goal_regions_.size() >= kRegions) goal_regions_.erase(goal_regions_.begin());
  goal_regions_.push_back({plan_.goal, d, knownNear(grid, plan_.goal)});
  region_ = goal_regions_.size() - 1;
  progress_best_ = d;
}

void FrontierExplorer::replan(double now, const Pose2D& pose, const PlanningGrid& grid,
                              ExplorerDecision* out) {
  const auto t0 = std::chrono::steady_clock::now();
  // A periodic replan keeps a goal that is still a frontier (no dithering between two frontiers
  // at nearly the same distance) and only renews the path to it.
  PlannedPath next;
  if (!force_plan_ && plan_.found && goalStillFrontier(grid)) {
    // Bounded by what the path cost when it was planned (the robot has come nearer since): a
    // goal cut off by a new obstacle would otherwise flood the whole map with A*.
    next = planPath(grid, Point2{pose.x, pose.y}, plan_.goal, config_.planner, &workspace_,
                    1.5 * plan_.path_cost + 5.0);
    next.goal_cells = plan_.goal_cells;
    next.clusters = plan_.clusters;
  }
  if (!next.found) {
    // Committed to the current goal's region: a frontier elsewhere must be clearly nearer.
    next = planToFrontier(grid, pose, config_.planner, blacklist_, &workspace_,
                          plan_.found ? &plan_.goal : nullptr);
    if (!next.found && next.clusters == 0 && next.blacklisted > 0 &&
        blacklist_rounds_ < config_.blacklist_retries) {
      // Every frontier left was given up, some perhaps only because a person was in the way:
      // try them all again, with fresh progress records (returning to a region is no progress).
      ++blacklist_rounds_;
      blacklist_.clear();
      goal_regions_.clear();
      region_ = 0;
      addNote(out, "every frontier left was blacklisted: trying them again (" +
                       std::to_string(blacklist_rounds_) + " of " +
                       std::to_string(config_.blacklist_retries) + ")");
      next = planToFrontier(grid, pose, config_.planner, blacklist_, &workspace_, nullptr);
    }
  }
  out->plan_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out->replanned = true;
  last_plan_ = now;
  force_plan_ = false;
  if (!next.found) {
    follower_.clear();
    const bool nothing_left = next.clusters == 0;
    plan_ = next;
    if (unreachable_since_ < 0.0) unreachable_since_ = now;
    if (nothing_left ||
        (failed_plans_ >= 2 && now - unreachable_since_ >= config_.unreachable_patience)) {
      if (state_ != ExplorerState::kDone) addNote(out, "done: " + next.reason);
      state_ = ExplorerState::kDone;
      return;
    }
    ++failed_plans_;
    addNote(out, next.reason);
    startRecovery(now, out);
    return;
  }
  failed_plans_ = 0;
  unreachable_since_ = -1.0;
  const bool new_goal = !plan_.found || distance(plan_.goal, next.goal.x, next.goal.y) > 1.0;
  if (new_goal) {
    // blocked_since_ and progress_time_ stay: a robot blocked or stuck between two goals that
    // take turns would otherwise never reach blocked_timeout or progress_timeout.
    addNote(out, "goal (" + std::to_string(next.goal.x) + ", " + std::to_string(next.goal.y) +
                     "), " + std::to_string(next.length) + " m away");
  }
  plan_ = next;
  trackGoal(grid, pose, new_goal);
  follower_.setPath(plan_.points);
  if (state_ == ExplorerState::kDone || state_ == ExplorerState::kIdle) {
    state_ = ExplorerState::kFollowing;
  }
}

ExplorerDecision FrontierExplorer::decide(double now, const Pose2D& pose, const PlanningGrid& grid,
                                          const std::vector<Point2>& scan_obstacles) {
  follower_.setAmongPeople(config_.avoidance.enabled &&
                           now - last_person_seen_ <= config_.avoidance.people_memory &&
                           now >= last_person_seen_);
  ExplorerDecision out = explore(now, pose, grid, scan_obstacles);
  if (config_.safety.enabled) {
    // Before the people: a way out is chosen among the commands the filter keeps.
    std::vector<float> xy;
    xy.reserve(2 * scan_obstacles.size());
    for (const Point2& p : scan_obstacles) {
      xy.push_back(static_cast<float>(p.x));
      xy.push_back(static_cast<float>(p.y));
    }
    safety_.setObstacles(std::move(xy));
  }
  if (config_.avoidance.enabled) avoidPeople(now, pose, scan_obstacles, &out);
  if (config_.safety.enabled) {
    const SafeCommand safe = safety_.limit(out.linear, out.angular);
    out.linear = safe.linear;
    out.angular = safe.angular;
    out.safety_limited = safe.limited;
  }
  return out;
}

Obstacles FrontierExplorer::staticObstacles() const {
  // Everything of the last decision but the people.
  return exploration::staticObstacles(obstacles_.scan, tracker_.pointIsMoving(), unmapped_flags_,
                                      obstacles_.map_cells, obstacles_.cell_size);
}

DodgeCommand FrontierExplorer::guard(double linear, double angular, const Pose2D& pose,
                                     const std::vector<MovingObstacle>& people,
                                     const CommandCheck& allowed) const {
  return guardAgainst(linear, angular, pose, people, staticObstacles(), follower_,
                      config_.avoidance, allowed);
}

DodgeCommand FrontierExplorer::guardAgainstPeople(double linear, double angular,
                                                  const Pose2D& pose) const {
  // With avoidance off the tracker is never updated (decide): nobody moving, the command as it is.
  return guard(linear, angular, pose, tracker_.moving());
}

void FrontierExplorer::avoidPeople(double now, const Pose2D& pose,
                                   const std::vector<Point2>& scan_obstacles,
                                   ExplorerDecision* out) {
  tracker_.update(now, pose, scan_obstacles, unmapped_flags_, config_.obstacle_range);
  const std::vector<MovingObstacle> people = tracker_.moving();
  // A well-seen person starts the among-people memory.
  for (const MovingObstacle& person : people) {
    if (person.hits >= config_.avoidance.people_confirm_scans) last_person_seen_ = now;
  }
  CommandCheck kept;
  if (config_.safety.enabled) {
    kept = [this](double linear, double angular) {
      return safety_.keepsAtLeast(linear, angular, config_.avoidance.dodge_min_safety_scale);
    };
  }
  const DodgeCommand d = guard(out->linear, out->angular, pose, people, kept);
  out->linear = d.linear;
  out->angular = d.angular;
  if (d.dodged) {
    out->dodged = true;
    if (!dodging_) {
      char text[120];
      std::snprintf(text, sizeof(text),
                    "stepping out of a moving obstacle's way (v %.2f, w %.2f, %.2f m predicted)",
                    d.linear, d.angular, d.clearance);
      out->note += out->note.empty() ? text : std::string("; ") + text;
    }
  }
  dodging_ = d.dodged;
}

ExplorerDecision FrontierExplorer::explore(double now, const Pose2D& pose, const PlanningGrid& grid,
                                           const std::vector<Point2>& scan_obstacles) {
  ExplorerDecision out;
  obstacles_.scan = scan_obstacles;
  collectMapObstacles(pose, grid);
  // Returns with no occupied map cell within a cell of them are what the map does not know yet.
  obstacles_.unmapped.clear();
  unmapped_flags_.assign(scan_obstacles.size(), 0);
  {
    const double c = std::cos(pose.yaw);
    const double s = std::sin(pose.yaw);
    for (std::size_t i = 0; i < scan_obstacles.size(); ++i) {
      const Point2& p = scan_obstacles[i];
      const mapping::CellIndex cell =
          grid.cellOf(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y);
      bool mapped = false;
      for (int dy = -1; dy <= 1 && !mapped; ++dy) {
        for (int dx = -1; dx <= 1 && !mapped; ++dx) {
          mapped = grid.stateAt(cell.x + dx, cell.y + dy) == PlanningGrid::kOccupied;
        }
      }
      if (!mapped) {
        obstacles_.unmapped.push_back(p);
        unmapped_flags_[i] = 1;
      }
    }
  }
  if (dodging_ && started_) {
    // Time spent stepping out of people's way is neither a lack of progress nor being stuck.
    const double paused = std::max(0.0, now - last_decision_);
    progress_time_ += paused;
    anchor_time_ += paused;
    if (blocked_since_ >= 0.0) blocked_since_ += paused;
  }
  last_decision_ = now;
  if (!started_) {
    started_ = true;
    anchor_ = pose;
    anchor_time_ = now;
    progress_time_ = now;
  }
  if (state_ == ExplorerState::kRecovering) {
    recover(now, &out);
    if (state_ == ExplorerState::kRecovering) return out;
  }
  if (plan_.found && !goalStillFrontier(grid)) force_plan_ = true;
  if (planDue(now)) replan(now, pose, grid, &out);
  if (state_ == ExplorerState::kRecovering) {
    recover(now, &out);
    return out;
  }
  if (state_ == ExplorerState::kDone || !follower_.hasPath()) {
    out.state = state_;
    return out;
  }
  // No progress towards the goal, or not moving at all: give it up / recover.
  const double to_goal = distance(plan_.goal, pose.x, pose.y);
  const auto area_cells = static_cast<std::size_t>(
      std::ceil(config_.progress_area / (grid.resolution() * grid.resolution())));
  // Map gained around the goal's region only (far returns through windows or over low walls
  // keep adding known cells while a stuck robot turns), against a baseline kept per region and
  // never lowered, so that cells flickering between known and unknown give no credit and goals
  // taking turns do not restart it.
  if (region_ < goal_regions_.size()) {
    GoalRegion& region = goal_regions_[region_];
    const std::size_t known = knownNear(grid, region.goal);
    if (to_goal < progress_best_ - config_.progress_distance ||
        known >= region.known + area_cells) {
      progress_best_ = std::min(progress_best_, to_goal);
      progress_time_ = now;
      region.known = std::max(region.known, known);
    }
    region.best = std::min(region.best, to_goal);
  }
  if (std::hypot(pose.x - anchor_.x, pose.y - anchor_.y) > config_.stuck_distance) {
    anchor_ = pose;
    anchor_time_ = now;
  }
  if (now - progress_time_ > config_.progress_timeout) {
    blacklistGoal("no progress for " + std::to_string(config_.progress_timeout) + " s", &out);
    replan(now, pose, grid, &out);
  } else if (now - anchor_time_ > config_.stuck_timeout) {
    anchor_time_ = now;
    startRecovery(now, &out);
    recover(now, &out);
    return out;
  }
  if (!follower_.hasPath()) {
    out.state = state_;
    return out;
  }
  FollowCommand command = follower_.follow(pose, obstacles_);
  if (command.status == FollowStatus::kArrived) {
    // Standing on a goal that is still a frontier: it cannot be seen from here.
    if (goalStillFrontier(grid)) blacklistGoal("reached, still unseen", &out);
    replan(now, pose, grid, &out);
    if (!follower_.hasPath()) {
      out.state = state_;
      return out;
    }
    command = follower_.follow(pose, obstacles_);
  }
  if (command.status == FollowStatus::kBlocked) {
    // The first blocked scan plans again with what it added to the map; after that the
    // planner_frequency does (planning at every scan of a long block cost most of a run's time).
    if (blocked_since_ < 0.0) {
      blocked_since_ = now;
      force_plan_ = true;
    }
    state_ = ExplorerState::kBlocked;
    if (now - blocked_since_ > config_.blocked_timeout) {
      blacklistGoal("blocked for " + std::to_string(config_.blocked_timeout) + " s", &out);
    }
    out.state = state_;
    if (out.note.empty()) out.note = command.reason;
    return out;
  }
  blocked_since_ = command.status == FollowStatus::kFollowing ? -1.0 : blocked_since_;
  state_ = ExplorerState::kFollowing;
  out.state = state_;
  out.linear = command.linear;
  out.angular = command.angular;
  return out;
}

}  // namespace lidar_active_slam::exploration
