// policy_node with a guided card on a clock this test drives (/clock, half speed): the plan of
// frontier_node and the odometry beside the depth images and local maps. Decisions come at the
// input rate whatever the guide does; bad plans are refused and a missing one is named.
// Private parameter ~map_value (default 0.5, all unknown): the local maps' cells. 1 (all
// occupied, policy_node_guide_bearing.test) leaves no cell for the map guide to draw into, so
// that the plan reaches the network only through the depth image's bearing row.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/Image.h>

#include "lidar_active_slam/PolicyDecision.h"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

constexpr double kStep = 0.01;  // s of simulated time per clock tick

sensor_msgs::Image image(int height, int width, float value, ros::Time stamp) {
  sensor_msgs::Image msg;
  msg.header.stamp = stamp;
  msg.height = static_cast<std::uint32_t>(height);
  msg.width = static_cast<std::uint32_t>(width);
  msg.encoding = "32FC1";
  msg.step = msg.width * 4;
  msg.data.resize(static_cast<std::size_t>(msg.step) * msg.height);
  for (std::size_t i = 0; i < msg.data.size(); i += 4) std::memcpy(&msg.data[i], &value, 4);
  return msg;
}

nav_msgs::Odometry odometry(ros::Time stamp) {
  nav_msgs::Odometry msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "odom";
  msg.pose.pose.position.x = 1.0;
  msg.pose.pose.orientation.w = 1.0;
  return msg;
}

/// From the robot 8 m ahead and 4 m to the left, in 0.2 m steps.
nav_msgs::Path plan(ros::Time stamp, const std::string& frame = "odom") {
  nav_msgs::Path msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame;
  for (int i = 0; i <= 40; ++i) {
    geometry_msgs::PoseStamped pose;
    pose.header = msg.header;
    pose.pose.position.x = 1.0 + 0.2 * i;
    pose.pose.position.y = i > 20 ? 0.2 * (i - 20) : 0.0;
    pose.pose.orientation.w = 1.0;
    msg.poses.push_back(pose);
  }
  return msg;
}

class PolicyNodeGuide : public ::testing::Test {
 protected:
  void SetUp() override {
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    depth_pub_ = nh_.advertise<sensor_msgs::Image>("/test/depth_image", 200);
    map_pub_ = nh_.advertise<sensor_msgs::Image>("/test/local_map", 200);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("/test/odom", 200);
    plan_pub_ = nh_.advertise<nav_msgs::Path>("/test/plan", 200);
    advice_pub_ = nh_.advertise<geometry_msgs::TwistStamped>("/test/advice", 200);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/test/points", 200);
    cmd_sub_ = nh_.subscribe("/cmd_vel", 1000, &PolicyNodeGuide::onCmd, this);
    decision_sub_ =
        nh_.subscribe("/active_slam/decision", 1000, &PolicyNodeGuide::onDecision, this);
    log_sub_ = nh_.subscribe("/rosout", 1000, &PolicyNodeGuide::onLog, this);
    ros::NodeHandle("~").param("map_value", map_value_, 0.5);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
    while (ros::ok() && ros::WallTime::now() < deadline &&
           (depth_pub_.getNumSubscribers() == 0 || map_pub_.getNumSubscribers() == 0 ||
            odom_pub_.getNumSubscribers() == 0 || plan_pub_.getNumSubscribers() == 0 ||
            advice_pub_.getNumSubscribers() == 0 || cloud_pub_.getNumSubscribers() == 0 ||
            cmd_sub_.getNumPublishers() == 0 || decision_sub_.getNumPublishers() == 0 ||
            clock_pub_.getNumSubscribers() == 0)) {
      tick();
    }
    ASSERT_GT(plan_pub_.getNumSubscribers(), 0U) << "policy_node never subscribed to the plan";
    ASSERT_GT(odom_pub_.getNumSubscribers(), 0U) << "policy_node never subscribed to odometry";
    ASSERT_GT(depth_pub_.getNumSubscribers(), 0U) << "policy_node never subscribed";
  }

