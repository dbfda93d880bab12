// People on waypoint loops, from YAML.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "lidar_active_slam/sim/pedestrians.hpp"

namespace lidar_active_slam::sim {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Pedestrians, KeepTheirSpeedAroundTheLoop) {
  PedestrianRoute route;
  route.name = "p";
  route.speed = 0.7;
  route.waypoints = {{0, 0}, {4, 0}, {4, 3}};  // a 3-4-5 triangle: loop length 12 m
  Pedestrians people({route});
  const double dt = 0.005;
  Eigen::Vector2d previous = people.positions()[0];
  double path = 0.0;
  for (int i = 0; i < 4000; ++i) {  // 20 s: more than one loop
    people.advance(dt);
    const Eigen::Vector2d now = people.positions()[0];
    const double stride = (now - previous).norm();
    // Straight strides are exactly speed * dt; corner strides cut the corner, so are shorter.
    EXPECT_LE(stride, 0.7 * dt + 1e-12);
    path += stride;
    previous = now;
  }
  EXPECT_NEAR(people.walked(0), 0.7 * 20.0, 1e-9);
  EXPECT_NEAR(path, 14.0, 0.01);
  // 14 m along a 12 m loop: 2 m past the start, on the first leg.
  EXPECT_NEAR(people.positions()[0].x(), 2.0, 1e-6);
  EXPECT_NEAR(people.positions()[0].y(), 0.0, 1e-6);
  people.reset();
  EXPECT_EQ(people.positions()[0], Eigen::Vector2d(0, 0));
}

TEST(Pedestrians, CapsulesStandOnTheGround) {
  PedestrianRoute route;
  route.waypoints = {{1, 2}, {3, 2}};
  const std::vector<Capsule> capsules = Pedestrians({route}).capsules();
  ASSERT_EQ(capsules.size(), 1U);
  EXPECT_FLOAT_EQ(capsules[0].bottom.z() - capsules[0].radius, 0.0F);
  EXPECT_FLOAT_EQ(capsules[0].top.z() + capsules[0].radius, 1.7F);
}

TEST(Pedestrians, LoadFromYaml) {
  const std::string path = writeFile("people.yaml", R"(
pedestrians:
  - {name: alice, speed: 0.7, waypoints: [[0, 0], [5, 0]]}
  - {speed: 1.2, radius: 0.25, height: 1.6, waypoints: [[1, 1], [2, 2], [3, 1]]}
)");
  const std::vector<PedestrianRoute> routes = loadPedestrianRoutes(path);
  ASSERT_EQ(routes.size(), 2U);
  EXPECT_EQ(routes[0].name, "alice");
  EXPECT_EQ(routes[1].name, "pedestrian_1");
  EXPECT_DOUBLE_EQ(routes[1].speed, 1.2);
  EXPECT_DOUBLE_EQ(routes[1].radius, 0.25);
  EXPECT_EQ(routes[1].waypoints.size(), 3U);
}

TEST(Pedestrians, BadYamlIsRefusedWithItsReason) {
  const auto refuses = [](const std::string& text, const std::string& reason) {
    const std::string path = writeFile("bad_people.yaml", text);
    try {
      loadPedestrianRoutes(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(reason), std::string::npos) << error.what();
    }
  };
  refuses("people: []", "pedestrians");
  refuses("5", "pedestrians");  // regression (fuzzing): a scalar threw YAML::BadSubscript
  refuses("[1, 2]", "pedestrians");
  refuses("pedestrians:\n  - {waypoints: [[0, 0]]}", ">= 2 waypoints");
  refuses("pedestrians:\n  - {waypoints: [[0, 0, 1], [1, 1]]}", "[x, y]");
  refuses("pedestrians:\n  - {speed: -1, waypoints: [[0, 0], [1, 1]]}", "speed");
  refuses("pedestrians:\n  - {speed: fast, waypoints: [[0, 0], [1, 1]]}", "pedestrian 0");
  refuses("pedestrians:\n  - {radius: 1.0, height: 1.0, waypoints: [[0, 0], [1, 1]]}", "radius");
  refuses("pedestrians: [", "bad_people.yaml");
  refuses("pedestrians:\n  - {waypoints: [[0, .nan], [1, 1]]}", "finite");
  refuses("pedestrians:\n  - {height: .inf, waypoints: [[0, 0], [1, 1]]}", "height");
  refuses("pedestrians:\n  - {speed: 1.0, waypoints: [[0, 0], [1, 1]]}\n  - {waypoints: [[0, 0]]}",
          "bad_people.yaml");
  try {
    loadPedestrianRoutes("/nonexistent/people.yaml");
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/people.yaml"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace lidar_active_slam::sim
