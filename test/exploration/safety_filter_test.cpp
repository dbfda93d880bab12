#include "lidar_active_slam/exploration/safety_filter.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace lidar_active_slam::exploration {
namespace {

SafetyFilterConfig staticWorld() {
  SafetyFilterConfig config;
  config.obstacle_speed = 0.0;
  return config;
}

/// reaction v + v^2 / (2 a) + closing (reaction + v / a): the distance the filter must leave free.
double stoppingDistance(const SafetyFilterConfig& c, double v) {
  return c.reaction_time * v + v * v / (2.0 * c.linear_deceleration) +
         c.obstacle_speed * (c.reaction_time + v / c.linear_deceleration);
}

/// A wall of points across the path at x = distance, from y = -3 to 3 m.
std::vector<float> wallAhead(double distance) {
  std::vector<float> xy;
  for (double y = -3.0; y <= 3.0; y += 0.02) {
    xy.push_back(static_cast<float>(distance));
    xy.push_back(static_cast<float>(y));
  }
  return xy;
}

TEST(SafetyFilter, ADisabledFilterPassesTheCommand) {
  SafetyFilterConfig config = staticWorld();
  config.enabled = false;
  SafetyFilter filter(config);
  filter.setObstacles(wallAhead(0.4));
  const SafeCommand out = filter.limit(1.5, 0.3);
  EXPECT_DOUBLE_EQ(out.linear, 1.5);
  EXPECT_DOUBLE_EQ(out.angular, 0.3);
  EXPECT_FALSE(out.limited);
}

TEST(SafetyFilter, AClearRoadKeepsTheCommand) {
  SafetyFilter filter(staticWorld());
  filter.setObstacles(wallAhead(20.0));
  const SafeCommand out = filter.limit(1.8, -0.5);
  EXPECT_DOUBLE_EQ(out.linear, 1.8);
  EXPECT_DOUBLE_EQ(out.angular, -0.5);
  EXPECT_FALSE(out.limited);
  EXPECT_TRUE(std::isinf(out.free_travel));
}

TEST(SafetyFilter, SlowsSoThatItCanStopBeforeAWall) {
  const SafetyFilterConfig config = staticWorld();
  SafetyFilter filter(config);
  const double wall = 1.5;
  filter.setObstacles(wallAhead(wall));
  const SafeCommand out = filter.limit(1.8, 0.0);
  ASSERT_TRUE(out.limited);
  EXPECT_FALSE(out.stopped);
  // Free travel: the wall minus the front of the footprint and the margin, to a path step.
  const double free = wall - config.footprint_front - config.stop_margin;
  EXPECT_NEAR(out.free_travel, free, config.path_step + 1e-9);
  EXPECT_LE(out.free_travel, free + 1e-9) << "free travel must never be overestimated";
  EXPECT_NEAR(stoppingDistance(config, out.linear), out.free_travel, 1e-9);
  EXPECT_LT(out.linear, 1.8);
  EXPECT_GT(out.linear, 0.5);
  EXPECT_FALSE(out.reason.empty());
  // A command slow enough to stop in time is kept.
  const SafeCommand slow = filter.limit(0.5 * out.linear, 0.0);
  EXPECT_FALSE(slow.limited);
  EXPECT_DOUBLE_EQ(slow.linear, 0.5 * out.linear);
}

TEST(SafetyFilter, AnObstacleWithinTheMarginStopsDead) {
  const SafetyFilterConfig config = staticWorld();
  SafetyFilter filter(config);
  filter.setObstacles(wallAhead(config.footprint_front + 0.5 * config.stop_margin));
  const SafeCommand out = filter.limit(0.4, 0.2);
  EXPECT_TRUE(out.stopped);
  EXPECT_EQ(out.linear, 0.0);
  EXPECT_EQ(out.angular, 0.0);
  EXPECT_NE(out.reason.find("stopped"), std::string::npos) << out.reason;
  // Driving away from it is free.
  const SafeCommand back = filter.limit(-0.4, 0.0);
  EXPECT_FALSE(back.limited);
  EXPECT_DOUBLE_EQ(back.linear, -0.4);
}

TEST(SafetyFilter, SomethingBehindOrBesideThePathDoesNotHoldTheRobot) {
  const SafetyFilterConfig config = staticWorld();
  SafetyFilter filter(config);
  // Just behind, inside the margin, and a row of points 0.1 m beyond the margin to the left.
  std::vector<float> xy = {-0.35F, 0.0F};
  for (double x = -1.0; x <= 5.0; x += 0.05) {
    xy.push_back(static_cast<float>(x));
    xy.push_back(static_cast<float>(config.footprint_left + config.stop_margin + 0.1));
  }
  filter.setObstacles(xy);
  EXPECT_FALSE(filter.limit(1.5, 0.0).limited);
  // Turning left into the row is limited; turning right, away from it, is not.
  EXPECT_TRUE(filter.limit(1.5, 1.0).limited);
  EXPECT_FALSE(filter.limit(1.5, -1.0).limited);
}

TEST(SafetyFilter, SlowingKeepsTheCurvature) {
  SafetyFilter filter(staticWorld());
  filter.setObstacles(wallAhead(1.2));
  const SafeCommand out = filter.limit(1.5, 0.4);
  ASSERT_TRUE(out.limited);
  ASSERT_GT(out.linear, 0.0);
  EXPECT_NEAR(out.angular / out.linear, 0.4 / 1.5, 1e-12);
  EXPECT_NEAR(out.scale, out.linear / 1.5, 1e-12);
}

TEST(SafetyFilter, TurningOnTheSpotChecksTheSweptCorners) {
  const SafetyFilterConfig config = staticWorld();
  SafetyFilter filter(config);
  // A post just outside the grown front-left corner: turning left swings the side into it at once;
  // far posts do not matter.
  filter.setObstacles({static_cast<float>(config.footprint_front + 0.05), 0.45F, 5.0F, 5.0F});
  const SafeCommand left = filter.limit(0.0, 1.0);
  EXPECT_TRUE(left.stopped) << left.reason;
  EXPECT_EQ(left.angular, 0.0);
  filter.setObstacles({5.0F, 5.0F});
  EXPECT_FALSE(filter.limit(0.0, 1.0).limited);
}

TEST(SafetyFilter, PeopleWalkingTowardsTheRobotNeedMoreRoom) {
  SafetyFilterConfig walking = staticWorld();
  walking.obstacle_speed = 0.7;
  SafetyFilter static_filter(staticWorld());
  SafetyFilter people_filter(walking);
  static_filter.setObstacles(wallAhead(2.0));
  people_filter.setObstacles(wallAhead(2.0));
  const SafeCommand a = static_filter.limit(1.8, 0.0);
  const SafeCommand b = people_filter.limit(1.8, 0.0);
  ASSERT_TRUE(b.limited);
  EXPECT_LT(b.linear, a.linear);
  EXPECT_NEAR(stoppingDistance(walking, b.linear), b.free_travel, 1e-9);
}

TEST(SafetyFilter, MaxSpeedInvertsTheStoppingDistance) {
  SafetyFilterConfig config;
  for (const double closing : {0.0, 0.7}) {
    config.obstacle_speed = closing;
    for (const double v : {0.05, 0.3, 1.0, 1.8, 3.0}) {
      const double d = stoppingDistance(config, v);
      EXPECT_NEAR(
          SafetyFilter::maxSpeed(d, config.linear_deceleration, config.reaction_time, closing), v,
          1e-9);
    }
  }
  EXPECT_EQ(SafetyFilter::maxSpeed(0.05, 1.0, 0.15, 0.7), 0.0);  // closes 0.105 m while reacting
  EXPECT_TRUE(
      std::isinf(SafetyFilter::maxSpeed(std::numeric_limits<double>::infinity(), 1.0, 0.15, 0.7)));
}

TEST(SafetyFilter, ScanPointsBecomeObstaclesOnlyBetweenTheHeights) {
  SafetyFilterConfig config = staticWorld();  // sensor 0.3 m above base_link, ground at 0
  SafetyFilter filter(config);
  common::LidarScan scan;
  auto add = [&scan](float x, float y, float z) {
    common::LidarPoint p;
    p.x = x;
    p.y = y;
    p.z = z;
    scan.points.push_back(p);
  };
  add(2.0F, 0.0F, -0.3F);  // ground
  add(2.0F, 0.0F, 0.0F);   // 0.3 m high: an obstacle
  add(2.0F, 0.0F, 1.5F);   // 1.8 m high: an overhang
  add(0.1F, 0.1F, 0.0F);   // the robot's own body
  add(std::numeric_limits<float>::quiet_NaN(), 0.0F, 0.0F);
  add(-3.0F, 1.0F, 0.2F);  // an obstacle behind
  filter.setScan(scan);
  EXPECT_EQ(filter.obstacleCount(), 2U);
  EXPECT_TRUE(filter.limit(1.8, 0.0).limited);
}

// The command the filter lets through, played out (reaction, then braking at the deceleration),
// never brings the footprint grown by the margin (less a path step) onto a static obstacle.
TEST(SafetyFilter, TheBrakingPathOfWhatItAllowsIsFree) {
  const SafetyFilterConfig config = staticWorld();
  SafetyFilter filter(config);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-4.0, 4.0);
  std::uniform_real_distribution<double> speed(-1.8, 1.8);
  std::uniform_real_distribution<double> turn(-1.2, 1.2);
  const double grow = config.stop_margin - config.path_step - 1e-6;
  auto inside = [&config](double x, double y, double g) {
    return x < config.footprint_front + g && x > -config.footprint_rear - g &&
           y < config.footprint_left + g && y > -config.footprint_right - g;
  };
  int limited = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<float> xy;
    for (int i = 0; i < 20; ++i) {
      xy.push_back(static_cast<float>(coordinate(rng)));
      xy.push_back(static_cast<float>(coordinate(rng)));
    }
    filter.setObstacles(xy);
    const double v0 = trial % 5 == 0 ? 0.0 : speed(rng);
    const double w0 = turn(rng);
    const SafeCommand out = filter.limit(v0, w0);
    limited += out.limited ? 1 : 0;
    // Points already inside the grown footprint that the motion moves away from are not counted.
    std::vector<bool> counted(xy.size() / 2);
    for (std::size_t i = 0; i < counted.size(); ++i) {
      counted[i] = !inside(xy[2 * i], xy[2 * i + 1], config.stop_margin);
    }
    double x = 0.0;
    double y = 0.0;
    double heading = 0.0;
    double v = out.linear;
    double w = out.angular;
    const bool on_spot = std::abs(v) < 1e-3;
    const double dt = 1e-3;
    for (double t = 0.0; t < 10.0 && (std::abs(v) > 0.0 || std::abs(w) > 0.0); t += dt) {
      x += v * std::cos(heading) * dt;
      y += v * std::sin(heading) * dt;
      heading += w * dt;
      if (t >= config.reaction_time) {
        // Braking keeps the curvature: v and w fall in proportion.
        const double decel = on_spot ? config.angular_deceleration : config.linear_deceleration;
        const double now = on_spot ? std::abs(w) : std::abs(v);
        const double next = std::max(0.0, now - decel * dt);
        const double ratio = now > 0.0 ? next / now : 0.0;
        v *= ratio;
        w *= ratio;
      }
      const double c = std::cos(heading);
      const double s = std::sin(heading);
      for (std::size_t i = 0; i < counted.size(); ++i) {
        if (!counted[i]) continue;
        const double dx = xy[2 * i] - x;
        const double dy = xy[2 * i + 1] - y;
        ASSERT_FALSE(inside(c * dx + s * dy, -s * dx + c * dy, grow))
            << "trial " << trial << ": command (" << v0 << ", " << w0 << ") -> (" << out.linear
            << ", " << out.angular << ") reaches obstacle " << i << " at t = " << t;
      }
    }
  }
  EXPECT_GT(limited, 30) << "the random worlds should limit a fair share of the commands";
}

