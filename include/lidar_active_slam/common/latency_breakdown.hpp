#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace lidar_active_slam::common {

/// End-to-end latency of the decision pipeline from a scan's arrival to the /cmd_vel it causes,
/// split into the share of each stage. A scan is known by its stamp, which every stage carries
/// through (cloud -> depth image -> decision); each stage reports the wall time it saw that stamp.
class LatencyBreakdown {
 public:
  /// stages: names of the points in the chain in order, the first the scan's arrival, the last the
  /// /cmd_vel publication (at least two). max_pending: scans kept while their chain is open.
  explicit LatencyBreakdown(std::vector<std::string> stages, std::size_t max_pending = 200);

  /// Stage `stage` (not the last) saw the scan stamped `stamp_ns` at wall time `wall` (s).
  void arrived(std::size_t stage, std::int64_t stamp_ns, double wall);

  /// Stage `stage` saw a scan under a new stamp (a LiDAR odometry that moves each sweep to its end
  /// time): it belongs to the newest open scan stamped in [stamp_ns - max_shift_ns, stamp_ns] that
  /// this stage has not seen, whose chain goes on under stamp_ns. False (nothing recorded) when no
  /// such scan is open.
  bool restamped(std::size_t stage, std::int64_t stamp_ns, double wall, std::int64_t max_shift_ns);

  /// The last stage saw `stamp_ns` at `wall`: when every stage saw it, the chain's latencies are
  /// stored and true is returned. A chain with a stage missing or out of order is dropped (false).
  bool complete(std::int64_t stamp_ns, double wall);

  /// Why the chains that reached the last stage were not counted, for finding a probe's blind
  /// spots: a stage that is often missing or seen out of order says which sighting is unreliable.
  struct Drops {
    std::size_t unseen = 0;                 ///< a stamp no earlier stage saw (or evicted)
    std::vector<std::size_t> missing;       ///< per stage: chains without its sighting
    std::vector<std::size_t> out_of_order;  ///< per stage: seen before the stage before it
    std::size_t restamp_unmatched = 0;      ///< restamped() sightings no open scan took
  };

  struct Summary {
    std::size_t decisions = 0;  ///< complete() calls: chains that reached the last stage
    std::size_t samples = 0;
    double median_ms = 0.0;  ///< first stage -> last
    double p90_ms = 0.0;
    double max_ms = 0.0;
    std::vector<std::string> shares;      ///< "stage a -> stage b" per step
    std::vector<double> median_share_ms;  ///< median of each step
    Drops drops;
  };
  Summary summary() const;

  /// A few lines for a person: the median and p90, then each step's median share.
  static std::string describe(const Summary& summary);

 private:
  std::vector<std::string> stages_;
  std::size_t max_pending_;
  std::map<std::int64_t, std::vector<double>> pending_;  // stamp -> wall per stage (NaN unseen)
  std::vector<double> totals_;
  std::vector<std::vector<double>> steps_;  // per step, each chain's share
  std::size_t decisions_ = 0;
  Drops drops_;
};

/// The q-quantile (0..1, linear between order statistics) of values; 0 when empty.
double quantile(std::vector<double> values, double q);

}  // namespace lidar_active_slam::common
