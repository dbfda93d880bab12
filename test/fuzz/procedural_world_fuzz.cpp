// Procedural world specs: every field of ProceduralWorldConfig from the bytes, sizes kept to what
// a fuzz run can afford (up to 60 m a side), then generation when validate() accepts it.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <stdexcept>

#include "lidar_active_slam/sim/procedural_world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  lidar_active_slam::sim::ProceduralWorldConfig c;
  auto number = [&in](double low, double high) {
    return in.ConsumeBool() ? in.ConsumeFloatingPoint<double>()
                            : in.ConsumeFloatingPointInRange<double>(low, high);
  };
  c.size_x = in.ConsumeFloatingPointInRange<double>(-10.0, 60.0);
  c.size_y = in.ConsumeFloatingPointInRange<double>(-10.0, 60.0);
  c.seed = in.ConsumeIntegral<std::uint64_t>();
  c.wall_height = number(-1.0, 5.0);
  c.wall_thickness = number(-0.1, 1.0);
  c.block_min = number(-1.0, 20.0);
  c.block_max = number(-1.0, 30.0);
  c.corridor_width = number(-1.0, 6.0);
  c.door_width = number(-1.0, 3.0);
  c.open_fraction = number(-0.5, 1.5);
  c.room_clutter = number(-0.1, 0.3);
  c.open_clutter = number(-0.1, 0.3);
  c.pedestrians = in.ConsumeIntegralInRange<int>(-2, 20);
  if (!c.validate().empty()) return 0;
  try {
    lidar_active_slam::sim::generateProceduralWorld(c);
  } catch (const std::invalid_argument&) {
    // refused with a reason: fine
  }
  return 0;
}
