#include "lidar_active_slam/ros/param_reader.hpp"

#include <stdexcept>
#include <type_traits>

namespace lidar_active_slam::ros_conversions {

template <typename T>
bool RosParamReader::read(const std::string& key, T* value, const char* type) const {
  XmlRpc::XmlRpcValue raw;
  if (!nh_.getParam(key, raw)) return false;
  const auto refuse = [&]() {
    return std::invalid_argument("parameter " + nh_.resolveName(key) + " is not a " + type);
  };
  if constexpr (std::is_same_v<T, double>) {
    // YAML writes "3" as an integer; accept it where a number is wanted.
    if (raw.getType() == XmlRpc::XmlRpcValue::TypeInt) {
      *value = static_cast<int>(raw);
    } else if (raw.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
      *value = static_cast<double>(raw);
    } else {
      throw refuse();
    }
  } else if constexpr (std::is_same_v<T, int>) {
    if (raw.getType() != XmlRpc::XmlRpcValue::TypeInt) throw refuse();
    *value = static_cast<int>(raw);
  } else if constexpr (std::is_same_v<T, bool>) {
    if (raw.getType() != XmlRpc::XmlRpcValue::TypeBoolean) throw refuse();
    *value = static_cast<bool>(raw);
  } else {
    if (raw.getType() != XmlRpc::XmlRpcValue::TypeString) throw refuse();
    *value = static_cast<std::string>(raw);
  }
  return true;
}

bool RosParamReader::get(const std::string& key, double* value) const {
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
