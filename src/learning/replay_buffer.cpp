#include "lidar_active_slam/learning/replay_buffer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lidar_active_slam::learning {

namespace {

std::uint8_t quantise(float x, float lo, float hi) {
  const float t = (x - lo) / (hi - lo);
  if (!(t > 0.0F)) return 0;  // also NaN
  if (t >= 1.0F) return 255;
  return static_cast<std::uint8_t>(std::lround(t * 255.0F));
}

// Depth on a square-root scale: code c means t = (c / 255)^2 of the range, so the step is
// 2 sqrt(t) / 255 (of the compact card's 80 m: 5 cm at 0.5 m, 10 cm at 2 m, 0.6 m at 80 m) where
// the linear code's 0.31 m everywhere hid how near an obstacle is.
std::uint8_t quantiseSqrt(float x, float lo, float hi) {
  const float t = (x - lo) / (hi - lo);
  if (!(t > 0.0F)) return 0;  // also NaN
  if (t >= 1.0F) return 255;
  return static_cast<std::uint8_t>(std::lround(std::sqrt(t) * 255.0F));
}

// With a negative depth_min (a card's bearing guide: its marks are the normalised -1 and no
// range is below 0), code 0 is depth_min and codes 1-255 the square-root scale over [0, max].
std::uint8_t quantiseDepth(float x, float lo, float hi) {
  if (!(lo < 0.0F)) return quantiseSqrt(x, lo, hi);
  if (!(x >= 0.0F)) return x < 0.5F * lo ? 0 : 1;  // NaN too: 1, as it is 0 on the plain scale
  const float t = x / hi;
  if (t >= 1.0F) return 255;
  return static_cast<std::uint8_t>(1 + std::lround(std::sqrt(t) * 254.0F));
}

}  // namespace

PrioritisedReplay::PrioritisedReplay(const FrameShape& shape, std::size_t capacity, double alpha,
                                     double epsilon)
    : shape_(shape),
      capacity_(capacity),
      alpha_(alpha),
      epsilon_(epsilon),
      // Each step adds one frame, each episode one more than it adds transitions: 1/16 spare
      // plus a fixed margin keeps the frames of the oldest transition alive.
      frame_capacity_(capacity + capacity / 16 + 1024),
      tree_(capacity == 0 ? 1 : capacity) {
  if (capacity == 0) throw std::invalid_argument("replay capacity must be positive");
  if (!(alpha >= 0.0 && alpha <= 1.0)) {
    throw std::invalid_argument("replay priority exponent a = " + std::to_string(alpha) +
                                ": must be in [0, 1]");
  }
  if (!(epsilon > 0.0)) {
    throw std::invalid_argument("replay priority offset e = " + std::to_string(epsilon) +
                                ": must be > 0");
  }
  if (shape.depthSize() == 0 || shape.mapSize() == 0 || !(shape.depth_max > shape.depth_min) ||
      !(shape.map_max > shape.map_min)) {
    throw std::invalid_argument("replay frame shape is empty or has an empty value range");
  }
  for (int c = 0; c < 256; ++c) {
    if (shape.depth_min < 0.0F) {
      const float t = static_cast<float>(c - 1) / 254.0F;
      depth_values_[static_cast<std::size_t>(c)] =
          c == 0 ? shape.depth_min : shape.depth_max * t * t;
      continue;
    }
    const float t = static_cast<float>(c) / 255.0F;
    depth_values_[static_cast<std::size_t>(c)] =
        shape.depth_min + (shape.depth_max - shape.depth_min) * t * t;
  }
  depth_frames_.resize(frame_capacity_ * shape.depthSize());
  map_frames_.resize(frame_capacity_ * shape.mapSize());
  transitions_.resize(capacity);
}

