// train_policy: trains the DBD3QNN policy on ExplorationEnv (Algorithm 1), or draws a training
// curve over several runs. See README "Training the policy".
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "lidar_active_slam/learning/frontier_teacher.hpp"
#include "lidar_active_slam/learning/trainer.hpp"

namespace fs = std::filesystem;
using namespace lidar_active_slam;

namespace {

const char* kUsage =
    "usage: train_policy --config FILE --output DIR [--resume DIR] [--seed S]\n"
    "                    [--max-seconds T] [--export NAME] [--no-train]\n"
    "       train_policy --curve OUT.png [--column NAME] --variant LABEL DIR [DIR ...]\n"
    "                    [--variant LABEL DIR ...]\n"
    "  --resume DIR     continue from DIR/checkpoint.safetensors (the replay starts empty)\n"
    "  --max-seconds T  stop (with a checkpoint) after T s of wall time\n"
    "  --export NAME    write models/NAME.safetensors and models/NAME.yaml (card) at the end\n"
    "  --no-train       only resume and export (or evaluate the resumed weights)\n"
    "  touch DIR/STOP   ends a running training at its next phase, with a checkpoint\n"
    "  --curve          mean and +-1 sd band over the runs of each variant (training.csv)\n";

// The source card with the exported weights' name and the run's provenance.
void exportModel(learning::Trainer& trainer, const std::string& name, const std::string& source) {
  const fs::path models = fs::path(learning::resolvePath("models"));
  const fs::path weights = models / (name + ".safetensors");
  trainer.online().saveWeights(weights.string());
  std::ifstream in(learning::resolvePath(trainer.config().model_card));
  std::stringstream card;
  card << in.rdbuf();
  std::string text = card.str();
  text = std::regex_replace(text, std::regex("(^|\n)name: [^\n]*"), "$1name: " + name);
  text = std::regex_replace(text, std::regex("(^|\n)weights: [^\n]*"),
                            "$1weights: " + name + ".safetensors");
  std::ostringstream head;
  head << "# Trained by train_policy (weights of " << source << "): iteration "
       << trainer.iteration() << ", " << trainer.updates() << " updates, " << trainer.episodes()
       << " episodes, config " << trainer.config().model_card << " card.\n";
  std::ofstream((models / (name + ".yaml")).string()) << head.str() << text;
  std::cout << "exported " << weights.string() << " and its card\n";
}

int drawCurves(int argc, char** argv) {
  std::string out, column = "avg_return";
  std::vector<learning::CurveSeries> series;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--curve" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--column" && i + 1 < argc) {
      column = argv[++i];
    } else if (a == "--variant" && i + 1 < argc) {
      series.push_back({argv[++i], {}});
    } else if (!series.empty()) {
      series.back().runs.push_back(
          learning::readCsvColumns((fs::path(a) / "training.csv").string(), "iteration", column));
    } else {
      std::cerr << kUsage;
      return 2;
    }
  }
  learning::writeTrainingCurve(out, column + " over training", column, series);
  std::cout << "wrote " << out << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    for (int i = 1; i < argc; ++i) {
      if (std::string(argv[i]) == "--curve") return drawCurves(argc, argv);
    }
    std::string config_path, output, resume, export_name;
    long seed = -1;
    double max_seconds = 0.0;
    bool train = true;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--config") {
        config_path = next();
      } else if (a == "--output") {
        output = next();
      } else if (a == "--resume") {
        resume = next();
      } else if (a == "--seed") {
        seed = std::stol(next());
      } else if (a == "--max-seconds") {
        max_seconds = std::stod(next());
      } else if (a == "--export") {
        export_name = next();
      } else if (a == "--no-train") {
        train = false;
      } else if (a == "--help" || a == "-h") {
        std::cout << kUsage;
        return 0;
      } else {
        std::cerr << "unknown argument " << a << "\n" << kUsage;
        return 2;
      }
    }
    if (config_path.empty() || output.empty()) {
      std::cerr << kUsage;
      return 2;
    }
    learning::TrainerConfig config = learning::loadTrainerConfig(config_path);
    if (seed >= 0) config.seed = static_cast<unsigned long>(seed);
    learning::Trainer trainer(config, output);
    if (config.demonstration_steps > 0 || config.demonstration_episode_fraction > 0.0 ||
        config.teacher_labels) {
      trainer.setTeacherFactory([] { return std::make_unique<learning::FrontierTeacher>(); });
      std::cout << "frontier-planner demonstrations for the first " << config.demonstration_steps
                << " iterations, then in " << config.demonstration_episode_fraction * 100.0
                << " % of the episodes; advice on the agent's steps: "
                << (config.teacher_labels ? "yes (DAgger)" : "no") << "\n";
    }
    if (!resume.empty()) {
      trainer.resume(resume);
      std::cout << "resumed from " << resume << " at iteration " << trainer.iteration() << "\n";
    }
    if (train) {
      trainer.run(max_seconds, &std::cout, 10.0);
      std::cout << trainer.profileReport();
    }
    try {
      learning::writeTrainingCurve(
          (fs::path(output) / "curve.png").string(), "average episodic reward", "avg_return",
          {{fs::path(config_path).stem().string(),
            {learning::readCsvColumns((fs::path(output) / "training.csv").string(), "iteration",
                                      "avg_return")}}});
    } catch (const std::exception& e) {
      std::cout << "no curve yet: " << e.what() << "\n";
    }
    if (!export_name.empty()) exportModel(trainer, export_name, train ? output : resume);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "train_policy: " << e.what() << "\n";
    return 1;
  }
}
