#include "lidar_active_slam/exploration/tum_stream.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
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

std::vector<TumPose> TumStream::adopt(const std::string& previous) {
  std::vector<TumPose> taken;
  if (previous == working_path_) return taken;
  std::ifstream in(previous);
  if (!in) return taken;
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: the kill cut this line short
    TumPose p;
    char rest = 0;
    if (line.empty() || line[0] == '#' ||
        std::sscanf(line.c_str(), "%lf %lf %lf %lf %lf %lf %lf %lf %c", &p.time, &p.x, &p.y, &p.z,
                    &p.qx, &p.qy, &p.qz, &p.qw, &rest) != 8) {
      continue;
    }
    if (add(p)) taken.push_back(p);
  }
  in.close();
  std::remove(previous.c_str());
  return taken;
}

bool TumStream::flush() {
  if (std::fflush(out_) != 0) write_failed_ = true;
  return !write_failed_;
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
