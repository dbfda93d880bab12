#pragma once

#include <initializer_list>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "lidar_active_slam/nn/kernels.hpp"
#include "lidar_active_slam/nn/tensor.hpp"

namespace lidar_active_slam::nn {

class WorkerPool;

/// A learnable tensor of a layer, named the way the weights file names it (without the prefix),
/// with its gradient (same shape; backward passes add into it, zeroGradients() clears it).
struct Parameter {
  std::string name;
  Tensor* value;
  Tensor* grad = nullptr;
};

/// One layer. Shapes are per sample; the batch versions take and give (N, per-sample shape...).
/// forwardBatch keeps what backward needs (in the layer's workspace, sized once per batch size, so
/// a steady-state pass allocates nothing); the caller keeps the input and output alive until
/// backward.
class Layer {
 public:
  virtual ~Layer() = default;
  virtual std::string type() const = 0;
  /// The output shape for this per-sample input shape; throws std::invalid_argument when it does
  /// not fit.
  virtual std::vector<int> outputShape(const std::vector<int>& input) const = 0;
  /// One sample (the robot's path): the per-sample input shape gives the per-sample output shape.
  virtual void forward(const Tensor& input, Tensor* output) = 0;
  /// A batch: input (N, ...), output (N, outputShape(...)). Equals N single forwards.
  virtual void forwardBatch(const Tensor& input, Tensor* output) = 0;
  /// Backward of the last forwardBatch on (input, output): adds dL/dparameters into the
  /// gradients and, when grad_input is not null, writes dL/dinput (the input's shape) there.
  virtual void backward(const Tensor& input, const Tensor& output, const Tensor& grad_output,
                        Tensor* grad_input) = 0;
  virtual std::vector<Parameter> parameters() { return {}; }
  /// A deep copy: weights, noise, precision (workspaces are not copied).
  virtual std::unique_ptr<Layer> clone() const = 0;
  /// Lets the big products of this layer run on `pool` (null: the calling thread only).
  void setWorkers(WorkerPool* pool) { workers_ = pool; }

 protected:
  WorkerPool* workers_ = nullptr;
};

/// The batch size of a batched tensor whose samples hold `per_sample` values; throws
/// std::invalid_argument (naming `layer`) when the shapes do not fit.
int batchOf(const Tensor& input, std::size_t per_sample, const char* layer);

/// 2-D convolution over a (C, H, W) input: blocked GEMM over the patch matrix. Weight [out, in,
/// kh, kw]. Without padding and with output rows that fill most of a half tile, the forward pass
/// is an implicit GEMM: the tiles read each kernel tap's row of the (phase-split) input in place,
/// with no patch matrix (the same bits as the patch-matrix product).
/// Batches run in chunks of samples whose patch matrices lie side by side (one wide matrix per
/// chunk, multiplied while it is in cache; the small weights stay in cache), so the late layers'
/// few output pixels still fill whole GEMM tiles. A chunk's patch matrix lives in a buffer of its
/// thread that stays in L2; the backward pass builds it again from its input rather than keeping
/// a batch of them (tens of MB written and read back through memory): dW += dY cols^T (dot
/// products over the chunk's samples at once), dcols = W^T dY, col2im undoes the im2col layout and
/// the stride-phase split. The implicit-forward layers need no patch matrix backward either: dW
/// from dY and the input in place (one run per output row), dX with col2im folded into the
/// tiles' stores.
class Conv2d : public Layer {
 public:
  explicit Conv2d(const ConvGeometry& geometry);
  std::string type() const override { return "conv2d"; }
  std::vector<int> outputShape(const std::vector<int>& input) const override;
  void forward(const Tensor& input, Tensor* output) override;
  void forwardBatch(const Tensor& input, Tensor* output) override;
  void backward(const Tensor& input, const Tensor& output, const Tensor& grad_output,
                Tensor* grad_input) override;
  std::vector<Parameter> parameters() override {
    return {{"weight", &weight, &weight_grad}, {"bias", &bias, &bias_grad}};
  }
  std::unique_ptr<Layer> clone() const override;
  /// forward / forwardBatch followed by a ReLU in place, each sample (or chunk) while it is still
  /// in cache: the bits of the two layers, without the ReLU's pass over the whole output.
  void forwardRelu(const Tensor& input, Tensor* output);
  void forwardBatchRelu(const Tensor& input, Tensor* output);
  const ConvGeometry& geometry() const { return geometry_; }
  /// Samples per chunk of a batch: enough that a chunk has kWideColumns output pixels, at most
  /// kChunkSamples.
  int chunkSamples() const;

  Tensor weight;
  Tensor bias;
  Tensor weight_grad;
  Tensor bias_grad;

