#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>

#include "lidar_active_slam/common/fast_math.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

using sensor_msgs::PointField;

int sizeOf(std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8:
    case PointField::UINT8:
      return 1;
    case PointField::INT16:
    case PointField::UINT16:
      return 2;
    case PointField::INT32:
    case PointField::UINT32:
    case PointField::FLOAT32:
      return 4;
    case PointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

const char* typeName(std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8:
      return "INT8";
    case PointField::UINT8:
      return "UINT8";
    case PointField::INT16:
      return "INT16";
    case PointField::UINT16:
      return "UINT16";
    case PointField::INT32:
      return "INT32";
    case PointField::UINT32:
      return "UINT32";
    case PointField::FLOAT32:
      return "FLOAT32";
    case PointField::FLOAT64:
      return "FLOAT64";
    default:
      return "unknown";
  }
}

bool isInteger(std::uint8_t datatype) {
  return datatype != PointField::FLOAT32 && datatype != PointField::FLOAT64 && sizeOf(datatype) > 0;
}

// One field's place in a point and how to read it as a double.
struct FieldReader {
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
  bool swap = false;

  template <typename T>
  T load(const std::uint8_t* point) const {
    std::uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, point + offset, sizeof(T));
    if (swap) std::reverse(bytes, bytes + sizeof(T));
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }

  double read(const std::uint8_t* point) const {
    switch (datatype) {
      case PointField::INT8:
        return load<std::int8_t>(point);
      case PointField::UINT8:
        return load<std::uint8_t>(point);
      case PointField::INT16:
        return load<std::int16_t>(point);
      case PointField::UINT16:
        return load<std::uint16_t>(point);
      case PointField::INT32:
        return load<std::int32_t>(point);
      case PointField::UINT32:
        return load<std::uint32_t>(point);
      case PointField::FLOAT32:
        return load<float>(point);
      default:
        return load<double>(point);
    }
  }
};

const PointField* findField(const sensor_msgs::PointCloud2& msg, const std::string& name) {
  for (const PointField& field : msg.fields) {
    if (field.name == name) return &field;
  }
  return nullptr;
}

CloudConversionResult refuse(const std::string& why) {
  CloudConversionResult result;
  result.error = why;
  return result;
}

}  // namespace

