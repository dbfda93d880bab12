#include "lidar_active_slam/nn/model_card.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::nn {

namespace {

// Every failure names the source and the key path so that a card author finds the line.
class CardReader {
 public:
  explicit CardReader(std::string source) : source_(std::move(source)) {}

  std::invalid_argument error(const std::string& key, const std::string& what) const {
    return std::invalid_argument(source_ + ": " + key + ": " + what);
  }

  YAML::Node child(const YAML::Node& node, const std::string& key, const std::string& path) const {
    // operator[] on a scalar or a list throws YAML::BadSubscript, which would escape the card's
    // std::invalid_argument contract (found by fuzzing: "actions: 5").
    if (!node.IsMap()) throw error(path + key, "missing: its parent entry is not a map");
    const YAML::Node value = node[key];
    if (!value) throw error(path + key, "missing");
    return value;
  }

  template <typename T>
  T scalar(const YAML::Node& node, const std::string& path, const char* type) const {
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      throw error(path, std::string("is not ") + type);
    }
  }

  std::vector<int> ints(const YAML::Node& node, const std::string& path, std::size_t n) const {
    if (!node.IsSequence() || node.size() != n) {
      throw error(path, "must be a list of " + std::to_string(n) + " integers");
    }
    std::vector<int> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(scalar<int>(node[i], path, "an integer"));
    return out;
  }

  std::vector<double> numbers(const YAML::Node& node, const std::string& path) const {
    if (!node.IsSequence() || node.size() == 0) throw error(path, "must be a non-empty list");
    std::vector<double> out;
    for (std::size_t i = 0; i < node.size(); ++i) {
      out.push_back(scalar<double>(node[i], path + "[" + std::to_string(i) + "]", "a number"));
    }
    return out;
  }

  InputSpec input(const YAML::Node& node, const std::string& path) const {
    InputSpec spec;
    const std::vector<int> shape = ints(child(node, "shape", path), path + "shape", 3);
    spec.channels = shape[0];
    spec.height = shape[1];
    spec.width = shape[2];
    spec.encoding = scalar<std::string>(child(node, "encoding", path), path + "encoding", "text");
    const std::string npath = path + "normalisation.";
    const YAML::Node norm = child(node, "normalisation", path);
    InputNormalisation& n = spec.normalisation;
    n.divide_by = scalar<double>(child(norm, "divide_by", npath), npath + "divide_by", "a number");
    n.clamp_min = scalar<double>(child(norm, "clamp_min", npath), npath + "clamp_min", "a number");
    n.clamp_max = scalar<double>(child(norm, "clamp_max", npath), npath + "clamp_max", "a number");
    n.non_finite =
        scalar<double>(child(norm, "non_finite", npath), npath + "non_finite", "a number");
    if (node["pooling"]) {
      spec.pooling = scalar<std::string>(node["pooling"], path + "pooling", "text");
      if (spec.pooling != "mean" && spec.pooling != "any_occupied") {
        throw error(path + "pooling", "'" + spec.pooling + "' is not one of mean, any_occupied");
      }
    }
    if (node["guide"]) {
      spec.guide = scalar<std::string>(node["guide"], path + "guide", "text");
      if (spec.guide != "frontier_path" && spec.guide != "frontier_bearing") {
        throw error(path + "guide",
                    "'" + spec.guide + "' is not one of frontier_path, frontier_bearing");
      }
    }
    return spec;
  }

  std::vector<LayerSpec> layers(const YAML::Node& node, const std::string& path) const {
    if (!node.IsSequence() || node.size() == 0) throw error(path, "must be a non-empty layer list");
    std::vector<LayerSpec> out;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string lpath = path + "[" + std::to_string(i) + "].";
      const YAML::Node layer = node[i];
      LayerSpec spec;
      spec.type = scalar<std::string>(child(layer, "type", lpath), lpath + "type", "text");
      if (spec.type == "relu") {
        out.push_back(spec);
        continue;
      }
      if (spec.type != "conv2d" && spec.type != "linear" && spec.type != "noisy_linear") {
        throw error(lpath + "type",
                    "'" + spec.type + "' is not one of conv2d, linear, noisy_linear, relu");
      }
      spec.out = scalar<int>(child(layer, "out", lpath), lpath + "out", "an integer");
      if (spec.type == "conv2d") {
        const auto kernel = ints(child(layer, "kernel", lpath), lpath + "kernel", 2);
        const auto stride = ints(child(layer, "stride", lpath), lpath + "stride", 2);
        std::vector<int> pad = {0, 0};
        if (layer["padding"]) pad = ints(layer["padding"], lpath + "padding", 2);
        spec.kernel_h = kernel[0];
        spec.kernel_w = kernel[1];
        spec.stride_h = stride[0];
        spec.stride_w = stride[1];
        spec.pad_h = pad[0];
        spec.pad_w = pad[1];
      }
      out.push_back(spec);
    }
    return out;
  }

 private:
  std::string source_;
};

}  // namespace

ModelCard ModelCard::fromFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument("cannot read model card " + path + ": " + error.what());
  }
  return fromYaml(YAML::Dump(root), path);
}

