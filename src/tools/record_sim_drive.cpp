// record_sim_drive --world W --length METRES --output BAG [--seed S] [--size METRES]
//                  [--chassis 0|1] [--ramps N]
// Drives the simulated Scout-mini along a tour of random reachable waypoints (up to 1.8 m/s and
// pi/3 rad/s) and records /velodyne_points, /imu/data and /ground_truth/odom (50 Hz) to a bag.
// W: "procedural", a Gazebo .world / model.sdf, or a map_server .yaml. --chassis 1: roll/pitch/
// heave vibration, bumps, the body occluding the lowest rings, and (procedural) one ramp per
// 400 m^2 unless --ramps says otherwise; the ground truth then carries height, roll and pitch.
#include <cmath>
#include <exception>
#include <iostream>
#include <string>

#include <rosbag/bag.h>

#include "lidar_active_slam/ros/point_cloud_conversion.hpp"
#include "lidar_active_slam/ros/sim_conversions.hpp"
#include "lidar_active_slam/sim/drive_route.hpp"
#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"
#include "lidar_active_slam/sim/world_source.hpp"

namespace sim = lidar_active_slam::sim;
namespace rc = lidar_active_slam::ros_conversions;

int main(int argc, char** argv) {
  std::string world_arg, output;
  double length = 0.0, size = 80.0;
  std::uint64_t seed = 1;
  bool chassis = false;
  int ramps = -1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i], value = argv[i + 1];
    if (arg == "--world")
      world_arg = value;
    else if (arg == "--length")
      length = std::stod(value);
    else if (arg == "--output")
      output = value;
    else if (arg == "--seed")
      seed = std::stoull(value);
    else if (arg == "--size")
      size = std::stod(value);
    else if (arg == "--chassis")
      chassis = value == "1";
    else if (arg == "--ramps")
      ramps = std::stoi(value);
    else {
      std::cerr << "record_sim_drive: unknown option " << arg << "\n";
      return 2;
    }
  }
  if (world_arg.empty() || output.empty() || !(length > 0.0)) {
    std::cerr << "usage: record_sim_drive --world procedural|FILE.world|MAP.yaml --length METRES "
                 "--output BAG [--seed S] [--size METRES] [--chassis 0|1] [--ramps N]\n";
    return 2;
  }
  try {
    sim::WorldSource source;
    if (world_arg == "procedural") {
      source.type = "procedural";
      source.procedural.size_x = size;
      source.procedural.size_y = size;
      source.procedural.seed = seed;
      source.procedural.ramps =
          ramps >= 0 ? ramps : (chassis ? static_cast<int>(size * size / 400.0) : 0);
    } else {
      const bool yaml = world_arg.size() > 5 && world_arg.substr(world_arg.size() - 5) == ".yaml";
      source.type = yaml ? "map" : "sdf";
      source.file = world_arg;
    }
    const auto world = sim::loadWorld(source);
    if (!world->start) throw std::invalid_argument(world_arg + ": the world names no start pose");
    sim::SimConfig config;
    if (chassis) {
      config.chassis.enabled = true;
      config.chassis.vibration_roll = 0.005;   // rad (0.29 deg)
      config.chassis.vibration_pitch = 0.007;  // rad (0.4 deg)
      config.chassis.vibration_heave = 0.004;  // m
      config.chassis.bump_spacing = 3.0;
      config.chassis.bump_height = 0.02;
      config.lidar.body_occlusion = true;
    }
    sim::SimEnvironment env(config);
    env.reset(world, *world->start, seed);
    sim::GroundTruthMapConfig map_config;
    map_config.viewpoint_spacing = 10.0;
    const sim::GroundTruthMap map = sim::computeGroundTruthMap(*world, *world->start, map_config);
    sim::DriveRoute route(map, *world->start, sim::DriveRouteConfig{}, seed);

    rosbag::Bag bag(output, rosbag::bagmode::Write);
    const double offset = 100.0;  // ROS time of sim time 0
    const int ticks_per_odom = static_cast<int>(std::lround(config.physics_rate / 50.0));
    const int ticks_per_command = static_cast<int>(std::lround(config.physics_rate / 10.0));
    double driven = 0.0;
    sim::Pose2 last = env.pose();
    long ticks = 0, scans = 0, unstuck = 0;
    sim::Pose2 progress_pose = env.pose();
    double progress_time = 0.0, reverse_until = -1.0;
    while (driven < length) {
      if (ticks % ticks_per_command == 0) {
        const sim::Pose2 p = env.pose();
        if (std::hypot(p.x - progress_pose.x, p.y - progress_pose.y) > 0.3) {
          progress_pose = p;
          progress_time = env.time();
        } else if (env.time() - progress_time > 4.0 && env.time() > 2.0) {
          // Stuck against something: back off, then head for another waypoint.
          reverse_until = env.time() + 1.5;
          progress_time = env.time();
          route.abandonLeg();
          ++unstuck;
        }
        sim::Twist2 command;
        // One second at rest first: the odometry initialises from it.
        if (env.time() >= 1.0) command = route.command(p);
        if (env.time() < reverse_until) command = sim::Twist2{-0.3, 0.0};
        env.setCommand(command);
      }
      const sim::TickResult tick = env.tick();
      ++ticks;
      const ros::Time now(offset + tick.time);
      if (tick.imu) {
        bag.write("/imu/data", now,
                  rc::toImuMsg(*tick.imu, offset + tick.imu->stamp, config.imu, "imu_link"));
      }
      if (ticks % ticks_per_odom == 0) {
        bag.write("/ground_truth/odom", now,
                  chassis ? rc::toOdometryMsg(env.pose3(), env.twist(), offset + tick.time, "world",
                                              "base_link")
                          : rc::toOdometryMsg(env.pose(), env.twist(), offset + tick.time, "world",
                                              "base_link"));
      }
      if (tick.scan) {
        sensor_msgs::PointCloud2 cloud = rc::toPointCloud2(*tick.scan);
        cloud.header.stamp.fromSec(offset + tick.scan->stamp);
        cloud.header.frame_id = "velodyne";
        bag.write("/velodyne_points", now, cloud);
        if (++scans % 100 == 0) {
          std::cerr << "\rrecord_sim_drive: " << scans << " scans, " << int(driven) << " m"
                    << std::flush;
        }
      }
      const sim::Pose2 p = env.pose();
      driven += std::hypot(p.x - last.x, p.y - last.y);
      last = p;
      if (unstuck > 50) throw std::runtime_error("the robot keeps getting stuck");
    }
    bag.close();
    std::cerr << "\nrecord_sim_drive: " << world->ramps.size() << " ramps, final height "
              << env.pose3().translation().z() << " m";
    std::cerr << "\nrecord_sim_drive: " << driven << " m in " << env.time() << " s, " << scans
              << " scans, " << env.collisions() << " collisions, " << unstuck << " times stuck, "
              << route.legs() << " legs\n";
  } catch (const std::exception& error) {
    std::cerr << "record_sim_drive: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
