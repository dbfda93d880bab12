#include "lidar_active_slam/common/map_server_io.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "lidar_active_slam/common/atomic_file.hpp"

namespace lidar_active_slam::common {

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
    } else if (c == EOF || std::isspace(c) != 0) {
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

/// 8-bit grey pixels, top row first: a binary PGM by its own reader (so that a truncated file says
/// so), anything else through OpenCV.
std::vector<unsigned char> readImage(const std::string& path, int* width, int* height) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot read the image");
  const std::string magic = pgmToken(in);
  if (magic == "P5") {
    *width = pgmNumber(in, path, "width");
    *height = pgmNumber(in, path, "height");
    if (pgmNumber(in, path, "maxval") != 255) fail(path, "only 8-bit PGM is read");
    if (static_cast<double>(*width) * *height > 1.0e9) fail(path, "image too large");
    std::vector<unsigned char> pixels(static_cast<std::size_t>(*width) * *height);
    in.read(reinterpret_cast<char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
    if (in.gcount() != static_cast<std::streamsize>(pixels.size())) fail(path, "truncated");
    return pixels;
  }
  in.close();
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& error) {
    fail(path, std::string("cannot read the image: ") + error.what());
  }
  if (image.empty()) fail(path, "cannot read the image (not a binary PGM, nor one OpenCV reads)");
  *width = image.cols;
  *height = image.rows;
  std::vector<unsigned char> pixels(static_cast<std::size_t>(image.cols) * image.rows);
  for (int row = 0; row < image.rows; ++row) {
    for (int col = 0; col < image.cols; ++col) {
      pixels[static_cast<std::size_t>(row) * image.cols + col] = image.at<std::uint8_t>(row, col);
    }
  }
  return pixels;
}

}  // namespace

MapServerMap mapServerMapOf(const std::vector<std::int8_t>& cells, int width, int height,
                            double resolution, double origin_x, double origin_y,
                            int occupied_percent) {
  if (width < 0 || height < 0 || cells.size() != static_cast<std::size_t>(width) * height) {
    throw std::invalid_argument(std::to_string(cells.size()) + " cells for a map of " +
                                std::to_string(width) + " x " + std::to_string(height));
  }
  MapServerMap map;
  map.width = width;
  map.height = height;
  map.resolution = resolution;
  map.origin_x = origin_x;
  map.origin_y = origin_y;
  map.cells.reserve(cells.size());
  for (const std::int8_t v : cells) {
    map.cells.push_back(v < 0 ? CellState::kUnknown
                              : (v >= occupied_percent ? CellState::kOccupied : CellState::kFree));
  }
  return map;
}

void saveMapServer(const MapServerMap& map, const std::string& yaml_path) {
  if (map.width < 0 || map.height < 0 ||
      map.cells.size() != static_cast<std::size_t>(map.width) * map.height) {
    fail(yaml_path, "the map's cells do not match its " + std::to_string(map.width) + " x " +
                        std::to_string(map.height));
  }
  const std::filesystem::path yaml(yaml_path);
  std::filesystem::path pgm = yaml;
  pgm.replace_extension(".pgm");
  // Both files are written in full before either replaces its previous version, the image first:
  // a kill during a save leaves the last saved map whole.
  writeAtomically({pgm.string(), yaml.string()}, [&](const std::vector<std::string>& temp) {
    {
      std::ofstream out(temp[0], std::ios::binary);
      if (!out) fail(pgm.string(), "cannot open for writing");
      out << "P5\n# lidar_active_slam map, " << map.resolution << " m/pix\n"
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
    out.precision(17);  // 6 digits moved a 1 km origin by up to 0.5 m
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
    if (!root["image"]) fail(yaml_path, "has no 'image'");
    if (!root["resolution"]) fail(yaml_path, "has no 'resolution'");
    const YAML::Node origin = root["origin"];
    if (!origin || !origin.IsSequence() || origin.size() != 3) {
      fail(yaml_path, "needs 'origin: [x, y, yaw]'");
    }
    image = root["image"].as<std::string>();
    map.resolution = root["resolution"].as<double>();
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
  if (!std::isfinite(map.origin_x) || !std::isfinite(map.origin_y) ||
      !std::isfinite(map.origin_yaw)) {
    fail(yaml_path, "origin must be finite");
  }
  if (!(occupied_thresh > 0.0 && occupied_thresh <= 1.0)) {
    fail(yaml_path, "occupied_thresh must be in (0, 1]");
  }
  if (!(free_thresh >= 0.0 && free_thresh <= occupied_thresh)) {
    fail(yaml_path, "free_thresh must be in [0, occupied_thresh]");
  }
  if (mode != "trinary" && mode != "scale" && mode != "raw") {
    fail(yaml_path, "mode '" + mode + "' is not trinary, scale or raw");
  }
  if (image.empty()) fail(yaml_path, "'image' is empty");
  std::filesystem::path file(image);
  if (file.is_relative()) file = std::filesystem::path(yaml_path).parent_path() / file;
  std::vector<unsigned char> pixels;
  try {
    pixels = readImage(file.string(), &map.width, &map.height);
  } catch (const std::runtime_error& error) {
    fail(yaml_path, error.what());
  }
  map.cells.resize(pixels.size());
  for (int row = 0; row < map.height; ++row) {
    for (int x = 0; x < map.width; ++x) {
      const int px = pixels[static_cast<std::size_t>(row) * map.width + x];
      CellState state = CellState::kUnknown;
      if (mode == "raw") {
        // raw: the pixel is the occupancy in percent; above 100 unknown.
        if (px <= 100 && px / 100.0 > occupied_thresh) {
          state = CellState::kOccupied;
        } else if (px <= 100 && px / 100.0 < free_thresh) {
          state = CellState::kFree;
        }
      } else {
        // map_server: occupancy = (255 - pixel) / 255, or pixel / 255 when negated.
        const double p = negate != 0 ? px / 255.0 : (255 - px) / 255.0;
        if (p > occupied_thresh) {
          state = CellState::kOccupied;
        } else if (p < free_thresh) {
          state = CellState::kFree;
        }
      }
      map.cells[static_cast<std::size_t>(map.height - 1 - row) * map.width + x] = state;
    }
  }
  return map;
}

}  // namespace lidar_active_slam::common