CloudConversionResult fromPointCloud2(const sensor_msgs::PointCloud2& msg,
                                      const CloudConversionConfig& config,
                                      common::LidarScan* scan) {
  scan->points.clear();
  scan->stamp = msg.header.stamp.toSec();
  scan->frame_id = msg.header.frame_id;
  scan->has_ring = false;
  scan->has_time = false;

  const bool swap = msg.is_bigendian != 0;
  const auto reader_for = [&](const PointField& field,
                              std::string* why) -> std::optional<FieldReader> {
    const int size = sizeOf(field.datatype);
    if (size == 0) {
      *why = "field '" + field.name + "' has unknown datatype " + std::to_string(field.datatype);
      return std::nullopt;
    }
    if (static_cast<std::uint64_t>(field.offset) + static_cast<std::uint64_t>(size) >
        msg.point_step) {
      *why = "field '" + field.name + "' at offset " + std::to_string(field.offset) +
             " does not fit in point_step " + std::to_string(msg.point_step);
      return std::nullopt;
    }
    return FieldReader{field.offset, field.datatype, swap};
  };

  std::string why;
  FieldReader xyz[3];
  const char* axis_names[3] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    const PointField* field = findField(msg, axis_names[axis]);
    if (field == nullptr) return refuse(std::string("missing field '") + axis_names[axis] + "'");
    if (field->datatype != PointField::FLOAT32 && field->datatype != PointField::FLOAT64) {
      return refuse(std::string("field '") + axis_names[axis] + "' has datatype " +
                    typeName(field->datatype) + ", expected FLOAT32 or FLOAT64");
    }
    auto reader = reader_for(*field, &why);
    if (!reader) return refuse(why);
    xyz[axis] = *reader;
  }

  std::optional<FieldReader> intensity;
  if (const PointField* field = findField(msg, "intensity")) {
    intensity = reader_for(*field, &why);
    if (!intensity) return refuse(why);
  }
  std::optional<FieldReader> ring;
  if (const PointField* field = findField(msg, "ring")) {
    if (!isInteger(field->datatype)) {
      return refuse(std::string("field 'ring' has datatype ") + typeName(field->datatype) +
                    ", expected an integer type");
    }
    ring = reader_for(*field, &why);
    if (!ring) return refuse(why);
  }

  CloudConversionResult result;
  result.time_source = TimeSource::kAzimuth;
  // The first time layout present wins: velodyne, then rslidar, then ouster.
  struct TimeLayout {
    const char* name;
    TimeSource source;
    bool (*accepts)(std::uint8_t);
    const char* expected;
  };
  static const TimeLayout kTimeLayouts[] = {
      {"time", TimeSource::kRelativeSeconds,
       [](std::uint8_t t) { return t == PointField::FLOAT32 || t == PointField::FLOAT64; },
       "FLOAT32 or FLOAT64 seconds"},
      {"timestamp", TimeSource::kAbsoluteSeconds,
       [](std::uint8_t t) { return t == PointField::FLOAT64; }, "FLOAT64 absolute seconds"},
      {"t", TimeSource::kRelativeNanoseconds,
       [](std::uint8_t t) { return t == PointField::UINT32; }, "UINT32 nanoseconds"},
  };
  std::optional<FieldReader> time;
  for (const TimeLayout& layout : kTimeLayouts) {
    const PointField* field = findField(msg, layout.name);
    if (field == nullptr) continue;
    if (!layout.accepts(field->datatype)) {
      return refuse(std::string("field '") + layout.name + "' has datatype " +
                    typeName(field->datatype) + ", expected " + layout.expected);
    }
    result.time_source = layout.source;
    time = reader_for(*field, &why);
    break;
  }
  if (result.time_source != TimeSource::kAzimuth && !time) return refuse(why);

  const std::uint64_t width = msg.width;
  const std::uint64_t height = msg.height;
  const std::uint64_t point_step = msg.point_step;
  const std::uint64_t row_step = msg.row_step;
  if (width * height > 0) {
    if (point_step == 0) return refuse("point_step is 0");
    if (row_step < width * point_step) {
      return refuse("row_step " + std::to_string(row_step) + " is less than width " +
                    std::to_string(width) + " * point_step " + std::to_string(point_step));
    }
    const std::uint64_t needed = (height - 1) * row_step + width * point_step;
    if (msg.data.size() < needed) {
      std::ostringstream text;
      text << "data holds " << msg.data.size() << " bytes, but " << width << " x " << height
           << " points of " << point_step << " bytes (row_step " << row_step << ") need " << needed;
      return refuse(text.str());
    }
  }

  scan->points.reserve(width * height);
  // A cloud with no columns has no points, however many rows it claims (fuzzing found 4e9 empty
  // rows taking minutes).
  const std::uint64_t rows = width == 0 ? 0 : height;
  for (std::uint64_t row = 0; row < rows; ++row) {
    const std::uint8_t* row_start = msg.data.data() + row * row_step;
    for (std::uint64_t column = 0; column < width; ++column) {
      const std::uint8_t* point = row_start + column * point_step;
      // Tested as the floats they become: a finite FLOAT64 beyond float range would be infinite
      // (fuzzing found one let through).
      common::LidarPoint p;
      p.x = static_cast<float>(xyz[0].read(point));
      p.y = static_cast<float>(xyz[1].read(point));
      p.z = static_cast<float>(xyz[2].read(point));
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        ++result.dropped_nonfinite;
        continue;
      }
      if (intensity) {
        // An intensity that is no finite float (NaN, infinite, or a FLOAT64 beyond float range)
        // reads as 0: the point's place is good, and no consumer should see a NaN intensity.
        p.intensity = static_cast<float>(intensity->read(point));
        if (!std::isfinite(p.intensity)) {
          p.intensity = 0.0F;
          ++result.invalid_intensity;
        }
      }
      if (ring) {
        const double value = ring->read(point);
        p.ring = value >= 0.0 && value < common::kNoRing ? static_cast<std::uint16_t>(value)
                                                         : common::kNoRing;
      }
      if (time) {
        const double value = time->read(point);
        switch (result.time_source) {
          case TimeSource::kAbsoluteSeconds:
            p.time = static_cast<float>(value - scan->stamp);
            break;
          case TimeSource::kRelativeNanoseconds:
            p.time = static_cast<float>(value * 1e-9);
            break;
          default:
            p.time = static_cast<float>(value);
            break;
        }
        // A point whose time is no finite float (NaN, infinite, a FLOAT64 beyond float range, an
        // absolute stamp that far from the scan's) cannot be de-skewed: dropped as non-finite.
        if (!std::isfinite(p.time)) {
          ++result.dropped_nonfinite;
          continue;
        }
      }
      scan->points.push_back(p);
    }
  }

  scan->has_ring = ring.has_value() && std::none_of(scan->points.begin(), scan->points.end(),
                                                    [](const common::LidarPoint& p) {
                                                      return p.ring == common::kNoRing;
                                                    });
  scan->has_time = time.has_value();
  if (!time && !scan->points.empty()) {
    // The sensor sweeps azimuth at a constant rate, so the angle turned since the first point
    // gives the time within the revolution.
    const common::LidarPoint& first = scan->points.front();
    const double start = common::fastAtan2(first.y, first.x);
    const double direction = config.clockwise ? -1.0 : 1.0;
    for (common::LidarPoint& p : scan->points) {
      double turned = direction * (common::fastAtan2(p.y, p.x) - start);
      turned = std::fmod(turned, 2.0 * M_PI);
      if (turned < 0.0) turned += 2.0 * M_PI;
      p.time = static_cast<float>(turned / (2.0 * M_PI) * config.scan_period);
    }
  }
  result.ok = true;
  return result;
}

sensor_msgs::PointCloud2 toPointCloud2(const common::LidarScan& scan) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp.fromSec(scan.stamp);
  msg.header.frame_id = scan.frame_id;
  const auto add_field = [&msg](const char* name, std::uint32_t offset, std::uint8_t datatype) {
    PointField field;
    field.name = name;
    field.offset = offset;
    field.datatype = datatype;
    field.count = 1;
    msg.fields.push_back(field);
  };
  add_field("x", 0, PointField::FLOAT32);
  add_field("y", 4, PointField::FLOAT32);
  add_field("z", 8, PointField::FLOAT32);
  add_field("intensity", 12, PointField::FLOAT32);
  add_field("ring", 16, PointField::UINT16);
  add_field("time", 18, PointField::FLOAT32);
  msg.point_step = 22;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(scan.points.size());
  msg.row_step = msg.point_step * msg.width;
  msg.is_bigendian = false;
  msg.is_dense = true;
  msg.data.resize(msg.row_step);
  std::uint8_t* out = msg.data.data();
  for (const common::LidarPoint& p : scan.points) {
    std::memcpy(out, &p.x, 4);
    std::memcpy(out + 4, &p.y, 4);
    std::memcpy(out + 8, &p.z, 4);
    std::memcpy(out + 12, &p.intensity, 4);
    std::memcpy(out + 16, &p.ring, 2);
    std::memcpy(out + 18, &p.time, 4);
    out += msg.point_step;
  }
  return msg;
}

}  // namespace lidar_active_slam::ros_conversions