  void onCmd(const geometry_msgs::Twist::ConstPtr& msg) {
    commands_.push_back(now_);
    twists_.push_back(*msg);
  }
  void onDecision(const PolicyDecision::ConstPtr& msg) {
    decisions_.push_back(now_);
    last_decision_ = *msg;
  }
  void onLog(const rosgraph_msgs::Log::ConstPtr& msg) {
    if (msg->name == "/policy_node" && msg->level >= rosgraph_msgs::Log::WARN) {
      warnings_.push_back(msg->msg);
    }
  }
  // One clock for all the tests of this process, so that a new test does not jump it back.
  static double& simulatedTime() {
    static double time = 100.0;
    return time;
  }

  // kStep of simulated time in 2 kStep of wall time (half speed: a slow node is measured on the
  // clock it lives by).
  void tick() {
    now_ += kStep;
    rosgraph_msgs::Clock clock;
    clock.clock = ros::Time(now_);
    clock_pub_.publish(clock);
    ros::WallDuration(2.0 * kStep).sleep();
    ros::spinOnce();
  }

  // `seconds` of the clock with depth images, local maps and odometry at 10 Hz, and `path(stamp)`
  // on the plan topic at 10 Hz when given.
  void run(double seconds, const std::function<nav_msgs::Path(ros::Time)>& path) {
    const auto ticks = static_cast<int>(std::lround(seconds / kStep));
    for (int i = 0; i < ticks && ros::ok(); ++i) {
      if (++phase_ % 10 == 0) {
        const ros::Time stamp(now_);
        odom_pub_.publish(odometry(stamp));
        if (path) plan_pub_.publish(path(stamp));
        map_pub_.publish(image(256, 256, static_cast<float>(map_value_), stamp));
        if (advise_) {
          // frontier_node's own command (~advice), as in drive: false.
          geometry_msgs::TwistStamped advice;
          advice.header.stamp = stamp;
          advice.twist.linear.x = kAdviceLinear;
          advice.twist.angular.z = kAdviceAngular;
          advice_pub_.publish(advice);
        }
        if (person_at_ > 0.0) {
          // A person's near side (a 0.3 m circle) person_at_ m ahead of the LiDAR, walking at it
          // at person_speed_ m/s (0: standing).
          common::LidarScan scan;
          scan.frame_id = "velodyne";
          scan.stamp = stamp.toSec();
          for (int k = -4; k <= 4; ++k) {
            common::LidarPoint p;
            p.x = static_cast<float>(person_at_ - 0.3 * std::cos(0.25 * k));
            p.y = static_cast<float>(0.3 * std::sin(0.25 * k));
            scan.points.push_back(p);
          }
          cloud_pub_.publish(ros_conversions::toPointCloud2(scan));
          person_at_ = std::max(0.8, person_at_ - 0.1 * person_speed_);
        }
        depth_pub_.publish(image(16, 256, 12.0F, stamp));
      }
      tick();
    }
  }

  // Entries from index `first` on, received at `from` or later (the clock may have gone back).
  static std::size_t countSince(const std::vector<double>& times, std::size_t first, double from) {
    std::size_t n = 0;
    for (std::size_t i = first; i < times.size(); ++i) n += times[i] >= from;
    return n;
  }
  // The highest N of the warnings "<text>N so far" from index `first` on.
  std::size_t highestCount(std::size_t first, const std::string& text) const {
    std::size_t highest = 0;
    for (std::size_t i = first; i < warnings_.size(); ++i) {
      const std::size_t at = warnings_[i].find(text);
      if (at == std::string::npos) continue;
      highest = std::max<std::size_t>(highest, std::stoul(warnings_[i].substr(at + text.size())));
    }
    return highest;
  }
  std::size_t warnedSince(std::size_t first, const std::string& text) const {
    std::size_t n = 0;
    for (std::size_t i = first; i < warnings_.size(); ++i) {
      n += warnings_[i].find(text) != std::string::npos;
    }
    return n;
  }

