#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "lidar_active_slam/exploration/run_record.hpp"

namespace lidar_active_slam::exploration {

/// One curve of a Fig. 6-style plot: explored area against trajectory length.
struct ExplorationCurve {
  std::string label;
  std::vector<double> length;  ///< m
  std::vector<double> area;    ///< m^2
};

/// The curve of a recorded run (each sample's area against the length driven by its time).
ExplorationCurve curveOf(const RunRecord& record, const std::string& label);

/// The paper's Fig. 6: explored area (m^2) against trajectory length (m), one coloured line per
/// curve, axes with ticks, the explorable area as a dashed line when > 0, a legend.
cv::Mat drawExplorationCurves(const std::vector<ExplorationCurve>& curves, double explorable_area,
                              const std::string& title);

}  // namespace lidar_active_slam::exploration
