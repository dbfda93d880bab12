#include "lidar_active_slam/mapping/map_server_io.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace lidar_active_slam::mapping {
namespace {

std::filesystem::path scratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("las_map_io_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

OccupancyGrid2D randomGrid() {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> x(-150, 90);
  std::uniform_int_distribution<int> y(-40, 170);
  std::bernoulli_distribution hit(0.3);
  for (int i = 0; i < 40000; ++i) grid.update({x(rng), y(rng)}, hit(rng));
  return grid;
}

TEST(MapServerIo, FilesParseBackToTheSameGrid) {
  const OccupancyGrid2D grid = randomGrid();
  const auto dir = scratchDir("roundtrip");
  const std::string yaml = (dir / "site.yaml").string();
  const MapServerMap saved = toMapServerMap(grid);
  saveMapServer(saved, yaml);
  ASSERT_TRUE(std::filesystem::exists(dir / "site.pgm"));

  const YAML::Node root = YAML::LoadFile(yaml);
  EXPECT_EQ(root["image"].as<std::string>(), "site.pgm");
  EXPECT_EQ(root["mode"].as<std::string>(), "trinary");
  EXPECT_DOUBLE_EQ(root["resolution"].as<double>(), 0.2);

  const MapServerMap loaded = loadMapServer(yaml);
  EXPECT_EQ(loaded.width, saved.width);
  EXPECT_EQ(loaded.height, saved.height);
  EXPECT_DOUBLE_EQ(loaded.origin_x, saved.origin_x);
  EXPECT_DOUBLE_EQ(loaded.origin_y, saved.origin_y);
  EXPECT_EQ(loaded.cells, saved.cells);

  OccupancyGrid2D reloaded(OccupancyGridConfig{});
  loadIntoGrid(loaded, &reloaded);
  std::size_t known = 0;
  for (int y = -200; y < 250; ++y) {
    for (int x = -200; x < 150; ++x) {
      ASSERT_EQ(reloaded.state({x, y}), grid.state({x, y})) << x << ", " << y;
      known += grid.state({x, y}) != CellState::kUnknown;
    }
  }
  EXPECT_GT(known, 10000U);
  EXPECT_EQ(reloaded.knownCells(), grid.knownCells());
  std::filesystem::remove_all(dir);
}

TEST(MapServerIo, PgmTopRowIsTheNorthEdge) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  grid.update({0, 63}, true);  // top row of tile (0, 0)
  const auto dir = scratchDir("orientation");
  saveMapServer(toMapServerMap(grid), (dir / "m.yaml").string());
  std::ifstream in(dir / "m.pgm", std::ios::binary);
  std::string magic, comment;
  std::getline(in, magic);
  std::getline(in, comment);
  int width = 0, height = 0, maxval = 0;
  in >> width >> height >> maxval;
  in.get();
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(width, 64);
  EXPECT_EQ(height, 64);
  EXPECT_EQ(in.get(), 0);    // (0, 63): occupied, black, first pixel of the file
  EXPECT_EQ(in.get(), 205);  // (1, 63): unknown
  std::filesystem::remove_all(dir);
}

TEST(MapServerIo, NegatedAndScaleImagesFollowMapServer) {
  const auto dir = scratchDir("negate");
  std::ofstream(dir / "n.yaml") << "image: n.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\n"
                                   "negate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
                                   "mode: scale\n";
  {
    std::ofstream pgm(dir / "n.pgm", std::ios::binary);
    pgm << "P5\n# comment\n3 1\n255\n";
    pgm.put(static_cast<char>(255));  // negated: occupancy 1.0
    pgm.put(static_cast<char>(0));    // occupancy 0.0
    pgm.put(static_cast<char>(128));  // 0.5: unknown
  }
  const MapServerMap map = loadMapServer((dir / "n.yaml").string());
  ASSERT_EQ(map.width, 3);
  EXPECT_EQ(map.at(0, 0), CellState::kOccupied);
  EXPECT_EQ(map.at(1, 0), CellState::kFree);
  EXPECT_EQ(map.at(2, 0), CellState::kUnknown);
  EXPECT_DOUBLE_EQ(freeArea(map), 0.25);
  OccupancyGrid2D grid(OccupancyGridConfig{});
  EXPECT_THROW(loadIntoGrid(map, &grid), std::invalid_argument);  // 0.5 m map, 0.2 m grid
  std::filesystem::remove_all(dir);
}

// Saves are atomic: a process killed at random moments while it saves map after map always
// leaves a map that loads whole (one of the two it was saving, never a torn file).
TEST(MapServerIo, AKillDuringASaveLeavesAWholeMap) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("map_kill_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string yaml = (dir / "map.yaml").string();
  auto map = [](int width, int height) {
    MapServerMap m;
    m.width = width;
    m.height = height;
    m.resolution = 0.2;
    m.cells.assign(static_cast<std::size_t>(width) * height, CellState::kFree);
    return m;
  };
  const MapServerMap a = map(1600, 1200);
  const MapServerMap b = map(1200, 1700);
  saveMapServer(a, yaml);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> delay_us(0, 40000);
  for (int round = 0; round < 15; ++round) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (int i = 0;; ++i) saveMapServer(i % 2 == 0 ? b : a, yaml);
    }
    ::usleep(static_cast<useconds_t>(delay_us(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    MapServerMap loaded;
    ASSERT_NO_THROW(loaded = loadMapServer(yaml)) << "round " << round << ": a torn map";
    EXPECT_TRUE((loaded.width == a.width && loaded.height == a.height) ||
                (loaded.width == b.width && loaded.height == b.height));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lidar_active_slam::mapping
