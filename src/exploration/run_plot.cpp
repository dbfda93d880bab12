#include "lidar_active_slam/exploration/run_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace lidar_active_slam::exploration {

namespace {

// A tick step of 1, 2 or 5 times a power of ten giving about five ticks.
double tickStep(double range) {
  const double raw = range / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", v);
  return text;
}

}  // namespace

ExplorationCurve curveOf(const RunRecord& record, const std::string& label) {
  ExplorationCurve curve;
  curve.label = label;
  const std::vector<PathPoint>& path = record.path();
  std::size_t p = 0;
  double length = 0.0;
  for (const ExplorationSample& s : record.samples()) {
    while (p + 1 < path.size() && path[p + 1].time <= s.time) {
      length += std::hypot(path[p + 1].x - path[p].x, path[p + 1].y - path[p].y);
      ++p;
    }
    curve.length.push_back(length);
    curve.area.push_back(s.explored_area);
  }
  return curve;
}

cv::Mat drawExplorationCurves(const std::vector<ExplorationCurve>& curves, double explorable_area,
                              const std::string& title) {
  const int width = 800;
  const int height = 560;
  const int left = 80;
  const int right = 20;
  const int top = 40;
  const int bottom = 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double max_length = 1.0;
  double max_area = std::max(1.0, explorable_area);
  for (const ExplorationCurve& c : curves) {
    for (const double v : c.length) max_length = std::max(max_length, v);
    for (const double v : c.area) max_area = std::max(max_area, v);
  }
  max_area *= 1.05;
  const auto px = [&](double length, double area) {
    return cv::Point(
        left + static_cast<int>(std::lround(length / max_length * (width - left - right))),
        height - bottom - static_cast<int>(std::lround(area / max_area * (height - top - bottom))));
  };
  const cv::Scalar black(0, 0, 0);
  const cv::Scalar grey(200, 200, 200);
  const double lstep = tickStep(max_length);
  for (double v = 0.0; v <= max_length + 1e-9; v += lstep) {
    cv::line(image, px(v, 0.0), px(v, max_area), grey, 1);
    cv::putText(image, number(v), px(v, 0.0) + cv::Point(-12, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                black, 1, cv::LINE_AA);
  }
  const double astep = tickStep(max_area);
  for (double v = 0.0; v <= max_area + 1e-9; v += astep) {
    cv::line(image, px(0.0, v), px(max_length, v), grey, 1);
    cv::putText(image, number(v), px(0.0, v) + cv::Point(-70, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                black, 1, cv::LINE_AA);
  }
  cv::rectangle(image, px(0.0, max_area), px(max_length, 0.0), black, 1);
  cv::putText(image, "trajectory length (m)", cv::Point(width / 2 - 90, height - 15),
              cv::FONT_HERSHEY_SIMPLEX, 0.55, black, 1, cv::LINE_AA);
  cv::putText(image, "explored area (m^2)", cv::Point(5, top - 12), cv::FONT_HERSHEY_SIMPLEX, 0.55,
              black, 1, cv::LINE_AA);
  cv::putText(image, title, cv::Point(left + 170, top - 12), cv::FONT_HERSHEY_SIMPLEX, 0.55, black,
              1, cv::LINE_AA);
  if (explorable_area > 0.0) {
    for (double v = 0.0; v < max_length; v += max_length / 60.0) {
      cv::line(image, px(v, explorable_area),
               px(std::min(max_length, v + max_length / 120.0), explorable_area),
               cv::Scalar(0, 0, 160), 1);
    }
  }
  static const cv::Scalar kColours[] = {
      {180, 119, 31}, {14, 127, 255},  {44, 160, 44},   {40, 39, 214},  {189, 103, 148},
      {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const ExplorationCurve& c = curves[i];
    const cv::Scalar colour = kColours[i % 10];
    for (std::size_t k = 1; k < c.length.size() && k < c.area.size(); ++k) {
      cv::line(image, px(c.length[k - 1], c.area[k - 1]), px(c.length[k], c.area[k]), colour, 2,
               cv::LINE_AA);
    }
    if (i < 12) {
      const cv::Point at(width - right - 190, top + 18 + static_cast<int>(i) * 18);
      cv::line(image, at, at + cv::Point(20, 0), colour, 2);
      cv::putText(image, c.label, at + cv::Point(26, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                  cv::LINE_AA);
    }
  }
  return image;
}

}  // namespace lidar_active_slam::exploration
