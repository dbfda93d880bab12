#pragma once

#include <cstddef>
#include <vector>

namespace lidar_active_slam::learning {

/// A binary tree of priorities whose inner nodes hold the sums of their children, so that a
/// transition can be drawn with probability p_k / sum_i p_i (eq. 8, with p_k already raised to the
/// power a) in O(log N), and a priority changed in O(log N). Sums are kept in double precision.
class SumTree {
 public:
  /// Throws std::invalid_argument for a capacity of 0.
  explicit SumTree(std::size_t capacity);

  std::size_t capacity() const { return capacity_; }
  /// Sets leaf `index` to `priority` (>= 0, finite; throws std::invalid_argument otherwise).
  void set(std::size_t index, double priority);
  double get(std::size_t index) const { return nodes_[leaves_ + index]; }
  double total() const { return nodes_[1]; }
  /// The largest priority ever set (the running maximum new transitions get).
  double maxPriority() const { return max_priority_; }
  /// The leaf where the running sum of leaves 0..k first exceeds `prefix`: the k with
  /// sum_{i<k} p_i <= prefix < sum_{i<=k} p_i. A prefix outside [0, total) is clamped, and the
  /// result is always a leaf with a positive priority while total() > 0.
  std::size_t find(double prefix) const;
  /// The smallest positive priority, or 0 when the tree is empty.
  double minPositive() const;

 private:
  std::size_t capacity_;
  std::size_t leaves_;  // a power of two >= capacity; leaf i is node leaves_ + i
  std::vector<double> nodes_;
  std::vector<double> min_nodes_;  // the same tree over min (0 leaves count as +inf)
  double max_priority_ = 0.0;
};

}  // namespace lidar_active_slam::learning
