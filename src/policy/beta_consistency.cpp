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
                          int stop_angular) {
  ActionChoice choice;
  choice.linear = argmax(q1);
  const AngularChoice turn = selectAngular(q2, previous_angular, beta);
  choice.angular = turn.index;
  choice.kept_previous = turn.kept_previous;
  if (allowed.empty()) return choice;
  const std::size_t n2 = q2.size();
  if (allowed.size() != q1.size() * n2) {
    throw std::invalid_argument("action mask of " + std::to_string(allowed.size()) +
                                " entries for " + std::to_string(q1.size()) + " x " +
                                std::to_string(n2) + " actions");
  }
  if (allowed[static_cast<std::size_t>(choice.linear) * n2 +
              static_cast<std::size_t>(choice.angular)] != 0) {
    return choice;
  }
  choice.kept_previous = false;
  double best = -std::numeric_limits<double>::infinity();
  int best_i = -1;
  int best_j = -1;
  for (std::size_t i = 0; i < q1.size(); ++i) {
    for (std::size_t j = 0; j < n2; ++j) {
      if (allowed[i * n2 + j] == 0) continue;
      const double score = double{q1[i]} + double{q2[j]};
      if (score > best) {
        best = score;
        best_i = static_cast<int>(i);
        best_j = static_cast<int>(j);
      }
    }
  }
  if (best_i < 0) {
    choice.linear = stop_linear;
    choice.angular = stop_angular;
    choice.all_masked = true;
  } else {
    choice.linear = best_i;
    choice.angular = best_j;
  }
  choice.masked = true;
  return choice;
}

double betaSchedule(long iteration, double start, double end, long iterations) {
  if (iteration <= 0 || iterations <= 0) return iteration >= iterations ? end : start;
  if (iteration >= iterations) return end;
  return start + (end - start) * static_cast<double>(iteration) / static_cast<double>(iterations);
}

}  // namespace lidar_active_slam::policy
