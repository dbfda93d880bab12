#include "lidar_active_slam/sim/map_image_world.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "lidar_active_slam/common/atomic_file.hpp"

namespace lidar_active_slam::sim {

bool MapImage::occupied(int col, int row) const {
  const double value = pixels[static_cast<std::size_t>(row) * width + col];
  const double p = negate ? value / 255.0 : (255.0 - value) / 255.0;
  return p > occupied_thresh;
}

namespace {

std::string folderOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

}  // namespace

MapImage loadMapImage(const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument(yaml_path + ": " + error.what());
  }
  MapImage map;
  try {
    if (!root["image"]) throw std::invalid_argument("has no 'image'");
    if (!root["resolution"]) throw std::invalid_argument("has no 'resolution'");
    if (!root["origin"] || !root["origin"].IsSequence() || root["origin"].size() != 3) {
      throw std::invalid_argument("needs 'origin: [x, y, yaw]'");
    }
    map.image_path = root["image"].as<std::string>();
    map.resolution = root["resolution"].as<double>();
    map.origin_x = root["origin"][0].as<double>();
    map.origin_y = root["origin"][1].as<double>();
    map.origin_yaw = root["origin"][2].as<double>();
    if (root["negate"]) map.negate = root["negate"].as<int>() != 0;
    if (root["occupied_thresh"]) map.occupied_thresh = root["occupied_thresh"].as<double>();
    if (root["free_thresh"]) map.free_thresh = root["free_thresh"].as<double>();
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument(yaml_path + ": " + error.what());
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(yaml_path + ": " + error.what());
  }
  if (!(map.resolution > 0.0 && std::isfinite(map.resolution))) {
    throw std::invalid_argument(yaml_path + ": resolution must be > 0");
  }
  if (!std::isfinite(map.origin_x) || !std::isfinite(map.origin_y) ||
      !std::isfinite(map.origin_yaw)) {
    throw std::invalid_argument(yaml_path + ": origin must be finite");
  }
  if (!(map.occupied_thresh > 0.0 && map.occupied_thresh <= 1.0)) {
    throw std::invalid_argument(yaml_path + ": occupied_thresh must be in (0, 1]");
  }
  if (map.image_path.empty() || map.image_path[0] != '/') {
    map.image_path = folderOf(yaml_path) + "/" + map.image_path;
  }
  const cv::Mat image = cv::imread(map.image_path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw std::invalid_argument(yaml_path + ": cannot read " + map.image_path);
  map.width = image.cols;
  map.height = image.rows;
  map.pixels.resize(static_cast<std::size_t>(map.width) * map.height);
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      map.pixels[static_cast<std::size_t>(row) * map.width + col] =
          image.at<std::uint8_t>(row, col);
    }
  }
  return map;
}

World extrudeMapImage(const MapImage& map, double wall_height) {
  World world;
  world.name = map.image_path;
  world.addGroundPlane();
  // Greedy rectangles: take a row run, grow it downwards while the rows below have the same run.
  std::vector<bool> used(map.pixels.size(), false);
  const auto free_cell = [&](int col, int row) {
    return !map.occupied(col, row) || used[static_cast<std::size_t>(row) * map.width + col];
  };
  const double c = std::cos(map.origin_yaw);
  const double s = std::sin(map.origin_yaw);
  int boxes = 0;
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      if (free_cell(col, row)) continue;
      int end = col;
      while (end + 1 < map.width && !free_cell(end + 1, row)) ++end;
      int bottom = row;
      const auto row_matches = [&](int r) {
        for (int k = col; k <= end; ++k) {
          if (free_cell(k, r)) return false;
        }
        return true;
      };
      while (bottom + 1 < map.height && row_matches(bottom + 1)) ++bottom;
      for (int r = row; r <= bottom; ++r) {
        for (int k = col; k <= end; ++k) used[static_cast<std::size_t>(r) * map.width + k] = true;
      }
      // Image row 0 is the top of the map, the world's +y end.
      const double local_x = (0.5 * (col + end) + 0.5) * map.resolution;
      const double local_y = (map.height - 0.5 * (row + bottom) - 0.5) * map.resolution;
      world.addBox("map_" + std::to_string(boxes++), map.origin_x + c * local_x - s * local_y,
                   map.origin_y + s * local_x + c * local_y, map.origin_yaw,
                   (end - col + 1) * map.resolution, (bottom - row + 1) * map.resolution,
                   wall_height);
      col = end;
    }
  }
  return world;
}

void writeMapImage(const std::string& yaml_path, const std::vector<std::int8_t>& cells, int width,
                   int height, double resolution, double origin_x, double origin_y) {
  if (cells.size() != static_cast<std::size_t>(width) * height) {
    throw std::runtime_error("writeMapImage: cells do not match width x height");
  }
  cv::Mat image(height, width, CV_8UC1);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const std::int8_t cell = cells[static_cast<std::size_t>(height - 1 - row) * width + col];
      image.at<std::uint8_t>(row, col) = cell < 0 ? 205 : (cell >= 50 ? 0 : 254);
    }
  }
  std::string image_path = yaml_path;
  const std::size_t dot = image_path.find_last_of('.');
  image_path = (dot == std::string::npos ? image_path : image_path.substr(0, dot)) + ".pgm";
  // Both files through temporaries, the image renamed before the YAML that names it: a kill in the
  // middle of a save leaves the previous map whole.
  common::writeAtomically({image_path, yaml_path}, [&](const std::vector<std::string>& temporary) {
    if (!cv::imwrite(temporary[0], image)) throw std::runtime_error("cannot write " + image_path);
    std::ofstream yaml(temporary[1]);
    if (!yaml) throw std::runtime_error("cannot write " + yaml_path);
    yaml << std::setprecision(17);  // the default 6 digits moved a 1 km origin by up to 0.5 m
    const std::size_t slash = image_path.find_last_of('/');
    yaml << "image: " << (slash == std::string::npos ? image_path : image_path.substr(slash + 1))
         << "\nresolution: " << resolution << "\norigin: [" << origin_x << ", " << origin_y
         << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    yaml.close();
    if (!yaml) throw std::runtime_error("cannot write " + yaml_path);
  });
}

}  // namespace lidar_active_slam::sim
