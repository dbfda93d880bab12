#include "lidar_active_slam/nn/tensor.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

namespace lidar_active_slam::nn {

namespace {
constexpr std::size_t kAlignment = 64;
}

std::size_t shapeSize(const std::vector<int>& shape) {
  std::size_t n = 1;
  for (const int d : shape) {
    if (d < 0) throw std::invalid_argument("negative dimension in shape " + shapeToString(shape));
    n *= static_cast<std::size_t>(d);
  }
  return n;
}

std::string shapeToString(const std::vector<int>& shape) {
  std::string text = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(shape[i]);
  }
  return text + "]";
}

void Tensor::FreeDeleter::operator()(float* p) const { std::free(p); }

Tensor::Tensor(std::vector<int> shape) {
  reshape(std::move(shape));
  fill(0.0F);
}

Tensor::Tensor(const Tensor& other) : Tensor() { *this = other; }

Tensor& Tensor::operator=(const Tensor& other) {
  if (this == &other) return *this;
  if (other.size_ == 0) {
    // Keeps the storage; an empty source (default-constructed or moved-from) has no data to copy.
    shape_ = other.shape_;
    size_ = 0;
    return *this;
  }
  reshape(other.shape_);
  std::memcpy(data_.get(), other.data_.get(), size_ * sizeof(float));
  return *this;
}

Tensor::Tensor(Tensor&& other) noexcept
    : shape_(std::move(other.shape_)),
      size_(other.size_),
      capacity_(other.capacity_),
      data_(std::move(other.data_)) {
  other.shape_.clear();
  other.size_ = 0;
  other.capacity_ = 0;
}

Tensor& Tensor::operator=(Tensor&& other) noexcept {
  if (this == &other) return *this;
  shape_ = std::move(other.shape_);
  size_ = other.size_;
  capacity_ = other.capacity_;
  data_ = std::move(other.data_);
  other.shape_.clear();
  other.size_ = 0;
  other.capacity_ = 0;
  return *this;
}

void Tensor::reshape(std::vector<int> shape) {
  const std::size_t n = shapeSize(shape);
  if (n > capacity_) {
    // aligned_alloc wants a multiple of the alignment; the padding also lets kernels over-read.
    const std::size_t bytes = ((n * sizeof(float) + kAlignment - 1) / kAlignment) * kAlignment;
    float* p = static_cast<float*>(std::aligned_alloc(kAlignment, bytes));
    if (p == nullptr) throw std::bad_alloc();
    data_.reset(p);
    capacity_ = bytes / sizeof(float);
  }
  shape_ = std::move(shape);
  size_ = n;
}

void Tensor::fill(float value) {
  if (size_ > 0) std::fill(data_.get(), data_.get() + size_, value);
}

}  // namespace lidar_active_slam::nn
