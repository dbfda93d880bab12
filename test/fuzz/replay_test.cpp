// Replays a fuzz target's committed inputs as a unit test, in every build (gcc, and ASan + UBSan
// under make test SANITIZE=1): the seed corpus test/fuzz/corpus/<target>/ and the inputs of fixed
// crashes, test/fuzz/regressions/<target>/. An input that makes the target throw or crash fails.
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <gtest/gtest.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

TEST(FuzzReplay, EveryCommittedInputIsHandled) {
  const std::filesystem::path root = std::filesystem::path(LAS_SOURCE_DIR) / "test" / "fuzz";
  std::size_t inputs = 0;
  for (const char* folder : {"corpus", "regressions"}) {
    const std::filesystem::path dir = root / folder / LAS_FUZZ_TARGET;
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (!entry.is_regular_file()) continue;
      std::ifstream in(entry.path(), std::ios::binary);
      const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                            std::istreambuf_iterator<char>());
      try {
        LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
      } catch (const std::exception& error) {
        ADD_FAILURE() << entry.path() << ": " << error.what();
      }
      ++inputs;
    }
  }
  EXPECT_GT(inputs, 0U) << "no committed inputs for " << LAS_FUZZ_TARGET;
}

}  // namespace
