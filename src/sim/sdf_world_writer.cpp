#include "lidar_active_slam/sim/sdf_world_writer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace lidar_active_slam::sim {

namespace {

void writePose(std::ostream& out, const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.linear();
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const Eigen::Vector3d t = pose.translation();
  out << "<pose>" << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << roll << ' ' << pitch << ' '
      << yaw << "</pose>";
}

bool writeGeometry(std::ostream& out, const WorldShape& shape) {
  out << "<geometry>";
  switch (shape.type) {
    case ShapeType::kBox:
      out << "<box><size>" << shape.size.x() << ' ' << shape.size.y() << ' ' << shape.size.z()
          << "</size></box>";
      break;
    case ShapeType::kCylinder:
      out << "<cylinder><radius>" << shape.radius << "</radius><length>" << shape.length
          << "</length></cylinder>";
      break;
    case ShapeType::kSphere:
      out << "<sphere><radius>" << shape.radius << "</radius></sphere>";
      break;
    case ShapeType::kPlane:
      out << "<plane><normal>" << shape.normal.x() << ' ' << shape.normal.y() << ' '
          << shape.normal.z() << "</normal><size>1000 1000</size></plane>";
      break;
    case ShapeType::kMesh:
      return false;
  }
  out << "</geometry>";
  return true;
}

/// SDF names may not hold '::' (the scope separator) nor XML specials.
std::string sdfName(const std::string& name) {
  std::string out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == ':' || c == '<' || c == '>' || c == '&' || c == '"' || c == '\'') {
      out += '_';
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

void writePedestrianRoutes(const World& world, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << std::setprecision(10) << "pedestrians:\n";
  for (const PedestrianRoute& route : world.pedestrians) {
    out << "  - {name: " << route.name << ", speed: " << route.speed << ", radius: " << route.radius
        << ", height: " << route.height << ", waypoints: [";
    for (std::size_t i = 0; i < route.waypoints.size(); ++i) {
      out << (i == 0 ? "" : ", ") << '[' << route.waypoints[i].x() << ", " << route.waypoints[i].y()
          << ']';
    }
    out << "]}\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

void writeSdfWorld(const World& world, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  const std::string name = sdfName(world.name.empty() ? "world" : world.name);
  out << std::setprecision(10);
  out << "<?xml version=\"1.0\"?>\n<sdf version=\"1.7\">\n<world name=\"" << name << "\">\n";
  out << "<model name=\"" << name << "_site\">\n<static>true</static>\n<link name=\"link\">\n";
  int index = 0;
  for (const WorldShape& shape : world.shapes) {
    const std::string item =
        sdfName(shape.name.empty() ? "shape" : shape.name) + "_" + std::to_string(index++);
    for (const char* part : {"collision", "visual"}) {
      std::ostringstream geometry;
      geometry << std::setprecision(10);
      if (!writeGeometry(geometry, shape)) break;
      out << '<' << part << " name=\"" << item << "\">";
      writePose(out, shape.pose);
      out << geometry.str() << "</" << part << ">\n";
    }
  }
  out << "</link>\n</model>\n</world>\n</sdf>\n";
  if (!out) throw std::runtime_error("cannot write " + path);
  if (!world.pedestrians.empty()) {
    writePedestrianRoutes(
        world, std::filesystem::path(path).replace_extension(".pedestrians.yaml").string());
  }
}

}  // namespace lidar_active_slam::sim
