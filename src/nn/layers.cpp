#include "lidar_active_slam/nn/layers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lidar_active_slam::nn {

namespace {

std::invalid_argument misfit(const std::string& layer, const std::vector<int>& input,
                             const std::string& wanted) {
  return std::invalid_argument(layer + " cannot take an input of shape " + shapeToString(input) +
                               ": it wants " + wanted);
}

}  // namespace

void concatenate(const std::vector<const Tensor*>& parts, Tensor* out) {
  std::size_t total = 0;
  for (const Tensor* part : parts) total += part->size();
  out->reshape({static_cast<int>(total)});
  float* at = out->data();
  for (const Tensor* part : parts) {
    std::copy(part->data(), part->data() + part->size(), at);
    at += part->size();
  }
}

float noiseShape(float x) { return std::copysign(std::sqrt(std::fabs(x)), x); }

Conv2d::Conv2d(const ConvGeometry& geometry)
    : weight({geometry.out_channels, geometry.in_channels, geometry.kernel_h, geometry.kernel_w}),
      bias({geometry.out_channels}),
      geometry_(geometry) {
  const std::string why = geometry.validate();
  if (!why.empty()) throw std::invalid_argument("conv2d: " + why);
}

std::vector<int> Conv2d::outputShape(const std::vector<int>& input) const {
  const ConvGeometry& g = geometry_;
  if (input != std::vector<int>{g.in_channels, g.in_height, g.in_width}) {
    throw misfit("conv2d", input, shapeToString({g.in_channels, g.in_height, g.in_width}));
  }
  return {g.out_channels, g.outHeight(), g.outWidth()};
}

void Conv2d::forward(const Tensor& input, Tensor* output) {
  output->reshape(outputShape(input.shape()));
  const ConvGeometry& g = geometry_;
  const int n = g.outHeight() * g.outWidth();
  columns_.reshape({g.patchSize(), n});
  im2col(input.data(), g, columns_.data(), &phases_);
  gemm(g.out_channels, n, g.patchSize(), weight.data(), columns_.data(), bias.data(),
       output->data());
}

Linear::Linear(int in_features, int out_features)
    : weight({out_features, in_features}),
      bias({out_features}),
      in_(in_features),
      out_(out_features) {
  if (in_features <= 0 || out_features <= 0) {
    throw std::invalid_argument("linear: features must be > 0, got " + std::to_string(in_features) +
                                " -> " + std::to_string(out_features));
  }
}

std::vector<int> Linear::outputShape(const std::vector<int>& input) const {
  if (shapeSize(input) != static_cast<std::size_t>(in_)) {
    throw misfit("linear", input, std::to_string(in_) + " values");
  }
  return {out_};
}

void Linear::setPrecision(WeightPrecision precision) {
  precision_ = precision;
  if (precision == WeightPrecision::kInt8) {
    quantized_ = quantizeRows(out_, in_, weight.data());
  } else {
    quantized_ = QuantizedMatrix{};
  }
}

void Linear::forward(const Tensor& input, Tensor* output) {
  output->reshape(outputShape(input.shape()));
  if (precision_ == WeightPrecision::kInt8) {
    gemvInt8(quantized_, input.data(), bias.data(), output->data());
  } else {
    gemv(out_, in_, weight.data(), input.data(), bias.data(), output->data());
  }
}

NoisyLinear::NoisyLinear(int in_features, int out_features)
    : weight_mu({out_features, in_features}),
      weight_sigma({out_features, in_features}),
      bias_mu({out_features}),
      bias_sigma({out_features}),
      noise_in({in_features}),
      noise_out({out_features}),
      in_(in_features),
      out_(out_features) {
  if (in_features <= 0 || out_features <= 0) {
    throw std::invalid_argument("noisy_linear: features must be > 0, got " +
                                std::to_string(in_features) + " -> " +
                                std::to_string(out_features));
  }
}

std::vector<int> NoisyLinear::outputShape(const std::vector<int>& input) const {
  if (shapeSize(input) != static_cast<std::size_t>(in_)) {
    throw misfit("noisy_linear", input, std::to_string(in_) + " values");
  }
  return {out_};
}

void NoisyLinear::resampleNoise(std::mt19937_64& rng) {
  std::normal_distribution<float> normal(0.0F, 1.0F);
  for (std::size_t i = 0; i < noise_in.size(); ++i) noise_in[i] = noiseShape(normal(rng));
  for (std::size_t i = 0; i < noise_out.size(); ++i) noise_out[i] = noiseShape(normal(rng));
}

void NoisyLinear::setPrecision(WeightPrecision precision) {
  precision_ = precision;
  if (precision == WeightPrecision::kInt8) {
    quantized_mu_ = quantizeRows(out_, in_, weight_mu.data());
  } else {
    quantized_mu_ = QuantizedMatrix{};
  }
}

void NoisyLinear::forward(const Tensor& input, Tensor* output) {
  output->reshape(outputShape(input.shape()));
  if (precision_ == WeightPrecision::kInt8) {
    gemvInt8(quantized_mu_, input.data(), bias_mu.data(), output->data());
  } else {
    gemv(out_, in_, weight_mu.data(), input.data(), bias_mu.data(), output->data());
  }
  if (!noisy_) return;
  // Factorised noise never forms the noisy matrix: sigma_W (f(e_in) * x), scaled by f(e_out).
  scaled_input_.reshape({in_});
  for (int i = 0; i < in_; ++i) scaled_input_[i] = input[i] * noise_in[i];
  sigma_term_.reshape({out_});
  gemv(out_, in_, weight_sigma.data(), scaled_input_.data(), bias_sigma.data(), sigma_term_.data());
  for (int j = 0; j < out_; ++j) (*output)[j] += noise_out[j] * sigma_term_[j];
}

void Relu::forward(const Tensor& input, Tensor* output) {
  output->reshape(input.shape());
  const float* in = input.data();
  float* out = output->data();
  for (std::size_t i = 0; i < input.size(); ++i) out[i] = std::max(in[i], 0.0F);
}

const Tensor& Sequential::forward(const Tensor& input) {
  if (layers_.empty()) throw std::logic_error("Sequential::forward on an empty layer stack");
  activations_.resize(layers_.size());
  const Tensor* current = &input;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    layers_[i]->forward(*current, &activations_[i]);
    current = &activations_[i];
  }
  return *current;
}

std::vector<int> Sequential::outputShape(std::vector<int> input) const {
  for (const auto& layer : layers_) input = layer->outputShape(input);
  return input;
}

}  // namespace lidar_active_slam::nn
