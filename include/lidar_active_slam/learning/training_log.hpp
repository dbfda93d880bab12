#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace lidar_active_slam::learning {

/// The running figures a progress line shows.
struct ProgressFigures {
  long iteration = 0;
  long iterations = 0;
  long episodes = 0;
  double average_reward = 0.0;  ///< mean episodic extrinsic reward of the recent episodes
  double explored_area = 0.0;   ///< m^2, mean of the recent episodes
  double loss = 0.0;            ///< mean of the recent updates
  double steps_per_second = 0.0;
  double updates_per_second = 0.0;
  double elapsed_seconds = 0.0;  ///< of this process (ETA from the rate since it started)
  long iterations_at_start = 0;  ///< where this process began (after a resume)
};

/// "[#####.....]  42.0%  168000/400000  ETA 1h02m  ep 336  R 12.3  area 410 m2  loss 0.031
/// 41.2 steps/s  10.3 upd/s", one line, for a terminal (\r) or a log file (\n).
std::string progressLine(const ProgressFigures& f, int bar_width = 24);
/// 3725 s -> "1h02m", 59 s -> "59s".
std::string formatDuration(double seconds);

/// A CSV file with a fixed header; opening an existing file with the same header appends (a
/// resumed run continues its log), a different header is refused.
class CsvLog {
 public:
  CsvLog(const std::string& path, std::vector<std::string> columns);
  /// Throws std::invalid_argument when the row's width differs from the header's.
  void write(const std::vector<double>& row);
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
};

/// A column of a CSV log read back: the (x, y) pairs of rows where y is a number.
std::vector<std::pair<double, double>> readCsvColumns(const std::string& path,
                                                      const std::string& x_column,
                                                      const std::string& y_column);

/// One curve of a training-curve figure: several runs (seeds) of one variant; drawn as the mean
/// over runs with a band of +- one standard deviation, runs resampled on a common x grid.
struct CurveSeries {
  std::string label;
  std::vector<std::vector<std::pair<double, double>>> runs;
};

/// Draws a Fig. 4-style training-curve PNG (OpenCV): x = iterations, y = the given figure.
/// Throws std::runtime_error when the file cannot be written, std::invalid_argument with no data.
void writeTrainingCurve(const std::string& path, const std::string& title,
                        const std::string& y_label, const std::vector<CurveSeries>& series);

}  // namespace lidar_active_slam::learning