/// The naive twin of freeTravel: every point against every pose of the path, no pruning by
/// reach or by the band around the arc.
double naiveFreeTravel(const SafetyFilterConfig& c, const std::vector<float>& xy, double linear,
                       double angular, double horizon) {
  const double inf = std::numeric_limits<double>::infinity();
  const bool on_spot = std::abs(linear) < 1e-3;
  if ((on_spot && std::abs(angular) < 1e-3) || !(horizon > 0.0)) return inf;
  const double m = c.stop_margin;
  auto depth = [&c, m](double x, double y) {
    return std::min(std::min(c.footprint_front + m - x, x + c.footprint_rear + m),
                    std::min(c.footprint_left + m - y, y + c.footprint_right + m));
  };
  const double corner = std::hypot(std::max(c.footprint_front, c.footprint_rear) + m,
                                   std::max(c.footprint_left, c.footprint_right) + m);
  const double step = on_spot ? c.path_step / corner : c.path_step;
  horizon = std::min(horizon, on_spot ? 2.0 * M_PI + step : SafetyFilter::kMaxPathHorizon);
  const int steps = static_cast<int>(std::ceil(horizon / step));
  const double curvature = on_spot ? 0.0 : angular / linear;
  int first = steps + 1;
  for (std::size_t i = 0; i + 1 < xy.size(); i += 2) {
    const double px = xy[i];
    const double py = xy[i + 1];
    const double now = depth(px, py);
    for (int k = 1; k <= steps && k < first; ++k) {
      const double s = std::min(k * step, horizon);
      double x = 0.0, y = 0.0, heading = 0.0;
      if (on_spot) {
        heading = (angular < 0.0 ? -1.0 : 1.0) * s;
      } else {
        const double u = (linear < 0.0 ? -1.0 : 1.0) * s;
        heading = curvature * u;
        if (std::abs(curvature) < 1e-9) {
          x = u;
          y = 0.5 * curvature * u * u;
        } else {
          x = std::sin(heading) / curvature;
          y = (1.0 - std::cos(heading)) / curvature;
        }
      }
      const double dx = px - x;
      const double dy = py - y;
      const double ch = std::cos(heading);
      const double sh = std::sin(heading);
      const double d = depth(ch * dx + sh * dy, -sh * dx + ch * dy);
      if (d > 0.0 && d > now + 1e-9) {
        first = k;
        break;
      }
    }
  }
  return first > steps ? inf : (first - 1) * step;
}

