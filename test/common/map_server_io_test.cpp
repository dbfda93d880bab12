// The one map_server reader and writer: exact round trips, map_server's pixel rules, and every
// kind of bad file refused with a reason that names it.
#include "lidar_active_slam/common/map_server_io.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace lidar_active_slam::common {
namespace {

std::filesystem::path scratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("las_common_map_io_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

MapServerMap randomMap(int width, int height, unsigned seed) {
  MapServerMap map;
  map.width = width;
  map.height = height;
  map.resolution = 0.05;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> state(0, 2);
  map.cells.resize(static_cast<std::size_t>(width) * height);
  for (CellState& cell : map.cells) cell = static_cast<CellState>(state(rng));
  return map;
}

TEST(MapServerIo, RoundTripKeepsEveryDigitAndCell) {
  const auto dir = scratchDir("roundtrip");
  MapServerMap map = randomMap(37, 23, 3);
  // Numbers that 6 significant digits would round (-1234.57, 9876.54): they must come back exact.
  map.resolution = 0.0512345678901234;
  map.origin_x = -1234.5678901234567;
  map.origin_y = 9876.5432198765432;
  map.origin_yaw = 0.12345678901234567;
  const std::string yaml = (dir / "exact.yaml").string();
  saveMapServer(map, yaml);
  const MapServerMap loaded = loadMapServer(yaml);
  EXPECT_EQ(loaded.width, map.width);
  EXPECT_EQ(loaded.height, map.height);
  EXPECT_EQ(loaded.resolution, map.resolution);
  EXPECT_EQ(loaded.origin_x, map.origin_x);
  EXPECT_EQ(loaded.origin_y, map.origin_y);
  EXPECT_EQ(loaded.origin_yaw, map.origin_yaw);
  EXPECT_EQ(loaded.cells, map.cells);
  // Saving again over it replaces both files.
  const MapServerMap other = randomMap(5, 9, 4);
  saveMapServer(other, yaml);
  EXPECT_EQ(loadMapServer(yaml).cells, other.cells);
  std::filesystem::remove_all(dir);
}

TEST(MapServerIo, Row0IsTheLowerEdgeAndTheImageTopRowTheUpper) {
  const auto dir = scratchDir("rows");
  MapServerMap map;
  map.width = 2;
  map.height = 3;
  map.resolution = 0.1;
  map.cells.assign(6, CellState::kFree);
  map.cells[0] = CellState::kOccupied;  // (0, 0): lower-left
  map.cells[5] = CellState::kUnknown;   // (1, 2): upper-right
  saveMapServer(map, (dir / "m.yaml").string());
  const cv::Mat image = cv::imread((dir / "m.pgm").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(image.rows, 3);
  EXPECT_EQ(image.at<std::uint8_t>(2, 0), 0);    // bottom-left pixel: occupied
  EXPECT_EQ(image.at<std::uint8_t>(0, 1), 205);  // top-right pixel: unknown
  EXPECT_EQ(image.at<std::uint8_t>(0, 0), 254);
  std::filesystem::remove_all(dir);
}

TEST(MapServerIo, ReadsPngThroughOpenCv) {
  const auto dir = scratchDir("png");
  cv::Mat image(2, 3, CV_8UC1, cv::Scalar(254));
  image.at<std::uint8_t>(0, 0) = 0;    // top-left: occupied
  image.at<std::uint8_t>(1, 2) = 205;  // bottom-right: unknown
  ASSERT_TRUE(cv::imwrite((dir / "m.png").string(), image));
  std::ofstream(dir / "m.yaml") << "image: m.png\nresolution: 0.5\norigin: [1, 2, 0]\n";
  const MapServerMap map = loadMapServer((dir / "m.yaml").string());
  ASSERT_EQ(map.width, 3);
  ASSERT_EQ(map.height, 2);
  EXPECT_EQ(map.at(0, 1), CellState::kOccupied);
  EXPECT_EQ(map.at(2, 0), CellState::kUnknown);
  EXPECT_EQ(map.at(1, 0), CellState::kFree);
  EXPECT_EQ(map.origin_y, 2.0);
  std::filesystem::remove_all(dir);
}

TEST(MapServerIo, ModesNegateAndThresholdsFollowMapServer) {
  const auto dir = scratchDir("modes");
  {
    std::ofstream pgm(dir / "p.pgm", std::ios::binary);
    pgm << "P5\n# a comment\n5 1\n255\n";
    for (const int value : {0, 100, 128, 200, 255}) pgm.put(static_cast<char>(value));
  }
  const auto load = [&](const std::string& extra) {
    std::ofstream(dir / "p.yaml") << "image: p.pgm\nresolution: 1\norigin: [0, 0, 0]\n" << extra;
    return loadMapServer((dir / "p.yaml").string());
  };
  using S = CellState;
  // p = (255 - v) / 255: 1.0, 0.61, 0.498, 0.216, 0.0 against 0.65 / 0.196.
  EXPECT_EQ(load("").cells,
            (std::vector<S>{S::kOccupied, S::kUnknown, S::kUnknown, S::kUnknown, S::kFree}));
  // negate: p = v / 255.
  EXPECT_EQ(load("negate: 1\n").cells,
            (std::vector<S>{S::kFree, S::kUnknown, S::kUnknown, S::kOccupied, S::kOccupied}));
  EXPECT_EQ(load("occupied_thresh: 0.5\nfree_thresh: 0.3\nmode: scale\n").cells,
            (std::vector<S>{S::kOccupied, S::kOccupied, S::kUnknown, S::kFree, S::kFree}));
  // raw: the value is the occupancy in percent, above 100 unknown.
  EXPECT_EQ(load("mode: raw\n").cells,
            (std::vector<S>{S::kFree, S::kOccupied, S::kUnknown, S::kUnknown, S::kUnknown}));
  std::filesystem::remove_all(dir);
}

TEST(MapServerIo, BadFilesAreRefusedNamingTheFileAndTheFault) {
  const auto dir = scratchDir("bad");
  const std::string yaml = (dir / "bad_map.yaml").string();
  const auto refuses = [&](const std::string& text, const std::string& reason) {
    std::ofstream(yaml) << text;
    try {
      loadMapServer(yaml);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find(reason), std::string::npos) << what;
      EXPECT_NE(what.find("bad_map.yaml"), std::string::npos) << what;
    }
  };
  {
    std::ofstream(dir / "ok.pgm", std::ios::binary) << "P5\n1 1\n255\n" << '\xfe';
    std::ofstream(dir / "short.pgm", std::ios::binary) << "P5\n10 10\n255\nabc";
    std::ofstream(dir / "wide.pgm", std::ios::binary) << "P5\n1 1\n65535\n"
                                                      << "\x01\x02";
    std::ofstream(dir / "zero.pgm", std::ios::binary) << "P5\n0 4\n255\n";
    std::ofstream(dir / "words.pgm", std::ios::binary) << "P5\nten 4\n255\n";
    std::ofstream(dir / "garbage.png", std::ios::binary) << "\x89PNG not really";
  }
  const std::string ok = "image: ok.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
  std::ofstream(yaml) << ok;
  EXPECT_EQ(loadMapServer(yaml).cells, std::vector<CellState>{CellState::kFree});
  refuses("image: [\n", "bad_map.yaml");
  refuses("- just\n- a list\n", "not a YAML map");
  refuses("resolution: 0.1\norigin: [0, 0, 0]\n", "image");
  refuses("image: ok.pgm\norigin: [0, 0, 0]\n", "resolution");
  refuses("image: ok.pgm\nresolution: 0.1\n", "origin");
  refuses("image: ok.pgm\nresolution: 0.1\norigin: [0, 0]\n", "origin");
  refuses("image: ok.pgm\nresolution: 0.1\norigin: 3\n", "origin");
  refuses("image: ok.pgm\nresolution: -1\norigin: [0, 0, 0]\n", "resolution");
  refuses("image: ok.pgm\nresolution: .inf\norigin: [0, 0, 0]\n", "resolution");
  refuses("image: ok.pgm\nresolution: fine\norigin: [0, 0, 0]\n", "bad_map.yaml");
  refuses("image: ok.pgm\nresolution: 0.1\norigin: [.nan, 0, 0]\n", "origin");
  refuses(ok + "mode: fancy\n", "fancy");
  refuses(ok + "occupied_thresh: 1.5\n", "occupied_thresh");
  refuses(ok + "free_thresh: 0.9\n", "free_thresh");
  refuses(ok + "negate: maybe\n", "bad_map.yaml");
  refuses("image: ''\nresolution: 0.1\norigin: [0, 0, 0]\n", "image");
  refuses("image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "missing.pgm");
  refuses("image: short.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "truncated");
  refuses("image: wide.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "8-bit");
  refuses("image: zero.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "width");
  refuses("image: words.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "'ten'");
  refuses("image: garbage.png\nresolution: 0.1\norigin: [0, 0, 0]\n", "garbage.png");
  try {
    loadMapServer((dir / "no_such_map.yaml").string());
    ADD_FAILURE() << "a missing YAML file was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("no_such_map.yaml"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST(MapServerIo, OccupancyGridCellsBecomeTheThreeStates) {
  const std::vector<std::int8_t> cells = {-1, 0, 49, 50, 59, 60, 100, -128};
  const MapServerMap half = mapServerMapOf(cells, 4, 2, 0.1, -3.0, 4.0);
  using S = CellState;
  EXPECT_EQ(half.cells, (std::vector<S>{S::kUnknown, S::kFree, S::kFree, S::kOccupied, S::kOccupied,
                                        S::kOccupied, S::kOccupied, S::kUnknown}));
  EXPECT_EQ(half.at(3, 0), S::kOccupied);  // row 0 is the first row of cells
  EXPECT_EQ(half.origin_x, -3.0);
  const MapServerMap sixty = mapServerMapOf(cells, 4, 2, 0.1, 0.0, 0.0, 60);
  EXPECT_EQ(sixty.at(1, 1), S::kOccupied);  // 60
  EXPECT_EQ(sixty.at(0, 1), S::kFree);      // 59
  EXPECT_EQ(sixty.at(3, 0), S::kFree);      // 50
  EXPECT_THROW(mapServerMapOf(cells, 3, 2, 0.1, 0.0, 0.0), std::invalid_argument);
}

TEST(MapServerIo, SavingABadMapOrToNowhereThrows) {
  const auto dir = scratchDir("bad_save");
  MapServerMap torn = randomMap(4, 4, 1);
  torn.cells.pop_back();
  EXPECT_THROW(saveMapServer(torn, (dir / "torn.yaml").string()), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "torn.yaml"));
  EXPECT_THROW(saveMapServer(randomMap(2, 2, 1), (dir / "no" / "such" / "dir.yaml").string()),
               std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lidar_active_slam::common
