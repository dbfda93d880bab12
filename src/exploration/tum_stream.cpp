#include "lidar_active_slam/exploration/tum_stream.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "lidar_active_slam/common/atomic_file.hpp"

namespace lidar_active_slam::exploration {

namespace {

const char kHeader[] = "# timestamp tx ty tz qx qy qz qw\n";

}  // namespace

TumStream::TumStream(const std::string& path) : path_(path) {
  const std::filesystem::path target(path);
  working_path_ =
      (target.parent_path() / ("." + target.stem().string() + ".stream-" +
                               std::to_string(::getpid()) + target.extension().string()))
          .string();
  out_ = std::fopen(working_path_.c_str(), "w");
  if (out_ == nullptr) throw std::runtime_error("cannot write the trajectory " + working_path_);
  write_failed_ = std::fputs(kHeader, out_) < 0;
}

TumStream::~TumStream() {
  std::fclose(out_);
  std::remove(working_path_.c_str());
}

bool TumStream::add(const TumPose& p) {
  // The same pose would be refused by TumTrajectory::add, so that both write the same file.
  TumTrajectory check;
  if (size_ > 0) check.add(last_);
  if (!check.add(p)) return false;
  last_ = p;
  ++size_;
  if (std::fprintf(out_, "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.time, p.x, p.y, p.z, p.qx,
                   p.qy, p.qz, p.qw) < 0) {
    write_failed_ = true;
  }
  return true;
}

void TumStream::publish() {
  if (write_failed_ || std::fflush(out_) != 0) {
    throw std::runtime_error("error writing the trajectory " + working_path_);
  }
  common::writeAtomically(path_, [this](const std::string& temporary) {
    std::filesystem::copy_file(working_path_, temporary,
                               std::filesystem::copy_options::overwrite_existing);
  });
}

}  // namespace lidar_active_slam::exploration