 private:
  void run(const float* input, int batch, float* output);
  /// Whether the forward pass reads the GEMM's B straight from the (phase-split) input, without a
  /// patch matrix: no padding, and output rows wide enough to fill most of a half tile (each tile
  /// holds two runs of up to tile_cols / 2 pixels of one output row each).
  bool implicitForward() const;
  /// The forward pass of implicitForward() layers: per sample, each tile of the output its two
  /// runs of an output row straight from the input, bias added on the way into the output.
  void runImplicit(const float* input, int batch, float* output);
  /// Floats a row of a sample's source (its input, or the phase-split copy of a strided one).
  std::size_t sourceRowLength() const;
  /// Fills tap_offsets_ (once; on the calling thread).
  void prepareTapOffsets();
  struct PartScratch;
  /// The backward pass of implicitForward() layers: dW (out x C*kh*kw) of samples [n0, n0 +
  /// count) into dw, each entry a sum over every output row of the chunk of dY's row
  /// times the input row the tap read (x86 gemm_nt_runs_tile), dy the chunk's dY in place.
  void implicitWeightGradient(const float* input, const float* dy, int n0, int count,
                              PartScratch* part, float* dw) const;
  /// The input gradient of one sample of an implicitForward() layer: dX = col2im(W^T dY) with
  /// the col2im folded into the tiles (x86 scatter_add_tile adds each tile's rows where their
  /// kernel taps read), then the phase split undone.
  void implicitInputGradient(const float* dy, PartScratch* part, float* grad_input) const;
  /// The patch matrix of samples [n0, n0 + count) of `input` into part.columns, side by side.
  void chunkColumns(const float* input, int n0, int count, PartScratch* part) const;
  /// Sizes parts_ (on the calling thread) for `parts` threads; returns the number of parts.
  int prepareParts(int chunks, bool backward, bool grad_input);

  /// Samples per chunk of a batch: the chunks run on the worker threads (each thread with its own
  /// scratch), and their weight-gradient partial sums are added in chunk order, so the result does
  /// not depend on the number of threads.
  static constexpr int kChunkSamples = 8;
  static constexpr int kWideColumns = 256;
  struct PartScratch {
    std::vector<float> phases;
    GemmWorkspace gemm;
    Tensor columns;                      // the chunk's patch matrix, (C*kh*kw, samples * pixels)
    Tensor product;                      // the chunk's (out, samples * pixels) output or dY
    Tensor grad_columns;                 // dcols of the chunk
    std::vector<const float*> tap_rows;  // implicit forward: each tap's first input row
    std::vector<std::ptrdiff_t> run_a;   // implicit dW: each output row's start in dY
    std::vector<std::ptrdiff_t> run_b;   // and in the sources
    std::vector<float> grad_phases;      // implicit dX in the phase-split layout
    std::vector<const float*> dy_rows;   // implicit dX: each channel's row of dY
  };
  struct ChunkGradient {
    Tensor weight_grad;  // this chunk's partial sums
    Tensor bias_grad;
  };

  ConvGeometry geometry_;
  PackedRows packed_weight_;    // W in GEMM panels (forward)
  Tensor packed_from_;          // the weights packed_weight_ was packed from
  PackedRows packed_weight_t_;  // W^T in GEMM panels (backward)
  std::vector<PartScratch> parts_;
  std::vector<ChunkGradient> chunk_grads_;
  std::vector<std::ptrdiff_t>
      tap_offsets_;    // implicit forward: tap p's start in its sample's source
  bool relu_ = false;  // the forward pass in progress applies the ReLU (forwardRelu)
};

/// How a Linear layer stores its weights for the single-sample forward pass.
enum class WeightPrecision { kFloat32, kInt8 };

/// y = W x + b on the flattened input. Weight [out, in]. The fp32 weights stay the master copy;
/// kInt8 keeps an additional per-row-scaled int8 copy for inference (see quantizeRows).
/// Batches: Y = X W^T (one product, W read once per batch); backward dX = dY W, dW += dY^T X,
/// db += column sums of dY.
class Linear : public Layer {
 public:
  Linear(int in_features, int out_features);
  std::string type() const override { return "linear"; }
  std::vector<int> outputShape(const std::vector<int>& input) const override;
  void forward(const Tensor& input, Tensor* output) override;
  void forwardBatch(const Tensor& input, Tensor* output) override;
  void backward(const Tensor& input, const Tensor& output, const Tensor& grad_output,
                Tensor* grad_input) override;
  std::vector<Parameter> parameters() override {
    return {{"weight", &weight, &weight_grad}, {"bias", &bias, &bias_grad}};
  }
  std::unique_ptr<Layer> clone() const override;
  /// Chooses the storage used by forward(); call again after the weights change.
  void setPrecision(WeightPrecision precision);
  WeightPrecision precision() const { return precision_; }
  int inFeatures() const { return in_; }
  int outFeatures() const { return out_; }

  Tensor weight;
  Tensor bias;
  Tensor weight_grad;
  Tensor bias_grad;

