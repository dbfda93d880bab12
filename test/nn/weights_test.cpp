// Model cards and safetensors: round trips, and every way a file can be wrong.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "lidar_active_slam/nn/dual_branch_network.hpp"
#include "lidar_active_slam/nn/model_card.hpp"
#include "lidar_active_slam/nn/safetensors.hpp"

namespace lidar_active_slam::nn {
namespace {

const std::string kModels = std::string(LAS_SOURCE_DIR) + "/models/";

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("las_nn_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeAll(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The message of the WeightFileError that `f` throws, or "no error".
template <typename F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const std::exception& error) {
    return error.what();
  }
  return "no error";
}

class WeightFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    card_ = ModelCard::fromFile(kModels + "compact.yaml");
    path_ = tempPath("compact.safetensors");
    DualBranchQNetwork network(card_);
    network.initialise(3);
    network.saveWeights(path_);
    bytes_ = readAll(path_);
    std::memcpy(&header_length_, bytes_.data(), 8);
  }
  void TearDown() override { std::filesystem::remove(path_); }

  std::string header() const { return bytes_.substr(8, header_length_); }
  // Rewrites the file with a new header (padded to the old length) and the old data.
  void replaceHeader(std::string text) {
    ASSERT_LE(text.size(), header_length_);
    text.append(header_length_ - text.size(), ' ');
    writeAll(path_, bytes_.substr(0, 8) + text + bytes_.substr(8 + header_length_));
  }
  std::string loadError() {
    DualBranchQNetwork network(card_);
    return errorOf([&] { network.loadWeights(path_); });
  }

  ModelCard card_;
  std::string path_;
  std::string bytes_;
  std::uint64_t header_length_ = 0;
};

TEST(ModelCard, ShippedCardsParseWithThePaperActionTables) {
  for (const std::string name : {"paper", "compact"}) {
    const ModelCard card = ModelCard::fromFile(kModels + name + ".yaml");
    EXPECT_EQ(card.name, name);
    EXPECT_EQ(card.linear_actions.size(), 9U);
    ASSERT_EQ(card.angular_actions.size(), 9U);
    EXPECT_DOUBLE_EQ(card.linear_actions[4], 0.8);
    EXPECT_NEAR(card.angular_actions[0], -M_PI / 3.0, 1e-12);
    EXPECT_NEAR(card.angular_actions[5], M_PI / 12.0, 1e-12);
    EXPECT_DOUBLE_EQ(card.depth_input.normalisation.divide_by, 80.0);
    EXPECT_NE(card.map_input.encoding.find("unknown 0.5"), std::string::npos);
    EXPECT_NO_THROW(DualBranchQNetwork{card});
  }
}

TEST(ModelCard, TheMaskedCardKeepsTheShapeWithAStopActionPoolingAndTheMask) {
  const ModelCard compact = ModelCard::fromFile(kModels + "compact.yaml");
  const ModelCard masked = ModelCard::fromFile(kModels + "compact_masked.yaml");
  EXPECT_FALSE(compact.action_mask);
  EXPECT_EQ(compact.map_input.pooling, "mean");
  EXPECT_TRUE(masked.action_mask);
  EXPECT_FALSE(compact.anti_stall);
  EXPECT_TRUE(masked.anti_stall);
  EXPECT_EQ(masked.map_input.pooling, "any_occupied");
  EXPECT_EQ(masked.depth_input.pooling, "mean");
  EXPECT_DOUBLE_EQ(masked.linear_actions[0], 0.0);
  // The same network: the compact weights load into it tensor for tensor.
  DualBranchQNetwork a(compact);
  DualBranchQNetwork b(masked);
  EXPECT_EQ(a.parameterCount(), b.parameterCount());
  EXPECT_NO_THROW(b.loadWeights(kModels + "compact.safetensors"));
  const std::string good = readAll(kModels + "compact_masked.yaml");
  const auto error = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return errorOf([&] { ModelCard::fromYaml(text, "card.yaml"); });
  };
  EXPECT_NE(error("pooling: any_occupied", "pooling: median").find("'median' is not one of"),
            std::string::npos);
  EXPECT_NE(error("action_mask: true", "action_mask: maybe").find("action_mask: is not true"),
            std::string::npos);
  EXPECT_NE(error("anti_stall: true", "anti_stall: 2").find("anti_stall: is not true"),
            std::string::npos);
  // Only a card whose slowest actions stand still may forbid standing still.
  EXPECT_NE(error("linear: [0.0,", "linear: [0.1,").find("does not stand still"),
            std::string::npos);
  std::string compact_text = readAll(kModels + "compact.yaml");
  compact_text += "anti_stall: true\n";
  EXPECT_NE(
      errorOf([&] { ModelCard::fromYaml(compact_text, "card.yaml"); }).find("does not stand still"),
      std::string::npos);
}

