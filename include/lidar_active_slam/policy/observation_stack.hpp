#pragma once

#include <string>
#include <vector>

#include "lidar_active_slam/nn/model_card.hpp"
#include "lidar_active_slam/nn/tensor.hpp"

namespace lidar_active_slam::policy {

/// A row-major single-channel image (a depth image in metres or a local map in [0, 1]).
struct Frame {
  int height = 0;
  int width = 0;
  std::vector<float> values;
};

/// The network input of one modality: the last `channels` frames (newest in channel 0),
/// normalised as the model card says (x / divide_by, clamped; NaN and inf -> non_finite) and,
/// for a frame larger than the card's input by a whole factor, block-averaged down to it
/// (the compact card's 64 x 64 map from the 256 x 256 one). Until `channels` frames have arrived
/// the oldest one fills the missing channels, so the first decision needs only one frame.
class FrameStack {
 public:
  FrameStack(const nn::InputSpec& spec, std::string name);

  /// Throws std::invalid_argument naming the sizes when the frame cannot become an input.
  /// Allocates nothing once the stack has been filled: the oldest frame's buffer is reused.
  void push(const Frame& frame);
  void clear() { count_ = 0; }
  bool empty() const { return count_ == 0; }
  /// (channels, height, width) as the network wants it; empty() must be false.
  const nn::Tensor& tensor();

 private:
  nn::InputSpec spec_;
  std::string name_;
  std::vector<std::vector<float>> slots_;  // normalised, at the card's size; a ring of channels
  int newest_ = 0;                         // slot of the newest frame
  int count_ = 0;                          // frames held, <= channels
  std::vector<float> sums_;                // the running block sums of one output row
  std::vector<float> tops_;                // the running block maxima ("any_occupied" pooling)
  nn::Tensor tensor_;
};

/// The two stacks of the paper (section III-B): 3 depth images and 3 local maps.
class ObservationStack {
 public:
  explicit ObservationStack(const nn::ModelCard& card)
      : depth(card.depth_input, "depth image"), map(card.map_input, "local map") {}
  bool ready() const { return !depth.empty() && !map.empty(); }
  void clear() {
    depth.clear();
    map.clear();
  }

  FrameStack depth;
  FrameStack map;
};

}  // namespace lidar_active_slam::policy
