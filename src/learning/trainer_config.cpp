#include "lidar_active_slam/learning/trainer_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::learning {

namespace {

// Every field by its YAML key, once: parsing and printing both walk this list.
template <typename Config, typename Visitor>
void visitFields(Config& c, Visitor&& v) {
  v("model_card", c.model_card);
  v("initial_weights", c.initial_weights);
  v("seed", c.seed);
  v("iterations", c.iterations);
  v("episode_steps", c.episode_steps);
  v("batch_size", c.batch_size);
  v("gamma", c.gamma);
  v("learning_rate", c.learning_rate);
  v("adam_beta1", c.adam_beta1);
  v("adam_beta2", c.adam_beta2);
  v("adam_epsilon", c.adam_epsilon);
  v("loss_alpha1", c.loss_alpha1);
  v("loss_alpha2", c.loss_alpha2);
  v("loss_alpha3", c.loss_alpha3);
  v("target_sync_updates", c.target_sync_updates);
  v("gradient_clip", c.gradient_clip);
  v("n_step", c.n_step);
  v("steps_per_update", c.steps_per_update);
  v("learning_starts", c.learning_starts);
  v("replay_capacity", c.replay_capacity);
  v("per_alpha", c.per_alpha);
  v("per_beta", c.per_beta);
  v("per_beta_final", c.per_beta_final);
  v("per_epsilon", c.per_epsilon);
  v("noisy_acting", c.noisy_acting);
  v("beta_consistency", c.beta_consistency);
  v("beta_start", c.beta_start);
  v("beta_end", c.beta_end);
  v("beta_iterations", c.beta_iterations);
  v("environments", c.environments);
  v("threads", c.threads);
  v("phase_updates", c.phase_updates);
  v("episodes_per_world", c.episodes_per_world);
  v("pedestrians", c.pedestrians);
  v("rnd", c.rnd);
  v("rnd_weight", c.rnd_weight);
  v("rnd_learning_rate", c.rnd_learning_rate);
  v("rnd_features", c.rnd_features);
  v("rnd_observation_clip", c.rnd_observation_clip);
  v("demonstration_steps", c.demonstration_steps);
  v("margin", c.margin);
  v("margin_weight", c.margin_weight);
  v("demonstration_priority_bonus", c.demonstration_priority_bonus);
  v("demonstration_episode_fraction", c.demonstration_episode_fraction);
  v("teacher_labels", c.teacher_labels);
  v("curriculum_world_sizes", c.curriculum_world_sizes);
  v("curriculum_until", c.curriculum_until);
  v("evaluation_interval", c.evaluation_interval);
  v("evaluation_episodes", c.evaluation_episodes);
  v("evaluation_seed", c.evaluation_seed);
  v("checkpoint_interval", c.checkpoint_interval);
  v("log_interval", c.log_interval);
}

template <typename T>
void emit(std::ostringstream& out, const T& value) {
  out << value;
}
void emit(std::ostringstream& out, bool value) { out << (value ? "true" : "false"); }
// A YAML double-quoted scalar: quotes, backslashes and control characters escaped (a path holding
// a quote was written back as text that did not load; found by fuzz_config_yaml).
void emit(std::ostringstream& out, const std::string& value) {
  static const char* kHex = "0123456789abcdef";
  out << '"';
  for (const char c : value) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out << '\\' << c;
    } else if (byte < 0x20 || byte == 0x7f) {
      out << "\\x" << kHex[byte >> 4] << kHex[byte & 0xf];
    } else {
      out << c;
    }
  }
  out << '"';
}
void emit(std::ostringstream& out, double value) {
  std::ostringstream s;
  s.precision(10);
  s << value;
  out << s.str();
}
template <typename T>
void emit(std::ostringstream& out, const std::vector<T>& values) {
  out << '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out << ", ";
    emit(out, values[i]);
  }
  out << ']';
}

// common::badValue for each numeric field type (a long does not convert to double silently).
std::string badValue(const char* field, double value, const char* rule) {
  return common::badValue(field, value, rule);
}
std::string badValue(const char* field, long value, const char* rule) {
  return common::badValue(field, static_cast<double>(value), rule);
}
std::string badValue(const char* field, int value, const char* rule) {
  return common::badValue(field, value, rule);
}

}  // namespace