TEST(ModelCard, TheGuidedCardDrawsTheFrontierPathIntoItsMapAndNeedsItsRange) {
  const ModelCard guided = ModelCard::fromFile(kModels + "compact_guided.yaml");
  const ModelCard masked = ModelCard::fromFile(kModels + "compact_masked.yaml");
  EXPECT_EQ(guided.map_input.guide, "frontier_path");
  EXPECT_EQ(masked.map_input.guide, "");
  EXPECT_EQ(guided.depth_input.guide, "");
  EXPECT_DOUBLE_EQ(guided.map_input.normalisation.clamp_min, kGuidePathValue);
  DualBranchQNetwork a(masked);
  DualBranchQNetwork b(guided);
  EXPECT_EQ(a.parameterCount(), b.parameterCount());
  const std::string good = readAll(kModels + "compact_guided.yaml");
  const auto error = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return errorOf([&] { ModelCard::fromYaml(text, "card.yaml"); });
  };
  EXPECT_NE(error("guide: frontier_path", "guide: goal")
                .find("'goal' is not one of frontier_path, frontier_bearing"),
            std::string::npos);
  // The path's -1 must survive the normalisation.
  EXPECT_NE(error("clamp_min: -1.0, clamp_max: 1.0", "clamp_min: 0.0, clamp_max: 1.0")
                .find("must keep the path's -1"),
            std::string::npos);
  EXPECT_NE(error("divide_by: 1.0, clamp_min: -1.0", "divide_by: 2.0, clamp_min: -1.0")
                .find("must keep the path's -1"),
            std::string::npos);
  // The depth input takes the bearing only, and keeps its -1.
  EXPECT_NE(error("non_finite: 1.0}", "non_finite: 1.0}\n    guide: frontier_path")
                .find("takes frontier_bearing only"),
            std::string::npos);
  EXPECT_NE(error("non_finite: 1.0}", "non_finite: 1.0}\n    guide: frontier_bearing")
                .find("must keep the bearing's -1"),
            std::string::npos);
  EXPECT_NE(error("guide: frontier_path", "guide: frontier_bearing").find("frontier_path only"),
            std::string::npos);
  const ModelCard bearing = ModelCard::fromFile(kModels + "compact_guided_bearing.yaml");
  EXPECT_EQ(bearing.depth_input.guide, "frontier_bearing");
  EXPECT_EQ(bearing.map_input.guide, "frontier_path");
  EXPECT_TRUE(bearing.guided());
  EXPECT_FALSE(masked.guided());
  EXPECT_EQ(DualBranchQNetwork(bearing).parameterCount(), a.parameterCount());
}

TEST(ModelCard, BadCardsNameTheKey) {
  const std::string good = readAll(kModels + "compact.yaml");
  const auto error = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return errorOf([&] { DualBranchQNetwork network(ModelCard::fromYaml(text, "card.yaml")); });
  };
  EXPECT_NE(error("name: compact", "title: compact").find("card.yaml: name: missing"),
            std::string::npos);
  EXPECT_NE(error("type: relu", "type: tanh").find("'tanh' is not one of"), std::string::npos);
  EXPECT_NE(error("divide_by: 80.0", "divide_by: 0").find("divide_by = 0"), std::string::npos);
  EXPECT_NE(error("kernel: [4, 8]", "kernel: [4]").find("kernel: must be a list of 2"),
            std::string::npos);
  EXPECT_NE(error("architecture: dual_branch_d3qn", "architecture: resnet").find("resnet"),
            std::string::npos);
  // A kernel larger than its input is a shape error naming the layer.
  EXPECT_NE(error("kernel: [8, 8]", "kernel: [80, 8]").find("branches.map[0] (conv2d)"),
            std::string::npos);
  // A stream that does not end in one value per action.
  EXPECT_NE(error("{type: noisy_linear, out: 1}", "{type: noisy_linear, out: 2}")
                .find("streams.value ends in [2]"),
            std::string::npos);
  // Regression (fuzzing, test/fuzz/regressions/model_card/): a scalar where a map belongs threw
  // YAML::BadSubscript past the card's std::invalid_argument.
  const std::string head = good.substr(0, good.find("actions:"));
  EXPECT_NE(errorOf([&] {
              ModelCard::fromYaml(head + "actions: 5\n", "card.yaml");
            }).find("card.yaml: actions.linear: missing"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              ModelCard::fromYaml(head + "actions: [1, 2]\n", "card.yaml");
            }).find("actions.linear: missing"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              ModelCard::fromFile("/nonexistent/card.yaml");
            }).find("cannot read model card /nonexistent/card.yaml"),
            std::string::npos);
}