 private:
  int in_;
  int out_;
  WeightPrecision precision_ = WeightPrecision::kFloat32;
  QuantizedMatrix quantized_;
  GemmWorkspace gemm_;
  PackedRows packed_;  // dY or dY^T in GEMM panels (backward)
};

/// NoisyNet linear layer with factorised Gaussian noise (paper eq. 4-5):
/// W = mu_W + sigma_W * (f(e_out) f(e_in)^T), b = mu_b + sigma_b * f(e_out), f(x) = sgn(x)sqrt|x|.
/// Mean weights unless noise is switched on. kInt8 keeps an int8 copy of mu_W for the forward pass
/// (the noise term sigma_W stays fp32). The noise is fixed between resampleNoise() calls, so a
/// backward pass differentiates the forward that used it: dmu_W = dY^T X, dsigma_W = (dY f_out)^T
/// (X f_in), dmu_b = sum dY, dsigma_b = sum dY f_out (all summed over the batch).
class NoisyLinear : public Layer {
 public:
  NoisyLinear(int in_features, int out_features);
  std::string type() const override { return "noisy_linear"; }
  std::vector<int> outputShape(const std::vector<int>& input) const override;
  void forward(const Tensor& input, Tensor* output) override;
  void forwardBatch(const Tensor& input, Tensor* output) override;
  void backward(const Tensor& input, const Tensor& output, const Tensor& grad_output,
                Tensor* grad_input) override;
  std::vector<Parameter> parameters() override {
    return {{"weight_mu", &weight_mu, &weight_mu_grad},
            {"weight_sigma", &weight_sigma, &weight_sigma_grad},
            {"bias_mu", &bias_mu, &bias_mu_grad},
            {"bias_sigma", &bias_sigma, &bias_sigma_grad}};
  }
  std::unique_ptr<Layer> clone() const override;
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
  Tensor weight_mu_grad;
  Tensor weight_sigma_grad;
  Tensor bias_mu_grad;
  Tensor bias_sigma_grad;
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
  Tensor scaled_grad_;  // dY * f(e_out)
  Tensor sigma_input_grad_;
  GemmWorkspace gemm_;
  PackedRows packed_;
};

/// max(x, 0), any shape; NaN passes through (so that a broken input stops the policy).
class Relu : public Layer {
 public:
  std::string type() const override { return "relu"; }
  std::vector<int> outputShape(const std::vector<int>& input) const override { return input; }
  void forward(const Tensor& input, Tensor* output) override;
  void forwardBatch(const Tensor& input, Tensor* output) override;
  void backward(const Tensor& input, const Tensor& output, const Tensor& grad_output,
                Tensor* grad_input) override;
  std::unique_ptr<Layer> clone() const override { return std::make_unique<Relu>(); }
};

/// The flattened parts one after another (the joining of the two branches, Fig. 2).
void concatenate(const std::vector<const Tensor*>& parts, Tensor* out);
/// Batches: row n of `out` (N x sum of the parts' per-sample sizes) is row n of each part in turn.
void concatenateBatch(std::initializer_list<const Tensor*> parts, int batch, Tensor* out);
/// The backward of concatenateBatch: splits dL/dout at the same offsets into the parts' shapes.
/// (An initializer list, so that a steady-state pass allocates nothing.)
void splitBatch(const Tensor& grad_out, int batch, std::initializer_list<Tensor*> grad_parts);

/// f(x) = sgn(x) sqrt(|x|), the noise shaping of factorised NoisyNet (eq. 5).
float noiseShape(float x);

/// The layer stack of one branch or stream; keeps every layer's output for the backward pass.
class Sequential {
 public:
  Sequential() = default;
  /// Deep copies (every layer cloned).
  Sequential(const Sequential& other);
  Sequential& operator=(const Sequential& other);
  Sequential(Sequential&&) noexcept = default;
  Sequential& operator=(Sequential&&) noexcept = default;

  void add(std::unique_ptr<Layer> layer) { layers_.push_back(std::move(layer)); }
  /// Runs every layer; the result stays valid until the next forward().
  const Tensor& forward(const Tensor& input);
  /// A batch (N, ...); `input` must stay alive and unchanged until backward().
  const Tensor& forwardBatch(const Tensor& input);
  /// Backward of the last forwardBatch: adds every layer's parameter gradients; returns dL/dinput
  /// (empty when need_input_grad is false: the first layer then skips its input gradient).
  const Tensor& backward(const Tensor& grad_output, bool need_input_grad = true);
  std::vector<int> outputShape(std::vector<int> input) const;
  std::vector<std::unique_ptr<Layer>>& layers() { return layers_; }
  const std::vector<std::unique_ptr<Layer>>& layers() const { return layers_; }
  /// activations()[i] is the output of layer i in the last forward pass, except a Conv2d followed
  /// by a Relu: the pair runs as one (Conv2d::forwardRelu) into the Relu's activation, and the
  /// Conv2d's stays as it was (no layer's backward reads it).
  const std::vector<Tensor>& activations() const { return activations_; }
  void setWorkers(WorkerPool* pool);

 private:
  /// Layer i when it is a Conv2d with a Relu after it, else null.
  Conv2d* convBeforeRelu(std::size_t i) const;
  std::vector<std::unique_ptr<Layer>> layers_;
  std::vector<Tensor> activations_;
  std::vector<Tensor> gradients_;  // gradients_[i]: dL/d(input of layer i)
  const Tensor* batch_input_ = nullptr;
  Tensor no_gradient_;
};

}  // namespace lidar_active_slam::nn