  // Warnings that the plan was refused or missing from index `first` on. Not the odometry's age:
  // on a loaded machine a frame now and then comes before the odometry sent beside it, and finds
  // the previous one old (max_guide_pose_age 0.5 s now; the frame goes without, as it should).
  std::size_t planTroubleSince(std::size_t first) const {
    return warnedSince(first, "refused") + warnedSince(first, "no guide drawn: no plan") +
           warnedSince(first, "no guide drawn: the plan on") +
           warnedSince(first, "no guide drawn: a ");
  }

  // Decisions and commands over the last 2 s of the clock: 10 Hz, the depth images' rate.
  void expectInputRate(const char* what) {
    const double from = now_;
    const std::size_t first_decision = decisions_.size();
    const std::size_t first_command = commands_.size();
    run(2.0, current_);
    const std::size_t decisions = countSince(decisions_, first_decision, from + 0.05);
    const std::size_t commands = countSince(commands_, first_command, from + 0.05);
    EXPECT_GE(decisions, 17U) << what;
    EXPECT_LE(decisions, 21U) << what;
    EXPECT_GE(commands, 17U) << what;
    EXPECT_LE(commands, 22U) << what;
  }

  ros::NodeHandle nh_;
  static constexpr double kAdviceLinear = 0.33;
  static constexpr double kAdviceAngular = -0.11;
  ros::Publisher clock_pub_, depth_pub_, map_pub_, odom_pub_, plan_pub_, advice_pub_;
  bool advise_ = false;
  ros::Publisher cloud_pub_;
  double person_at_ = 0.0;  ///< m ahead; 0: no cloud
  double person_speed_ = 0.0;
  std::vector<geometry_msgs::Twist> twists_;
  ros::Subscriber cmd_sub_, decision_sub_, log_sub_;
  double& now_ = simulatedTime();
  int phase_ = 0;
  double map_value_ = 0.5;
  std::function<nav_msgs::Path(ros::Time)> current_;
  std::vector<double> commands_;
  std::vector<double> decisions_;
  PolicyDecision last_decision_;
  std::vector<std::string> warnings_;
};

// The largest difference between two decisions' Q values.
float qDifference(const PolicyDecision& a, const PolicyDecision& b) {
  float most = 0.0F;
  for (std::size_t i = 0; i < a.linear_q.size(); ++i) {
    most = std::max(most, std::abs(a.linear_q[i] - b.linear_q[i]));
  }
  for (std::size_t i = 0; i < a.angular_q.size(); ++i) {
    most = std::max(most, std::abs(a.angular_q[i] - b.angular_q[i]));
  }
  return most;
}

TEST_F(PolicyNodeGuide, AGoodPlanIsDrawnAndDecisionsComeAtTheInputRate) {
  current_ = [](ros::Time stamp) { return plan(stamp); };
  run(1.0, current_);
  const std::size_t first = warnings_.size();
  expectInputRate("with a good plan");
  EXPECT_EQ(planTroubleSince(first), 0U) << "warned about a good guide";
  const PolicyDecision guided = last_decision_;
  // An empty plan (the explorer is done) is valid: nothing is drawn, nothing is said.
  current_ = [](ros::Time stamp) {
    nav_msgs::Path empty = plan(stamp);
    empty.poses.clear();
    return empty;
  };
  expectInputRate("with an empty plan");
  EXPECT_EQ(planTroubleSince(first), 0U) << "warned about an empty plan";
  // The same inputs but the path: the network saw the path (the card acts on mean weights, so
  // equal inputs give equal Q values).
  EXPECT_GT(qDifference(guided, last_decision_), 1e-6F) << "the plan never reached the network";
  const PolicyDecision plain = last_decision_;
  run(0.5, current_);
  EXPECT_EQ(qDifference(plain, last_decision_), 0.0F) << "equal inputs, different Q values";
}

