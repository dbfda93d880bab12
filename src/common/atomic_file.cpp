#include "lidar_active_slam/common/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace lidar_active_slam::common {

namespace {

void fail(const std::string& path, const char* what) {
  throw std::runtime_error("cannot write " + path + ": " + what + " (" + std::strerror(errno) +
                           ")");
}

/// Flushes a file (or a folder, for the rename in it) to disk.
bool syncToDisk(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

void removeAll(const std::vector<std::string>& paths) {
  for (const std::string& p : paths) std::remove(p.c_str());
}

}  // namespace

std::string temporaryPathFor(const std::string& path) {
  const std::filesystem::path target(path);
  const std::string name = "." + target.stem().string() + ".tmp-" + std::to_string(::getpid()) +
                           target.extension().string();
  return (target.parent_path() / name).string();
}

void writeAtomically(const std::string& path,
                     const std::function<void(const std::string& temporary_path)>& write) {
  writeAtomically(std::vector<std::string>{path},
                  [&write](const std::vector<std::string>& temporary) { write(temporary[0]); });
}

void writeAtomically(
    const std::vector<std::string>& paths,
    const std::function<void(const std::vector<std::string>& temporary_paths)>& write) {
  std::vector<std::string> temporary;
  temporary.reserve(paths.size());
  for (const std::string& p : paths) temporary.push_back(temporaryPathFor(p));
  try {
    write(temporary);
  } catch (...) {
    removeAll(temporary);
    throw;
  }
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (!syncToDisk(temporary[i], false)) {
      removeAll(temporary);
      fail(paths[i], "the temporary file was not written");
    }
  }
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (std::rename(temporary[i].c_str(), paths[i].c_str()) != 0) {
      removeAll(temporary);
      fail(paths[i], "rename failed");
    }
  }
  const std::filesystem::path folder = std::filesystem::path(paths.front()).parent_path();
  syncToDisk(folder.empty() ? "." : folder.string(), true);
}

}  // namespace lidar_active_slam::common
