#include "lidar_active_slam/mapping/map_server_io.hpp"

#include "lidar_active_slam/common/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace lidar_active_slam::mapping {

namespace {

constexpr int kOccupiedPixel = 0;
constexpr int kFreePixel = 254;
constexpr int kUnknownPixel = 205;

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

// The next whitespace-separated header token of a PGM, skipping '#' comments.
std::string pgmToken(std::istream& in) {
  std::string token;
  while (in) {
    const int c = in.get();
    if (c == '#') {
      std::string comment;
      std::getline(in, comment);
    } else if (std::isspace(c) != 0 || c == EOF) {
      if (!token.empty()) return token;
    } else {
      token.push_back(static_cast<char>(c));
    }
  }
  return token;
}

int pgmNumber(std::istream& in, const std::string& path, const char* what) {
  const std::string token = pgmToken(in);
  try {
    std::size_t used = 0;
    const int value = std::stoi(token, &used);
    if (used == token.size() && value > 0) return value;
  } catch (const std::exception&) {
  }
  fail(path, std::string("bad PGM ") + what + " '" + token + "'");
}

}  // namespace

MapServerMap toMapServerMap(const OccupancyGrid2D& grid) {
  MapServerMap map;
  map.resolution = grid.resolution();
  CellIndex min_cell;
  CellIndex max_cell;
  if (!grid.bounds(&min_cell, &max_cell)) return map;
  map.width = max_cell.x - min_cell.x + 1;
  map.height = max_cell.y - min_cell.y + 1;
  map.origin_x = min_cell.x * grid.resolution();
  map.origin_y = min_cell.y * grid.resolution();
  map.cells.assign(static_cast<std::size_t>(map.width) * map.height, CellState::kUnknown);
  constexpr int kSize = OccupancyGrid2D::kTileSize;
  grid.forEachTile([&](const OccupancyGrid2D::Tile& tile) {
    const int x0 = tile.tile_x * kSize - min_cell.x;
    const int y0 = tile.tile_y * kSize - min_cell.y;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        map.cells[static_cast<std::size_t>((y0 + y) * map.width + x0 + x)] =
            grid.stateOf(tile.log_odds[static_cast<std::size_t>(y * kSize + x)]);
      }
    }
  });
  return map;
}

void saveMapServer(const MapServerMap& map, const std::string& yaml_path) {
  const std::filesystem::path yaml(yaml_path);
  std::filesystem::path pgm = yaml;
  pgm.replace_extension(".pgm");
  // Both files are written in full before either replaces its previous version, the image first:
  // a kill during a save leaves the last saved map whole.
  common::writeAtomically({pgm.string(), yaml.string()}, [&](const std::vector<std::string>& temp) {
    {
      std::ofstream out(temp[0], std::ios::binary);
      if (!out) fail(pgm.string(), "cannot open for writing");
      out << "P5\n# lidar_active_slam occupancy map, " << map.resolution << " m/pix\n"
          << map.width << " " << map.height << "\n255\n";
      std::vector<char> row(static_cast<std::size_t>(map.width));
      for (int y = map.height - 1; y >= 0; --y) {  // PGM rows run top (max y) to bottom
        for (int x = 0; x < map.width; ++x) {
          const CellState s = map.at(x, y);
          row[static_cast<std::size_t>(x)] = static_cast<char>(
              s == CellState::kOccupied ? kOccupiedPixel
                                        : (s == CellState::kFree ? kFreePixel : kUnknownPixel));
        }
        out.write(row.data(), static_cast<std::streamsize>(row.size()));
      }
      if (!out) fail(pgm.string(), "write failed");
    }
    std::ofstream out(temp[1]);
    if (!out) fail(yaml.string(), "cannot open for writing");
    out.precision(17);
    out << "image: " << pgm.filename().string() << "\nresolution: " << map.resolution
        << "\norigin: [" << map.origin_x << ", " << map.origin_y << ", " << map.origin_yaw
        << "]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
    if (!out) fail(yaml.string(), "write failed");
  });
}

