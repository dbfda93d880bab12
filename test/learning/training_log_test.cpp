#include "lidar_active_slam/learning/training_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

namespace lidar_active_slam::learning {
namespace {

std::filesystem::path tempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("las_training_log_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(ProgressLine, ShowsFractionEtaAndFigures) {
  ProgressFigures f;
  f.iteration = 150;
  f.iterations = 400;
  f.iterations_at_start = 100;
  f.elapsed_seconds = 10.0;  // 5 iterations/s since the start -> 250 left = 50 s
  f.episodes = 3;
  f.average_reward = 12.5;
  f.loss = 0.25;
  const std::string line = progressLine(f, 8);
  EXPECT_NE(line.find("[###.....]"), std::string::npos) << line;
  EXPECT_NE(line.find("37.5%"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 50s"), std::string::npos) << line;
  EXPECT_NE(line.find("ep 3"), std::string::npos) << line;
  EXPECT_NE(line.find("R 12.50"), std::string::npos) << line;
  f.elapsed_seconds = 0.0;
  EXPECT_NE(progressLine(f).find("ETA --"), std::string::npos);
  EXPECT_EQ(formatDuration(3725.0), "1h02m");
  EXPECT_EQ(formatDuration(61.0), "1m01s");
  EXPECT_EQ(formatDuration(-1.0), "--");
}

TEST(CsvLog, AppendsOnResumeAndRefusesAnotherHeader) {
  const auto dir = tempDir("csv");
  const std::string path = (dir / "log.csv").string();
  {
    CsvLog log(path, {"iteration", "reward"});
    log.write({1, 0.5});
    log.write({2, std::nan("")});
    EXPECT_THROW(log.write({1, 2, 3}), std::invalid_argument);
  }
  {
    CsvLog log(path, {"iteration", "reward"});
    log.write({3, 1.5});
  }
  const auto column = readCsvColumns(path, "iteration", "reward");
  ASSERT_EQ(column.size(), 2U);  // the nan row is left out
  EXPECT_EQ(column[0], std::make_pair(1.0, 0.5));
  EXPECT_EQ(column[1], std::make_pair(3.0, 1.5));
  EXPECT_THROW(CsvLog(path, {"iteration", "loss"}), std::invalid_argument);
  EXPECT_THROW(readCsvColumns(path, "iteration", "loss"), std::invalid_argument);
  EXPECT_THROW(readCsvColumns((dir / "none.csv").string(), "a", "b"), std::invalid_argument);
}

TEST(TrainingCurve, DrawsMeanAndBand) {
  const auto dir = tempDir("curve");
  CurveSeries a{"DBD3QNN", {}};
  CurveSeries b{"efficient", {}};
  for (int seed = 0; seed < 3; ++seed) {
    std::vector<std::pair<double, double>> run_a, run_b;
    for (int i = 0; i <= 100; ++i) {
      run_a.emplace_back(i * 100.0, std::sqrt(i) + seed);
      run_b.emplace_back(i * 100.0, 0.1 * i - seed);
    }
    a.runs.push_back(run_a);
    b.runs.push_back(run_b);
  }
  const std::string path = (dir / "curve.png").string();
  writeTrainingCurve(path, "reward", "average reward", {a, b});
  const cv::Mat image = cv::imread(path);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 900);
  // Some pixels carry each series' colour (blue-ish first, red-ish second).
  int blue = 0, red = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const cv::Vec3b p = image.at<cv::Vec3b>(r, c);
      if (p == cv::Vec3b(200, 90, 30)) ++blue;
      if (p == cv::Vec3b(40, 40, 220)) ++red;
    }
  }
  EXPECT_GT(blue, 100);
  EXPECT_GT(red, 100);
  EXPECT_THROW(writeTrainingCurve(path, "t", "y", {CurveSeries{"empty", {}}}),
               std::invalid_argument);
  EXPECT_THROW(writeTrainingCurve("/nonexistent/dir/c.png", "t", "y", {a}), std::runtime_error);
}

}  // namespace
}  // namespace lidar_active_slam::learning
