#pragma once

#include <unistd.h>

#include <ros/node_handle.h>

namespace lidar_active_slam::ros_conversions {

/// Whether roslaunch restarted this node (`respawn="true"`) rather than starting it afresh. The
/// private parameter `launched_by` holds the pid of the process that started the node's first
/// instance; finding our own parent there means the same roslaunch started us again after a death.
/// A new roslaunch on the same master has another pid, so its nodes start afresh. Records our
/// parent for the next instance: call it once per process, before anything is restored.
inline bool restartedByRoslaunch(const ros::NodeHandle& private_nh) {
  const int parent = static_cast<int>(::getppid());
  int launched_by = 0;
  const bool restarted = private_nh.getParam("launched_by", launched_by) && launched_by == parent;
  private_nh.setParam("launched_by", parent);
  return restarted;
}

}  // namespace lidar_active_slam::ros_conversions