FrameId PrioritisedReplay::addFrames(const float* depth, const float* map) {
  const std::size_t slot = next_frame_ % frame_capacity_;
  std::uint8_t* d = depth_frames_.data() + slot * shape_.depthSize();
  for (std::size_t i = 0; i < shape_.depthSize(); ++i) {
    d[i] = quantiseDepth(depth[i], shape_.depth_min, shape_.depth_max);
  }
  std::uint8_t* m = map_frames_.data() + slot * shape_.mapSize();
  for (std::size_t i = 0; i < shape_.mapSize(); ++i) {
    m[i] = quantise(map[i], shape_.map_min, shape_.map_max);
  }
  return next_frame_++;
}

bool PrioritisedReplay::live(const Transition& t) const {
  for (FrameId id : t.state) {
    if (!holds(id)) return false;
  }
  for (FrameId id : t.next_state) {
    if (!holds(id)) return false;
  }
  return true;
}

void PrioritisedReplay::add(const Transition& transition) {
  if (!live(transition)) {
    throw std::invalid_argument("replay transition names a frame that is not stored");
  }
  transitions_[next_] = transition;
  tree_.set(next_, max_priority_);
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

void PrioritisedReplay::decode(const StackIds& ids, float* depth, float* map) const {
  const float ms = (shape_.map_max - shape_.map_min) / 255.0F;
  for (std::size_t c = 0; c < ids.size(); ++c) {
    if (!holds(ids[c])) throw std::logic_error("replay frame " + std::to_string(ids[c]) + " gone");
    const std::size_t slot = ids[c] % frame_capacity_;
    const std::uint8_t* d = depth_frames_.data() + slot * shape_.depthSize();
    float* dout = depth + c * shape_.depthSize();
    for (std::size_t i = 0; i < shape_.depthSize(); ++i) dout[i] = depth_values_[d[i]];
    const std::uint8_t* m = map_frames_.data() + slot * shape_.mapSize();
    float* mout = map + c * shape_.mapSize();
    for (std::size_t i = 0; i < shape_.mapSize(); ++i) mout[i] = shape_.map_min + ms * m[i];
  }
}

ReplayBatch PrioritisedReplay::sample(std::size_t batch, double beta, std::mt19937_64& rng) const {
  if (size_ == 0 || !(tree_.total() > 0.0)) throw std::logic_error("replay buffer is empty");
  ReplayBatch out;
  const std::size_t ds = 3 * shape_.depthSize();
  const std::size_t ms = 3 * shape_.mapSize();
  out.indices.resize(batch);
  out.weights.resize(batch);
  out.depth.resize(batch * ds);
  out.next_depth.resize(batch * ds);
  out.map.resize(batch * ms);
  out.next_map.resize(batch * ms);
  out.linear_action.resize(batch);
  out.angular_action.resize(batch);
  out.reward.resize(batch);
  out.discount.resize(batch);
  out.demonstration.resize(batch);
  out.expert_linear.resize(batch);
  out.expert_angular.resize(batch);
  const double total = tree_.total();
  const double slice = total / static_cast<double>(batch);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double max_weight = 0.0;
  for (std::size_t b = 0; b < batch; ++b) {
    std::size_t index = tree_.find((static_cast<double>(b) + uniform(rng)) * slice);
    // A transition whose frames were overwritten (only ever the very oldest) is not used: draw
    // again anywhere.
    for (int tries = 0; !live(transitions_[index]) && tries < 64; ++tries) {
      index = tree_.find(uniform(rng) * total);
    }
    if (!live(transitions_[index])) throw std::logic_error("replay holds no live transition");
    const Transition& t = transitions_[index];
    const double p = tree_.get(index) / total;
    const double w = std::pow(static_cast<double>(size_) * p, -beta);
    max_weight = std::max(max_weight, w);
    out.indices[b] = index;
    out.weights[b] = static_cast<float>(w);
    decode(t.state, out.depth.data() + b * ds, out.map.data() + b * ms);
    decode(t.next_state, out.next_depth.data() + b * ds, out.next_map.data() + b * ms);
    out.linear_action[b] = t.linear_action;
    out.angular_action[b] = t.angular_action;
    out.reward[b] = t.reward;
    out.discount[b] = t.discount;
    out.demonstration[b] = t.demonstration ? 1 : 0;
    out.expert_linear[b] = t.expert_linear;
    out.expert_angular[b] = t.expert_angular;
  }
  for (float& w : out.weights) w = static_cast<float>(w / max_weight);
  return out;
}

void PrioritisedReplay::updatePriorities(const std::vector<std::size_t>& indices,
                                         const std::vector<float>& delta) {
  if (indices.size() != delta.size()) {
    throw std::invalid_argument("replay priority update: " + std::to_string(indices.size()) +
                                " indices but " + std::to_string(delta.size()) + " errors");
  }
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const double d = std::isfinite(delta[i]) ? std::fabs(delta[i]) : 0.0;
    const double p = std::pow(d + epsilon_, alpha_);
    max_priority_ = std::max(max_priority_, p);
    tree_.set(indices[i], p);
  }
}

