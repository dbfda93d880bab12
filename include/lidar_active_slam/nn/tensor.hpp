#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace lidar_active_slam::nn {

/// A dense float tensor in row-major (C, H, W) order whose storage starts on a 64-byte boundary,
/// so that vector kernels can use aligned loads and rows never straddle a cache line at the start.
class Tensor {
 public:
  /// No shape, no elements (size() == 0, data() == nullptr).
  Tensor() = default;
  /// Zero-filled tensor of the given shape.
  explicit Tensor(std::vector<int> shape);
  /// Deep copies; an empty tensor copies to an empty tensor.
  Tensor(const Tensor& other);
  Tensor& operator=(const Tensor& other);
  /// The moved-from tensor is left empty (no shape, size 0, no data), never half-valid.
  Tensor(Tensor&& other) noexcept;
  Tensor& operator=(Tensor&& other) noexcept;

  /// Changes the shape; keeps the storage when it is large enough (values are then unspecified).
  void reshape(std::vector<int> shape);
  void fill(float value);

  const std::vector<int>& shape() const { return shape_; }
  int dim(std::size_t axis) const { return shape_.at(axis); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  /// Floats allocated (reshape within this keeps the storage and the data pointer).
  std::size_t capacity() const { return capacity_; }
  float* data() { return data_.get(); }
  const float* data() const { return data_.get(); }
  float& operator[](std::size_t i) { return data_.get()[i]; }
  float operator[](std::size_t i) const { return data_.get()[i]; }

 private:
  struct FreeDeleter {
    void operator()(float* p) const;
  };
  std::vector<int> shape_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
  std::unique_ptr<float[], FreeDeleter> data_;
};

/// Number of elements of a shape; throws std::invalid_argument for a negative dimension.
std::size_t shapeSize(const std::vector<int>& shape);
/// "[3, 16, 256]".
std::string shapeToString(const std::vector<int>& shape);

}  // namespace lidar_active_slam::nn
