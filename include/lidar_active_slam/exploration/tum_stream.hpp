#pragma once

#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "lidar_active_slam/exploration/tum_trajectory.hpp"

namespace lidar_active_slam::exploration {

/// A TUM trajectory of any length in bounded memory, for a node that records a whole run (an hour
/// at 50 Hz is 180,000 poses): each pose that TumTrajectory::add would accept is appended at once
/// to a hidden working file beside `path` (".<stem>.stream-<pid><ext>"), in the same format as
/// TumTrajectory::write, and nothing is kept in memory but the last pose. publish() makes `path` a
/// whole copy of every pose accepted so far, atomically (common::writeAtomically), and may be
/// called any number of times while poses keep coming; a kill at any moment leaves the previous
/// `path` whole. The working file is removed when the stream is destroyed.
class TumStream {
 public:
  /// Throws std::runtime_error naming the working file when it cannot be created.
  explicit TumStream(const std::string& path);
  ~TumStream();
  TumStream(const TumStream&) = delete;
  TumStream& operator=(const TumStream&) = delete;

  /// The checks of TumTrajectory::add: false for a non-finite pose, a non-unit quaternion or a
  /// time not after the last accepted one.
  bool add(const TumPose& pose);
  /// Takes over `previous`, the working file of an instance killed before it could publish (a node
  /// restarted by roslaunch): each whole line that add() accepts is added here, a line cut short
  /// by the kill is skipped, and `previous` is removed. Call it before the first add(). Returns the
  /// poses taken over; none when `previous` cannot be read or is this stream's own file.
  std::vector<TumPose> adopt(const std::string& previous);
  /// Hands the poses buffered in memory to the working file, so that a kill loses none written
  /// before (adopt() of the next instance finds them); false when that fails.
  bool flush();
  /// Poses accepted so far.
  std::size_t size() const { return size_; }
  /// Writes `path` (see the class comment); throws std::runtime_error naming the file on failure.
  void publish();
  const std::string& path() const { return path_; }
  const std::string& workingPath() const { return working_path_; }

 private:
  std::string path_;
  std::string working_path_;
  std::FILE* out_ = nullptr;
  bool write_failed_ = false;
  std::size_t size_ = 0;
  TumPose last_;
};

}  // namespace lidar_active_slam::exploration
