// eval_worlds_tool: generates the four evaluation worlds (paper Fig. 5) as SDF 1.7 files, loads
// them back the way sim_node does and records their explorable areas in <dir>/worlds.yaml.
//   eval_worlds_tool <output dir>
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "lidar_active_slam/sim/ground_truth_map.hpp"
#include "lidar_active_slam/sim/sdf_world_writer.hpp"
#include "lidar_active_slam/sim/training_world.hpp"
#include "lidar_active_slam/sim/world_source.hpp"

namespace {

namespace sim = lidar_active_slam::sim;

struct EvalWorld {
  std::string name;
  std::string description;
  double paper_area;
  sim::TrainingWorldConfig config;
};

std::vector<EvalWorld> evalWorlds() {
  std::vector<EvalWorld> worlds;
  sim::TrainingWorldConfig c;
  c.size_x = 85.0;
  c.size_y = 64.0;
  c.seed = 101;
  c.hall_fraction = 0.45;
  c.second_door = 0.6;
  c.room_clutter = 0.03;
  c.hall_clutter = 0.04;
  c.closed_fraction = 0.5;
  worlds.push_back({"env-1", "mixed buildings, walls and open ground, 85 x 64 m", 4146.0, c});
  c = sim::TrainingWorldConfig{};
  c.size_x = 160.0;
  c.size_y = 120.0;
  c.seed = 102;
  c.block_min = 12.0;
  c.block_max = 40.0;
  c.corridor_width = 4.0;
  c.hall_fraction = 0.8;
  c.closed_fraction = 0.3;
  c.room_clutter = 0.01;
  c.hall_clutter = 0.008;
  worlds.push_back({"env-2", "large and sparse, 160 x 120 m", 18215.0, c});
  c = sim::TrainingWorldConfig{};
  c.size_x = 200.0;
  c.size_y = 182.0;
  c.seed = 103;
  c.block_min = 20.0;
  c.block_max = 60.0;
  c.corridor_width = 1.8;
  c.closed_fraction = 1.0;
  c.hall_fraction = 0.1;
  c.hall_clutter = 0.15;
  c.room_clutter = 0.08;
  worlds.push_back({"env-3", "cluttered, 200 x 182 m", 4582.0, c});
  c = sim::TrainingWorldConfig{};
  c.size_x = 22.0;
  c.size_y = 22.0;
  c.seed = 104;
  c.block_min = 5.0;
  c.block_max = 12.4;
  c.hall_fraction = 0.5;
  c.hall_clutter = 0.1;
  c.room_clutter = 0.08;
  c.closed_fraction = 0.3;
  c.pedestrians = 3;
  worlds.push_back({"env-4", "small, people walking at 0.7 m/s, 22 x 22 m", 351.0, c});
  return worlds;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output dir>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  try {
    std::ofstream yaml(dir + "/worlds.yaml");
    yaml << "# The evaluation worlds (paper Fig. 5). Written by `eval_worlds_tool " << dir
         << "`; never train on them.\n# explorable_area_m2: ground truth at 0.2 m (the grid of "
            "ExplorationEnv) from start, the denominator of rho.\n";
    for (const EvalWorld& w : evalWorlds()) {
      sim::World world = sim::generateTrainingWorld(w.config);
      world.name = w.name;
      const std::string file = dir + "/" + w.name + ".world";
      sim::writeSdfWorld(world, file);
      sim::WorldSource source;
      source.type = "sdf";
      source.file = file;
      const auto loaded = sim::loadWorld(source);
      sim::GroundTruthMapConfig truth_config;
      truth_config.resolution = 0.2;
      const sim::GroundTruthMap truth =
          sim::computeGroundTruthMap(*loaded, *world.start, truth_config);
      std::printf("%s: %zu shapes (%zu skipped), %zu people, explorable %.0f m^2 (paper %.0f)\n",
                  w.name.c_str(), loaded->shapes.size(), loaded->skipped.size(),
                  loaded->pedestrians.size(), truth.explorableArea(), w.paper_area);
      yaml << w.name << ":\n  file: " << w.name << ".world\n  description: \"" << w.description
           << "\"\n  size_m: [" << w.config.size_x << ", " << w.config.size_y << "]\n  start: ["
           << world.start->x << ", " << world.start->y << ", " << world.start->yaw
           << "]\n  explorable_area_m2: " << truth.explorableArea()
           << "\n  paper_explorable_area_m2: " << w.paper_area
           << "\n  people: " << loaded->pedestrians.size() << "\n";
    }
    if (!yaml) throw std::runtime_error("cannot write " + dir + "/worlds.yaml");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "eval_worlds_tool: %s\n", error.what());
    return 1;
  }
  return 0;
}