TEST(SafetyFilter, FreeTravelEqualsTheNaiveSweepOfEveryPointAndPose) {
  // freeTravel skips points beyond the path's reach and outside the band around its arc; the
  // naive sweep checks them all. Dense clutter, every action of the compact card, both ways.
  const SafetyFilterConfig config;
  SafetyFilter filter(config);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(-5.0, 5.0);
  int blocked = 0;
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<float> xy;
    for (int i = 0; i < 150; ++i) {
      xy.push_back(static_cast<float>(coordinate(rng)));
      xy.push_back(static_cast<float>(coordinate(rng)));
    }
    filter.setObstacles(xy);
    // setObstacles drops the points inside the bare footprint; the twin gets the same ones.
    std::vector<float> kept;
    for (std::size_t i = 0; i < xy.size(); i += 2) {
      const bool inside = xy[i] < config.footprint_front && xy[i] > -config.footprint_rear &&
                          xy[i + 1] < config.footprint_left && xy[i + 1] > -config.footprint_right;
      if (inside) continue;
      kept.push_back(xy[i]);
      kept.push_back(xy[i + 1]);
    }
    for (double v : {0.0, 0.2, 0.6, 1.0, 1.8, -0.4}) {
      for (double w : {-1.047, -0.3, 0.0, 1e-10, 0.262, 0.785}) {
        for (double horizon : {0.5, 2.0, 4.0}) {
          const double ours = filter.freeTravel(v, w, horizon);
          const double naive = naiveFreeTravel(config, kept, v, w, horizon);
          ASSERT_EQ(ours, naive) << "trial " << trial << " v " << v << " w " << w << " horizon "
                                 << horizon;
          ++checked;
          blocked += std::isfinite(ours) ? 1 : 0;
        }
      }
    }
  }
  EXPECT_GT(blocked, checked / 5);
  EXPECT_LT(blocked, checked);
}

