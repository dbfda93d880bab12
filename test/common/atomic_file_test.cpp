#include "lidar_active_slam/common/atomic_file.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

namespace lidar_active_slam::common {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() / ("atomic_file_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "record.json").string();
    writeText(path_, "the previous record");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::size_t filesInDir() const {
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir_),
                                                  std::filesystem::directory_iterator()));
  }

  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(AtomicFile, ReplacesTheFileAndLeavesNoTemporary) {
  std::string used;
  writeAtomically(path_, [&used](const std::string& temporary) {
    used = temporary;
    writeText(temporary, "the new record");
  });
  EXPECT_EQ(read(path_), "the new record");
  EXPECT_EQ(filesInDir(), 1U);
  EXPECT_EQ(std::filesystem::path(used).parent_path(), dir_);
  EXPECT_EQ(std::filesystem::path(used).extension(), ".json") << "writers pick formats by it";
  EXPECT_NE(used, path_);
}

TEST_F(AtomicFile, AFailedWriteLeavesThePreviousFile) {
  EXPECT_THROW(writeAtomically(path_,
                               [](const std::string& temporary) {
                                 writeText(temporary, "half a rec");
                                 throw std::runtime_error("disk full");
                               }),
               std::runtime_error);
  EXPECT_EQ(read(path_), "the previous record");
  EXPECT_EQ(filesInDir(), 1U) << "the temporary file was left behind";
  // A writer that writes nothing is a failure too, not an empty file.
  EXPECT_THROW(writeAtomically(path_, [](const std::string&) {}), std::runtime_error);
  EXPECT_EQ(read(path_), "the previous record");
}

TEST_F(AtomicFile, AKillDuringTheWriteLeavesThePreviousFileWhole) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    writeAtomically(path_, [](const std::string& temporary) {
      std::ofstream out(temporary);
      out << "half of the new rec";
      out.flush();
      ::kill(::getpid(), SIGKILL);  // killed in the middle of the save
    });
    ::_exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(read(path_), "the previous record");
}

TEST_F(AtomicFile, SeveralFilesAreAllWrittenBeforeAnyIsReplaced) {
  const std::string image = (dir_ / "map.pgm").string();
  const std::string yaml = (dir_ / "map.yaml").string();
  writeText(image, "old image");
  writeText(yaml, "old yaml");
  EXPECT_THROW(writeAtomically({image, yaml},
                               [](const std::vector<std::string>& temporary) {
                                 writeText(temporary[0], "new image");
                                 throw std::runtime_error("the yaml failed");
                               }),
               std::runtime_error);
  EXPECT_EQ(read(image), "old image");
  EXPECT_EQ(read(yaml), "old yaml");
  writeAtomically({image, yaml}, [](const std::vector<std::string>& temporary) {
    writeText(temporary[0], "new image");
    writeText(temporary[1], "new yaml");
  });
  EXPECT_EQ(read(image), "new image");
  EXPECT_EQ(read(yaml), "new yaml");
  EXPECT_EQ(filesInDir(), 3U);
}

TEST(AtomicFilePath, TheTemporaryIsHiddenBesideTheFileWithItsExtension) {
  const std::string temporary = temporaryPathFor("/some/folder/map.png");
  EXPECT_EQ(temporary, "/some/folder/.map.tmp-" + std::to_string(::getpid()) + ".png");
  EXPECT_EQ(temporaryPathFor("run.csv"), ".run.tmp-" + std::to_string(::getpid()) + ".csv");
}

}  // namespace
}  // namespace lidar_active_slam::common
