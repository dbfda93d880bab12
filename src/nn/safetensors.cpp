#include "lidar_active_slam/nn/safetensors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lidar_active_slam/common/atomic_file.hpp"

namespace lidar_active_slam::nn {

namespace {

static_assert(sizeof(float) == 4, "F32 tensors are written as 4-byte floats");

// The format is little-endian; so is every machine this runs on, which this check makes explicit.
bool hostIsLittleEndian() {
  const std::uint32_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

WeightFileError fail(const std::string& path, const std::string& what) {
  return WeightFileError("weights file " + path + ": " + what);
}

}  // namespace

void writeSafetensors(const std::string& path, const std::vector<NamedTensor>& tensors,
                      const std::map<std::string, std::string>& metadata) {
  if (!hostIsLittleEndian()) throw fail(path, "writing needs a little-endian host");
  nlohmann::json header = nlohmann::json::object();
  std::uint64_t offset = 0;
  for (const NamedTensor& t : tensors) {
    const std::uint64_t bytes = shapeSize(t.shape) * sizeof(float);
    header[t.name] = {
        {"dtype", "F32"}, {"shape", t.shape}, {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
  }
  if (!metadata.empty()) header["__metadata__"] = metadata;
  std::string text = header.dump();
  text.append((8 - text.size() % 8) % 8, ' ');  // keeps the data 8-byte aligned, as the spec allows
  // Through a temporary file renamed over `path`: a kill in the middle of a save (a checkpoint, a
  // model) leaves the previous file whole.
  try {
    common::writeAtomically(path, [&](const std::string& temporary) {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      if (!out) throw fail(path, "cannot open for writing");
      const std::uint64_t length = text.size();
      out.write(reinterpret_cast<const char*>(&length), sizeof(length));
      out.write(text.data(), static_cast<std::streamsize>(text.size()));
      for (const NamedTensor& t : tensors) {
        out.write(reinterpret_cast<const char*>(t.data),
                  static_cast<std::streamsize>(shapeSize(t.shape) * sizeof(float)));
      }
      out.close();
      if (!out) throw fail(path, "write failed");
    });
  } catch (const WeightFileError&) {
    throw;
  } catch (const std::runtime_error& error) {
    throw fail(path, error.what());  // the flush or the rename
  }
}

SafetensorsFile readSafetensors(const std::string& path) {
  if (!hostIsLittleEndian()) throw fail(path, "reading needs a little-endian host");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw fail(path, "cannot open (missing or unreadable)");
  const std::uint64_t file_size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  if (file_size < 8) {
    throw fail(path, "truncated: " + std::to_string(file_size) +
                         " bytes, fewer than the 8-byte header length");
  }
  std::uint64_t header_length = 0;
  in.read(reinterpret_cast<char*>(&header_length), sizeof(header_length));
  if (header_length > file_size - 8) {
    throw fail(path, "truncated: the header claims " + std::to_string(header_length) +
                         " bytes but only " + std::to_string(file_size - 8) + " follow");
  }
  std::string text(header_length, '\0');
  in.read(text.data(), static_cast<std::streamsize>(header_length));
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& error) {
    throw fail(path, std::string("header is not JSON: ") + error.what());
  }
  if (!header.is_object()) throw fail(path, "header is not a JSON object");
  const std::uint64_t data_size = file_size - 8 - header_length;
  SafetensorsFile result;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges;
  for (const auto& [name, entry] : header.items()) {
    if (name == "__metadata__") {
      if (!entry.is_object()) throw fail(path, "__metadata__ is not an object");
      for (const auto& [key, value] : entry.items()) {
        if (!value.is_string()) throw fail(path, "__metadata__." + key + " is not a string");
        result.metadata[key] = value.get<std::string>();
      }
      continue;
    }
    const std::string where = "tensor '" + name + "'";
    if (!entry.is_object() || !entry.contains("dtype") || !entry.contains("shape") ||
        !entry.contains("data_offsets")) {
      throw fail(path, where + " lacks dtype, shape or data_offsets");
    }
    if (!entry["dtype"].is_string() || entry["dtype"].get<std::string>() != "F32") {
      throw fail(path, where + " has dtype " + entry["dtype"].dump() + "; only F32 is supported");
    }
    std::vector<int> shape;
    for (const auto& d : entry["shape"]) {
      if (!d.is_number_unsigned() || d.get<std::uint64_t>() > 0x7fffffffU) {
        throw fail(path, where + " has a bad shape " + entry["shape"].dump());
      }
      shape.push_back(d.get<int>());
    }
    const auto& offsets = entry["data_offsets"];
    if (!offsets.is_array() || offsets.size() != 2 || !offsets[0].is_number_unsigned() ||
        !offsets[1].is_number_unsigned()) {
      throw fail(path, where + " has bad data_offsets " + offsets.dump());
    }
    const std::uint64_t begin = offsets[0].get<std::uint64_t>();
    const std::uint64_t end = offsets[1].get<std::uint64_t>();
    const std::uint64_t expected = shapeSize(shape) * sizeof(float);
    if (end < begin || end - begin != expected) {
      throw fail(path, where + " of shape " + shapeToString(shape) + " needs " +
                           std::to_string(expected) + " bytes but data_offsets " + offsets.dump() +
                           " span " + std::to_string(end >= begin ? end - begin : 0));
    }
    if (end > data_size) {
      throw fail(path, "truncated: " + where + " ends at data byte " + std::to_string(end) +
                           " but the file holds only " + std::to_string(data_size) + " data bytes");
    }
    ranges.emplace_back(begin, end);
    Tensor tensor(shape);
    in.seekg(static_cast<std::streamoff>(8 + header_length + begin));
    in.read(reinterpret_cast<char*>(tensor.data()), static_cast<std::streamsize>(expected));
    if (!in) throw fail(path, "read failed in " + where);
    for (std::size_t i = 0; i < tensor.size(); ++i) {
      if (!std::isfinite(tensor[i])) {
        throw fail(path, where + " holds " + (std::isnan(tensor[i]) ? "NaN" : "an infinite value") +
                             " at element " + std::to_string(i));
      }
    }
    result.tensors.emplace(name, std::move(tensor));
  }
  std::sort(ranges.begin(), ranges.end());
  for (std::size_t i = 1; i < ranges.size(); ++i) {
    if (ranges[i].first < ranges[i - 1].second) throw fail(path, "two tensors overlap in the data");
  }
  return result;
}

}  // namespace lidar_active_slam::nn
