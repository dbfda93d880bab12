#include "lidar_active_slam/lio/point_files.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lidar_active_slam::lio {

common::LidarScan readKittiBin(const std::string& path, double stamp) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  const std::streamoff size = in.tellg();
  if (size % 16 != 0) {
    throw std::runtime_error(path + ": " + std::to_string(size) +
                             " bytes is not a whole number of 16-byte KITTI points");
  }
  in.seekg(0);
  common::LidarScan scan;
  scan.stamp = stamp;
  scan.points.reserve(static_cast<std::size_t>(size / 16));
  float v[4];
  while (in.read(reinterpret_cast<char*>(v), sizeof(v))) {
    common::LidarPoint p;
    p.x = v[0];
    p.y = v[1];
    p.z = v[2];
    p.intensity = v[3];
    scan.points.push_back(p);
  }
  return scan;
}

void writeKittiBin(const std::string& path, const std::vector<common::LidarPoint>& points) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  for (const common::LidarPoint& p : points) {
    const float v[4] = {p.x, p.y, p.z, p.intensity};
    out.write(reinterpret_cast<const char*>(v), sizeof(v));
  }
  if (!out) throw std::runtime_error(path + ": cannot be written");
}

std::vector<common::LidarPoint> readPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::string line;
  if (!std::getline(in, line) || line != "ply") throw std::runtime_error(path + ": not a PLY");
  std::size_t count = 0;
  bool binary_le = false, in_vertex = false, header_done = false;
  std::vector<std::string> properties;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      std::string format;
      words >> format;
      binary_le = format == "binary_little_endian";
    } else if (word == "element") {
      std::string name;
      words >> name;
      in_vertex = name == "vertex";
      if (in_vertex) words >> count;
    } else if (word == "property" && in_vertex) {
      std::string type, name;
      words >> type >> name;
      if (type != "float" && type != "float32") {
        throw std::runtime_error(path + ": vertex property " + name + " is " + type +
                                 ", only float is read");
      }
      properties.push_back(name);
    } else if (word == "end_header") {
      header_done = true;
      break;
    }
  }
  if (!header_done) throw std::runtime_error(path + ": no end_header");
  if (!binary_le) throw std::runtime_error(path + ": only binary_little_endian PLY is read");
  if (properties.size() < 3 || properties[0] != "x" || properties[1] != "y" ||
      properties[2] != "z") {
    throw std::runtime_error(path + ": vertices must start with float x, y, z");
  }
  int intensity = -1;
  for (std::size_t k = 3; k < properties.size(); ++k) {
    if (properties[k] == "intensity" || properties[k] == "scalar_intensity") {
      intensity = static_cast<int>(k);
    }
  }
  std::vector<common::LidarPoint> points;
  points.reserve(count);
  std::vector<float> row(properties.size());
  for (std::size_t i = 0; i < count; ++i) {
    if (!in.read(reinterpret_cast<char*>(row.data()),
                 static_cast<std::streamsize>(row.size() * sizeof(float)))) {
      throw std::runtime_error(path + ": ends after " + std::to_string(i) + " of " +
                               std::to_string(count) + " vertices");
    }
    common::LidarPoint p;
    p.x = row[0];
    p.y = row[1];
    p.z = row[2];
    if (intensity >= 0) p.intensity = row[static_cast<std::size_t>(intensity)];
    points.push_back(p);
  }
  return points;
}

}  // namespace lidar_active_slam::lio
