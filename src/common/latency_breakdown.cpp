#include "lidar_active_slam/common/latency_breakdown.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace lidar_active_slam::common {

LatencyBreakdown::LatencyBreakdown(std::vector<std::string> stages, std::size_t max_pending)
    : stages_(std::move(stages)), max_pending_(max_pending), steps_(stages_.size() - 1) {
  if (stages_.size() < 2) throw std::invalid_argument("a latency chain needs at least two stages");
  if (max_pending_ == 0) throw std::invalid_argument("max_pending must be > 0");
  drops_.missing.assign(stages_.size(), 0);
  drops_.out_of_order.assign(stages_.size(), 0);
}

void LatencyBreakdown::arrived(std::size_t stage, std::int64_t stamp_ns, double wall) {
  if (stage + 1 >= stages_.size() || !std::isfinite(wall)) return;
  auto found = pending_.find(stamp_ns);
  if (found == pending_.end()) {
    if (pending_.size() >= max_pending_) pending_.erase(pending_.begin());  // the oldest scan
    found = pending_
                .emplace(stamp_ns, std::vector<double>(stages_.size(),
                                                       std::numeric_limits<double>::quiet_NaN()))
                .first;
  }
  if (std::isnan(found->second[stage])) found->second[stage] = wall;  // the first sighting counts
}

bool LatencyBreakdown::restamped(std::size_t stage, std::int64_t stamp_ns, double wall,
                                 std::int64_t max_shift_ns) {
  if (stage == 0 || stage + 1 >= stages_.size() || !std::isfinite(wall) || max_shift_ns < 0) {
    return false;
  }
  auto it = pending_.upper_bound(stamp_ns);
  while (it != pending_.begin()) {
    --it;
    if (it->first < stamp_ns - max_shift_ns) break;
    if (!std::isnan(it->second[stage])) continue;  // this stage saw that scan already
    std::vector<double> times = std::move(it->second);
    pending_.erase(it);
    times[stage] = wall;
    auto [slot, inserted] = pending_.emplace(stamp_ns, times);
    if (!inserted) {  // a scan stamped exactly stamp_ns is open too: keep the earlier sightings
      for (std::size_t i = 0; i < times.size(); ++i) {
        if (std::isnan(slot->second[i])) slot->second[i] = times[i];
      }
    }
    return true;
  }
  ++drops_.restamp_unmatched;
  return false;
}

bool LatencyBreakdown::complete(std::int64_t stamp_ns, double wall) {
  ++decisions_;
  const auto found = pending_.find(stamp_ns);
  if (found == pending_.end()) {
    ++drops_.unseen;
    return false;
  }
  std::vector<double> times = found->second;
  pending_.erase(found);
  times.back() = wall;
  bool usable = true;
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i])) {
      ++drops_.missing[i];
      usable = false;
    } else if (i > 0 && std::isfinite(times[i - 1]) && times[i] < times[i - 1]) {
      ++drops_.out_of_order[i];
      usable = false;
    }
  }
  if (!usable) return false;
  totals_.push_back(1e3 * (times.back() - times.front()));
  for (std::size_t i = 0; i + 1 < times.size(); ++i) {
    steps_[i].push_back(1e3 * (times[i + 1] - times[i]));
  }
  return true;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double t = position - static_cast<double>(below);
  return values[below] + t * (values[above] - values[below]);
}

LatencyBreakdown::Summary LatencyBreakdown::summary() const {
  Summary s;
  s.decisions = decisions_;
  s.drops = drops_;
  s.samples = totals_.size();
  s.median_ms = quantile(totals_, 0.5);
  s.p90_ms = quantile(totals_, 0.9);
  s.max_ms = totals_.empty() ? 0.0 : *std::max_element(totals_.begin(), totals_.end());
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    s.shares.push_back(stages_[i] + " -> " + stages_[i + 1]);
    s.median_share_ms.push_back(quantile(steps_[i], 0.5));
  }
  return s;
}

std::string LatencyBreakdown::describe(const Summary& s) {
  char line[256];
  std::snprintf(line, sizeof(line), "%zu decisions: median %.1f ms, p90 %.1f ms, max %.1f ms",
                s.samples, s.median_ms, s.p90_ms, s.max_ms);
  std::string out = line;
  for (std::size_t i = 0; i < s.shares.size(); ++i) {
    std::snprintf(line, sizeof(line), "\n  %-60s median %.1f ms", s.shares[i].c_str(),
                  s.median_share_ms[i]);
    out += line;
  }
  if (s.decisions > s.samples) {
    std::snprintf(line, sizeof(line),
                  "\n  %zu of %zu decisions not counted:", s.decisions - s.samples, s.decisions);
    out += line;
    if (s.drops.unseen > 0) {
      std::snprintf(line, sizeof(line), " %zu never seen before;", s.drops.unseen);
      out += line;
    }
    for (std::size_t i = 0; i < s.drops.missing.size() && i < s.shares.size() + 1; ++i) {
      if (s.drops.missing[i] > 0) {
        std::snprintf(line, sizeof(line), " %zu missing stage %zu;", s.drops.missing[i], i);
        out += line;
      }
      if (s.drops.out_of_order[i] > 0) {
        std::snprintf(line, sizeof(line), " %zu with stage %zu before stage %zu;",
                      s.drops.out_of_order[i], i, i - 1);
        out += line;
      }
    }
  }
  if (s.drops.restamp_unmatched > 0) {
    std::snprintf(line, sizeof(line), "\n  %zu re-stamped sightings matched no open scan",
                  s.drops.restamp_unmatched);
    out += line;
  }
  return out;
}

}  // namespace lidar_active_slam::common
