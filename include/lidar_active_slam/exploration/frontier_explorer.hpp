#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_active_slam/common/height_band.hpp"
#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/exploration/frontier_planner.hpp"
#include "lidar_active_slam/exploration/moving_obstacles.hpp"
#include "lidar_active_slam/exploration/path_follower.hpp"
#include "lidar_active_slam/exploration/planning_grid.hpp"
#include "lidar_active_slam/exploration/safety_filter.hpp"

namespace lidar_active_slam::exploration {

/// Everything the nearest-frontier explorer needs (explore_lite's names where they mean the same).
struct FrontierExplorerConfig {
  CostmapConfig costmap;
  FrontierPlannerConfig planner;
  FollowerConfig follower;
  double planner_frequency = 2.0;  ///< Hz of replanning (and whenever the goal disappears)
  /// s without progress: blacklist the goal. Progress is getting progress_distance nearer the
  /// goal than ever before (per goal region, so two goals that take turns do not reset it) or
  /// progress_area more known map around the goal; a goal switch alone is none.
  double progress_timeout = 20.0;
  double progress_distance = 0.5;  ///< m
  double progress_area = 2.0;      ///< m^2 of newly known map
  double stuck_timeout = 5.0;      ///< s without moving stuck_distance: recover
  double stuck_distance = 0.25;    ///< m
  double blocked_timeout = 6.0;    ///< s blocked on the same goal: blacklist it
  /// Times the blacklist is forgiven when every frontier left is on it (a goal given up while a
  /// person stood in the way may be reachable now); 0: done at once.
  int blacklist_retries = 2;
  /// s with frontiers left but none reachable (a person in a door, a trail the map has not
  /// cleared yet) before the explorer calls itself done; it recovers meanwhile.
  double unreachable_patience = 15.0;
  double recovery_rotate_time = 3.0;    ///< s turning on the spot (pi/3 rad/s: about a half turn)
  double recovery_backoff_time = 1.5;   ///< s backing off after the turn
  double recovery_backoff_speed = 0.2;  ///< m/s
  /// m above the ground: lower returns are the ground. The body's band, the mapper's too: a
  /// return the checks see but the map never gets blocked paths the planner could not avoid.
  double obstacle_min_height = common::kObstacleBandLow;
  double obstacle_max_height = common::kObstacleBandHigh;  ///< m: higher returns clear the body
  double obstacle_range = 4.0;  ///< m around the robot that the checks look at
  /// Tracking people in the scan and stepping out of their way (they do not avoid the robot).
  PersonAvoidanceConfig avoidance;
  /// The safety layer (beyond the paper) on every command, fed with the scan's returns in the
  /// body's height band: off here, so that evaluations stay comparable with the paper;
  /// frontier_node switches it on (config/frontier.yaml, safety_enabled).
  SafetyFilterConfig safety = [] {
    SafetyFilterConfig c;
    c.enabled = false;
    return c;
  }();
  /// Empty when usable, else "field = value: rule" for the first bad field.
  std::string validate() const;
};

enum class ExplorerState { kIdle, kFollowing, kBlocked, kRecovering, kDone };
const char* toString(ExplorerState state);

struct ExplorerDecision {
  double linear = 0.0;
  double angular = 0.0;
  ExplorerState state = ExplorerState::kIdle;
  bool replanned = false;
  double plan_ms = 0.0;         ///< of the planning, when replanned
  bool dodged = false;          ///< the command steps out of a moving obstacle's way
  bool safety_limited = false;  ///< the safety filter slowed or stopped the command
  std::string note;             ///< what changed (new goal, blacklisted, recovering, done ...)
};

/// Nearest-frontier exploration as a state machine around the pure planner: replans at
/// planner_frequency and when the goal stops being a frontier, follows the path, blacklists goals
/// it makes no progress towards, recovers when stuck (turn on the spot, back off) and stops when
/// no frontier is left. The same object drives frontier_node and the evaluate tool.
class FrontierExplorer {
 public:
  /// Throws std::invalid_argument when config.validate() complains.
  explicit FrontierExplorer(const FrontierExplorerConfig& config);

  /// True when the next decide() will plan: a caller that refreshes its PlanningGrid lazily does
  /// it now.
  bool planDue(double now) const;
  /// One decision per scan. `scan_obstacles` are the scan's returns in the robot frame (from
  /// scanObstacles()); the grid gives the mapped obstacles and the frontiers.
  ExplorerDecision decide(double now, const Pose2D& pose, const PlanningGrid& grid,
                          const std::vector<Point2>& scan_obstacles);
  void reset();
  /// The area to explore (FrontierPlannerConfig's bounds; evaluate gives the world's extent).
  /// Throws std::invalid_argument for an empty rectangle.
  void setBounds(double min_x, double min_y, double max_x, double max_y);

