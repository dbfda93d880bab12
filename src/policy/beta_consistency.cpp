#include "lidar_active_slam/policy/beta_consistency.hpp"

#include <algorithm>
#include <cmath>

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

double betaSchedule(long iteration, double start, double end, long iterations) {
  if (iteration <= 0 || iterations <= 0) return iteration >= iterations ? end : start;
  if (iteration >= iterations) return end;
  return start + (end - start) * static_cast<double>(iteration) / static_cast<double>(iterations);
}

}  // namespace lidar_active_slam::policy
