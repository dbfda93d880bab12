#include "lidar_active_slam/learning/training_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace lidar_active_slam::learning {

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "--";
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof(text), "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(text, sizeof(text), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof(text), "%lds", s);
  }
  return text;
}

std::string progressLine(const ProgressFigures& f, int bar_width) {
  const double fraction =
      f.iterations > 0
          ? std::clamp(static_cast<double>(f.iteration) / static_cast<double>(f.iterations), 0.0,
                       1.0)
          : 0.0;
  const int filled = static_cast<int>(std::lround(fraction * bar_width));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(bar_width - filled), '.');
  const double done_here = static_cast<double>(f.iteration - f.iterations_at_start);
  const double rate = f.elapsed_seconds > 0.0 ? done_here / f.elapsed_seconds : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(f.iterations - f.iteration) / rate
                                : std::numeric_limits<double>::infinity();
  char text[256];
  std::snprintf(text, sizeof(text),
                "[%s] %5.1f%% %ld/%ld ETA %s  ep %ld  R %.2f  area %.0f m2  loss %.4f  %.1f "
                "steps/s  %.2f upd/s",
                bar.c_str(), 100.0 * fraction, f.iteration, f.iterations,
                formatDuration(eta).c_str(), f.episodes, f.average_reward, f.explored_area, f.loss,
                f.steps_per_second, f.updates_per_second);
  return text;
}

namespace {

std::string joinHeader(const std::vector<std::string>& columns) {
  std::string line;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) line += ',';
    line += columns[i];
  }
  return line;
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

}  // namespace

CsvLog::CsvLog(const std::string& path, std::vector<std::string> columns)
    : path_(path), columns_(std::move(columns)) {
  const std::string header = joinHeader(columns_);
  bool append = false;
  if (std::filesystem::exists(path)) {
    std::ifstream in(path);
    std::string first;
    std::getline(in, first);
    if (!first.empty()) {
      if (first != header) {
        throw std::invalid_argument(path + " has the header '" + first + "', not '" + header + "'");
      }
      append = true;
    }
  }
  out_.open(path, append ? std::ios::app : std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + path);
  if (!append) out_ << header << '\n' << std::flush;
}

void CsvLog::write(const std::vector<double>& row) {
  if (row.size() != columns_.size()) {
    throw std::invalid_argument(path_ + ": a row of " + std::to_string(row.size()) +
                                " values for " + std::to_string(columns_.size()) + " columns");
  }
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i > 0) out_ << ',';
    char cell[40];
    std::snprintf(cell, sizeof(cell), "%.9g", row[i]);
    out_ << cell;
  }
  out_ << '\n' << std::flush;
}

std::vector<std::pair<double, double>> readCsvColumns(const std::string& path,
                                                      const std::string& x_column,
                                                      const std::string& y_column) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read " + path);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = splitCsv(line);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::invalid_argument(path + " has no column '" + name + "'");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t xi = column(x_column);
  const std::size_t yi = column(y_column);
  std::vector<std::pair<double, double>> out;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = splitCsv(line);
    if (cells.size() != header.size()) continue;
    try {
      const double x = std::stod(cells[xi]);
      const double y = std::stod(cells[yi]);
      if (std::isfinite(x) && std::isfinite(y)) out.emplace_back(x, y);
    } catch (const std::exception&) {
      // a cell that is not a number (nan is one) is left out
    }
  }
  return out;
}

namespace {

double interpolate(const std::vector<std::pair<double, double>>& run, double x) {
  if (x <= run.front().first) return run.front().second;
  if (x >= run.back().first) return run.back().second;
  const auto it = std::lower_bound(run.begin(), run.end(), std::make_pair(x, -1e300));
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double t = (x - a.first) / std::max(1e-12, b.first - a.first);
  return a.second + t * (b.second - a.second);
}

}  // namespace

