// evaluate: runs a planner headless on a world, N times, and reports the paper's Table III columns
// (success rate, exploration time and trajectory length of the successful runs) with per-run CSV,
// maps and a Fig. 6-style plot of explored area against trajectory length.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "lidar_active_slam/exploration/headless_exploration.hpp"
#include "lidar_active_slam/exploration/map_picture.hpp"
#include "lidar_active_slam/exploration/policy_agent.hpp"
#include "lidar_active_slam/exploration/run_plot.hpp"
#include "lidar_active_slam/mapping/map_server_io.hpp"
#include "lidar_active_slam/ros/frontier_params.hpp"
#include "lidar_active_slam/sim/training_world.hpp"
#include "lidar_active_slam/sim/world_source.hpp"

namespace fs = std::filesystem;
using namespace lidar_active_slam;

namespace {

const char* kUsage =
    "usage: evaluate --world FILE --planner policy|frontier --runs N --seed S --time-limit "
    "SECONDS\n"
    "                --pose ground_truth|lio --output DIR [--model FILE] [--pedestrians FILE]\n"
    "                [--start X,Y,YAW|random] [--explorable-area M2] [--model-path DIR1:DIR2]\n"
    "                [--safety-filter on|off] [--frontier-config FILE.yaml]\n"
    "                [--action-mask card|on|off] [--people-guard on|off]\n"
    "                [--stall-fallback on|off]\n"
    "  --start random: a seeded random collision-free start per run (seed + run), even when the\n"
    "  world has a start of its own.\n"
    "  --model: the policy's model card (default: models/trained_guided.yaml, the trained one)\n"
    "  FILE: an SDF/.world file (model:// searched in --model-path, $GAZEBO_MODEL_PATH and the\n"
    "  file's folder), a map_server YAML, a procedural spec YAML (size_x, size_y, seed, ...) or\n"
    "  procedural:SIZE_X,SIZE_Y,SEED or training:SIZE,SEED (a held-out training-kind world of\n"
    "  SIZE x SIZE m, as compare_policies draws them). --safety-filter: the safety layer on every "
    "command (off by\n"
    "  default, as in the paper); --frontier-config: frontier_node's parameters "
    "(config/frontier.yaml\n"
    "  layout) instead of the built-in defaults. --action-mask: the policy with the safety action\n"
    "  mask (on), without (off), or as its model card says (card, the default). --people-guard:\n"
    "  the policy's commands slowed near walking people and replaced by a step out of their way\n"
    "  (the frontier planner's people layer, beyond the paper; on by default, as in policy_node).\n"
    "  --stall-fallback: the guide's explorer drives for 10 s whenever the\n"
    "  robot has not moved 0.5 m in 15 s under the policy (beyond the paper; on by default, as in\n"
    "  policy_node).\n";

exploration::StallFallbackConfig stallFallback(bool on) {
  exploration::StallFallbackConfig c;
  c.enabled = on;
  return c;
}

struct Options {
  std::string world;
  std::string planner;
  int runs = 1;
  std::uint64_t seed = 1;
  double time_limit = 600.0;
  std::string pose = "ground_truth";
  std::string output;
  std::string model;
  std::string pedestrians;
  bool have_start = false;
  bool random_start = false;  ///< --start random: a seeded random start per run
  sim::Pose2 start;
  double explorable_area = 0.0;
  std::string model_path;
  std::string frontier_config;
  bool safety_filter = false;
  std::optional<bool> action_mask;  ///< unset: as the model card says
  bool people_guard = true;         ///< as policy_node (people_guard: true)
  bool stall_fallback = true;       ///< as policy_node (stall_fallback: true)
};

[[noreturn]] void fail(const std::string& why, int code = 1) {
  std::cerr << "evaluate: " << why << "\n";
  std::exit(code);
}

double number(const std::string& flag, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) throw std::invalid_argument(text);
    return v;
  } catch (const std::exception&) {
    fail(flag + " '" + text + "' is not a number");
  }
}

