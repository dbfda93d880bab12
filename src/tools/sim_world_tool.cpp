// sim_world_tool: loads a world the way sim_node does, prints what it holds and what was skipped,
// and writes its ground truth (occupancy and explorable area) as map_server maps.
//   sim_world_tool <sdf|map|procedural> <file or seed> <output stem> [model_path] [start_x start_y]
#include <cstdio>
#include <exception>
#include <string>

#include "lidar_active_slam/sim/ground_truth_map.hpp"
#include "lidar_active_slam/sim/world_source.hpp"

int main(int argc, char** argv) {
  namespace sim = lidar_active_slam::sim;
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: %s <sdf|map|procedural> <file | procedural seed> <output stem> "
                 "[model_path] [start_x start_y]\n",
                 argv[0]);
    return 2;
  }
  try {
    sim::WorldSource source;
    source.type = argv[1];
    if (source.type == "procedural") {
      source.procedural.seed = std::stoull(argv[2]);
    } else {
      source.file = argv[2];
    }
    if (argc > 4) source.model_path = argv[4];
    const auto world = sim::loadWorld(source);
    std::printf("%s: %zu boxes, %zu cylinders, %zu spheres, %zu meshes, %zu planes, %zu people\n",
                world->name.c_str(), world->count(sim::ShapeType::kBox),
                world->count(sim::ShapeType::kCylinder), world->count(sim::ShapeType::kSphere),
                world->count(sim::ShapeType::kMesh), world->count(sim::ShapeType::kPlane),
                world->pedestrians.size());
    for (const std::string& item : world->skipped) std::printf("skipped: %s\n", item.c_str());
    sim::Pose2 start = world->start.value_or(sim::Pose2{});
    if (argc > 6) start = sim::Pose2{std::stod(argv[5]), std::stod(argv[6]), 0.0};
    const sim::GroundTruthMap map =
        sim::computeGroundTruthMap(*world, start, sim::GroundTruthMapConfig{});
    sim::writeGroundTruthMaps(map, argv[3]);
    std::printf("ground truth: %d x %d cells of %.2f m, explorable %.1f m^2 from (%.2f, %.2f)\n",
                map.width, map.height, map.resolution, map.explorableArea(), start.x, start.y);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "sim_world_tool: %s\n", error.what());
    return 1;
  }
  return 0;
}