void writeTrainingCurve(const std::string& path, const std::string& title,
                        const std::string& y_label, const std::vector<CurveSeries>& series) {
  double x_max = 0.0;
  double y_min = std::numeric_limits<double>::infinity();
  double y_max = -y_min;
  struct Band {
    std::vector<double> x, mean, sd;
  };
  std::vector<Band> bands;
  for (const CurveSeries& s : series) {
    Band band;
    double common_end = std::numeric_limits<double>::infinity();
    double start = -common_end;
    for (const auto& run : s.runs) {
      if (run.empty()) continue;
      common_end = std::min(common_end, run.back().first);
      start = std::max(start, run.front().first);
    }
    if (std::isfinite(common_end) && common_end >= start) {
      const int points = 200;
      for (int i = 0; i <= points; ++i) {
        const double x = start + (common_end - start) * i / points;
        double sum = 0.0, sq = 0.0;
        int n = 0;
        for (const auto& run : s.runs) {
          if (run.empty()) continue;
          const double y = interpolate(run, x);
          sum += y;
          sq += y * y;
          ++n;
        }
        const double mean = sum / n;
        const double sd = std::sqrt(std::max(0.0, sq / n - mean * mean));
        band.x.push_back(x);
        band.mean.push_back(mean);
        band.sd.push_back(sd);
        x_max = std::max(x_max, x);
        y_min = std::min(y_min, mean - sd);
        y_max = std::max(y_max, mean + sd);
      }
    }
    bands.push_back(std::move(band));
  }
  if (!std::isfinite(y_min)) throw std::invalid_argument("training curve " + path + ": no data");
  if (y_max - y_min < 1e-9) {
    y_max += 1.0;
    y_min -= 1.0;
  }
  if (x_max <= 0.0) x_max = 1.0;
  const int width = 900, height = 560, left = 80, right = 20, top = 40, bottom = 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto px = [&](double x, double y) {
    return cv::Point(
        static_cast<int>(left + (width - left - right) * x / x_max),
        static_cast<int>(top + (height - top - bottom) * (y_max - y) / (y_max - y_min)));
  };
  cv::rectangle(image, cv::Point(left, top), cv::Point(width - right, height - bottom),
                cv::Scalar(0, 0, 0), 1);
  for (int i = 0; i <= 4; ++i) {
    const double y = y_min + (y_max - y_min) * i / 4;
    const cv::Point p = px(0.0, y);
    cv::line(image, p, cv::Point(width - right, p.y), cv::Scalar(225, 225, 225), 1);
    char text[32];
    std::snprintf(text, sizeof(text), "%.3g", y);
    cv::putText(image, text, cv::Point(8, p.y + 4), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    const double x = x_max * i / 4;
    std::snprintf(text, sizeof(text), "%.3g", x);
    cv::putText(image, text, cv::Point(px(x, y_min).x - 15, height - bottom + 20),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(image, title, cv::Point(left, 26), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0),
              1, cv::LINE_AA);
  cv::putText(image, "iterations", cv::Point(width / 2 - 40, height - 15), cv::FONT_HERSHEY_SIMPLEX,
              0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(image, y_label, cv::Point(left + 6, top + 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  const std::vector<cv::Scalar> colours = {{200, 90, 30},  {40, 40, 220}, {40, 160, 40},
                                           {160, 40, 160}, {0, 140, 200}, {90, 90, 90}};
  for (std::size_t s = 0; s < bands.size(); ++s) {
    const Band& b = bands[s];
    const cv::Scalar colour = colours[s % colours.size()];
    if (b.x.empty()) continue;
    std::vector<cv::Point> polygon;
    for (std::size_t i = 0; i < b.x.size(); ++i) polygon.push_back(px(b.x[i], b.mean[i] + b.sd[i]));
    for (std::size_t i = b.x.size(); i-- > 0;) polygon.push_back(px(b.x[i], b.mean[i] - b.sd[i]));
    cv::Mat overlay = image.clone();
    cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{polygon}, colour);
    cv::addWeighted(overlay, 0.2, image, 0.8, 0.0, image);
    for (std::size_t i = 1; i < b.x.size(); ++i) {
      cv::line(image, px(b.x[i - 1], b.mean[i - 1]), px(b.x[i], b.mean[i]), colour, 2, cv::LINE_AA);
    }
    const cv::Point legend(width - right - 260, top + 20 + 20 * static_cast<int>(s));
    cv::line(image, legend, legend + cv::Point(24, 0), colour, 3);
    cv::putText(image, series[s].label + " (" + std::to_string(series[s].runs.size()) + " seeds)",
                legend + cv::Point(30, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  if (!cv::imwrite(path, image)) throw std::runtime_error("cannot write " + path);
}

}  // namespace lidar_active_slam::learning