ModelCard ModelCard::fromYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument(source + ": not YAML: " + error.what());
  }
  if (!root.IsMap()) throw std::invalid_argument(source + ": a model card must be a YAML map");
  const CardReader r(source);
  ModelCard card;
  card.name = r.scalar<std::string>(r.child(root, "name", ""), "name", "text");
  card.architecture =
      r.scalar<std::string>(r.child(root, "architecture", ""), "architecture", "text");
  if (root["weights"]) card.weights = r.scalar<std::string>(root["weights"], "weights", "text");
  if (card.architecture != "rnd_feature_net" || root["noisy_sigma0"]) {
    card.noisy_sigma0 =
        r.scalar<double>(r.child(root, "noisy_sigma0", ""), "noisy_sigma0", "a number");
  }
  const YAML::Node inputs = r.child(root, "inputs", "");
  card.depth_input = r.input(r.child(inputs, "depth", "inputs."), "inputs.depth.");
  const YAML::Node branches = r.child(root, "branches", "");
  card.depth_branch = r.layers(r.child(branches, "depth", "branches."), "branches.depth");
  if (card.isFeatureNet()) {
    // The RND feature net (eq. 6): the depth input and its layer list, nothing else.
    const std::string why = card.validate();
    if (!why.empty()) throw std::invalid_argument(source + ": " + why);
    return card;
  }
  card.map_input = r.input(r.child(inputs, "map", "inputs."), "inputs.map.");
  card.map_branch = r.layers(r.child(branches, "map", "branches."), "branches.map");
  const YAML::Node streams = r.child(root, "streams", "");
  card.value_stream = r.layers(r.child(streams, "value", "streams."), "streams.value");
  card.linear_advantage_stream =
      r.layers(r.child(streams, "linear_advantage", "streams."), "streams.linear_advantage");
  card.angular_advantage_stream =
      r.layers(r.child(streams, "angular_advantage", "streams."), "streams.angular_advantage");
  const YAML::Node actions = r.child(root, "actions", "");
  card.linear_actions = r.numbers(r.child(actions, "linear", "actions."), "actions.linear");
  card.angular_actions = r.numbers(r.child(actions, "angular", "actions."), "actions.angular");
  if (root["action_mask"]) {
    card.action_mask = r.scalar<bool>(root["action_mask"], "action_mask", "true or false");
  }
  if (root["anti_stall"]) {
    card.anti_stall = r.scalar<bool>(root["anti_stall"], "anti_stall", "true or false");
  }
  const std::string why = card.validate();
  if (!why.empty()) throw std::invalid_argument(source + ": " + why);
  return card;
}

std::string ModelCard::validate() const {
  if (name.empty()) return "name is empty";
  if (architecture != "dual_branch_d3qn" && architecture != "rnd_feature_net") {
    return "architecture = '" + architecture +
           "': only dual_branch_d3qn and rnd_feature_net are known";
  }
  if (!std::isfinite(noisy_sigma0) || noisy_sigma0 < 0.0) {
    return common::badValue("noisy_sigma0", noisy_sigma0, "must be >= 0");
  }
  std::vector<std::pair<const char*, const InputSpec*>> inputs = {{"depth", &depth_input}};
  if (!isFeatureNet()) inputs.emplace_back("map", &map_input);
  for (const auto& [label, in] : inputs) {
    if (in->channels <= 0 || in->height <= 0 || in->width <= 0) {
      return std::string("inputs.") + label + ".shape must be positive";
    }
    const InputNormalisation& n = in->normalisation;
    if (!std::isfinite(n.divide_by) || n.divide_by <= 0.0) {
      const std::string field = std::string("inputs.") + label + ".normalisation.divide_by";
      return common::badValue(field.c_str(), n.divide_by, "must be > 0");
    }
    if (!(n.clamp_min < n.clamp_max)) {
      return std::string("inputs.") + label + ".normalisation: clamp_min must be < clamp_max";
    }
  }
  if (!depth_input.guide.empty()) {
    if (isFeatureNet() || depth_input.guide != "frontier_bearing") {
      return "inputs.depth.guide: the depth input of a Q network takes frontier_bearing only";
    }
    if (depth_input.normalisation.clamp_min > kGuidePathValue) {
      return "inputs.depth.guide is frontier_bearing: the normalisation must keep the bearing's "
             "-1 (clamp_min <= -1)";
    }
  }
  if (!isFeatureNet() && !map_input.guide.empty()) {
    const InputNormalisation& n = map_input.normalisation;
    if (map_input.guide != "frontier_path") {
      return "inputs.map.guide: the map input takes frontier_path only";
    }
    if (n.divide_by != 1.0 || n.clamp_min > kGuidePathValue) {
      return "inputs.map.guide is " + map_input.guide +
             ": the normalisation must keep the path's -1 (divide_by 1, clamp_min <= -1)";
    }
  }
  if (isFeatureNet()) return "";
  if (linear_actions.size() > 255 || angular_actions.size() > 255) {
    return "an action table has more than 255 entries";
  }
  for (const double v : linear_actions) {
    if (!std::isfinite(v) || v < 0.0) return "actions.linear holds " + std::to_string(v);
  }
  for (const double w : angular_actions) {
    if (!std::isfinite(w)) return "actions.angular holds a non-finite value";
  }
  if (anti_stall) {
    // The stop pair (slowest linear, smallest turn) must stand still for the key to mean it.
    double slowest = std::numeric_limits<double>::infinity();
    double smallest = std::numeric_limits<double>::infinity();
    for (const double v : linear_actions) slowest = std::min(slowest, std::abs(v));
    for (const double w : angular_actions) smallest = std::min(smallest, std::abs(w));
    if (!(slowest < 1e-3) || !(smallest < 1e-3)) {
      return "anti_stall is true but the slowest action (" + std::to_string(slowest) + " m/s, " +
             std::to_string(smallest) + " rad/s) does not stand still";
    }
  }
  return "";
}

std::string cardDirectory(const std::string& card_path) {
  const std::size_t slash = card_path.find_last_of('/');
  return slash == std::string::npos ? "." : card_path.substr(0, slash);
}

}  // namespace lidar_active_slam::nn
