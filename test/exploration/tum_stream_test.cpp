#include "lidar_active_slam/exploration/tum_stream.hpp"

#include <malloc.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace lidar_active_slam::exploration {
namespace {

namespace fs = std::filesystem;

fs::path freshFolder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("las_tum_stream_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string contents(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TumPose poseAt(int i) {
  TumPose p;
  p.time = 100.0 + 0.02 * i;
  p.x = 0.01 * i;
  p.y = -0.003 * i;
  p.z = 0.05;
  p.qz = std::sin(0.001 * i);
  p.qw = std::cos(0.001 * i);
  return p;
}

TEST(TumStream, WritesTheSameFileAsTumTrajectory) {
  const fs::path dir = freshFolder("same");
  TumStream stream((dir / "trajectory.tum").string());
  TumTrajectory reference;
  for (int i = 0; i < 1000; ++i) {
    TumPose p = poseAt(i);
    if (i % 97 == 5) p.x = std::numeric_limits<double>::quiet_NaN();  // refused by both
    if (i % 101 == 7) p.qw = 2.0;                                     // not a unit quaternion
    if (i % 89 == 3) p.time = 0.0;                                    // back in time
    EXPECT_EQ(stream.add(p), reference.add(p)) << "pose " << i;
  }
  EXPECT_EQ(stream.size(), reference.poses().size());
  EXPECT_LT(stream.size(), 1000u);
  stream.publish();
  reference.write((dir / "reference.tum").string());
  EXPECT_EQ(contents(dir / "trajectory.tum"), contents(dir / "reference.tum"));
  EXPECT_EQ(readTum((dir / "trajectory.tum").string()).size(), stream.size());
}

TEST(TumStream, PublishesWhatCameSoFarAndKeepsGoing) {
  const fs::path dir = freshFolder("again");
  const fs::path path = dir / "ground_truth.tum";
  {
    std::ofstream(path) << "# a previous run\n";
    TumStream stream(path.string());
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(stream.add(poseAt(i)));
    // Until publish() the previous file stays as it was; the poses go to the working file.
    EXPECT_EQ(contents(path), "# a previous run\n");
    EXPECT_TRUE(fs::exists(stream.workingPath()));
    stream.publish();
    EXPECT_EQ(readTum(path.string()).size(), 10u);
    EXPECT_EQ(readTum(stream.workingPath()).size(), 10u);
    for (int i = 10; i < 25; ++i) ASSERT_TRUE(stream.add(poseAt(i)));
    EXPECT_EQ(readTum(path.string()).size(), 10u);
    stream.publish();
    const std::vector<TumPose> back = readTum(path.string());
    ASSERT_EQ(back.size(), 25u);
    EXPECT_NEAR(back.back().time, poseAt(24).time, 1e-6);
    EXPECT_NEAR(back.back().qz, poseAt(24).qz, 1e-9);
  }
  // Destroyed: the working file is gone, the published one stays, nothing else is left beside it.
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "ground_truth.tum");
  }
  EXPECT_EQ(files, 1u);
}

TEST(TumStream, AnEmptyStreamPublishesTheHeaderOnly) {
  const fs::path dir = freshFolder("empty");
  TumStream stream((dir / "trajectory.tum").string());
  stream.publish();
  EXPECT_TRUE(readTum((dir / "trajectory.tum").string()).empty());
  EXPECT_EQ(contents(dir / "trajectory.tum"), "# timestamp tx ty tz qx qy qz qw\n");
}

TEST(TumStream, AdoptsTheWholeLinesAKilledInstanceLeftAndRemovesItsFile) {
  const fs::path dir = freshFolder("adopt");
  const fs::path previous = dir / ".trajectory.stream-1.tum";
  {
    std::ofstream out(previous);
    out << "# timestamp tx ty tz qx qy qz qw\n";
    for (int i = 0; i < 3; ++i) {
      const TumPose p = poseAt(i);
      out << std::fixed << p.time << " " << p.x << " " << p.y << " " << p.z << " " << p.qx << " "
          << p.qy << " " << p.qz << " " << p.qw << "\n";
    }
    out << "100.1 nan 0 0 0 0 0 1\n";  // refused by add(): not finite
    out << "99.0 0 0 0 0 0 0 1\n";     // refused: older than the last
    out << "100.2 0.5 0.5 0 0 0 0 1 junk\n";
    out << "100.3 0.5 0.";  // cut short by the kill, no newline
  }
  TumStream stream((dir / "trajectory.tum").string());
  const std::vector<TumPose> taken = stream.adopt(previous.string());
  ASSERT_EQ(taken.size(), 3U);
  EXPECT_DOUBLE_EQ(taken[2].time, poseAt(2).time);
  EXPECT_FALSE(fs::exists(previous));
  EXPECT_EQ(stream.size(), 3U);
  EXPECT_FALSE(stream.add(poseAt(1))) << "a pose older than the adopted ones";
  EXPECT_TRUE(stream.add(poseAt(3)));
  stream.publish();
  const std::vector<TumPose> written = readTum((dir / "trajectory.tum").string());
  ASSERT_EQ(written.size(), 4U);
  EXPECT_NEAR(written[3].x, poseAt(3).x, 1e-6);
  // Nothing to adopt: a missing file, or the stream's own working file.
  TumStream other((dir / "other.tum").string());
  EXPECT_TRUE(other.adopt((dir / "missing.tum").string()).empty());
  EXPECT_TRUE(other.adopt(other.workingPath()).empty());
  EXPECT_TRUE(fs::exists(other.workingPath()));
}

TEST(TumStream, FlushPutsEveryPoseInTheWorkingFileForTheNextInstance) {
  const fs::path dir = freshFolder("flush");
  TumStream stream((dir / "trajectory.tum").string());
  for (int i = 0; i < 3; ++i) stream.add(poseAt(i));
  ASSERT_TRUE(stream.flush());
  // What a restarted instance would find if this one were killed now.
  fs::copy_file(stream.workingPath(), dir / "left_behind.tum");
  TumStream next((dir / "next.tum").string());
  EXPECT_EQ(next.adopt((dir / "left_behind.tum").string()).size(), 3U);
}

TEST(TumStream, AMissingFolderIsRefusedWithItsName) {
  const fs::path dir = freshFolder("missing") / "not_there";
  try {
    TumStream stream((dir / "trajectory.tum").string());
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("not_there"), std::string::npos) << error.what();
  }
}

TEST(TumStream, ALongRunKeepsOnlyTheLastPoseInMemory) {
  // 20,000 poses (1.3 MB as TumPoses; an hour at 50 Hz is 180,000): the heap in use does not grow
  // by more than the file buffer, the file does. (Under AddressSanitizer mallinfo2 reads 0: no
  // check.)
  const fs::path dir = freshFolder("long");
  TumStream stream((dir / "trajectory.tum").string());
  ASSERT_TRUE(stream.add(poseAt(0)));
  const std::size_t heap_before = ::mallinfo2().uordblks;
  for (int i = 1; i < 20000; ++i) ASSERT_TRUE(stream.add(poseAt(i)));
  const std::size_t heap_after = ::mallinfo2().uordblks;
  EXPECT_LT(heap_after, heap_before + 64 * 1024) << heap_before << " -> " << heap_after << " bytes";
  stream.publish();
  EXPECT_EQ(readTum((dir / "trajectory.tum").string()).size(), 20000u);
}

}  // namespace
}  // namespace lidar_active_slam::exploration