TEST(SafetyFilter, KeepsAtLeastGivesLimitsVerdictOverAShorterPath) {
  // The reference is limit() itself: random clutter, the compact card's action table, and every
  // min_scale the mask uses; the short-path check must agree on every command.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-4.0, 4.0);
  const std::vector<double> linear = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.5, 1.8};
  const std::vector<double> angular = {-1.047, -0.785, -0.524, -0.262, 0.0,
                                       0.262,  0.524,  0.785,  1.047};
  SafetyFilter filter{SafetyFilterConfig{}};
  int checked = 0;
  int masked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<float> xy;
    const int points = 1 + trial % 40;
    for (int p = 0; p < points; ++p) {
      xy.push_back(static_cast<float>(coord(rng)));
      xy.push_back(static_cast<float>(coord(rng)));
    }
    filter.setObstacles(xy);
    for (double min_scale : {0.0, 0.25, 0.5, 1.0}) {
      for (double v : linear) {
        for (double w : angular) {
          for (double sign : {1.0, -1.0}) {
            const SafeCommand safe = filter.limit(sign * v, w);
            const bool kept = !safe.stopped && !(safe.limited && safe.scale < min_scale);
            ASSERT_EQ(filter.keepsAtLeast(sign * v, w, min_scale), kept)
                << "trial " << trial << " v " << sign * v << " w " << w << " min_scale "
                << min_scale << " scale " << safe.scale;
            ++checked;
            masked += kept ? 0 : 1;
          }
        }
      }
    }
  }
  // Both verdicts occur often enough for the comparison to mean something.
  EXPECT_GT(masked, checked / 10);
  EXPECT_LT(masked, checked * 9 / 10);
  // Non-finite commands are not kept; a disabled filter keeps everything.
  EXPECT_FALSE(filter.keepsAtLeast(std::nan(""), 0.0, 0.5));
  SafetyFilterConfig off;
  off.enabled = false;
  EXPECT_TRUE(SafetyFilter{off}.keepsAtLeast(1.8, 0.0, 1.0));
}

