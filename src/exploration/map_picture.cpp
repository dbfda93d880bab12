#include "lidar_active_slam/exploration/map_picture.hpp"

#include "lidar_active_slam/common/atomic_file.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lidar_active_slam::exploration {
namespace {

const cv::Vec3b kUnknown(128, 128, 128);
const cv::Vec3b kFree(255, 255, 255);
const cv::Vec3b kOccupied(0, 0, 0);

}  // namespace

GridPicture toGridPicture(const mapping::MapServerMap& map) {
  GridPicture picture;
  picture.width = map.width;
  picture.height = map.height;
  picture.resolution = map.resolution;
  picture.origin_x = map.origin_x;
  picture.origin_y = map.origin_y;
  picture.cells.reserve(map.cells.size());
  for (const mapping::CellState c : map.cells) {
    picture.cells.push_back(
        c == mapping::CellState::kFree
            ? std::int8_t{0}
            : (c == mapping::CellState::kOccupied ? std::int8_t{100} : std::int8_t{-1}));
  }
  return picture;
}

mapping::MapServerMap toMapServerMap(const GridPicture& picture, int occupied_percent) {
  return common::mapServerMapOf(picture.cells, picture.width, picture.height, picture.resolution,
                                picture.origin_x, picture.origin_y, occupied_percent);
}

cv::Mat drawExplorationMap(const GridPicture& grid, const std::vector<PathPoint>& path,
                           const std::vector<PathPoint>& collision_places) {
  if (grid.width <= 0 || grid.height <= 0 ||
      grid.cells.size() != static_cast<std::size_t>(grid.width) * grid.height ||
      !(grid.resolution > 0.0)) {
    throw std::invalid_argument("grid of " + std::to_string(grid.width) + " x " +
                                std::to_string(grid.height) + " cells at " +
                                std::to_string(grid.resolution) + " m holds " +
                                std::to_string(grid.cells.size()) + " cells");
  }
  // Image row 0 is the grid's last row, so +y points up as in rviz's top view.
  cv::Mat picture(grid.height, grid.width, CV_8UC3);
  for (int row = 0; row < grid.height; ++row) {
    const std::int8_t* cells = grid.cells.data() + static_cast<std::size_t>(row) * grid.width;
    auto* out = picture.ptr<cv::Vec3b>(grid.height - 1 - row);
    for (int column = 0; column < grid.width; ++column) {
      const int value = cells[column];
      out[column] = value < 0 ? kUnknown : (value >= 50 ? kOccupied : kFree);
    }
  }
  const auto pixel = [&grid](const PathPoint& p) {
    return cv::Point(
        static_cast<int>(std::floor((p.x - grid.origin_x) / grid.resolution)),
        grid.height - 1 - static_cast<int>(std::floor((p.y - grid.origin_y) / grid.resolution)));
  };
  for (std::size_t i = 1; i < path.size(); ++i) {
    cv::line(picture, pixel(path[i - 1]), pixel(path[i]), cv::Scalar(0, 0, 255), 1);
  }
  if (!path.empty()) cv::circle(picture, pixel(path.front()), 3, cv::Scalar(0, 200, 0), -1);
  for (const PathPoint& place : collision_places) {
    cv::drawMarker(picture, pixel(place), cv::Scalar(255, 0, 0), cv::MARKER_CROSS, 7, 2);
  }
  return picture;
}

void writePng(const cv::Mat& picture, const std::string& path) {
  common::writeAtomically(path, [&picture, &path](const std::string& temporary) {
    bool written = false;
    try {
      written = cv::imwrite(temporary, picture);
    } catch (const cv::Exception&) {
      written = false;
    }
    if (!written) throw std::runtime_error("cannot write " + path);
  });
}

}  // namespace lidar_active_slam::exploration