MapServerMap loadMapServer(const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const std::exception& error) {
    fail(yaml_path, error.what());
  }
  if (!root.IsMap()) fail(yaml_path, "not a YAML map");
  MapServerMap map;
  std::string image;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  int negate = 0;
  std::string mode = "trinary";
  try {
    if (!root["image"] || !root["resolution"] || !root["origin"]) {
      fail(yaml_path, "needs image, resolution and origin");
    }
    image = root["image"].as<std::string>();
    map.resolution = root["resolution"].as<double>();
    const YAML::Node origin = root["origin"];
    if (!origin.IsSequence() || origin.size() != 3) fail(yaml_path, "origin must be [x, y, yaw]");
    map.origin_x = origin[0].as<double>();
    map.origin_y = origin[1].as<double>();
    map.origin_yaw = origin[2].as<double>();
    if (root["occupied_thresh"]) occupied_thresh = root["occupied_thresh"].as<double>();
    if (root["free_thresh"]) free_thresh = root["free_thresh"].as<double>();
    if (root["negate"]) negate = root["negate"].as<int>();
    if (root["mode"]) mode = root["mode"].as<std::string>();
  } catch (const YAML::Exception& error) {
    fail(yaml_path, error.what());
  }
  if (!std::isfinite(map.resolution) || map.resolution <= 0.0) {
    fail(yaml_path, "resolution must be > 0");
  }
  if (mode != "trinary" && mode != "scale" && mode != "raw") {
    fail(yaml_path, "mode '" + mode + "' is not trinary, scale or raw");
  }
  std::filesystem::path pgm(image);
  if (pgm.is_relative()) pgm = std::filesystem::path(yaml_path).parent_path() / pgm;
  std::ifstream in(pgm, std::ios::binary);
  if (!in) fail(pgm.string(), "cannot open");
  if (pgmToken(in) != "P5") fail(pgm.string(), "not a binary PGM (P5)");
  map.width = pgmNumber(in, pgm.string(), "width");
  map.height = pgmNumber(in, pgm.string(), "height");
  if (pgmNumber(in, pgm.string(), "maxval") != 255) fail(pgm.string(), "only 8-bit PGM is read");
  if (static_cast<double>(map.width) * map.height > 1.0e9) fail(pgm.string(), "image too large");
  std::vector<unsigned char> pixels(static_cast<std::size_t>(map.width) * map.height);
  in.read(reinterpret_cast<char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
  if (in.gcount() != static_cast<std::streamsize>(pixels.size())) fail(pgm.string(), "truncated");
  map.cells.resize(pixels.size());
  for (int row = 0; row < map.height; ++row) {
    for (int x = 0; x < map.width; ++x) {
      const int px = pixels[static_cast<std::size_t>(row * map.width + x)];
      CellState state = CellState::kUnknown;
      if (mode == "raw") {
        state = px > 100
                    ? CellState::kUnknown
                    : (px / 100.0 > occupied_thresh
                           ? CellState::kOccupied
                           : (px / 100.0 < free_thresh ? CellState::kFree : CellState::kUnknown));
      } else {
        // map_server: occupancy = (255 - pixel) / 255, or pixel / 255 when negated.
        const double p = negate != 0 ? px / 255.0 : (255 - px) / 255.0;
        if (p > occupied_thresh) {
          state = CellState::kOccupied;
        } else if (p < free_thresh) {
          state = CellState::kFree;
        }
      }
      map.cells[static_cast<std::size_t>((map.height - 1 - row) * map.width + x)] = state;
    }
  }
  return map;
}

void loadIntoGrid(const MapServerMap& map, OccupancyGrid2D* grid) {
  if (std::fabs(map.resolution - grid->resolution()) > 1e-9 * grid->resolution()) {
    throw std::invalid_argument("map resolution " + std::to_string(map.resolution) +
                                " differs from the grid's " + std::to_string(grid->resolution()));
  }
  if (map.origin_yaw != 0.0) throw std::invalid_argument("rotated maps are not supported");
  const CellIndex corner =
      grid->cellOf(map.origin_x + 0.5 * map.resolution, map.origin_y + 0.5 * map.resolution);
  const float free = logOddsOf(grid->config().min_probability);
  const float occupied = logOddsOf(grid->config().max_probability);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const CellState state = map.at(x, y);
      if (state == CellState::kUnknown) continue;
      grid->setLogOdds({corner.x + x, corner.y + y}, state == CellState::kFree ? free : occupied);
    }
  }
}

double freeArea(const MapServerMap& map) {
  std::size_t free = 0;
  for (const CellState s : map.cells) free += s == CellState::kFree;
  return static_cast<double>(free) * map.resolution * map.resolution;
}

std::shared_ptr<const ExplorableRegion> explorableRegionOf(const MapServerMap& map,
                                                           double grid_resolution) {
  if (!(grid_resolution > 0.0) || !std::isfinite(grid_resolution)) {
    throw std::invalid_argument("explorable region: grid resolution " +
                                std::to_string(grid_resolution) + " must be > 0");
  }
  if (map.origin_yaw != 0.0) {
    throw std::invalid_argument("explorable region: the map is rotated (origin yaw " +
                                std::to_string(map.origin_yaw) + ")");
  }
  auto region = std::make_shared<ExplorableRegion>();
  region->min_x = static_cast<std::int32_t>(std::floor(map.origin_x / grid_resolution));
  region->min_y = static_cast<std::int32_t>(std::floor(map.origin_y / grid_resolution));
  const auto max_x = static_cast<std::int32_t>(
      std::floor((map.origin_x + map.width * map.resolution) / grid_resolution));
  const auto max_y = static_cast<std::int32_t>(
      std::floor((map.origin_y + map.height * map.resolution) / grid_resolution));
  region->width = std::max(0, max_x - region->min_x + 1);
  region->height = std::max(0, max_y - region->min_y + 1);
  region->cells.assign(static_cast<std::size_t>(region->width) * region->height, 0);
  for (int j = 0; j < region->height; ++j) {
    for (int i = 0; i < region->width; ++i) {
      const double x = (region->min_x + i + 0.5) * grid_resolution;
      const double y = (region->min_y + j + 0.5) * grid_resolution;
      const auto c = static_cast<int>(std::floor((x - map.origin_x) / map.resolution));
      const auto r = static_cast<int>(std::floor((y - map.origin_y) / map.resolution));
      if (c < 0 || r < 0 || c >= map.width || r >= map.height) continue;
      if (map.at(c, r) != CellState::kFree) continue;
      region->cells[static_cast<std::size_t>(j) * region->width + i] = 1;
      ++region->count;
    }
  }
  return region;
}

}  // namespace lidar_active_slam::mapping
