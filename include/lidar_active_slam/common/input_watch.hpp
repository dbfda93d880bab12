#pragma once

#include <string>
#include <vector>

namespace lidar_active_slam::common {

/// Remembers when each input of a node last arrived and says which have gone silent, so that a
/// node waiting on a topic nothing publishes says so instead of staying quiet. Times are seconds
/// on any monotonic clock (nodes use wall time: sim time stops when the simulator does).
class InputWatch {
 public:
  /// silence_after: seconds without a message before an input counts as silent; repeat_after:
  /// seconds between two reports of the same silent input. Throws std::invalid_argument for
  /// values that are not finite and > 0.
  InputWatch(double silence_after, double repeat_after);

  /// Starts watching `topic`; `waits_for` says what the node expects on it ("a PointCloud2 in
  /// frame odom"), for the report. Silence is counted from `now`.
  void watch(const std::string& topic, const std::string& waits_for, double now);

  /// A message arrived on `topic` (unknown topics are ignored).
  void arrived(const std::string& topic, double now);

  /// One sentence per input that is silent at `now` and was not reported in the last
  /// repeat_after seconds, e.g. "nothing on /lio/odometry for 5.0 s (waiting for nav_msgs/Odometry
  /// in frame odom)" or "no message on ... since 5.0 s" for one that never sent anything. Each
  /// returned input counts as reported at `now`.
  std::vector<std::string> due(double now);

  /// Seconds since `topic` last sent (or since watching began, if never); -1 when not watched.
  double silentFor(const std::string& topic, double now) const;

 private:
  struct Input {
    std::string topic;
    std::string waits_for;
    double since = 0.0;  // last arrival, or the start of watching
    bool ever = false;
    double reported = 0.0;
    bool was_reported = false;
  };

  double silence_after_;
  double repeat_after_;
  std::vector<Input> inputs_;
};

}  // namespace lidar_active_slam::common
