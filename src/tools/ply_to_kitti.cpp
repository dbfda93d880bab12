// ply_to_kitti --output DIR [--scans N] [--reference T.txt] A.ply B.ply ...
// Writes the PLY clouds as a KITTI velodyne folder (DIR/000000.bin ..., times.txt at 10 Hz) of N
// scans taken from the inputs in the order A B B A A B B ... (each move followed by a stay), and,
// with --reference (the 4 x 4 transform taking B's points into A's frame, as
// shared/data/registration/T_target_source.txt), DIR/poses.tum: A's scans at the identity, B's
// at that transform. For measuring lio_offline --kitti on real scans.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "lidar_active_slam/lio/point_files.hpp"
#include "lidar_active_slam/lio/trajectory.hpp"

namespace lio = lidar_active_slam::lio;

int main(int argc, char** argv) {
  std::string output, reference;
  long scans = 50;
  std::vector<std::string> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--output" || arg == "--scans" || arg == "--reference") && i + 1 < argc) {
      const std::string value = argv[++i];
      if (arg == "--output") output = value;
      if (arg == "--scans") scans = std::stol(value);
      if (arg == "--reference") reference = value;
    } else {
      inputs.push_back(arg);
    }
  }
  if (output.empty() || inputs.size() != 2 || scans < 1) {
    std::cerr << "usage: ply_to_kitti --output DIR [--scans N] [--reference T.txt] A.ply B.ply\n";
    return 2;
  }
  try {
    const std::vector<lidar_active_slam::common::LidarPoint> clouds[2] = {lio::readPly(inputs[0]),
                                                                          lio::readPly(inputs[1])};
    Eigen::Isometry3d b_in_a = Eigen::Isometry3d::Identity();
    if (!reference.empty()) {
      std::ifstream in(reference);
      Eigen::Matrix4d m;
      for (int k = 0; k < 16; ++k) in >> m(k / 4, k % 4);
      if (!in) throw std::runtime_error(reference + ": not a 4 x 4 matrix");
      b_in_a = Eigen::Isometry3d(m);
    }
    std::filesystem::create_directories(output);
    std::ofstream times(output + "/times.txt");
    lio::Trajectory poses;
    for (long k = 0; k < scans; ++k) {
      const int which = static_cast<int>(((k + 1) / 2) % 2);  // A B B A A B B ...
      char name[32];
      std::snprintf(name, sizeof(name), "/%06ld.bin", k);
      lio::writeKittiBin(output + name, clouds[which]);
      times << 0.1 * static_cast<double>(k) << "\n";
      poses.push_back(
          {0.1 * static_cast<double>(k), which == 0 ? Eigen::Isometry3d::Identity() : b_in_a});
    }
    if (!reference.empty() && !lio::writeTum(output + "/poses.tum", poses)) {
      throw std::runtime_error(output + "/poses.tum: cannot be written");
    }
    std::cerr << "ply_to_kitti: " << scans << " scans (" << clouds[0].size() << " and "
              << clouds[1].size() << " points) in " << output << "\n";
  } catch (const std::exception& error) {
    std::cerr << "ply_to_kitti: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
