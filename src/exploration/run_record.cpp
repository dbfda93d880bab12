#include "lidar_active_slam/exploration/run_record.hpp"

#include "lidar_active_slam/common/atomic_file.hpp"
#include "lidar_active_slam/common/config_error.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace lidar_active_slam::exploration {

std::string RunRecordConfig::validate() const {
  if (!(success_ratio > 0.0 && success_ratio <= 1.0)) {
    return common::badValue("success_ratio", success_ratio, "must be in (0, 1]");
  } else if (!(min_pose_spacing >= 0.0 && std::isfinite(min_pose_spacing))) {
    return common::badValue("min_pose_spacing", min_pose_spacing, "must be finite and >= 0");
  }
  return "";
}

RunRecord::RunRecord(const RunRecordConfig& config) : config_(config) {
  const std::string why = config_.validate();
  if (!why.empty()) throw std::invalid_argument("run record config: " + why);
}

bool RunRecord::addSample(const ExplorationSample& s) {
  const bool finite = std::isfinite(s.time) && std::isfinite(s.explored_area) &&
                      std::isfinite(s.explorable_area) && std::isfinite(s.explored_ratio) &&
                      std::isfinite(s.map_entropy);
  if (!finite || (!samples_.empty() && s.time < samples_.back().time)) {
    ++refused_;
    return false;
  }
  samples_.push_back(s);
  return true;
}

bool RunRecord::addPose(double time, double x, double y) {
  if (!std::isfinite(time) || !std::isfinite(x) || !std::isfinite(y) ||
      (have_pose_ && time < last_pose_.time)) {
    ++refused_;
    return false;
  }
  if (have_pose_) length_ += std::hypot(x - last_pose_.x, y - last_pose_.y);
  last_pose_ = PathPoint{time, x, y};
  const bool far_enough = path_.empty() || std::hypot(x - path_.back().x, y - path_.back().y) >=
                                               config_.min_pose_spacing;
  if (!have_pose_ || far_enough) {
    path_.push_back(last_pose_);
    cumulative_length_.push_back(length_);
  }
  have_pose_ = true;
  return true;
}

void RunRecord::addCollision(double time, const std::string& what) {
  collisions_.push_back(Collision{time, what});
}

double RunRecord::lengthAt(double time) const {
  // The last stored pose at or before `time`; poses are in time order.
  const auto after = std::upper_bound(path_.begin(), path_.end(), time,
                                      [](double t, const PathPoint& p) { return t < p.time; });
  if (after == path_.begin()) return 0.0;
  return cumulative_length_[static_cast<std::size_t>(after - path_.begin()) - 1];
}

RunSummary RunRecord::summary() const {
  RunSummary summary;
  double first = std::numeric_limits<double>::infinity();
  double last = -first;
  if (!samples_.empty()) {
    first = std::min(first, samples_.front().time);
    last = std::max(last, samples_.back().time);
    summary.explored_area = samples_.back().explored_area;
    summary.explorable_area = samples_.back().explorable_area;
    summary.explored_ratio = samples_.back().explored_ratio;
    for (const ExplorationSample& s : samples_) {
      if (s.explored_ratio >= config_.success_ratio) {
        summary.time_to_success = s.time;
        break;
      }
    }
  }
  if (have_pose_) {
    first = std::min(first, path_.front().time);
    last = std::max(last, last_pose_.time);
  }
  summary.duration = last >= first ? last - first : 0.0;
  summary.trajectory_length = length_;
  summary.collisions = static_cast<int>(collisions_.size());
  summary.success = summary.time_to_success >= 0.0 && collisions_.empty();
  return summary;
}

void RunRecord::writeCsv(const std::string& path) const {
  // Through a temporary file and a rename: a kill during a save leaves the last record whole.
  common::writeAtomically(path, [this, &path](const std::string& temporary) {
    std::ofstream out(temporary);
    if (!out) throw std::runtime_error("cannot write " + path);
    out << "time_s,explored_area_m2,explorable_area_m2,explored_ratio,map_entropy,"
           "trajectory_length_m\n";
    out << std::setprecision(10);
    for (const ExplorationSample& s : samples_) {
      out << s.time << ',' << s.explored_area << ',' << s.explorable_area << ',' << s.explored_ratio
          << ',' << s.map_entropy << ',' << lengthAt(s.time) << '\n';
    }
    if (!out) throw std::runtime_error("cannot write " + path);
  });
}

void RunRecord::writeJson(const std::string& path) const {
  const RunSummary s = summary();
  nlohmann::json json;
  json["duration_s"] = s.duration;
  json["explored_area_m2"] = s.explored_area;
  json["explorable_area_m2"] = s.explorable_area;
  json["explored_ratio"] = s.explored_ratio;
  json["trajectory_length_m"] = s.trajectory_length;
  json["collisions"] = s.collisions;
  json["success"] = s.success;
  json["success_ratio"] = config_.success_ratio;
  json["time_to_success_s"] = s.time_to_success;
  json["samples"] = samples_.size();
  json["refused_readings"] = refused_;
  nlohmann::json hits = nlohmann::json::array();
  for (const Collision& c : collisions_) hits.push_back({{"time_s", c.time}, {"what", c.what}});
  json["collision_events"] = hits;
  common::writeAtomically(path, [&json, &path](const std::string& temporary) {
    std::ofstream out(temporary);
    if (!out) throw std::runtime_error("cannot write " + path);
    out << json.dump(2) << '\n';
    if (!out) throw std::runtime_error("cannot write " + path);
  });
}

nlohmann::json tableSummary(const std::vector<RunOutcome>& runs) {
  std::vector<double> times;
  std::vector<double> lengths;
  double decision_sum = 0.0;
  int decisions = 0;
  for (const RunOutcome& r : runs) {
    if (r.success) {
      times.push_back(r.time);
      lengths.push_back(r.trajectory_length);
    }
    if (r.decision_ms >= 0.0) {
      decision_sum += r.decision_ms;
      ++decisions;
    }
  }
  const auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (const double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  const auto deviation = [](const std::vector<double>& v, double m) {
    if (v.size() < 2) return 0.0;
    double s = 0.0;
    for (const double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
  };
  nlohmann::json out;
  out["runs"] = runs.size();
  out["success_rate"] =
      runs.empty() ? 0.0 : static_cast<double>(times.size()) / static_cast<double>(runs.size());
  const double tm = mean(times);
  const double lm = mean(lengths);
  out["time_mean"] = tm;
  out["time_std"] = deviation(times, tm);
  out["trajectory_length_mean"] = lm;
  out["trajectory_length_std"] = deviation(lengths, lm);
  if (decisions > 0) out["decision_ms_mean"] = decision_sum / decisions;
  return out;
}

}  // namespace lidar_active_slam::exploration