TEST(Safetensors, RoundTripIsBitExactWithMetadata) {
  const std::string path = tempPath("round.safetensors");
  const float a[6] = {1.0F, -2.5F, 3.25F, 0.0F, 1e-30F, -7.0F};
  const float b[2] = {42.0F, -0.125F};
  writeSafetensors(path, {{"a", {2, 3}, a}, {"b.bias", {2}, b}}, {{"model_card", "x"}});
  const SafetensorsFile file = readSafetensors(path);
  ASSERT_EQ(file.tensors.size(), 2U);
  EXPECT_EQ(file.tensors.at("a").shape(), (std::vector<int>{2, 3}));
  EXPECT_EQ(std::memcmp(file.tensors.at("a").data(), a, sizeof(a)), 0);
  EXPECT_EQ(std::memcmp(file.tensors.at("b.bias").data(), b, sizeof(b)), 0);
  EXPECT_EQ(file.metadata.at("model_card"), "x");
  // The header length is 8-byte little-endian and the JSON names offsets into the data section.
  const std::string bytes = readAll(path);
  std::uint64_t length = 0;
  std::memcpy(&length, bytes.data(), 8);
  EXPECT_EQ(bytes.size(), 8 + length + sizeof(a) + sizeof(b));
  EXPECT_NE(bytes.find("\"data_offsets\":[0,24]"), std::string::npos);
  std::filesystem::remove(path);
}

TEST_F(WeightFiles, NetworkRoundTripGivesTheSameQValues) {
  DualBranchQNetwork original(card_);
  original.initialise(3);
  DualBranchQNetwork loaded(card_);
  loaded.loadWeights(path_);
  Tensor depth({3, 16, 256});
  Tensor map({3, 64, 64});
  for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = static_cast<float>(i % 17) / 17.0F;
  for (std::size_t i = 0; i < map.size(); ++i) map[i] = static_cast<float>(i % 3) * 0.5F;
  const QValues a = original.forward(depth, map);
  const QValues b = loaded.forward(depth, map);
  EXPECT_EQ(a.linear, b.linear);
  EXPECT_EQ(a.angular, b.angular);
}

TEST_F(WeightFiles, TruncatedFilesAreRefused) {
  writeAll(path_, bytes_.substr(0, 5));
  EXPECT_NE(loadError().find("truncated: 5 bytes, fewer than the 8-byte header length"),
            std::string::npos);
  writeAll(path_, bytes_.substr(0, 8 + header_length_ / 2));
  EXPECT_NE(loadError().find("truncated: the header claims"), std::string::npos);
  writeAll(path_, bytes_.substr(0, bytes_.size() - 4));
  EXPECT_NE(loadError().find("truncated: tensor '"), std::string::npos) << loadError();
  EXPECT_NE(loadError().find("ends at data byte"), std::string::npos);
}

TEST_F(WeightFiles, AWrongDtypeIsRefused) {
  std::string text = header();
  const std::size_t at = text.find("\"F32\"");
  text.replace(at, 5, "\"F16\"");
  replaceHeader(text);
  EXPECT_NE(loadError().find("has dtype \"F16\"; only F32 is supported"), std::string::npos);
}

TEST_F(WeightFiles, NaNAndInfiniteWeightsAreRefused) {
  for (const float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    std::string bytes = bytes_;
    std::memcpy(bytes.data() + 8 + header_length_ + 40, &bad, 4);  // element 10 of the data
    writeAll(path_, bytes);
    const std::string why = loadError();
    EXPECT_NE(why.find(std::isnan(bad) ? "holds NaN at element" : "holds an infinite value"),
              std::string::npos)
        << why;
  }
}

