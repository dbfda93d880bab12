#pragma once

#include <string>
#include <vector>

namespace lidar_active_slam::nn {

/// One entry of a card's layer list.
struct LayerSpec {
  std::string type;  ///< conv2d | linear | noisy_linear | relu
  int out = 0;       ///< output channels (conv2d) or features (linear, noisy_linear)
  int kernel_h = 1;
  int kernel_w = 1;
  int stride_h = 1;
  int stride_w = 1;
  int pad_h = 0;
  int pad_w = 0;
};

/// x' = clamp(x / divide_by, clamp_min, clamp_max); NaN and inf become non_finite.
struct InputNormalisation {
  double divide_by = 1.0;
  double clamp_min = 0.0;
  double clamp_max = 1.0;
  double non_finite = 1.0;
};

/// One input of the network: a stack of `channels` images of height x width.
struct InputSpec {
  int channels = 3;
  int height = 0;
  int width = 0;
  std::string encoding;  ///< what the raw pixel values mean, in words
  InputNormalisation normalisation;
  /// How a frame larger than the input by a whole factor is pooled down (optional key
  /// `pooling`): "mean" (the default) or "any_occupied": a block holding a normalised value of
  /// at least 0.75 (an occupied cell of the local map) reads its maximum, any other the mean, so
  /// that one occupied 0.4 m cell (a table leg) shows in the compact card's 1.6 m cell.
  std::string pooling = "mean";
  /// What is drawn into every local map before it becomes an input (optional key `guide`, map
  /// input only): "" (nothing, the paper) or "frontier_path": the nearest-frontier explorer's
  /// path from the robot to its goal, at the value kGuidePathValue (-1) in every input cell it
  /// crosses (exploration/frontier_guide.hpp), so clamp_min must reach -1. On the depth input:
  /// "" or "frontier_bearing": the top row of the depth image reads -divide_by (normalised -1)
  /// in the columns towards the path's points 0.8-3 m ahead of the robot along it.
  std::string guide;
};

/// The value of a local-map cell on the guide path (below free 0; no map cell holds it).
constexpr float kGuidePathValue = -1.0F;

/// The YAML model card: architecture, input sizes and normalisation, action tables. The weights
/// file must match it tensor for tensor. Two architectures: `dual_branch_d3qn` (the Q network:
/// both inputs, both branches, three streams, both action tables) and `rnd_feature_net` (the
/// RND feature net of eq. 6: the depth input and one layer list, `branches.depth`).
struct ModelCard {
  std::string name;
  std::string architecture = "dual_branch_d3qn";
  bool isFeatureNet() const { return architecture == "rnd_feature_net"; }
  /// Whether an actor must run the frontier explorer beside the policy (a `guide` on an input).
  bool guided() const { return !map_input.guide.empty() || !depth_input.guide.empty(); }
  std::string weights;  ///< weights file name, relative to the card's folder
  double noisy_sigma0 = 0.5;
  InputSpec depth_input;
  InputSpec map_input;
  std::vector<LayerSpec> depth_branch;
  std::vector<LayerSpec> map_branch;
  std::vector<LayerSpec> value_stream;
  std::vector<LayerSpec> linear_advantage_stream;
  std::vector<LayerSpec> angular_advantage_stream;
  std::vector<double> linear_actions;   ///< m/s
  std::vector<double> angular_actions;  ///< rad/s
  /// Optional key `action_mask`: the model acts (and was trained) with the safety action mask
  /// (exploration/action_mask.hpp); every actor of this package applies it when true.
  bool action_mask = false;
  /// Optional key `anti_stall`: policy::selectAction's anti-stall rules (the stop pair, linear
  /// 0 m/s and turn 0 rad/s, only when no other action is allowed; a replaced choice keeps the
  /// previous turn). Only valid on a card whose slowest actions stand still.
  bool anti_stall = false;

  /// Throws std::invalid_argument naming the file and the bad key.
  static ModelCard fromFile(const std::string& path);
  static ModelCard fromYaml(const std::string& text, const std::string& source = "model card");
  /// Empty, or a sentence naming what is inconsistent (shapes are checked by the network).
  std::string validate() const;
};

/// The folder of a card file, to resolve its `weights` entry.
std::string cardDirectory(const std::string& card_path);

}  // namespace lidar_active_slam::nn
