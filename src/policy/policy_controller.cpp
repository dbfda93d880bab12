#include "lidar_active_slam/policy/policy_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::policy {

namespace {

std::string age(double seconds) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.2f s", seconds);
  return text;
}

}  // namespace

std::string validateMaxInputAge(double max_input_age) {
  if (!std::isfinite(max_input_age) || max_input_age <= 0.0) {
    return common::badValue("max_input_age", max_input_age, "must be > 0 s");
  }
  return "";
}

PolicyController::PolicyController(Policy* policy, double max_input_age)
    : policy_(policy), max_input_age_(max_input_age) {
  const std::string why = validateMaxInputAge(max_input_age);
  if (!why.empty()) throw std::invalid_argument(why);
}

DriveCommand PolicyController::stop(const std::string& reason) {
  DriveCommand command;
  command.publish = true;
  command.stop = true;
  command.stop_reason = reason;
  return command;
}

void PolicyController::forgetAfterGap() {
  if (!gap_) policy_->reset();
  gap_ = true;
}

std::string PolicyController::resetIfTimeWentBack(double now) {
  const double latest = std::max(last_depth_, last_map_);
  if (latest < 0.0 || now >= latest) return "";
  // A simulator reset or a bag loop: what came before belongs to another timeline.
  const std::string why = "time went backwards by " + age(latest - now) +
                          " (a simulator reset or a bag loop): the inputs were forgotten";
  last_depth_ = -1.0;
  last_map_ = -1.0;
  map_error_.clear();
  gap_ = false;
  policy_->reset();
  return why;
}

std::string PolicyController::onLocalMap(const Frame& map, double now) {
  resetIfTimeWentBack(now);
  try {
    if (gap_) policy_->reset();
    policy_->observations().map.push(map);
  } catch (const std::invalid_argument& error) {
    map_error_ = error.what();
    return map_error_;
  }
  map_error_.clear();
  last_map_ = now;
  return "";
}

DriveCommand PolicyController::onDepthImage(const Frame& depth, double now,
                                            const std::vector<std::uint8_t>& allowed) {
  const std::string went_back = resetIfTimeWentBack(now);
  last_depth_ = now;  // received: this callback answers it, the timer need not
  if (!went_back.empty()) return stop(went_back);
  if (!map_error_.empty()) return stop("the last local map was refused: " + map_error_);
  if (last_map_ < 0.0) return stop("no local map received yet");
  if (now - last_map_ > max_input_age_) {
    forgetAfterGap();
    return stop("the local map is " + age(now - last_map_) + " old (max_input_age " +
                age(max_input_age_) + ")");
  }
  if (gap_) {
    // Inputs are back after a gap: start the stacks afresh from the newest map.
    gap_ = false;
  }
  try {
    policy_->observations().depth.push(depth);
  } catch (const std::invalid_argument& error) {
    return stop(std::string("depth image refused: ") + error.what());
  }
  DriveCommand command;
  command.publish = true;
  command.decision = policy_->decide(allowed);
  if (!command.decision.ok) {
    command.stop_reason = command.decision.reason;
    return command;
  }
  command.stop = false;
  command.linear = command.decision.linear_velocity;
  command.angular = command.decision.angular_velocity;
  return command;
}

DriveCommand PolicyController::onTimer(double now) {
  const std::string went_back = resetIfTimeWentBack(now);
  if (!went_back.empty()) return stop(went_back);
  if (last_depth_ < 0.0) return stop("no depth image received yet");
  if (now - last_depth_ > max_input_age_) {
    forgetAfterGap();
    return stop("the depth image is " + age(now - last_depth_) + " old (max_input_age " +
                age(max_input_age_) + ")");
  }
  return DriveCommand{};
}

}  // namespace lidar_active_slam::policy
