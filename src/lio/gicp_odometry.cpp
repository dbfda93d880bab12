#include "lidar_active_slam/lio/gicp_odometry.hpp"

#include <cmath>
#include <deque>

#include <pcl/common/transforms.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/ndt.h>

namespace lidar_active_slam::lio {

struct GicpOdometry::Impl {
  GicpOdometryConfig config;
  std::deque<pcl::PointCloud<pcl::PointXYZ>::Ptr> map_scans;  // in the world frame
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d velocity = Eigen::Isometry3d::Identity();  // last relative motion
  bool first = true;
};

GicpOdometry::GicpOdometry(const GicpOdometryConfig& config) : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
}

GicpOdometry::~GicpOdometry() = default;

Eigen::Isometry3d GicpOdometry::process(const std::vector<Eigen::Vector3d>& points) {
  Impl& s = *impl_;
  pcl::PointCloud<pcl::PointXYZ>::Ptr raw(new pcl::PointCloud<pcl::PointXYZ>);
  raw->reserve(points.size());
  // PCL's kd-trees abort on a non-finite query: only finite points reach PCL.
  for (const auto& p : points) {
    const pcl::PointXYZ q(float(p.x()), float(p.y()), float(p.z()));
    if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) raw->push_back(q);
  }
  if (raw->size() < 10) return s.pose;
  pcl::PointCloud<pcl::PointXYZ>::Ptr scan(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float leaf = static_cast<float>(s.config.voxel_size);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(raw);
  grid.filter(*scan);
  if (!s.first) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr map(new pcl::PointCloud<pcl::PointXYZ>);
    for (const auto& m : s.map_scans) *map += *m;
    const Eigen::Isometry3d guess = s.pose * s.velocity;
    pcl::PointCloud<pcl::PointXYZ> aligned;
    std::unique_ptr<pcl::Registration<pcl::PointXYZ, pcl::PointXYZ>> method;
    if (s.config.use_ndt) {
      auto ndt =
          std::make_unique<pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ>>();
      ndt->setResolution(static_cast<float>(s.config.ndt_resolution));
      ndt->setStepSize(0.1);
      ndt->setTransformationEpsilon(0.001);
      method = std::move(ndt);
    } else {
      auto gicp =
          std::make_unique<pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
      gicp->setMaxCorrespondenceDistance(s.config.max_correspondence);
      method = std::move(gicp);
    }
    auto& gicp = *method;
    gicp.setMaximumIterations(s.config.max_iterations);
    gicp.setInputSource(scan);
    gicp.setInputTarget(map);
    gicp.align(aligned, guess.matrix().cast<float>());
    Eigen::Isometry3d next(guess);
    const Eigen::Matrix4d solved = gicp.getFinalTransformation().cast<double>();
    if (gicp.hasConverged() && solved.allFinite()) next = Eigen::Isometry3d(solved);
    s.velocity = s.pose.inverse() * next;
    s.pose = next;
  }
  s.first = false;
  pcl::PointCloud<pcl::PointXYZ>::Ptr world(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::transformPointCloud(*scan, *world, s.pose.matrix().cast<float>());
  s.map_scans.push_back(world);
  while (static_cast<int>(s.map_scans.size()) > s.config.map_scans) s.map_scans.pop_front();
  return s.pose;
}

}  // namespace lidar_active_slam::lio