Options parse(int argc, char** argv) {
  Options o;
  std::map<std::string, bool> seen;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (i + 1 >= argc) fail(flag + " needs a value\n" + kUsage);
    const std::string value = argv[++i];
    seen[flag] = true;
    if (flag == "--world") {
      o.world = value;
    } else if (flag == "--planner") {
      o.planner = value;
    } else if (flag == "--runs") {
      const double n = number(flag, value);
      if (n < 1 || n != std::floor(n)) fail("--runs must be a whole number >= 1");
      o.runs = static_cast<int>(n);
    } else if (flag == "--seed") {
      const double n = number(flag, value);
      if (n < 0 || n != std::floor(n)) fail("--seed must be a whole number >= 0");
      o.seed = static_cast<std::uint64_t>(n);
    } else if (flag == "--time-limit") {
      o.time_limit = number(flag, value);
      if (o.time_limit <= 0.0) fail("--time-limit must be > 0 s");
    } else if (flag == "--pose") {
      o.pose = value;
    } else if (flag == "--output") {
      o.output = value;
    } else if (flag == "--model") {
      o.model = value;
    } else if (flag == "--pedestrians") {
      o.pedestrians = value;
    } else if (flag == "--start" && value == "random") {
      o.random_start = true;
    } else if (flag == "--start") {
      std::stringstream in(value);
      std::string part;
      std::vector<double> v;
      while (std::getline(in, part, ',')) v.push_back(number(flag, part));
      if (v.size() != 3) fail("--start wants X,Y,YAW");
      o.start = sim::Pose2{v[0], v[1], v[2]};
      o.have_start = true;
    } else if (flag == "--explorable-area") {
      o.explorable_area = number(flag, value);
      if (o.explorable_area <= 0.0) fail("--explorable-area must be > 0 m^2");
    } else if (flag == "--model-path") {
      o.model_path = value;
    } else if (flag == "--frontier-config") {
      o.frontier_config = value;
    } else if (flag == "--safety-filter") {
      if (value != "on" && value != "off")
        fail("--safety-filter '" + value + "': must be on or off");
      o.safety_filter = value == "on";
    } else if (flag == "--people-guard") {
      if (value != "on" && value != "off")
        fail("--people-guard '" + value + "': must be on or off");
      o.people_guard = value == "on";
    } else if (flag == "--stall-fallback") {
      if (value != "on" && value != "off")
        fail("--stall-fallback '" + value + "': must be on or off");
      o.stall_fallback = value == "on";
    } else if (flag == "--action-mask") {
      if (value == "on" || value == "off") {
        o.action_mask = value == "on";
      } else if (value != "card") {
        fail("--action-mask '" + value + "': must be card, on or off");
      }
    } else {
      fail("unknown option " + flag + "\n" + kUsage);
    }
  }
  for (const char* required :
       {"--world", "--planner", "--runs", "--seed", "--time-limit", "--pose", "--output"}) {
    if (!seen[required]) fail(std::string("missing ") + required + "\n" + kUsage);
  }
  if (o.planner != "policy" && o.planner != "frontier") {
    fail("--planner '" + o.planner + "': must be policy or frontier");
  }
  if (o.pose != "ground_truth" && o.pose != "lio")
    fail("--pose '" + o.pose + "': must be ground_truth or lio");
  // The shipped trained policy by default (README "Training the policy").
  if (o.planner == "policy" && o.model.empty()) {
    o.model = std::string(LAS_SOURCE_DIR) + "/models/trained_guided.yaml";
  }
  if (o.planner == "policy" && o.safety_filter) {
    fail("--safety-filter on: only the frontier planner runs it in evaluate so far");
  }
  return o;
}

