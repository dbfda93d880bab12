#pragma once

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "lidar_active_slam/nn/kernels.hpp"
#include "lidar_active_slam/nn/tensor.hpp"

namespace lidar_active_slam::nn {

/// A learnable tensor of a layer, named the way the weights file names it (without the prefix).
struct Parameter {
  std::string name;
  Tensor* value;
};

/// One layer: forward(input, output) computes, parameters() exposes the learnable tensors. Layers
/// keep what a backward pass needs (their input is owned by the caller and kept by Sequential).
class Layer {
 public:
  virtual ~Layer() = default;
  virtual std::string type() const = 0;
  /// The output shape for this input shape; throws std::invalid_argument when it does not fit.
  virtual std::vector<int> outputShape(const std::vector<int>& input) const = 0;
  virtual void forward(const Tensor& input, Tensor* output) = 0;
  virtual std::vector<Parameter> parameters() { return {}; }
};

/// 2-D convolution over a (C, H, W) input: im2col + blocked GEMM. Weight [out, in, kh, kw].
class Conv2d : public Layer {
 public:
  explicit Conv2d(const ConvGeometry& geometry);
  std::string type() const override { return "conv2d"; }
  std::vector<int> outputShape(const std::vector<int>& input) const override;
  void forward(const Tensor& input, Tensor* output) override;
  std::vector<Parameter> parameters() override { return {{"weight", &weight}, {"bias", &bias}}; }
  const ConvGeometry& geometry() const { return geometry_; }
  /// The patch matrix of the last forward pass (what the weight gradient multiplies).
  const Tensor& columns() const { return columns_; }

  Tensor weight;
  Tensor bias;

 private:
  ConvGeometry geometry_;
  Tensor columns_;
  std::vector<float> phases_;
};

/// How a Linear layer stores its weights for the forward pass.
enum class WeightPrecision { kFloat32, kInt8 };

/// y = W x + b on the flattened input. Weight [out, in]. The fp32 weights stay the master copy;
/// kInt8 keeps an additional per-row-scaled int8 copy for inference (see quantizeRows).
class Linear : public Layer {
 public:
  Linear(int in_features, int out_features);
  std::string type() const override { return "linear"; }
  std::vector<int> outputShape(const std::vector<int>& input) const override;
  void forward(const Tensor& input, Tensor* output) override;
  std::vector<Parameter> parameters() override { return {{"weight", &weight}, {"bias", &bias}}; }
  /// Chooses the storage used by forward(); call again after the weights change.
  void setPrecision(WeightPrecision precision);
  WeightPrecision precision() const { return precision_; }
  int inFeatures() const { return in_; }
  int outFeatures() const { return out_; }

  Tensor weight;
  Tensor bias;

 private:
  int in_;
  int out_;
  WeightPrecision precision_ = WeightPrecision::kFloat32;
  QuantizedMatrix quantized_;
};

/// NoisyNet linear layer with factorised Gaussian noise (paper eq. 4-5):
/// W = mu_W + sigma_W * (f(e_out) f(e_in)^T), b = mu_b + sigma_b * f(e_out), f(x) = sgn(x)sqrt|x|.
/// Mean weights unless noise is switched on. kInt8 keeps an int8 copy of mu_W for the forward pass
/// (the noise term sigma_W stays fp32).
class NoisyLinear : public Layer {
 public:
  NoisyLinear(int in_features, int out_features);
  std::string type() const override { return "noisy_linear"; }
  std::vector<int> outputShape(const std::vector<int>& input) const override;
  void forward(const Tensor& input, Tensor* output) override;
  std::vector<Parameter> parameters() override {
    return {{"weight_mu", &weight_mu},
            {"weight_sigma", &weight_sigma},
            {"bias_mu", &bias_mu},
            {"bias_sigma", &bias_sigma}};
  }
  /// Draws new factorised noise f(e_in), f(e_out) from N(0, 1).
  void resampleNoise(std::mt19937_64& rng);
  void setNoisy(bool noisy) { noisy_ = noisy; }
  bool noisy() const { return noisy_; }
  /// Chooses the storage of mu_W used by forward(); call again after the weights change.
  void setPrecision(WeightPrecision precision);
  WeightPrecision precision() const { return precision_; }
  int inFeatures() const { return in_; }
  int outFeatures() const { return out_; }

  Tensor weight_mu;
  Tensor weight_sigma;
  Tensor bias_mu;
  Tensor bias_sigma;
  Tensor noise_in;   ///< f(e_in), [in]
  Tensor noise_out;  ///< f(e_out), [out]

 private:
  int in_;
  int out_;
  bool noisy_ = false;
  WeightPrecision precision_ = WeightPrecision::kFloat32;
  QuantizedMatrix quantized_mu_;
  Tensor scaled_input_;  // x * f(e_in), kept for the backward pass of sigma
  Tensor sigma_term_;
};

/// max(x, 0), any shape.
class Relu : public Layer {
 public:
  std::string type() const override { return "relu"; }
  std::vector<int> outputShape(const std::vector<int>& input) const override { return input; }
  void forward(const Tensor& input, Tensor* output) override;
};

/// The flattened parts one after another (the joining of the two branches, Fig. 2). The
/// backward pass splits the gradient at the same offsets.
void concatenate(const std::vector<const Tensor*>& parts, Tensor* out);

/// f(x) = sgn(x) sqrt(|x|), the noise shaping of factorised NoisyNet (eq. 5).
float noiseShape(float x);

/// The layer stack of one branch or stream; keeps every layer's output for the backward pass.
class Sequential {
 public:
  void add(std::unique_ptr<Layer> layer) { layers_.push_back(std::move(layer)); }
  /// Runs every layer; the result stays valid until the next forward().
  const Tensor& forward(const Tensor& input);
  std::vector<int> outputShape(std::vector<int> input) const;
  std::vector<std::unique_ptr<Layer>>& layers() { return layers_; }
  const std::vector<std::unique_ptr<Layer>>& layers() const { return layers_; }
  /// activations()[i] is the output of layer i in the last forward pass.
  const std::vector<Tensor>& activations() const { return activations_; }

 private:
  std::vector<std::unique_ptr<Layer>> layers_;
  std::vector<Tensor> activations_;
};

}  // namespace lidar_active_slam::nn
