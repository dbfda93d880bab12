#include "lidar_active_slam/common/input_watch.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::common {

InputWatch::InputWatch(double silence_after, double repeat_after)
    : silence_after_(silence_after), repeat_after_(repeat_after) {
  if (!std::isfinite(silence_after) || silence_after <= 0.0) {
    throw std::invalid_argument(badValue("input_silence_warning", silence_after, "must be > 0 s"));
  }
  if (!std::isfinite(repeat_after) || repeat_after <= 0.0) {
    throw std::invalid_argument(badValue("input_warning_period", repeat_after, "must be > 0 s"));
  }
}

void InputWatch::watch(const std::string& topic, const std::string& waits_for, double now) {
  for (Input& input : inputs_) {
    if (input.topic == topic) {
      input.waits_for = waits_for;
      return;
    }
  }
  Input input;
  input.topic = topic;
  input.waits_for = waits_for;
  input.since = now;
  inputs_.push_back(input);
}

void InputWatch::arrived(const std::string& topic, double now) {
  for (Input& input : inputs_) {
    if (input.topic != topic) continue;
    input.since = now;
    input.ever = true;
    input.was_reported = false;  // a later silence is news again
  }
}

std::vector<std::string> InputWatch::due(double now) {
  std::vector<std::string> sentences;
  for (Input& input : inputs_) {
    const double silent = now - input.since;
    if (silent < silence_after_) continue;
    if (input.was_reported && now - input.reported < repeat_after_) continue;
    input.reported = now;
    input.was_reported = true;
    char seconds[32];
    std::snprintf(seconds, sizeof(seconds), "%.1f s", silent);
    sentences.push_back((input.ever ? "nothing on " + input.topic + " for "
                                    : "no message on " + input.topic + " yet, after ") +
                        seconds + " (waiting for " + input.waits_for + ")");
  }
  return sentences;
}

double InputWatch::silentFor(const std::string& topic, double now) const {
  for (const Input& input : inputs_) {
    if (input.topic == topic) return now - input.since;
  }
  return -1.0;
}

}  // namespace lidar_active_slam::common
