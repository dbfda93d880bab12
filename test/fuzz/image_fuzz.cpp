// sensor_msgs/Image -> depth image and policy frame: any encoding, size, step and data length.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <stdexcept>

#include "lidar_active_slam/ros/image_conversion.hpp"
#include "lidar_active_slam/ros/policy_params.hpp"

namespace {

const char* const kEncodings[] = {"32FC1", "32FC2", "16UC1", "mono8", "rgb8", "64FC1", ""};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lidar_active_slam::ros_conversions;
  FuzzedDataProvider in(data, size);
  sensor_msgs::Image msg;
  msg.encoding = kEncodings[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kEncodings) - 1)];
  msg.height = in.ConsumeBool() ? in.ConsumeIntegral<std::uint32_t>()
                                : in.ConsumeIntegralInRange<std::uint32_t>(0, 32);
  msg.width = in.ConsumeBool() ? in.ConsumeIntegral<std::uint32_t>()
                               : in.ConsumeIntegralInRange<std::uint32_t>(0, 300);
  msg.step = in.ConsumeBool() ? in.ConsumeIntegral<std::uint32_t>() : msg.width * 4;
  msg.is_bigendian = in.ConsumeIntegral<std::uint8_t>();
  msg.data = in.ConsumeRemainingBytes<std::uint8_t>();
  try {
    const auto image = fromImageMsg(msg);
    if (image.range.size() != static_cast<std::size_t>(image.height) * image.width) {
      throw std::logic_error("image size disagrees with its shape");
    }
    const auto frame = frameFromImageMsg(msg);
    if (frame.values.size() != image.range.size()) throw std::logic_error("frame size");
    const sensor_msgs::Image back = toImageMsg(image, msg.header);
    if (fromImageMsg(back).range.size() != image.range.size()) throw std::logic_error("round trip");
  } catch (const std::invalid_argument&) {
    // refused with a reason: fine
  }
  return 0;
}
