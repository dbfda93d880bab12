// compare_policies: the trained policy beside random actions, a reactive wall avoider and the
// frontier planner, on the same held-out worlds and starts, through ExplorationEnv (the
// training environment, so the policy sees exactly its training inputs). Prints Table III's
// columns per agent and writes one CSV row per run.
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "lidar_active_slam/learning/baseline_agents.hpp"
#include "lidar_active_slam/learning/frontier_teacher.hpp"
#include "lidar_active_slam/sim/training_world.hpp"
#include "lidar_active_slam/sim/world_source.hpp"

using namespace lidar_active_slam;

namespace {

const char* kUsage =
    "usage: compare_policies --model CARD.yaml [--runs N] [--world-size M | --world FILE.world]\n"
    "                        [--time-limit S] [--seed S] [--agents "
    "policy,random,reactive,frontier]\n"
    "                        [--start X,Y,YAW] [--output FILE.csv] [--action-mask "
    "card|on|off]\n"
    "                        [--mask-memory N] [--trace FILE.csv] [--noisy SEED] [--beta B]\n"
    "  --beta: the policy's beta-consistency threshold (eq. 7; default 0.05, policy_node's;\n"
    "  0: plain argmax).\n"
    "  --noisy: the policy acts with fresh NoisyNet noise each decision (seeded per run from\n"
    "  SEED), as policy_node with noisy: true; default: the mean weights.\n"
    "  --trace: the policy's decisions, a CSV row each (pose, speed, action indices before and\n"
    "  after the mask, how many actions the mask allowed), for diagnosing stalls.\n"
    "  --action-mask: the policy with the safety action mask (on), without (off), or as its card\n"
    "  says (card, the default). --mask-memory N: scans whose returns the mask remembers\n"
    "  (default 10, the last second; 1: the latest scan only).\n"
    "  Held-out training-kind worlds of M x M m with seeds S, S+1, ... (default 900000, above\n"
    "  every training seed), or one world file with a new start per run.\n";

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string model, world_file, output, trace_file,
        agents_text = "policy,random,reactive,frontier";
    int runs = 5;
    double size = 22.0, time_limit = 300.0;
    std::uint64_t seed = 900000;
    bool have_start = false;
    sim::Pose2 start;
    std::optional<bool> action_mask;
    std::optional<std::uint64_t> noise_seed;
    int mask_memory = learning::ExplorationEnvConfig{}.action_mask.recent_scans;
    double beta = 0.05;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--model")
        model = next();
      else if (a == "--runs")
        runs = std::stoi(next());
      else if (a == "--world-size")
        size = std::stod(next());
      else if (a == "--world")
        world_file = next();
      else if (a == "--time-limit")
        time_limit = std::stod(next());
      else if (a == "--seed")
        seed = std::stoull(next());
      else if (a == "--agents")
        agents_text = next();
      else if (a == "--output")
        output = next();
      else if (a == "--trace")
        trace_file = next();
      else if (a == "--noisy")
        noise_seed = std::stoull(next());
      else if (a == "--mask-memory")
        mask_memory = std::stoi(next());
      else if (a == "--beta") {
        beta = std::stod(next());
        if (!(beta >= 0.0 && beta <= 1.0)) throw std::invalid_argument("--beta must be in [0, 1]");
      } else if (a == "--action-mask") {
        const std::string v = next();
        if (v == "on")
          action_mask = true;
        else if (v == "off")
          action_mask = false;
        else if (v != "card")
          throw std::invalid_argument("--action-mask '" + v + "': must be card, on or off");
      } else if (a == "--start") {
        const std::vector<std::string> v = split(next());
        if (v.size() != 3) throw std::invalid_argument("--start wants X,Y,YAW");
        start.x = std::stod(v[0]);
        start.y = std::stod(v[1]);
        start.yaw = std::stod(v[2]);
        have_start = true;
      } else {
        std::cerr << kUsage;
        return 2;
      }
    }
    const std::vector<std::string> agents = split(agents_text);
    if (runs < 1 || !(time_limit > 0.0) || agents.empty()) {
      std::cerr << kUsage;
      return 2;
    }
    if (model.empty()) model = learning::resolvePath("models/compact.yaml");
    const nn::ModelCard card = nn::ModelCard::fromFile(model);
    learning::ExplorationEnvConfig env_config;
    env_config.max_steps = static_cast<int>(std::lround(time_limit * 10.0));
    env_config.action_mask.recent_scans = mask_memory;
    env_config.remember_returns = action_mask;  // unset: as the card says
    learning::ExplorationEnv env(env_config, card);
    std::shared_ptr<const sim::World> file_world;
    if (!world_file.empty()) {
      sim::WorldSource source;
      source.type = "sdf";
      source.file = world_file;
      file_world = sim::loadWorld(source);
    }
    std::ofstream csv;
    if (!output.empty()) {
      csv.open(output);
      csv << "agent,run,seed,success,collision,time,path_length,explored_area,explored_ratio,"
             "return,steps,collided_with,collision_command,collision_speed,collision_turn,"
             "nearest_ahead,nearest_ahead_1s,nearest_around\n";
    }
    std::ofstream trace;
    if (!trace_file.empty()) {
      trace.open(trace_file);
      if (!trace) throw std::invalid_argument("--trace: cannot write " + trace_file);
      learning::GreedyPolicyAgent::writeTraceHeader(trace);
    }
    std::cout << "agent     runs  success  collisions  time to rho>0.9 s (mean sd)  path m (mean "
                 "sd)  explored ratio  return\n";
    for (const std::string& name : agents) {
      std::vector<double> times, paths, ratios, returns;
      int successes = 0, collisions = 0;
      for (int r = 0; r < runs; ++r) {
        const std::uint64_t s = seed + static_cast<std::uint64_t>(r);
        std::unique_ptr<learning::Teacher> agent;
        if (name == "policy") {
          auto policy = std::make_unique<learning::GreedyPolicyAgent>(model, beta, action_mask);
          if (trace) policy->setTrace(&trace, r);
          if (noise_seed)
            policy->setNoise(*noise_seed * 1000003ULL + static_cast<std::uint64_t>(r));
          agent = std::move(policy);
        } else if (name == "random")
          agent = std::make_unique<learning::RandomAgent>(s);
        else if (name == "reactive")
          agent = std::make_unique<learning::ReactiveAgent>();
        else if (name == "frontier")
          agent = std::make_unique<learning::FrontierTeacher>();
        else
          throw std::invalid_argument("unknown agent " + name);
        const auto world =
            file_world ? file_world
                       : std::make_shared<const sim::World>(
                             sim::generateTrainingWorld(sim::trainingWorldConfig(s, size, size)));
        if (have_start) {
          env.reset(world, start, s);
        } else {
          env.reset(world, s);
        }
        const learning::AgentRun run = learning::runAgent(&env, agent.get());
        if (run.success) {
          ++successes;
          times.push_back(run.time);
          paths.push_back(run.path_length);
        }
        if (run.collision) ++collisions;
        ratios.push_back(run.explored_ratio);
        returns.push_back(run.extrinsic_return);
        if (csv) {
          csv << name << ',' << r << ',' << s << ',' << run.success << ',' << run.collision << ','
              << run.time << ',' << run.path_length << ',' << run.explored_area << ','
              << run.explored_ratio << ',' << run.extrinsic_return << ',' << run.steps << ','
              << run.collided_with << ',' << run.collision_command << ',' << run.collision_speed
              << ',' << run.collision_turn << ',' << run.nearest_ahead << ','
              << run.nearest_ahead_1s << ',' << run.nearest_around << '\n';
        }
      }
      char line[256];
      std::snprintf(line, sizeof(line),
                    "%-9s %4d  %5.0f %%  %10d  %8.1f %6.1f               %7.1f %6.1f    %6.3f  "
                    "%7.1f\n",
                    name.c_str(), runs, 100.0 * successes / runs, collisions, mean(times),
                    stddev(times), mean(paths), stddev(paths), mean(ratios), mean(returns));
      std::cout << line << std::flush;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "compare_policies: " << e.what() << "\n";
    return 1;
  }
}