TEST_F(PolicyNodeGuide, NaNPlansAndMismatchedFramesAreRefusedWithoutACrash) {
  std::size_t first = warnings_.size();
  current_ = [](ros::Time stamp) {
    nav_msgs::Path bad = plan(stamp);
    bad.poses[5].pose.position.x = std::numeric_limits<double>::quiet_NaN();
    return bad;
  };
  run(1.0, current_);
  expectInputRate("with NaN plans");
  EXPECT_GE(warnedSince(first, "path refused ("), 1U) << "a NaN plan was not refused";
  EXPECT_GE(warnedSince(first, "is not finite"), 1U);
  // 3 s of the clock at half speed: 6 s of wall time, warn_period 1 s; 30 plans refused.
  EXPECT_LE(warnedSince(first, "path refused ("), 8U) << "refusals not throttled";
  EXPECT_GE(highestCount(first, "path refused ("), 25U) << "refusals not counted";

  first = warnings_.size();
  current_ = [](ros::Time stamp) { return plan(stamp, "map"); };
  expectInputRate("with a plan in another frame");
  EXPECT_GE(warnedSince(first, "guide refused ("), 1U) << "a plan in frame map was drawn";
  EXPECT_GE(warnedSince(first, "'map', the odometry in 'odom'"), 1U);
  EXPECT_LE(warnedSince(first, "guide refused ("), 6U) << "refusals not throttled";
  EXPECT_GE(highestCount(first, "guide refused ("), 15U) << "refusals not counted";

  // A plan stamped before the previous one (the node's clock did not go back) is refused too.
  first = warnings_.size();
  current_ = [](ros::Time stamp) { return plan(stamp); };
  run(0.5, current_);
  current_ = [](ros::Time stamp) { return plan(stamp - ros::Duration(5.0)); };
  run(0.5, current_);
  EXPECT_GE(warnedSince(first, "before the previous one"), 1U);

  // Good plans again: accepted, decisions as before.
  current_ = [](ros::Time stamp) { return plan(stamp); };
  run(1.5, current_);
  first = warnings_.size();
  expectInputRate("with good plans again");
  EXPECT_EQ(warnedSince(first, "refused"), 0U);
}

TEST_F(PolicyNodeGuide, AMissingOrStalePlanIsNamedAndTheMapGoesWithout) {
  current_ = [](ros::Time stamp) { return plan(stamp); };
  run(1.0, current_);
  // The plan stops: after max_guide_age (2 s) the maps go without it, and the node says so.
  std::size_t first = warnings_.size();
  current_ = nullptr;
  run(2.5, current_);
  expectInputRate("without a plan");
  EXPECT_GE(warnedSince(first, "no guide drawn: the plan on /test/plan is"), 1U)
      << "the stale plan was not named";
  // Silence on the topic for input_silence_warning (3 s of wall time) is named too.
  EXPECT_GE(warnedSince(first, "/test/plan"), 2U);
  EXPECT_GE(warnedSince(first, "nav_msgs/Path"), 1U) << "InputWatch did not name the topic";

  // The clock goes back (a simulator reset): the plan and pose are forgotten, and until a new
  // plan comes the node says there is none.
  first = warnings_.size();
  current_ = [](ros::Time stamp) { return plan(stamp); };
  run(0.5, current_);
  now_ -= 50.0;
  current_ = nullptr;
  run(1.0, current_);
  EXPECT_GE(warnedSince(first, "the guide's plan and pose were forgotten"), 1U);
  EXPECT_GE(warnedSince(first, "no guide drawn: no plan received yet on /test/plan"), 1U);
  current_ = [](ros::Time stamp) { return plan(stamp); };
  run(1.5, current_);
  first = warnings_.size();
  expectInputRate("with plans on the new timeline");
  EXPECT_EQ(planTroubleSince(first), 0U);
}