TEST(SafetyFilter, NonFiniteCommandsStop) {
  SafetyFilter filter(staticWorld());
  const SafeCommand out = filter.limit(std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_TRUE(out.stopped);
  EXPECT_EQ(out.linear, 0.0);
  EXPECT_EQ(out.angular, 0.0);
}

// A node input can never crash a node: a huge finite command used to throw std::length_error
// (its swept path did not fit in a vector). Now it is slowed to what stops within the farthest
// the filter looks, or within the free travel it finds, and turning on the spot looks one turn.
TEST(SafetyFilter, HugeFiniteCommandsAreSlowedToWhatStopsInTime) {
  const SafetyFilterConfig config;  // people walking: obstacle_speed 0.7 m/s
  SafetyFilter clear(config);
  clear.setObstacles(wallAhead(60.0));
  SafetyFilter walled(config);
  walled.setObstacles(wallAhead(5.0));
  const double huge[] = {1e300, -1e300, 1e30, 25.0, std::numeric_limits<double>::max()};
  for (const double v : huge) {
    for (const double w : {0.0, 0.3, -1e300}) {
      SCOPED_TRACE(testing::Message() << "command (" << v << ", " << w << ")");
      SafeCommand out;
      ASSERT_NO_THROW(out = clear.limit(v, w));
      ASSERT_TRUE(std::isfinite(out.linear) && std::isfinite(out.angular));
      EXPECT_TRUE(out.limited);
      EXPECT_LE(out.free_travel, SafetyFilter::kMaxPathHorizon);
      // What it lets through stops within what it checked.
      EXPECT_LE(stoppingDistance(config, std::abs(out.linear)), out.free_travel + 1e-6);
      EXPECT_EQ(std::signbit(out.linear), std::signbit(v));
      if (w == 0.3) {
        EXPECT_NEAR(out.angular / out.linear, w / v, 1e-12 * std::abs(w / v));
      }
      ASSERT_NO_THROW(out = walled.limit(v, w));
      ASSERT_TRUE(std::isfinite(out.linear) && std::isfinite(out.angular));
      EXPECT_TRUE(out.limited);
      EXPECT_LE(stoppingDistance(config, std::abs(out.linear)), out.free_travel + 1e-6);
    }
  }
  // Straight at the wall 5 m ahead: the room before it, not the horizon, sets the speed.
  const SafeCommand at_wall = walled.limit(1e300, 0.0);
  EXPECT_LT(at_wall.free_travel, 5.0);
  EXPECT_GT(at_wall.linear, 0.5);
  // In the open: the speed that stops within kMaxPathHorizon, and the reason says so.
  const SafeCommand open = clear.limit(1e300, 0.0);
  EXPECT_NEAR(open.linear,
              SafetyFilter::maxSpeed(SafetyFilter::kMaxPathHorizon, config.linear_deceleration,
                                     config.reaction_time, config.obstacle_speed),
              1e-9);
  EXPECT_NE(open.reason.find("looks no farther"), std::string::npos) << open.reason;
  // Turning on the spot, however fast: one turn is checked, and nothing near is free forever.
  SafeCommand spin;
  ASSERT_NO_THROW(spin = clear.limit(0.0, 1e300));
  EXPECT_FALSE(spin.limited);
  SafetyFilter boxed(config);
  boxed.setObstacles({0.0F, 0.5F});  // beside the left side, within the corners' circle
  ASSERT_NO_THROW(spin = boxed.limit(0.0, 1e300));
  EXPECT_TRUE(std::isfinite(spin.angular));
  EXPECT_TRUE(spin.limited);
  // freeTravel itself: a horizon beyond any vector is cut, not allocated.
  EXPECT_NO_THROW(clear.freeTravel(1.0, 0.0, 1e300));
  EXPECT_NO_THROW(clear.freeTravel(0.0, 1.0, std::numeric_limits<double>::max()));
  EXPECT_LT(walled.freeTravel(1.0, 0.0, 1e300), 5.0);
}

TEST(SafetyFilterConfig, RefusesBadValuesByName) {
  auto refused = [](SafetyFilterConfig config, const std::string& field) {
    const std::string why = config.validate();
    EXPECT_NE(why.find(field), std::string::npos) << why;
    EXPECT_THROW(SafetyFilter{config}, std::invalid_argument);
  };
  EXPECT_EQ(SafetyFilterConfig{}.validate(), "");
  SafetyFilterConfig c;
  c.footprint_front = 0.0;
  refused(c, "footprint_front");
  c = {};
  c.linear_deceleration = -1.0;
  refused(c, "linear_deceleration");
  c = {};
  c.stop_margin = std::numeric_limits<double>::quiet_NaN();
  refused(c, "stop_margin");
  c = {};
  c.max_obstacle_height = c.min_obstacle_height;
  refused(c, "max_obstacle_height");
  c = {};
  c.path_step = 0.0;
  refused(c, "path_step");
  SafetyFilter filter{SafetyFilterConfig{}};
  EXPECT_THROW(filter.setObstacles({1.0F}), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::exploration
