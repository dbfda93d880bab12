#pragma once

#include <optional>
#include <string>
#include <variant>

#include <ros/node_handle.h>
#include <yaml-cpp/yaml.h>

namespace lidar_active_slam::ros_conversions {

/// A scalar parameter as the source stored it.
using ParamValue = std::variant<bool, int, double, std::string>;

/// A source of named parameters: a node's private rosparams, or a YAML file read without a ROS
/// master (the tests load every shipped config through this). get() leaves the value untouched
/// when the key is absent, so config structs keep their defaults; a value of the wrong type throws
/// std::invalid_argument naming the key. An integer is accepted where a number is wanted.
class ParamReader {
 public:
  virtual ~ParamReader() = default;
  bool get(const std::string& key, double* value) const;
  bool get(const std::string& key, int* value) const;
  bool get(const std::string& key, bool* value) const;
  bool get(const std::string& key, std::string* value) const;

 protected:
  /// The stored value of key, std::nullopt when absent; a list or map throws naming the key.
  virtual std::optional<ParamValue> lookup(const std::string& key) const = 0;
  /// The key as the user would write it, for messages.
  virtual std::string describe(const std::string& key) const { return key; }
};

/// Reads `~key` through a private NodeHandle.
class RosParamReader : public ParamReader {
 public:
  explicit RosParamReader(const ros::NodeHandle& private_nh) : nh_(private_nh) {}

 protected:
  std::optional<ParamValue> lookup(const std::string& key) const override;
  std::string describe(const std::string& key) const override;

 private:
  ros::NodeHandle nh_;
};

/// Reads top-level keys of a YAML map (the layout of the files in config/).
class YamlParamReader : public ParamReader {
 public:
  explicit YamlParamReader(YAML::Node root) : root_(std::move(root)) {}
  /// Throws std::invalid_argument when the file is missing or is not a YAML map.
  static YamlParamReader fromFile(const std::string& path);

 protected:
  std::optional<ParamValue> lookup(const std::string& key) const override;

 private:
  YAML::Node root_;
};

}  // namespace lidar_active_slam::ros_conversions