std::size_t PrioritisedReplay::bytes() const {
  return depth_frames_.size() + map_frames_.size() + transitions_.size() * sizeof(Transition) +
         2 * 2 * tree_.capacity() * sizeof(double);
}

void FrameIdStack::push(FrameId id) {
  if (count_ == 0) {
    ids_.fill(id);
  } else {
    for (std::size_t c = ids_.size() - 1; c > 0; --c) ids_[c] = ids_[c - 1];
    ids_[0] = id;
  }
  count_ = std::min<int>(count_ + 1, static_cast<int>(ids_.size()));
}

NStepAccumulator::NStepAccumulator(int n, double gamma) : n_(n), gamma_(gamma) {
  if (n < 1) throw std::invalid_argument("n-step length " + std::to_string(n) + ": must be >= 1");
  if (!(gamma >= 0.0 && gamma <= 1.0)) {
    throw std::invalid_argument("discount gamma = " + std::to_string(gamma) +
                                ": must be in [0, 1]");
  }
}

Transition NStepAccumulator::make(std::size_t first, const StackIds& next_state,
                                  bool terminal) const {
  Transition t;
  const Step& s = window_[first];
  t.state = s.state;
  t.next_state = next_state;
  t.linear_action = static_cast<std::uint8_t>(s.linear_action);
  t.angular_action = static_cast<std::uint8_t>(s.angular_action);
  t.demonstration = s.demonstration;
  t.expert_linear = static_cast<std::uint8_t>(s.expert_linear);
  t.expert_angular = static_cast<std::uint8_t>(s.expert_angular);
  double ret = 0.0;
  double g = 1.0;
  for (std::size_t k = first; k < window_.size(); ++k) {
    ret += g * window_[k].reward;
    g *= gamma_;
  }
  t.reward = static_cast<float>(ret);
  t.discount = terminal ? 0.0F : static_cast<float>(g);
  return t;
}

std::vector<Transition> NStepAccumulator::push(const StackIds& state, int linear_action,
                                               int angular_action, double reward,
                                               const StackIds& next_state, bool terminal,
                                               bool episode_end, bool demonstration,
                                               std::pair<int, int> expert) {
  const auto valid = [](int a) { return a >= 0 && a <= 255; };
  if (!valid(linear_action) || !valid(angular_action)) {
    throw std::invalid_argument("action index out of range");
  }
  const bool advised = expert.first != -1 || expert.second != -1;
  if (advised && (!valid(expert.first) || !valid(expert.second))) {
    throw std::invalid_argument("expert action index out of range");
  }
  if (!advised) expert = demonstration ? std::pair{linear_action, angular_action} : std::pair{0, 0};
  window_.push_back({state, linear_action, angular_action, reward, demonstration || advised,
                     expert.first, expert.second});
  std::vector<Transition> out;
  if (terminal || episode_end) {
    for (std::size_t i = 0; i < window_.size(); ++i) out.push_back(make(i, next_state, terminal));
    window_.clear();
  } else if (window_.size() == static_cast<std::size_t>(n_)) {
    out.push_back(make(0, next_state, false));
    window_.erase(window_.begin());
  }
  return out;
}

}  // namespace lidar_active_slam::learning
