#include "lidar_active_slam/learning/sum_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lidar_active_slam::learning {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

SumTree::SumTree(std::size_t capacity) : capacity_(capacity), leaves_(1) {
  if (capacity == 0) throw std::invalid_argument("sum tree capacity must be positive");
  while (leaves_ < capacity) leaves_ *= 2;
  nodes_.assign(2 * leaves_, 0.0);
  min_nodes_.assign(2 * leaves_, kInf);
}

void SumTree::set(std::size_t index, double priority) {
  if (index >= capacity_) {
    throw std::invalid_argument("sum tree index " + std::to_string(index) + " >= capacity " +
                                std::to_string(capacity_));
  }
  if (!std::isfinite(priority) || priority < 0.0) {
    throw std::invalid_argument("sum tree priority must be finite and >= 0, got " +
                                std::to_string(priority));
  }
  std::size_t node = leaves_ + index;
  nodes_[node] = priority;
  min_nodes_[node] = priority > 0.0 ? priority : kInf;
  max_priority_ = std::max(max_priority_, priority);
  for (node /= 2; node >= 1; node /= 2) {
    nodes_[node] = nodes_[2 * node] + nodes_[2 * node + 1];
    min_nodes_[node] = std::min(min_nodes_[2 * node], min_nodes_[2 * node + 1]);
  }
}

std::size_t SumTree::find(double prefix) const {
  if (!(total() > 0.0)) throw std::logic_error("sum tree is empty");
  prefix = std::clamp(prefix, 0.0, total());
  std::size_t node = 1;
  while (node < leaves_) {
    const std::size_t left = 2 * node;
    // Go right when the prefix passes the left sum, or when rounding left the left side empty.
    if (prefix >= nodes_[left] && nodes_[left + 1] > 0.0) {
      prefix -= nodes_[left];
      node = left + 1;
    } else if (nodes_[left] > 0.0) {
      node = left;
    } else {
      node = left + 1;
    }
  }
  return node - leaves_;
}

double SumTree::minPositive() const { return min_nodes_[1] == kInf ? 0.0 : min_nodes_[1]; }

}  // namespace lidar_active_slam::learning
