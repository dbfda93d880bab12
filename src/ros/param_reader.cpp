#include "lidar_active_slam/ros/param_reader.hpp"

#include <stdexcept>

namespace lidar_active_slam::ros_conversions {

template <typename T>
bool RosParamReader::read(const std::string& key, T* value, const char* type) const {
  if (!nh_.hasParam(key)) return false;
  T read_value{};
  if (!nh_.getParam(key, read_value)) {
    throw std::invalid_argument("parameter " + nh_.resolveName(key) + " is not a " + type);
  }
  *value = read_value;
  return true;
}

bool RosParamReader::get(const std::string& key, double* value) const {
  // rosparam stores "3" as an int; accept it where a double is wanted.
  int as_int = 0;
  if (nh_.hasParam(key) && nh_.getParam(key, as_int)) {
    *value = as_int;
    return true;
  }
  return read(key, value, "number");
}
bool RosParamReader::get(const std::string& key, int* value) const {
  return read(key, value, "integer");
}
bool RosParamReader::get(const std::string& key, bool* value) const {
  return read(key, value, "boolean");
}
bool RosParamReader::get(const std::string& key, std::string* value) const {
  return read(key, value, "string");
}

YamlParamReader YamlParamReader::fromFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument("cannot read " + path + ": " + error.what());
  }
  if (!root.IsMap()) throw std::invalid_argument(path + " is not a YAML map of parameters");
  return YamlParamReader(root);
}

template <typename T>
bool YamlParamReader::read(const std::string& key, T* value, const char* type) const {
  const YAML::Node node = root_[key];
  if (!node) return false;
  try {
    *value = node.as<T>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument("parameter " + key + " is not a " + type);
  }
  return true;
}

bool YamlParamReader::get(const std::string& key, double* value) const {
  return read(key, value, "number");
}
bool YamlParamReader::get(const std::string& key, int* value) const {
  return read(key, value, "integer");
}
bool YamlParamReader::get(const std::string& key, bool* value) const {
  return read(key, value, "boolean");
}
bool YamlParamReader::get(const std::string& key, std::string* value) const {
  return read(key, value, "string");
}

}  // namespace lidar_active_slam::ros_conversions
