#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "lidar_active_slam/learning/sum_tree.hpp"

namespace lidar_active_slam::learning {

/// Sequence number of one stored observation frame (a depth image and a local map of one step).
using FrameId = std::uint64_t;
/// The frames of one stacked observation, newest first (channel order of policy::FrameStack).
using StackIds = std::array<FrameId, 3>;

/// The sizes of one frame of each modality, at the model card's input size, and the value range
/// the card's normalisation clamps them to (what 0 and 255 of the uint8 storage mean). Maps are
/// stored on a linear scale, depth on a square-root one (fine near the robot, coarse far away).
struct FrameShape {
  int depth_height = 16;
  int depth_width = 256;
  int map_height = 64;
  int map_width = 64;
  float depth_min = 0.0F;
  float depth_max = 1.0F;
  float map_min = 0.0F;
  float map_max = 1.0F;
  std::size_t depthSize() const { return static_cast<std::size_t>(depth_height) * depth_width; }
  std::size_t mapSize() const { return static_cast<std::size_t>(map_height) * map_width; }
};

/// One n-step transition as the replay buffer keeps it: frames by id, never by copy, so a frame
/// shared by consecutive stacks (and by s_t of one transition and s_{t+n} of another) is stored
/// once.
struct Transition {
  StackIds state{};
  StackIds next_state{};
  std::uint8_t linear_action = 0;
  std::uint8_t angular_action = 0;
  float reward = 0.0F;         ///< sum_{k<n} gamma^k r_{t+k}
  float discount = 0.0F;       ///< gamma^n of the bootstrap, 0 when the episode terminated
  bool demonstration = false;  ///< labelled by the teacher (the large-margin loss applies)
  /// The teacher's action in s_t when labelled: the action taken for its own demonstrations, its
  /// advice for a step the agent took (teacher_labels, DAgger).
  std::uint8_t expert_linear = 0;
  std::uint8_t expert_angular = 0;
};

/// A sampled batch with its stacks decoded to float, laid out [batch, 3, h, w] per modality.
struct ReplayBatch {
  std::vector<std::size_t> indices;
  std::vector<float> weights;  ///< importance weights (N P(k))^-b / max over the batch
  std::vector<float> depth, map, next_depth, next_map;
  std::vector<int> linear_action, angular_action;
  std::vector<float> reward, discount;
  std::vector<std::uint8_t> demonstration;
  std::vector<int> expert_linear, expert_angular;  ///< the teacher's action where labelled
  std::size_t size() const { return indices.size(); }
};

/// Prioritised experience replay (eq. 8): P(k) = p_k^a / sum_i p_i^a with a sum tree,
/// stratified sampling (one draw in each of `batch` equal slices of the total), new transitions at
/// the running maximum priority, priorities |delta| + e, importance weights (N P(k))^-b normalised
/// by the batch maximum. Frames live in a ring of uint8 planes (1/4 of fp32) indexed by FrameId;
/// the ring is a little longer than the transition ring so the frames of the oldest live
/// transition are still there. Single-threaded: the trainer serialises access.
class PrioritisedReplay {
 public:
  /// Throws std::invalid_argument for a capacity of 0, a bad a or e.
  PrioritisedReplay(const FrameShape& shape, std::size_t capacity, double alpha, double epsilon);

  /// Stores one step's frames (values in the shape's ranges, at its sizes); returns their id.
  FrameId addFrames(const float* depth, const float* map);
  /// Stores a transition at the running maximum priority (1 for the first one).
  void add(const Transition& transition);
  /// Draws `batch` transitions (stratified) and decodes them; throws std::logic_error when empty.
  ReplayBatch sample(std::size_t batch, double beta, std::mt19937_64& rng) const;
  /// p_k = (|delta_k| + e)^a for the sampled indices.
  void updatePriorities(const std::vector<std::size_t>& indices, const std::vector<float>& delta);

  /// Decodes one stack into [3, h, w] planes per modality.
  void decode(const StackIds& ids, float* depth, float* map) const;
  bool holds(FrameId id) const { return id < next_frame_ && next_frame_ - id <= frame_capacity_; }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t frameCapacity() const { return frame_capacity_; }
  const Transition& at(std::size_t index) const { return transitions_.at(index); }
  double priority(std::size_t index) const { return tree_.get(index); }
  const SumTree& tree() const { return tree_; }
  const FrameShape& shape() const { return shape_; }
  /// Bytes of frame and transition storage.
  std::size_t bytes() const;

 private:
  bool live(const Transition& t) const;

  FrameShape shape_;
  std::size_t capacity_;
  double alpha_;
  double epsilon_;
  std::size_t frame_capacity_;
  std::array<float, 256> depth_values_{};  ///< the depth value of each uint8 code
  std::vector<std::uint8_t> depth_frames_;
  std::vector<std::uint8_t> map_frames_;
  FrameId next_frame_ = 0;
  std::vector<Transition> transitions_;
  std::size_t next_ = 0;
  std::size_t size_ = 0;
  double max_priority_ = 1.0;  // of p^a; new transitions get it
  SumTree tree_;
};

/// The frame ids of one environment's observation stack, newest first; until three frames have
/// arrived the oldest fills the missing places (as policy::FrameStack does).
class FrameIdStack {
 public:
  void clear() { count_ = 0; }
  void push(FrameId id);
  bool empty() const { return count_ == 0; }
  const StackIds& ids() const { return ids_; }

 private:
  StackIds ids_{};
  int count_ = 0;
};

/// Turns one environment's 1-step experience into n-step transitions (sum_{k<n} gamma^k r_{t+k},
/// bootstrap gamma^n Q(s_{t+n})); at the end of an episode the remaining shorter ones are flushed,
/// with discount 0 when it terminated (success or collision) and gamma^m when it was cut off.
class NStepAccumulator {
 public:
  /// Throws std::invalid_argument for n < 1 or gamma outside [0, 1].
  NStepAccumulator(int n, double gamma);

  /// Adds the step s_t -> s_{t+1}; returns the transitions that became complete. `demonstration`:
  /// the teacher took the step (its action is the label); `expert` (linear, angular), when not
  /// {-1, -1}: the teacher's advice for a step someone else took (the step is labelled with it).
  std::vector<Transition> push(const StackIds& state, int linear_action, int angular_action,
                               double reward, const StackIds& next_state, bool terminal,
                               bool episode_end, bool demonstration = false,
                               std::pair<int, int> expert = {-1, -1});
  void clear() { window_.clear(); }

 private:
  struct Step {
    StackIds state;
    int linear_action;
    int angular_action;
    double reward;
    bool demonstration;
    int expert_linear;
    int expert_angular;
  };
  Transition make(std::size_t first, const StackIds& next_state, bool terminal) const;

  int n_;
  double gamma_;
  std::vector<Step> window_;
};

}  // namespace lidar_active_slam::learning
