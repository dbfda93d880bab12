#include "lidar_active_slam/ros/param_reader.hpp"

#include <stdexcept>

namespace lidar_active_slam::ros_conversions {
namespace {

// The type of a stored value, with its article, for messages.
const char* typeName(const ParamValue& value) {
  switch (value.index()) {
    case 0:
      return "a boolean";
    case 1:
      return "an integer";
    case 2:
      return "a number";
    default:
      return "a string";
  }
}

}  // namespace

bool ParamReader::get(const std::string& key, double* value) const {
  const std::optional<ParamValue> stored = lookup(key);
  if (!stored) return false;
  if (const int* as_int = std::get_if<int>(&*stored)) {
    *value = *as_int;
  } else if (const double* as_double = std::get_if<double>(&*stored)) {
    *value = *as_double;
  } else {
    throw std::invalid_argument("parameter " + describe(key) + " is " + typeName(*stored) +
                                ", not a number");
  }
  return true;
}

template <typename T>
bool getExactly(const std::optional<ParamValue>& stored, const std::string& name, const char* type,
                T* value) {
  if (!stored) return false;
  const T* typed = std::get_if<T>(&*stored);
  if (typed == nullptr) {
    throw std::invalid_argument("parameter " + name + " is " + typeName(*stored) + ", not " + type);
  }
  *value = *typed;
  return true;
}

bool ParamReader::get(const std::string& key, int* value) const {
  return getExactly(lookup(key), describe(key), "an integer", value);
}
bool ParamReader::get(const std::string& key, bool* value) const {
  return getExactly(lookup(key), describe(key), "a boolean", value);
}
bool ParamReader::get(const std::string& key, std::string* value) const {
  return getExactly(lookup(key), describe(key), "a string", value);
}

std::optional<ParamValue> RosParamReader::lookup(const std::string& key) const {
  XmlRpc::XmlRpcValue raw;
  if (!nh_.getParam(key, raw)) return std::nullopt;
  switch (raw.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return ParamValue(static_cast<bool>(raw));
    case XmlRpc::XmlRpcValue::TypeInt:
      return ParamValue(static_cast<int>(raw));
    case XmlRpc::XmlRpcValue::TypeDouble:
      return ParamValue(static_cast<double>(raw));
    case XmlRpc::XmlRpcValue::TypeString:
      return ParamValue(static_cast<std::string>(raw));
    default:
      throw std::invalid_argument("parameter " + describe(key) + " is not a single value");
  }
}

std::string RosParamReader::describe(const std::string& key) const { return nh_.resolveName(key); }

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

std::optional<ParamValue> YamlParamReader::lookup(const std::string& key) const {
  const YAML::Node node = root_[key];
  if (!node) return std::nullopt;
  if (!node.IsScalar()) throw std::invalid_argument("parameter " + key + " is not a single value");
  // The YAML 1.1 types rosparam gives the same text: booleans, integers, floats, else a string.
  const std::string& text = node.Scalar();
  if (node.Tag() != "!") {  // quoted scalars are strings
    bool as_bool = false;
    if (YAML::convert<bool>::decode(node, as_bool)) return ParamValue(as_bool);
    int as_int = 0;
    if (YAML::convert<int>::decode(node, as_int)) return ParamValue(as_int);
    double as_double = 0.0;
    if (YAML::convert<double>::decode(node, as_double)) return ParamValue(as_double);
  }
  return ParamValue(text);
}

}  // namespace lidar_active_slam::ros_conversions
