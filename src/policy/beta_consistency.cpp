#include "lidar_active_slam/policy/beta_consistency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lidar_active_slam::policy {

std::vector<double> softmax(const std::vector<float>& q) {
  std::vector<double> p(q.size());
  if (q.empty()) return p;
  const double top = *std::max_element(q.begin(), q.end());
  double sum = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) sum += p[i] = std::exp(double(q[i]) - top);
  for (double& v : p) v /= sum;
  return p;
}

int argmax(const std::vector<float>& q) {
  return static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin());
}

AngularChoice selectAngular(const std::vector<float>& q2, int previous, double beta) {
  AngularChoice choice;
  choice.index = argmax(q2);
  if (previous < 0 || previous >= static_cast<int>(q2.size()) || previous == choice.index) {
    return choice;
  }
  const std::vector<double> p = softmax(q2);
  if (p[choice.index] - p[previous] < beta) {
    choice.index = previous;
    choice.kept_previous = true;
  }
  return choice;
}

ActionChoice selectAction(const std::vector<float>& q1, const std::vector<float>& q2,
                          int previous_angular, double beta,
                          const std::vector<std::uint8_t>& allowed, int stop_linear,
                          int stop_angular, bool anti_stall) {
  ActionChoice choice;
  choice.linear = argmax(q1);
  const AngularChoice turn = selectAngular(q2, previous_angular, beta);
  choice.angular = turn.index;
  choice.kept_previous = turn.kept_previous;
  const std::size_t n1 = q1.size();
  const std::size_t n2 = q2.size();
  if (!allowed.empty() && allowed.size() != n1 * n2) {
    throw std::invalid_argument("action mask of " + std::to_string(allowed.size()) +
                                " entries for " + std::to_string(n1) + " x " + std::to_string(n2) +
                                " actions");
  }
  const auto is_allowed = [&](std::size_t i, std::size_t j) {
    return allowed.empty() || allowed[i * n2 + j] != 0;
  };
  const bool stop_in_table = stop_linear >= 0 && stop_angular >= 0 &&
                             static_cast<std::size_t>(stop_linear) < n1 &&
                             static_cast<std::size_t>(stop_angular) < n2;
  const bool stop_forbidden = anti_stall && stop_in_table;
  const auto is_stop = [&](std::size_t i, std::size_t j) {
    return stop_forbidden && i == static_cast<std::size_t>(stop_linear) &&
           j == static_cast<std::size_t>(stop_angular);
  };
  const auto chosen_i = static_cast<std::size_t>(choice.linear);
  const auto chosen_j = static_cast<std::size_t>(choice.angular);
  const bool chose_stop = is_stop(chosen_i, chosen_j);
  if (is_allowed(chosen_i, chosen_j) && !chose_stop) return choice;
  choice.kept_previous = false;
  if (anti_stall && stop_in_table && previous_angular >= 0 &&
      static_cast<std::size_t>(previous_angular) < n2 && previous_angular != stop_angular) {
    // Keep turning the way the robot turned: the best allowed speed with the previous turn.
    const auto j = static_cast<std::size_t>(previous_angular);
    int keep_i = -1;
    for (std::size_t i = 0; i < n1; ++i) {
      if (!is_allowed(i, j) || is_stop(i, j)) continue;
      if (keep_i < 0 || q1[i] > q1[static_cast<std::size_t>(keep_i)]) keep_i = static_cast<int>(i);
    }
    if (keep_i >= 0) {
      choice.masked = !is_allowed(chosen_i, chosen_j);
      choice.stop_avoided = chose_stop;
      choice.kept_turn = true;
      choice.linear = keep_i;
      choice.angular = previous_angular;
      return choice;
    }
  }
  double best = -std::numeric_limits<double>::infinity();
  int best_i = -1;
  int best_j = -1;
  for (std::size_t i = 0; i < n1; ++i) {
    for (std::size_t j = 0; j < n2; ++j) {
      if (!is_allowed(i, j) || is_stop(i, j)) continue;
      const double score = double{q1[i]} + double{q2[j]};
      if (score > best) {
        best = score;
        best_i = static_cast<int>(i);
        best_j = static_cast<int>(j);
      }
    }
  }
  if (best_i < 0) {
    // Nothing else is allowed: a forbidden stop that was chosen and is allowed stays, otherwise
    // the stop pair replaces the choice.
    if (chose_stop && is_allowed(chosen_i, chosen_j)) return choice;
    choice.linear = stop_linear;
    choice.angular = stop_angular;
    choice.masked = true;
    choice.all_masked = true;
    return choice;
  }
  choice.masked = !is_allowed(chosen_i, chosen_j);
  choice.linear = best_i;
  choice.angular = best_j;
  choice.stop_avoided = chose_stop;
  return choice;
}

double betaSchedule(long iteration, double start, double end, long iterations) {
  if (iteration <= 0 || iterations <= 0) return iteration >= iterations ? end : start;
  if (iteration >= iterations) return end;
  return start + (end - start) * static_cast<double>(iteration) / static_cast<double>(iterations);
}

}  // namespace lidar_active_slam::policy