  const PlannedPath& plan() const { return plan_; }
  const std::vector<Point2>& blacklist() const { return blacklist_; }
  bool done() const { return state_ == ExplorerState::kDone; }
  const FrontierExplorerConfig& config() const { return config_; }
  /// The obstacles of the last decision (robot frame).
  const Obstacles& obstacles() const { return obstacles_; }
  /// The people (moving obstacles) tracked in the scan.
  const MovingObstacleTracker& tracker() const { return tracker_; }
  /// Whether the follower drives as among people (one seen within people_memory).
  bool amongPeople() const { return follower_.amongPeople(); }
  /// The people layer of the last decide() over another planner's command (beyond the paper: a
  /// guided policy, which has not learnt to keep out of the way of people who do not keep out of
  /// its): capped at avoidance.slow_speed while a moving obstacle is within slow_radius, and
  /// replaced by dodgePeople's way out when a person would come nearer than the clearance
  /// (`dodged`), exactly as the explorer treats its own commands. Call it after decide() on the
  /// same scan; unchanged while avoidance is off or nobody moving is tracked.
  DodgeCommand guardAgainstPeople(double linear, double angular, const Pose2D& pose) const;

 private:
  ExplorerDecision explore(double now, const Pose2D& pose, const PlanningGrid& grid,
                           const std::vector<Point2>& scan_obstacles);
  void avoidPeople(double now, const Pose2D& pose, const std::vector<Point2>& scan_obstacles,
                   ExplorerDecision* out);
  /// The speed cap near people and the dodge, for any command (the explorer's or another's);
  /// `allowed`: a way out must pass it too (decide: the safety filter keeps it).
  DodgeCommand guard(double linear, double angular, const Pose2D& pose,
                     const std::vector<MovingObstacle>& people,
                     const CommandCheck& allowed = {}) const;
  /// The last decision's obstacles without the people.
  Obstacles staticObstacles() const;
  void replan(double now, const Pose2D& pose, const PlanningGrid& grid, ExplorerDecision* out);
  void blacklistGoal(const std::string& why, ExplorerDecision* out);
  void startRecovery(double now, ExplorerDecision* out);
  void recover(double now, ExplorerDecision* out);
  bool goalStillFrontier(const PlanningGrid& grid);
  void collectMapObstacles(const Pose2D& pose, const PlanningGrid& grid);

  FrontierExplorerConfig config_;
  PathFollower follower_;
  MovingObstacleTracker tracker_;
  SafetyFilter safety_;
  std::vector<std::uint8_t> unmapped_flags_;  ///< per scan obstacle of the last decision
  bool dodging_ = false;
  double last_person_seen_ = -1e18;  ///< time of the last decision with a moving obstacle
  SearchWorkspace workspace_;
  std::vector<int> goal_frontier_cells_;  ///< scratch of goalStillFrontier
  PlannedPath plan_;
  std::vector<Point2> blacklist_;
  Obstacles obstacles_;
  ExplorerState state_ = ExplorerState::kIdle;
  double last_plan_ = -1e18;
  bool force_plan_ = true;
  /// Updates the progress bookkeeping for the goal of plan_ (call after a goal change).
  void trackGoal(const PlanningGrid& grid, const Pose2D& pose, bool new_goal);
  double progress_best_ = 0.0;
  double progress_time_ = 0.0;
  /// Known cells within max(2 m, goal_commit_radius) of the goal (a square).
  std::size_t knownNear(const PlanningGrid& grid, const Point2& goal) const;
  double last_decision_ = 0.0;  ///< time of the current decision
  struct GoalRegion {
    Point2 goal;
    double best = 0.0;      ///< nearest the robot got to it, m
    std::size_t known = 0;  ///< known cells around it at the last progress (never lowered)
  };
  std::vector<GoalRegion> goal_regions_;  ///< the recent goals, oldest first
  std::size_t region_ = 0;                ///< of plan_'s goal in goal_regions_
  Pose2D anchor_;
  double anchor_time_ = 0.0;
  double blocked_since_ = -1.0;
  double recovery_start_ = 0.0;
  double recovery_turn_ = 1.0;
  int failed_plans_ = 0;
  double unreachable_since_ = -1.0;  ///< first of the failed plans in a row
  int blacklist_rounds_ = 0;         ///< times the blacklist was forgiven
  bool started_ = false;
};

/// The returns of a scan that the body could touch, in the robot frame: the sensor-frame points
/// (sensor mounted at `mount` in base_link, axes aligned) between obstacle_min_height and
/// obstacle_max_height above the ground and within obstacle_range, the nearest per half degree.
std::vector<Point2> scanObstacles(const std::vector<common::LidarPoint>& points, double mount_x,
                                  double mount_y, double mount_z,
                                  const FrontierExplorerConfig& config);

}  // namespace lidar_active_slam::exploration
