#pragma once

#include <functional>
#include <string>
#include <vector>

namespace lidar_active_slam::common {

/// The temporary file writeAtomically() writes `path` through: hidden, beside it (same folder, so
/// the rename cannot cross file systems), with the same extension (writers such as cv::imwrite
/// pick the format by extension) and the process id (two writers never share one).
std::string temporaryPathFor(const std::string& path);

/// Writes `path` so that a reader, or a kill at any moment, sees either the previous file whole or
/// the new one whole: `write` writes the temporary file it is given, which is flushed to disk and
/// renamed over `path` only after `write` returned. If `write` throws, the temporary file is
/// removed, `path` is untouched and the exception goes on; std::runtime_error when the flush or the
/// rename fails.
void writeAtomically(const std::string& path,
                     const std::function<void(const std::string& temporary_path)>& write);

/// Writes several files: every temporary first, then the renames in the order given (a map_server
/// map renames its image before the YAML that names it).
void writeAtomically(
    const std::vector<std::string>& paths,
    const std::function<void(const std::vector<std::string>& temporary_paths)>& write);

}  // namespace lidar_active_slam::common