sim::WorldSource worldSource(const Options& o) {
  sim::WorldSource source;
  source.pedestrians_file = o.pedestrians;
  const char* env = std::getenv("GAZEBO_MODEL_PATH");
  source.model_path = o.model_path;
  if (env != nullptr && *env != '\0') {
    source.model_path += (source.model_path.empty() ? "" : ":") + std::string(env);
  }
  if (o.world.rfind("procedural:", 0) == 0) {
    std::stringstream in(o.world.substr(11));
    std::string part;
    std::vector<double> v;
    while (std::getline(in, part, ',')) v.push_back(number("--world", part));
    if (v.size() != 3) fail("--world procedural:SIZE_X,SIZE_Y,SEED");
    source.type = "procedural";
    source.procedural.size_x = v[0];
    source.procedural.size_y = v[1];
    source.procedural.seed = static_cast<std::uint64_t>(v[2]);
    return source;
  }
  if (!fs::is_regular_file(o.world)) fail("--world " + o.world + ": no such file");
  const std::string ext = fs::path(o.world).extension().string();
  source.file = o.world;
  if (ext == ".world" || ext == ".sdf") {
    source.type = "sdf";
    return source;
  }
  if (ext != ".yaml" && ext != ".yml") fail("--world " + o.world + ": not .world, .sdf or .yaml");
  // A map_server YAML or a procedural spec (sim::worldSourceFromYaml, fuzzed as world_yaml).
  sim::WorldSource parsed;
  try {
    parsed = sim::worldSourceFromYaml(o.world);
  } catch (const std::exception& error) {
    fail(std::string("--") + error.what());
  }
  parsed.pedestrians_file = source.pedestrians_file;
  parsed.model_path = source.model_path;
  return parsed;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::shared_ptr<const sim::World> world;
  try {
    if (o.world.rfind("training:", 0) == 0) {
      std::stringstream in(o.world.substr(9));
      std::string part;
      std::vector<double> v;
      while (std::getline(in, part, ',')) v.push_back(number("--world", part));
      if (v.size() != 2 || v[1] < 0.0) fail("--world training:SIZE,SEED");
      world = std::make_shared<const sim::World>(sim::generateTrainingWorld(
          sim::trainingWorldConfig(static_cast<std::uint64_t>(v[1]), v[0], v[0])));
    } else {
      world = sim::loadWorld(worldSource(o));
    }
  } catch (const std::exception& error) {
    fail(std::string("world not loaded: ") + error.what());
  }
  for (const std::string& item : world->skipped) std::cerr << "evaluate: skipped " << item << "\n";
  try {
    fs::create_directories(o.output);
  } catch (const std::exception& error) {
    fail("--output " + o.output + ": " + error.what());
  }
  sim::SimConfig sim_config;
  mapping::OccupancyMapperConfig mapper_config;
  mapper_config.octomap.enabled = false;
  exploration::FrontierExplorerConfig frontier_config;
  if (!o.frontier_config.empty()) {
    try {
      frontier_config = ros_conversions::loadFrontierNodeConfig(
                            ros_conversions::YamlParamReader::fromFile(o.frontier_config))
                            .explorer;
    } catch (const std::exception& error) {
      fail("--frontier-config " + o.frontier_config + ": " + error.what());
    }
  }
  // Off unless asked for, whatever the file says: the paper's numbers have no safety layer.
  frontier_config.safety.enabled = o.safety_filter;
  std::unique_ptr<exploration::HeadlessExploration> env;
  std::unique_ptr<exploration::ExplorationAgent> agent;
  try {
    // --pose lio: the mapper and the planner get the LiDAR-inertial odometry's pose (the lio
    // module's defaults, which are the simulated Scout-mini's VLP-16 and IMU); the ground truth
    // still scores the run.
    std::optional<lio::LioConfig> lio_config;
    if (o.pose == "lio") lio_config = lio::LioConfig{};
    env = std::make_unique<exploration::HeadlessExploration>(sim_config, mapper_config, lio_config);
    if (o.planner == "frontier") {
      agent = std::make_unique<exploration::FrontierAgent>(frontier_config);
    } else {
      agent = std::make_unique<exploration::PolicyAgent>(
          o.model, o.action_mask, exploration::ActionMaskConfig{}, o.people_guard,
          stallFallback(o.stall_fallback));
    }
  } catch (const std::exception& error) {
    fail(error.what());
  }
  // Starts: the given one, the world's, or a seeded random free pose per run.
  sim::GroundTruthMap occupancy;
  double free_area = 0.0;
  // A random start per run: when asked for, or when neither --start nor the world gives one.
  const bool random_starts = o.random_start || (!o.have_start && !world->start);
  if (random_starts) {
    sim::GroundTruthMapConfig c;
    c.sensor_range = 1.0;
    c.visibility_rays = 8;
    occupancy = sim::computeGroundTruthMap(*world, sim::Pose2{}, c);
    for (const std::int8_t v : occupancy.occupancy) free_area += v == 0 ? 1.0 : 0.0;
    free_area *= occupancy.resolution * occupancy.resolution;
  }
  std::vector<exploration::ExplorationCurve> curves;
  std::vector<exploration::RunOutcome> outcomes;
  int collisions = 0;
  double explorable = 0.0;
  for (int run = 0; run < o.runs; ++run) {
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(run);
    sim::Pose2 start = o.have_start ? o.start : (world->start ? *world->start : sim::Pose2{});
    bool started = false;
    for (int attempt = 0; attempt < 50 && !started; ++attempt) {
      try {
        if (random_starts) start = exploration::randomStart(occupancy, 0.6, seed * 1000 + attempt);
        env->reset(world, start, seed, o.explorable_area);
        // A random start in a closed-off corner would explore almost nothing: draw again.
        started =
            !random_starts || env->explorableArea() > 0.3 * free_area || o.explorable_area > 0.0;
      } catch (const std::exception& error) {
        if (!random_starts) fail(std::string("bad start: ") + error.what());
      }
    }
    if (!started) fail("no usable start found");
    explorable = env->explorableArea();
    exploration::RunRecord record;
    exploration::EpisodeOptions options;
    options.time_limit = o.time_limit;
    const int total = o.runs;
    options.progress = [run, total](double time, double rho) {
      std::fprintf(stderr, "\revaluate: run %d/%d  t %6.0f s  rho %.3f", run + 1, total, time, rho);
      std::fflush(stderr);
    };
    const std::string stem = o.output + "/run_" + std::to_string(run);
    std::FILE* log = std::fopen((stem + "_explorer.log").c_str(), "w");
    if (log != nullptr) std::setvbuf(log, nullptr, _IOLBF, 0);  // readable while it runs
    auto* frontier = dynamic_cast<exploration::FrontierAgent*>(agent.get());
    if (frontier != nullptr) frontier->setLog(log);
    const auto* policy_agent = dynamic_cast<const exploration::PolicyAgent*>(agent.get());
    const long dodged_before = policy_agent != nullptr ? policy_agent->dodgedDecisions() : 0;
    const long slowed_before = policy_agent != nullptr ? policy_agent->slowedDecisions() : 0;
    const long fallback_before = policy_agent != nullptr ? policy_agent->fallbackDecisions() : 0;
    const long takeovers_before = policy_agent != nullptr ? policy_agent->fallbackTakeovers() : 0;
    const std::clock_t cpu_start = std::clock();
    const exploration::EpisodeResult r =
        exploration::runEpisode(env.get(), agent.get(), options, &record);
    const double cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    if (frontier != nullptr) frontier->setLog(nullptr);
    if (log != nullptr) std::fclose(log);
    std::fprintf(stderr, "\n");
    record.writeCsv(stem + ".csv");
    {
      // One conversion of the final grid serves both the map_server files and the picture.
      const mapping::MapServerMap m = mapping::toMapServerMap(env->mapper().grid());
      mapping::saveMapServer(m, stem + "_map.yaml");
      const exploration::GridPicture picture = exploration::toGridPicture(m);
      std::vector<exploration::PathPoint> hits;
      if (r.ended == "collision" && !record.path().empty()) hits.push_back(record.path().back());
      cv::Mat image = exploration::drawExplorationMap(picture, record.path(), hits);
      const int scale = std::max(1, 800 / std::max(1, std::max(image.cols, image.rows)));
      cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_NEAREST);
      exploration::writePng(image, stem + "_map.png");
    }
    curves.push_back(exploration::curveOf(record, "run " + std::to_string(run)));
    nlohmann::json line;
    line["run"] = run;
    line["seed"] = seed;
    line["start"] = {r.start.x, r.start.y, r.start.yaw};
    line["success"] = r.success;
    line["ended"] = r.ended;
    line["time"] = r.time;
    line["trajectory_length"] = r.trajectory_length;
    line["explored_area"] = r.explored_area;
    line["explorable_area"] = r.explorable_area;
    line["rho"] = r.rho;
    line["collisions"] = r.collisions;
    line["hit"] = r.hit;
    line["safety_filter"] = o.safety_filter;
    if (policy_agent != nullptr) {
      line["people_guard"] = o.people_guard;
      // Decisions the people guard replaced by a step out of the way, or slowed.
      line["people_dodged_decisions"] = policy_agent->dodgedDecisions() - dodged_before;
      line["people_slowed_decisions"] = policy_agent->slowedDecisions() - slowed_before;
      line["stall_fallback"] = o.stall_fallback;
      // Decisions the explorer drove instead of the policy, and how often it took over.
      line["fallback_decisions"] = policy_agent->fallbackDecisions() - fallback_before;
      line["fallback_takeovers"] = policy_agent->fallbackTakeovers() - takeovers_before;
    }
    line["pose"] = o.pose;
    if (r.lio) {
      // How far the estimate the run was driven by had drifted from the ground truth (m).
      line["lio_drift_m"] = r.pose_error_final;
      line["lio_drift_max_m"] = r.pose_error_max;
      line["lio_tracked_sweeps"] = env->lioTracked();
    }
    line["decision_ms_median"] = r.decision_ms_median;
    line["wall_s"] = r.wall_s;
    line["real_time_factor"] = r.wall_s > 0.0 ? r.time / r.wall_s : 0.0;
    // CPU seconds of this process: what the run costs on one core, whatever else runs.
    line["cpu_s"] = cpu_s;
    line["sim_per_cpu_s"] = cpu_s > 0.0 ? r.time / cpu_s : 0.0;
    std::cout << line.dump() << std::endl;
    std::ofstream(stem + ".json") << line.dump(2) << "\n";
    outcomes.push_back({r.success, r.time, r.trajectory_length, r.decision_ms_median});
    collisions += r.collisions;
  }
  exploration::writePng(
      exploration::drawExplorationCurves(curves, explorable,
                                         fs::path(o.world).filename().string() + ", " + o.planner),
      o.output + "/explored_vs_length.png");
  nlohmann::json summary;
  summary["world"] = o.world;
  summary["planner"] = o.planner;
  summary.update(exploration::tableSummary(outcomes));
  summary["safety_filter"] = o.safety_filter;
  if (o.planner == "policy") {
    summary["people_guard"] = o.people_guard;
    summary["stall_fallback"] = o.stall_fallback;
  }
  summary["pose"] = o.pose;
  summary["collisions"] = collisions;
  std::cout << summary.dump() << std::endl;
  std::ofstream(o.output + "/summary.json") << summary.dump(2) << "\n";
  return 0;
}