TEST_F(WeightFiles, AFileOfAnotherCardIsRefused) {
  // A shape that differs from the card.
  std::string text = header();
  const std::string from = "\"shape\":[256,1344]";
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << text.substr(0, 300);
  DualBranchQNetwork network(card_);
  network.initialise(1);
  std::vector<NamedTensor> tensors;
  Tensor odd({256, 1343});
  for (auto& [name, tensor] : network.namedParameters()) {
    if (tensor->shape() == std::vector<int>{256, 1344}) {
      tensors.push_back({name, odd.shape(), odd.data()});
    } else {
      tensors.push_back({name, tensor->shape(), tensor->data()});
    }
  }
  writeSafetensors(path_, tensors);
  EXPECT_NE(loadError().find("tensor 'depth.6.weight' has shape [256, 1343] but the card wants "
                             "[256, 1344] (model card 'compact')"),
            std::string::npos)
      << loadError();
  // A missing tensor, and one the card does not name.
  tensors.pop_back();
  writeSafetensors(path_, tensors);
  EXPECT_NE(loadError().find("lacks tensor 'angular_advantage.2.bias_sigma'"), std::string::npos)
      << loadError();
  const float extra = 1.0F;
  tensors.push_back(
      {"angular_advantage.2.bias_sigma", {9}, network.namedParameters().back().second->data()});
  tensors.push_back({"spare", {1}, &extra});
  writeSafetensors(path_, tensors);
  EXPECT_NE(loadError().find("holds tensor 'spare' that the model card does not name"),
            std::string::npos);
  // The paper card refuses the compact file.
  DualBranchQNetwork paper(ModelCard::fromFile(kModels + "paper.yaml"));
  network.saveWeights(path_);
  EXPECT_NE(errorOf([&] { paper.loadWeights(path_); }).find("but the card wants"),
            std::string::npos);
}

TEST_F(WeightFiles, MalformedHeadersAreRefused) {
  replaceHeader("{\"a\": [1, 2]");
  EXPECT_NE(loadError().find("header is not JSON"), std::string::npos);
  replaceHeader("{\"a\": {\"dtype\": \"F32\", \"shape\": [2], \"data_offsets\": [0, 4]}}");
  EXPECT_NE(loadError().find("needs 8 bytes but data_offsets [0,4] span 4"), std::string::npos);
  replaceHeader("{\"a\": {\"dtype\": \"F32\", \"shape\": [1]}}");
  EXPECT_NE(loadError().find("lacks dtype, shape or data_offsets"), std::string::npos);
  replaceHeader(
      "{\"a\": {\"dtype\": \"F32\", \"shape\": [2], \"data_offsets\": [0, 8]},"
      "\"b\": {\"dtype\": \"F32\", \"shape\": [2], \"data_offsets\": [4, 12]}}");
  EXPECT_NE(loadError().find("two tensors overlap"), std::string::npos);
  EXPECT_NE(errorOf([] { readSafetensors("/nonexistent.safetensors"); }).find("cannot open"),
            std::string::npos);
}

TEST(CommittedWeights, CompactWeightsMatchTheirCardAndTheSeededInitialisation) {
  const ModelCard card = ModelCard::fromFile(kModels + "compact.yaml");
  DualBranchQNetwork committed(card);
  committed.loadWeights(kModels + card.weights);
  DualBranchQNetwork fresh(card);
  fresh.initialise(1);
  const auto a = committed.namedParameters();
  const auto b = fresh.namedParameters();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::memcmp(a[i].second->data(), b[i].second->data(), a[i].second->size() * 4), 0)
        << a[i].first << ": regenerate with init_model --card models/compact.yaml --seed 1";
  }
}

// Saves are atomic (checkpoints and models): a process killed at random moments while it writes
// weights file after weights file always leaves one that reads whole, one of the two it wrote.
TEST(Safetensors, AKillDuringASaveLeavesAWholeFile) {
  const std::filesystem::path dir = tempPath("kill");
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "weights.safetensors").string();
  std::vector<float> small(300000, 1.0F);
  std::vector<float> large(900000, 2.0F);
  const std::vector<NamedTensor> a = {{"w", {300, 1000}, small.data()}};
  const std::vector<NamedTensor> b = {{"w", {900, 1000}, large.data()}};
  writeSafetensors(path, a);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> delay_us(0, 40000);
  for (int round = 0; round < 12; ++round) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (int i = 0;; ++i) writeSafetensors(path, i % 2 == 0 ? b : a);
    }
    ::usleep(static_cast<useconds_t>(delay_us(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    SafetensorsFile file;
    ASSERT_NO_THROW(file = readSafetensors(path)) << "round " << round << ": a torn file";
    ASSERT_EQ(file.tensors.count("w"), 1U);
    const Tensor& w = file.tensors.at("w");
    const bool is_a = w.size() == small.size() && w[0] == 1.0F && w[w.size() - 1] == 1.0F;
    const bool is_b = w.size() == large.size() && w[0] == 2.0F && w[w.size() - 1] == 2.0F;
    EXPECT_TRUE(is_a || is_b) << "round " << round;
  }
  std::filesystem::remove_all(dir);  // with the temporaries the killed saves left beside it
}

}  // namespace
}  // namespace lidar_active_slam::nn
