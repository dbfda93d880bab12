#pragma once

#include <vector>

namespace lidar_active_slam::policy {

/// The angular action after eq. 7.
struct AngularChoice {
  int index = 0;
  bool kept_previous = false;  ///< the previous turn was held although another one scored higher
};

/// Numerically stable softmax.
std::vector<double> softmax(const std::vector<float>& q);

/// Beta-consistency (paper eq. 7): keep the previous angular action while
/// softmax(Q2)[best] - softmax(Q2)[previous] < beta, otherwise take the best one. A previous index
/// outside the table (no previous decision) always takes the best.
AngularChoice selectAngular(const std::vector<float>& q2, int previous, double beta);

/// The training schedule of beta (DESIGN.md): linear from 0.001 to 0.05 over 2e5 iterations.
double betaSchedule(long iteration, double start = 0.001, double end = 0.05,
                    long iterations = 200000);

/// Index of the largest value (the first one on ties).
int argmax(const std::vector<float>& q);

}  // namespace lidar_active_slam::policy
