#pragma once

#include <string>

#include <ros/node_handle.h>
#include <yaml-cpp/yaml.h>

namespace lidar_active_slam::ros_conversions {

/// A source of named parameters: a node's private rosparams, or a YAML file read without a ROS
/// master (the tests load every shipped config through this). get() leaves the value untouched
/// when the key is absent, so config structs keep their defaults; a value of the wrong type throws
/// std::invalid_argument naming the key.
class ParamReader {
 public:
  virtual ~ParamReader() = default;
  virtual bool get(const std::string& key, double* value) const = 0;
  virtual bool get(const std::string& key, int* value) const = 0;
  virtual bool get(const std::string& key, bool* value) const = 0;
  virtual bool get(const std::string& key, std::string* value) const = 0;
};

/// Reads `~key` through a private NodeHandle.
class RosParamReader : public ParamReader {
 public:
  explicit RosParamReader(const ros::NodeHandle& private_nh) : nh_(private_nh) {}
  bool get(const std::string& key, double* value) const override;
  bool get(const std::string& key, int* value) const override;
  bool get(const std::string& key, bool* value) const override;
  bool get(const std::string& key, std::string* value) const override;

 private:
  template <typename T>
  bool read(const std::string& key, T* value, const char* type) const;
  ros::NodeHandle nh_;
};

/// Reads top-level keys of a YAML map (the layout of the files in config/).
class YamlParamReader : public ParamReader {
 public:
  explicit YamlParamReader(YAML::Node root) : root_(std::move(root)) {}
  /// Throws std::invalid_argument when the file is missing or is not a YAML map.
  static YamlParamReader fromFile(const std::string& path);
  bool get(const std::string& key, double* value) const override;
  bool get(const std::string& key, int* value) const override;
  bool get(const std::string& key, bool* value) const override;
  bool get(const std::string& key, std::string* value) const override;

 private:
  template <typename T>
  bool read(const std::string& key, T* value, const char* type) const;
  YAML::Node root_;
};

}  // namespace lidar_active_slam::ros_conversions