TEST_F(PolicyNodeGuide, APersonWalkingAtTheRobotChangesItsCommandsAndAStandingOneDoesNot) {
  // The people guard (people_guard: true): the policy's command with nobody about, then with
  // someone standing 3 m ahead (no person: the same commands), then walking at the robot at
  // 0.7 m/s (slowed to 0.5 m/s or a step out of the way).
  current_ = [](ros::Time stamp) { return plan(stamp); };
  run(1.0, current_);
  ASSERT_FALSE(twists_.empty());
  const geometry_msgs::Twist alone = twists_.back();
  person_at_ = 3.0;
  person_speed_ = 0.0;
  run(1.0, current_);
  std::size_t first = twists_.size();
  run(2.0, current_);
  std::size_t changed = 0;
  for (std::size_t i = first; i < twists_.size(); ++i) {
    changed += std::abs(twists_[i].linear.x - alone.linear.x) > 1e-9 ||
               std::abs(twists_[i].angular.z - alone.angular.z) > 1e-9;
  }
  EXPECT_EQ(changed, 0U) << "a standing person changed " << changed << " commands";
  person_at_ = 3.5;
  person_speed_ = 0.7;
  run(0.6, current_);  // tracked after a few scans
  first = twists_.size();
  run(2.0, current_);
  changed = 0;
  for (std::size_t i = first; i < twists_.size(); ++i) {
    changed += std::abs(twists_[i].linear.x - alone.linear.x) > 1e-9 ||
               std::abs(twists_[i].angular.z - alone.angular.z) > 1e-9;
  }
  const std::size_t commands = twists_.size() - first;
  EXPECT_GE(commands, 15U);
  EXPECT_GE(changed, commands / 2)
      << "of " << commands << " commands; alone " << alone.linear.x << " m/s";
  person_at_ = 0.0;
  run(1.0, current_);
}

TEST_F(PolicyNodeGuide, AStalledRobotIsDrivenByFrontierNodesAdviceForTheTakeover) {
  // The odometry never moves: after stall_window (2 s in this launch file) frontier_node's
  // command drives for stall_takeover (1 s), then the policy again; stale advice is not driven.
  current_ = [](ros::Time stamp) { return plan(stamp); };
  advise_ = true;
  run(1.0, current_);
  const std::size_t first = twists_.size();
  const std::size_t first_warning = warnings_.size();
  run(8.0, current_);
  std::size_t advised = 0;
  std::size_t policy = 0;
  for (std::size_t i = first; i < twists_.size(); ++i) {
    const bool is_advice = std::abs(twists_[i].linear.x - kAdviceLinear) < 1e-9 &&
                           std::abs(twists_[i].angular.z - kAdviceAngular) < 1e-9;
    advised += is_advice ? 1 : 0;
    policy += is_advice ? 0 : 1;
  }
  // Two or three takeovers of 1 s (10 decisions each) in 8 s, the policy between them.
  EXPECT_GE(advised, 15U);
  EXPECT_LE(advised, 35U);
  EXPECT_GE(policy, 30U) << advised << " advised of " << twists_.size() - first;
  // Without advice the policy drives on, and the node says why.
  advise_ = false;
  run(1.0, current_);
  const std::size_t later = twists_.size();
  run(6.0, current_);
  for (std::size_t i = later; i < twists_.size(); ++i) {
    EXPECT_FALSE(std::abs(twists_[i].linear.x - kAdviceLinear) < 1e-9 &&
                 std::abs(twists_[i].angular.z - kAdviceAngular) < 1e-9)
        << "stale advice driven";
  }
  EXPECT_GT(warnedSince(first_warning, "no fresh advice"), 0U);
  advise_ = false;
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "policy_node_guide_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
