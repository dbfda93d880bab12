#include "lidar_active_slam/exploration/run_record.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace lidar_active_slam::exploration {
namespace {

ExplorationSample sample(double time, double explored, double ratio) {
  ExplorationSample s;
  s.time = time;
  s.explored_area = explored;
  s.explorable_area = 100.0;
  s.explored_ratio = ratio;
  s.map_entropy = 100.0 - explored;
  return s;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RunRecord, SummaryOfASuccessfulRun) {
  RunRecord record;
  // A 3-4-5 triangle's two legs, 7 m, with poses 1 cm apart below the storage spacing.
  for (int i = 0; i <= 300; ++i) record.addPose(0.1 * i, 0.01 * i, 0.0);
  for (int i = 1; i <= 400; ++i) record.addPose(30.0 + 0.1 * i, 3.0, 0.01 * i);
  EXPECT_NEAR(record.summary().trajectory_length, 7.0, 1e-9);
  EXPECT_LT(record.path().size(), 200U);  // thinned to 5 cm
  record.addSample(sample(0.0, 0.0, 0.0));
  record.addSample(sample(20.0, 60.0, 0.6));
  record.addSample(sample(50.0, 92.0, 0.92));
  record.addSample(sample(70.0, 95.0, 0.95));
  const RunSummary s = record.summary();
  EXPECT_NEAR(s.duration, 70.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.explored_area, 95.0);
  EXPECT_DOUBLE_EQ(s.explored_ratio, 0.95);
  EXPECT_DOUBLE_EQ(s.time_to_success, 50.0);
  EXPECT_TRUE(s.success);
  EXPECT_EQ(s.collisions, 0);
}

TEST(RunRecord, ACollisionMeansNoSuccess) {
  RunRecord record;
  record.addSample(sample(1.0, 95.0, 0.95));
  record.addCollision(2.0, "wall_3");
  const RunSummary s = record.summary();
  EXPECT_EQ(s.collisions, 1);
  EXPECT_FALSE(s.success);
  EXPECT_DOUBLE_EQ(s.time_to_success, 1.0);
}

TEST(RunRecord, NonFiniteAndBackwardReadingsAreRefused) {
  RunRecord record;
  EXPECT_TRUE(record.addPose(1.0, 0.0, 0.0));
  EXPECT_FALSE(record.addPose(2.0, std::numeric_limits<double>::quiet_NaN(), 0.0));
  EXPECT_FALSE(record.addPose(0.5, 1.0, 0.0));
  EXPECT_TRUE(record.addSample(sample(1.0, 1.0, 0.01)));
  ExplorationSample bad = sample(2.0, 1.0, 0.01);
  bad.map_entropy = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(record.addSample(bad));
  EXPECT_FALSE(record.addSample(sample(0.5, 1.0, 0.01)));
  EXPECT_EQ(record.refused(), 4);
  EXPECT_DOUBLE_EQ(record.summary().trajectory_length, 0.0);
}

TEST(RunRecord, CsvAndJsonHoldTheRun) {
  RunRecord record;
  record.addPose(0.0, 0.0, 0.0);
  record.addPose(10.0, 6.0, 8.0);
  record.addSample(sample(0.0, 0.0, 0.0));
  record.addSample(sample(10.0, 40.0, 0.4));
  record.addCollision(10.0, "person_1");
  const std::string csv_path = ::testing::TempDir() + "run_record_test.csv";
  const std::string json_path = ::testing::TempDir() + "run_record_test.json";
  record.writeCsv(csv_path);
  record.writeJson(json_path);
  const std::string csv = readFile(csv_path);
  EXPECT_EQ(csv,
            "time_s,explored_area_m2,explorable_area_m2,explored_ratio,map_entropy,"
            "trajectory_length_m\n0,0,100,0,100,0\n10,40,100,0.4,60,10\n");
  const nlohmann::json json = nlohmann::json::parse(readFile(json_path));
  EXPECT_DOUBLE_EQ(json["trajectory_length_m"].get<double>(), 10.0);
  EXPECT_EQ(json["collisions"].get<int>(), 1);
  EXPECT_EQ(json["collision_events"][0]["what"].get<std::string>(), "person_1");
  EXPECT_FALSE(json["success"].get<bool>());
  std::remove(csv_path.c_str());
  std::remove(json_path.c_str());
  EXPECT_THROW(record.writeCsv("/nonexistent-dir/run.csv"), std::runtime_error);
  EXPECT_THROW(record.writeJson("/nonexistent-dir/run.json"), std::runtime_error);
}

TEST(RunRecord, TableSummaryCountsOnlyTheSuccessfulRuns) {
  // Three successes (100, 200, 300 s; 50, 70, 90 m) and a failure that must not count.
  const nlohmann::json s = tableSummary({{true, 100.0, 50.0, 1.0},
                                         {false, 999.0, 999.0, 3.0},
                                         {true, 200.0, 70.0, -1.0},
                                         {true, 300.0, 90.0, 2.0}});
  EXPECT_EQ(s["runs"].get<int>(), 4);
  EXPECT_DOUBLE_EQ(s["success_rate"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(s["time_mean"].get<double>(), 200.0);
  EXPECT_DOUBLE_EQ(s["time_std"].get<double>(), 100.0);  // sample std
  EXPECT_DOUBLE_EQ(s["trajectory_length_mean"].get<double>(), 70.0);
  EXPECT_DOUBLE_EQ(s["trajectory_length_std"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(s["decision_ms_mean"].get<double>(), 2.0);  // the unmeasured run left out
  const nlohmann::json none = tableSummary({{false, 10.0, 5.0, -1.0}});
  EXPECT_DOUBLE_EQ(none["success_rate"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(none["time_mean"].get<double>(), 0.0);
  EXPECT_FALSE(none.contains("decision_ms_mean"));
}

TEST(RunRecord, BadConfigIsNamed) {
  RunRecordConfig config;
  config.success_ratio = 1.5;
  EXPECT_NE(config.validate().find("success_ratio = 1.5"), std::string::npos);
  EXPECT_THROW(RunRecord{config}, std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::exploration
