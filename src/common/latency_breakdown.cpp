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
  drops_.clamped.assign(stages_.size(), 0);
}

void LatencyBreakdown::countMissing(const std::vector<double>& times, Drops* drops) const {
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (std::isnan(times[i])) ++drops->missing[i];
  }
}

LatencyBreakdown::Chain LatencyBreakdown::open(std::int64_t stamp_ns) {
  auto found = pending_.find(stamp_ns);
  if (found != pending_.end()) return found;
  if (pending_.size() >= max_pending_) {  // the oldest stamp; a decision among them is dropped
    if (!std::isnan(pending_.begin()->second.back()))
      countMissing(pending_.begin()->second, &drops_);
    pending_.erase(pending_.begin());
  }
  return pending_
      .emplace(stamp_ns,
               std::vector<double>(stages_.size(), std::numeric_limits<double>::quiet_NaN()))
      .first;
}

bool LatencyBreakdown::finishIfComplete(Chain chain) {
  std::vector<double> times = chain->second;
  for (double t : times) {
    if (std::isnan(t)) return false;
  }
  finished_.insert(chain->first);
  if (finished_.size() > max_pending_) finished_.erase(finished_.begin());
  pending_.erase(chain);
  // Each stage's time: the earliest of its sighting and every later stage's (causality).
  bool reordered = false;
  for (std::size_t i = times.size() - 1; i-- > 0;) {
    if (times[i] > times[i + 1]) {
      times[i] = times[i + 1];
      ++drops_.clamped[i];
      reordered = true;
    }
  }
  if (reordered) ++drops_.reordered;
  totals_.push_back(1e3 * (times.back() - times.front()));
  for (std::size_t i = 0; i + 1 < times.size(); ++i) {
    steps_[i].push_back(1e3 * (times[i + 1] - times[i]));
  }
  return true;
}

bool LatencyBreakdown::arrived(std::size_t stage, std::int64_t stamp_ns, double wall) {
  if (stage + 1 >= stages_.size() || !std::isfinite(wall) || finished_.count(stamp_ns) > 0) {
    return false;
  }
  const Chain chain = open(stamp_ns);
  if (!std::isnan(chain->second[stage])) return false;  // the first sighting counts
  chain->second[stage] = wall;
  return !std::isnan(chain->second.back()) && finishIfComplete(chain);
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
    // Not a scan (later stages' sightings under the new stamp), or seen by this stage already.
    if (std::isnan(it->second[0]) || !std::isnan(it->second[stage])) continue;
    std::vector<double> times = std::move(it->second);
    pending_.erase(it);
    times[stage] = wall;
    auto [slot, inserted] = pending_.emplace(stamp_ns, times);
    if (!inserted) {  // later stages saw stamp_ns already: join their sightings with the scan's
      for (std::size_t i = 0; i < times.size(); ++i) {
        if (std::isnan(slot->second[i])) slot->second[i] = times[i];
      }
    }
    if (!std::isnan(slot->second.back())) finishIfComplete(slot);
    return true;
  }
  ++drops_.restamp_unmatched;
  return false;
}

bool LatencyBreakdown::complete(std::int64_t stamp_ns, double wall) {
  if (!std::isfinite(wall) || finished_.count(stamp_ns) > 0) return false;
  const Chain chain = open(stamp_ns);
  if (!std::isnan(chain->second.back())) return false;
  ++decisions_;
  chain->second.back() = wall;
  return finishIfComplete(chain);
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
  for (const auto& [stamp, times] : pending_) {
    if (!std::isnan(times.back())) countMissing(times, &s.drops);
  }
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
                  "\n  %zu of %zu decisions not counted (a stage unseen):", s.decisions - s.samples,
                  s.decisions);
    out += line;
    for (std::size_t i = 0; i < s.drops.missing.size(); ++i) {
      if (s.drops.missing[i] == 0) continue;
      std::snprintf(line, sizeof(line), " %zu without stage %zu;", s.drops.missing[i], i);
      out += line;
    }
  }
  if (s.drops.reordered > 0) {
    std::snprintf(line, sizeof(line),
                  "\n  %zu counted chains had a sighting after a later stage's (taken as that):",
                  s.drops.reordered);
    out += line;
    for (std::size_t i = 0; i < s.drops.clamped.size(); ++i) {
      if (s.drops.clamped[i] == 0) continue;
      std::snprintf(line, sizeof(line), " stage %zu in %zu;", i, s.drops.clamped[i]);
      out += line;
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