std::string TrainerConfig::validate() const {
  if (model_card.empty()) return "model_card is empty: name a model card YAML";
  if (iterations < 1) return badValue("iterations", iterations, "must be >= 1");
  if (episode_steps < 1) return badValue("episode_steps", episode_steps, "must be >= 1");
  if (batch_size < 1) return badValue("batch_size", batch_size, "must be >= 1");
  if (!(gamma >= 0.0 && gamma <= 1.0)) return badValue("gamma", gamma, "must be in [0, 1]");
  if (!(learning_rate > 0.0)) return badValue("learning_rate", learning_rate, "must be > 0");
  if (!(adam_beta1 >= 0.0 && adam_beta1 < 1.0)) {
    return badValue("adam_beta1", adam_beta1, "must be in [0, 1)");
  }
  if (!(adam_beta2 >= 0.0 && adam_beta2 < 1.0)) {
    return badValue("adam_beta2", adam_beta2, "must be in [0, 1)");
  }
  if (!(adam_epsilon > 0.0)) return badValue("adam_epsilon", adam_epsilon, "must be > 0");
  if (!(loss_alpha1 >= 0.0)) return badValue("loss_alpha1", loss_alpha1, "must be >= 0");
  if (!(loss_alpha2 >= 0.0)) return badValue("loss_alpha2", loss_alpha2, "must be >= 0");
  if (!(loss_alpha3 >= 0.0)) return badValue("loss_alpha3", loss_alpha3, "must be >= 0");
  if (!(loss_alpha1 + loss_alpha2 > 0.0)) {
    return badValue("loss_alpha1 + loss_alpha2", loss_alpha1 + loss_alpha2, "must be > 0");
  }
  if (target_sync_updates < 1) {
    return badValue("target_sync_updates", target_sync_updates, "must be >= 1");
  }
  if (!(gradient_clip >= 0.0)) return badValue("gradient_clip", gradient_clip, "must be >= 0");
  if (n_step < 1 || n_step > 20) return badValue("n_step", n_step, "must be in [1, 20]");
  if (steps_per_update < 1) return badValue("steps_per_update", steps_per_update, "must be >= 1");
  if (learning_starts < batch_size) {
    return badValue("learning_starts", learning_starts, "must be >= batch_size");
  }
  if (replay_capacity < learning_starts) {
    return badValue("replay_capacity", replay_capacity, "must be >= learning_starts");
  }
  if (!(per_alpha >= 0.0 && per_alpha <= 1.0)) {
    return badValue("per_alpha", per_alpha, "must be in [0, 1]");
  }
  if (!(per_beta >= 0.0 && per_beta <= 1.0))
    return badValue("per_beta", per_beta, "must be in [0, 1]");
  if (!(per_beta_final >= 0.0 && per_beta_final <= 1.0)) {
    return badValue("per_beta_final", per_beta_final, "must be in [0, 1]");
  }
  if (!(per_epsilon > 0.0)) return badValue("per_epsilon", per_epsilon, "must be > 0");
  if (!(beta_start >= 0.0 && beta_start <= 1.0)) {
    return badValue("beta_start", beta_start, "must be in [0, 1]");
  }
  if (!(beta_end >= 0.0 && beta_end <= 1.0))
    return badValue("beta_end", beta_end, "must be in [0, 1]");
  if (beta_iterations < 1) return badValue("beta_iterations", beta_iterations, "must be >= 1");
  if (environments < 1 || environments > 64) {
    return badValue("environments", environments, "must be in [1, 64]");
  }
  if (threads != 1 && threads != 2) return badValue("threads", threads, "must be 1 or 2");
  if (phase_updates < 1 || phase_updates > 1000) {
    return badValue("phase_updates", phase_updates, "must be in [1, 1000]");
  }
  if (pedestrians < 0 || pedestrians > 20) {
    return badValue("pedestrians", pedestrians, "must be in [0, 20]");
  }
  if (episodes_per_world < 1) {
    return badValue("episodes_per_world", episodes_per_world, "must be >= 1");
  }
  if (!(rnd_weight >= 0.0)) return badValue("rnd_weight", rnd_weight, "must be >= 0");
  if (!(rnd_learning_rate > 0.0)) {
    return badValue("rnd_learning_rate", rnd_learning_rate, "must be > 0");
  }
  if (rnd_features < 1) return badValue("rnd_features", rnd_features, "must be >= 1");
  if (!(rnd_observation_clip > 0.0)) {
    return badValue("rnd_observation_clip", rnd_observation_clip, "must be > 0");
  }
  if (demonstration_steps < 0) {
    return badValue("demonstration_steps", demonstration_steps, "must be >= 0");
  }
  if (demonstration_steps > replay_capacity) {
    return badValue("demonstration_steps", demonstration_steps, "must be <= replay_capacity");
  }
  if (!(demonstration_episode_fraction >= 0.0 && demonstration_episode_fraction <= 1.0)) {
    return badValue("demonstration_episode_fraction", demonstration_episode_fraction,
                    "must be in [0, 1]");
  }
  if (!(margin >= 0.0)) return badValue("margin", margin, "must be >= 0");
  if (!(margin_weight >= 0.0)) return badValue("margin_weight", margin_weight, "must be >= 0");
  if (!(demonstration_priority_bonus >= 0.0)) {
    return badValue("demonstration_priority_bonus", demonstration_priority_bonus, "must be >= 0");
  }
  if (curriculum_world_sizes.empty())
    return "curriculum_world_sizes is empty: give one size at least";
  for (double s : curriculum_world_sizes) {
    if (!(s >= 15.0 && s <= 400.0)) {
      return badValue("curriculum_world_sizes[]", s, "must be in [15, 400] m (training worlds)");
    }
  }
  if (curriculum_until.size() + 1 != curriculum_world_sizes.size()) {
    return badValue("curriculum_until size", static_cast<double>(curriculum_until.size()),
                    "must be one less than curriculum_world_sizes (the last size runs to the end)");
  }
  for (std::size_t i = 0; i < curriculum_until.size(); ++i) {
    if (curriculum_until[i] < 1 || (i > 0 && curriculum_until[i] <= curriculum_until[i - 1])) {
      return badValue("curriculum_until[]", static_cast<double>(curriculum_until[i]),
                      "must rise strictly from >= 1");
    }
  }
  if (evaluation_interval < 1) {
    return badValue("evaluation_interval", evaluation_interval, "must be >= 1");
  }
  if (evaluation_episodes < 0) {
    return badValue("evaluation_episodes", evaluation_episodes, "must be >= 0");
  }
  if (checkpoint_interval < 1) {
    return badValue("checkpoint_interval", checkpoint_interval, "must be >= 1");
  }
  if (log_interval < 1) return badValue("log_interval", log_interval, "must be >= 1");
  return {};
}

