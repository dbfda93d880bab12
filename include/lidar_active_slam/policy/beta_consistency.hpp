#pragma once

#include <cstdint>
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

/// Both actions of one decision.
struct ActionChoice {
  int linear = 0;
  int angular = 0;
  bool kept_previous = false;  ///< beta-consistency held the previous turn
  bool masked = false;         ///< the unmasked choice was not allowed and another one was taken
  bool all_masked = false;     ///< nothing was allowed: the stop action was taken
  bool stop_avoided = false;   ///< the stop pair was chosen, forbidden, and replaced (anti_stall)
  bool kept_turn = false;      ///< a replaced choice kept the previous turn (anti_stall)
};

/// The decision of every actor (trainer, evaluation agents, policy_node): argmax Q1 and eq. 7 on
/// Q2; where `allowed` (linear-major, allowed[i * |Q2| + j], empty: everything allowed) forbids
/// that pair, the allowed pair with the largest Q1[i] + Q2[j] (both branches estimate the same
/// return); where nothing is allowed, (stop_linear, stop_angular). Throws std::invalid_argument
/// for a mask of the wrong size.
///
/// `anti_stall` (the card's `anti_stall`, on a card whose stop pair stands still: v = 0, w = 0):
/// two rules against the stalls of run masked_seed1f and of the masked card, where a greedy
/// policy in a static world decides the same again until the time limit.
/// - The stop pair is taken only when no other pair is allowed: standing still never explores.
/// - A choice that is replaced (masked, or the forbidden stop) keeps the previous turn when that
///   was a turn (not the stop pair's angular) and some speed with it is allowed: the allowed pair
///   (i, previous_angular) with the largest Q1[i]. Without it the best allowed sum swings between
///   a left and a right turn on the spot (measured, seed1d's weights on held-out world 900004:
///   the last 1350 of 1500 decisions in one spot, the heading within 2.10-2.30 rad, the turn's
///   direction reversed 363 times), where a robot that keeps turning one way finds a way out.
/// Otherwise the best allowed pair as above.
ActionChoice selectAction(const std::vector<float>& q1, const std::vector<float>& q2,
                          int previous_angular, double beta,
                          const std::vector<std::uint8_t>& allowed, int stop_linear,
                          int stop_angular, bool anti_stall = false);

}  // namespace lidar_active_slam::policy
