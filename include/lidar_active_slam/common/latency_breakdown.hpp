#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace lidar_active_slam::common {

/// End-to-end latency of the decision pipeline from a scan's arrival to the /cmd_vel it causes,
/// split into the share of each stage. A scan is known by its stamp, which every stage carries
/// through (cloud -> depth image -> decision); each stage reports the wall time it saw that stamp.
///
/// The sightings come from different observers (a probe subscribed beside the consumers, and the
/// consumer's own receipt): a probe's sighting of a message can come after the next stage has
/// already used it, even after the decision. So a chain whose last stage is seen stays open for
/// late sightings, and each stage's time is taken as the earliest of its own sighting and every
/// later stage's (a message was published before anything it caused): every time is then an
/// upper bound of when that stage's message was out, and the chain is in order by construction.
class LatencyBreakdown {
 public:
  /// stages: names of the points in the chain in order, the first the scan's arrival, the last the
  /// /cmd_vel publication (at least two). max_pending: scans kept while their chain is open (the
  /// oldest stamp goes first).
  explicit LatencyBreakdown(std::vector<std::string> stages, std::size_t max_pending = 200);

  /// Stage `stage` (not the last) saw the scan stamped `stamp_ns` at wall time `wall` (s). True
  /// when that closed the scan's chain (its last stage was seen already).
  bool arrived(std::size_t stage, std::int64_t stamp_ns, double wall);

  /// Stage `stage` saw a scan under a new stamp (a LiDAR odometry that moves each sweep to its end
  /// time): it belongs to the newest open scan stamped in [stamp_ns - max_shift_ns, stamp_ns] that
  /// stage 0 saw and this stage has not, whose chain goes on under stamp_ns (joined with what later
  /// stages saw under stamp_ns already). False (nothing recorded) when no such scan is open.
  bool restamped(std::size_t stage, std::int64_t stamp_ns, double wall, std::int64_t max_shift_ns);

  /// The last stage saw `stamp_ns` at `wall`: when every stage saw it, the chain's latencies are
  /// stored and true is returned; else the chain waits (up to max_pending newer stamps) for the
  /// late sightings. A stamp the last stage saw already (or recently counted) is ignored.
  bool complete(std::int64_t stamp_ns, double wall);

  /// Why decisions (chains whose last stage was seen) are not counted, for finding a probe's blind
  /// spots. Chains still waiting are included as they stand at summary().
  struct Drops {
    std::vector<std::size_t> missing;  ///< per stage: chains without its sighting
    std::size_t reordered = 0;  ///< counted chains with a sighting later than a later stage's
    std::vector<std::size_t> clamped;   ///< per stage: counted chains whose time was taken later's
    std::size_t restamp_unmatched = 0;  ///< restamped() sightings no open scan took
  };

  struct Summary {
    std::size_t decisions = 0;  ///< chains that reached the last stage
    std::size_t samples = 0;    ///< of them complete, counted below
    double median_ms = 0.0;     ///< first stage -> last
    double p90_ms = 0.0;
    double max_ms = 0.0;
    std::vector<std::string> shares;      ///< "stage a -> stage b" per step
    std::vector<double> median_share_ms;  ///< median of each step
    Drops drops;
  };
  Summary summary() const;

  /// A few lines for a person: the median and p90, each step's median share, what was not counted.
  static std::string describe(const Summary& summary);

 private:
  using Chain = std::map<std::int64_t, std::vector<double>>::iterator;
  Chain open(std::int64_t stamp_ns);
  bool finishIfComplete(Chain chain);
  void countMissing(const std::vector<double>& times, Drops* drops) const;

  std::vector<std::string> stages_;
  std::size_t max_pending_;
  std::map<std::int64_t, std::vector<double>> pending_;  // stamp -> wall per stage (NaN unseen)
  std::set<std::int64_t> finished_;  // the newest max_pending counted stamps: repeats ignored
  std::vector<double> totals_;
  std::vector<std::vector<double>> steps_;  // per step, each chain's share
  std::size_t decisions_ = 0;
  Drops drops_;
};

/// The q-quantile (0..1, linear between order statistics) of values; 0 when empty.
double quantile(std::vector<double> values, double q);

}  // namespace lidar_active_slam::common