int TrainerConfig::peopleInWorld(std::uint64_t world_seed) const {
  if (pedestrians <= 0) return 0;
  return static_cast<int>(world_seed % static_cast<std::uint64_t>(pedestrians + 1));
}

double TrainerConfig::worldSize(long iteration) const {
  for (std::size_t i = 0; i < curriculum_until.size(); ++i) {
    if (iteration < curriculum_until[i]) return curriculum_world_sizes[i];
  }
  return curriculum_world_sizes.back();
}

TrainerConfig parseTrainerConfig(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": not YAML: " + e.what());
  }
  TrainerConfig config;
  if (!root || root.IsNull()) return config;
  if (!root.IsMap()) throw std::invalid_argument(source + ": the top level must be a mapping");
  std::set<std::string> known;
  visitFields(config, [&](const char* key, auto& field) {
    known.insert(key);
    const YAML::Node node = root[key];
    if (!node) return;
    try {
      field = node.as<std::remove_reference_t<decltype(field)>>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(source + ": key '" + key + "' has a value of the wrong type");
    }
  });
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (known.count(key) == 0) throw std::invalid_argument(source + ": unknown key '" + key + "'");
  }
  const std::string error = config.validate();
  if (!error.empty()) throw std::invalid_argument(source + ": " + error);
  return config;
}

TrainerConfig loadTrainerConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read trainer config " + path);
  std::stringstream text;
  text << in.rdbuf();
  return parseTrainerConfig(text.str(), path);
}

std::string toYaml(const TrainerConfig& config) {
  std::ostringstream out;
  visitFields(config, [&](const char* key, const auto& field) {
    out << key << ": ";
    emit(out, field);
    out << '\n';
  });
  return out.str();
}

}  // namespace lidar_active_slam::learning
