#include "lidar_active_slam/nn/layers.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <stdexcept>

#include "kernels_x86.hpp"
#include "lidar_active_slam/nn/worker_pool.hpp"

namespace lidar_active_slam::nn {

namespace {

std::invalid_argument misfit(const std::string& layer, const std::vector<int>& input,
                             const std::string& wanted) {
  return std::invalid_argument(layer + " cannot take an input of shape " + shapeToString(input) +
                               ": it wants " + wanted);
}

// Gives t the shape (N, shape...); compares before it builds a shape, so that a steady-state pass
// (same batch size) allocates nothing.
void reshapeBatch(Tensor* t, int batch, std::initializer_list<int> shape) {
  const std::vector<int>& now = t->shape();
  if (now.size() == shape.size() + 1 && now[0] == batch &&
      std::equal(shape.begin(), shape.end(), now.begin() + 1)) {
    return;
  }
  std::vector<int> full = {batch};
  full.insert(full.end(), shape.begin(), shape.end());
  t->reshape(std::move(full));
}

bool sameShape(const Tensor& a, const Tensor& b) { return a.shape() == b.shape(); }

// Sums the rows of a (batch x n) matrix into out[n].
void addColumnSums(const float* m, int batch, int n, float* out) {
  for (int b = 0; b < batch; ++b) {
    const float* row = m + static_cast<std::size_t>(b) * n;
    for (int j = 0; j < n; ++j) out[j] += row[j];
  }
}

// Asks for n floats from p to be brought towards L2 ahead of use: a batch's inputs (tens of kB a
// sample, MBs a batch) are out in memory when a layer reaches them, and the im2col that reads
// them first would otherwise wait for every line; issued before a chunk's GEMM, the loads overlap
// its arithmetic.
void prefetchAhead(const float* p, std::size_t n) {
  constexpr std::size_t kLineFloats = 64 / sizeof(float);
  for (std::size_t i = 0; i < n; i += kLineFloats) __builtin_prefetch(p + i, 0, 2);
}

// db of one channel: its dY rows of n floats in `count` samples (stride apart) summed in kLanes
// partial sums that the compiler keeps in vector registers (one float chain was a latency-bound
// add per element), then the lanes in order: a fixed order, whatever the threads.
float channelSum(const float* rows, int count, std::size_t stride, int n) {
  constexpr int kLanes = 16;
  float lanes[kLanes] = {};
  for (int s = 0; s < count; ++s) {
    const float* row = rows + s * stride;
    int j = 0;
    for (; j + kLanes <= n; j += kLanes) {
      for (int l = 0; l < kLanes; ++l) lanes[l] += row[j + l];
    }
    for (int l = 0; j < n; ++j, ++l) lanes[l] += row[j];
  }
  float sum = 0.0F;
  for (const float v : lanes) sum += v;
  return sum;
}

}  // namespace

int batchOf(const Tensor& input, std::size_t per_sample, const char* layer) {
  if (input.shape().size() < 2 || input.dim(0) <= 0 ||
      input.size() != static_cast<std::size_t>(input.dim(0)) * per_sample) {
    throw misfit(std::string(layer) + " (batch)", input.shape(),
                 "(N, ...) with " + std::to_string(per_sample) + " values per sample");
  }
  return input.dim(0);
}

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

void concatenateBatch(std::initializer_list<const Tensor*> parts, int batch, Tensor* out) {
  std::size_t total = 0;
  for (const Tensor* part : parts) total += part->size() / batch;
  reshapeBatch(out, batch, {static_cast<int>(total)});
  for (int n = 0; n < batch; ++n) {
    float* at = out->data() + static_cast<std::size_t>(n) * total;
    for (const Tensor* part : parts) {
      const std::size_t each = part->size() / batch;
      const float* src = part->data() + static_cast<std::size_t>(n) * each;
      at = std::copy(src, src + each, at);
    }
  }
}

void splitBatch(const Tensor& grad_out, int batch, std::initializer_list<Tensor*> grad_parts) {
  const std::size_t total = grad_out.size() / batch;
  std::size_t offset = 0;
  for (Tensor* part : grad_parts) {
    const std::size_t each = part->size() / batch;
    for (int n = 0; n < batch; ++n) {
      const float* src = grad_out.data() + static_cast<std::size_t>(n) * total + offset;
      std::copy(src, src + each, part->data() + static_cast<std::size_t>(n) * each);
    }
    offset += each;
  }
  if (offset != total) throw std::invalid_argument("splitBatch: the parts do not add up");
}

float noiseShape(float x) { return std::copysign(std::sqrt(std::fabs(x)), x); }

// ---- Conv2d ----------------------------------------------------------------------------------

Conv2d::Conv2d(const ConvGeometry& geometry)
    : weight({geometry.out_channels, geometry.in_channels, geometry.kernel_h, geometry.kernel_w}),
      bias({geometry.out_channels}),
      weight_grad(weight.shape()),
      bias_grad(bias.shape()),
      geometry_(geometry) {
  const std::string why = geometry.validate();
  if (!why.empty()) throw std::invalid_argument("conv2d: " + why);
}

std::unique_ptr<Layer> Conv2d::clone() const {
  auto copy = std::make_unique<Conv2d>(geometry_);
  copy->weight = weight;
  copy->bias = bias;
  copy->weight_grad = weight_grad;
  copy->bias_grad = bias_grad;
  return copy;
}

std::vector<int> Conv2d::outputShape(const std::vector<int>& input) const {
  const ConvGeometry& g = geometry_;
  if (input != std::vector<int>{g.in_channels, g.in_height, g.in_width}) {
    throw misfit("conv2d", input, shapeToString({g.in_channels, g.in_height, g.in_width}));
  }
  return {g.out_channels, g.outHeight(), g.outWidth()};
}

int Conv2d::chunkSamples() const {
  const int pixels = geometry_.outHeight() * geometry_.outWidth();
  return std::clamp((kWideColumns + pixels - 1) / pixels, 1, kChunkSamples);
}

int Conv2d::prepareParts(int chunks, bool backward, bool grad_input) {
  const ConvGeometry& g = geometry_;
  const int per_chunk = chunkSamples();
  const std::size_t wide = static_cast<std::size_t>(per_chunk) * g.outHeight() * g.outWidth();
  const int parts = workers_ != nullptr ? std::max(1, std::min(workers_->threads(), chunks)) : 1;
  if (parts_.size() < static_cast<std::size_t>(parts)) parts_.resize(parts);
  // Sized for a whole chunk whatever the batch, so that batch-1 and batch passes do not resize.
  for (int p = 0; p < parts; ++p) {
    PartScratch& part = parts_[p];
    if (part.columns.size() != static_cast<std::size_t>(g.patchSize()) * wide) {
      part.columns.reshape({g.patchSize(), static_cast<int>(wide)});
    }
    if (per_chunk > 1 && part.product.size() != static_cast<std::size_t>(g.out_channels) * wide) {
      part.product.reshape({g.out_channels, static_cast<int>(wide)});
    }
    if (backward && grad_input &&
        part.grad_columns.size() != static_cast<std::size_t>(g.patchSize()) * wide) {
      part.grad_columns.reshape({g.patchSize(), static_cast<int>(wide)});
    }
  }
  return parts;
}

void Conv2d::chunkColumns(const float* input, int n0, int count, PartScratch* part) const {
  const ConvGeometry& g = geometry_;
  const int pixels = g.outHeight() * g.outWidth();
  const std::size_t in_size = static_cast<std::size_t>(g.in_channels) * g.in_height * g.in_width;
  const std::size_t wide = static_cast<std::size_t>(count) * pixels;
  for (int s = 0; s < count; ++s) {
    const PatchSource source = preparePatches(input + (n0 + s) * in_size, g, &part->phases);
    im2colRange(source, g, 0, pixels, part->columns.data() + static_cast<std::size_t>(s) * pixels,
                wide);
  }
}

bool Conv2d::implicitForward() const {
  const ConvGeometry& g = geometry_;
  const int half = x86::kernels().tile_cols / 2;
  const int ow = g.outWidth();
  const int runs = (ow + half - 1) / half;  // runs of an output row
  return g.pad_h == 0 && g.pad_w == 0 && 4 * ow >= 3 * runs * half;
}

std::size_t Conv2d::sourceRowLength() const {
  const int sw = geometry_.stride_w;
  const int phase_len = sw > 1 ? (geometry_.in_width + sw - 1) / sw : geometry_.in_width;
  return static_cast<std::size_t>(sw > 1 ? sw * phase_len : geometry_.in_width);
}

void Conv2d::prepareTapOffsets() {
  const ConvGeometry& g = geometry_;
  if (tap_offsets_.size() == static_cast<std::size_t>(g.patchSize())) return;
  // Where tap (c, ki, kj) starts in a sample's source (the im2col row it would fill, read in
  // place): the layout of preparePatches, the same for every sample.
  const int sw = g.stride_w;
  const int phase_len = sw > 1 ? (g.in_width + sw - 1) / sw : g.in_width;
  const std::size_t row_len = sourceRowLength();
  tap_offsets_.clear();
  for (int c = 0; c < g.in_channels; ++c) {
    for (int ki = 0; ki < g.kernel_h; ++ki) {
      for (int kj = 0; kj < g.kernel_w; ++kj) {
        const std::size_t row = (static_cast<std::size_t>(c) * g.in_height + ki) * row_len;
        tap_offsets_.push_back(static_cast<std::ptrdiff_t>(row) +
                               (sw > 1 ? (kj % sw) * phase_len + kj / sw : kj));
      }
    }
  }
}

void Conv2d::implicitWeightGradient(const float* input, const float* dy, int n0, int count,
                                    PartScratch* part, float* dw) const {
  const ConvGeometry& g = geometry_;
  const x86::Kernels& kern = x86::kernels();
  const int oh = g.outHeight();
  const int ow = g.outWidth();
  const int pixels = oh * ow;
  const int k = g.patchSize();
  const std::size_t in_size = static_cast<std::size_t>(g.in_channels) * g.in_height * g.in_width;
  const std::size_t out_size = static_cast<std::size_t>(g.out_channels) * pixels;
  const std::size_t row_len = sourceRowLength();
  const int sw = g.stride_w;
  // The chunk's sources side by side: the inputs themselves, or their phase-split copies.
  const float* source = input + n0 * in_size;
  std::size_t source_size = in_size;
  if (sw > 1) {
    const int phase_len = static_cast<int>(row_len) / sw;
    source_size = static_cast<std::size_t>(g.in_channels) * g.in_height * row_len;
    part->phases.resize(source_size * count);
    const int rows = g.in_channels * g.in_height;
    for (int r = 0; r < rows * count; ++r) {
      kern.split_phases(sw, g.in_width, source + static_cast<std::size_t>(r) * g.in_width,
                        part->phases.data() + static_cast<std::size_t>(r) * row_len, phase_len);
    }
    source = part->phases.data();
  }
  // One run per output row of each sample: dY's row and, for every tap, the input row it read.
  const int runs = count * oh;
  part->run_a.resize(runs);
  part->run_b.resize(runs);
  for (int s = 0; s < count; ++s) {
    for (int oy = 0; oy < oh; ++oy) {
      part->run_a[s * oh + oy] = static_cast<std::ptrdiff_t>(s * out_size) + oy * ow;
      part->run_b[s * oh + oy] =
          static_cast<std::ptrdiff_t>(s * source_size) +
          static_cast<std::ptrdiff_t>(oy) * g.stride_h * static_cast<std::ptrdiff_t>(row_len);
    }
  }
  const int tr = kern.nt_rows;
  const int tc = kern.nt_cols;
  const float* a[4];
  const float* b[4];
  float tile[x86::kMaxNtTileFloats];
  for (int o0 = 0; o0 < g.out_channels; o0 += tr) {
    for (int i = 0; i < tr; ++i) {
      a[i] = dy + static_cast<std::size_t>(std::min(o0 + i, g.out_channels - 1)) * pixels;
    }
    const int rows = std::min(tr, g.out_channels - o0);
    for (int q0 = 0; q0 < k; q0 += tc) {
      for (int j = 0; j < tc; ++j) b[j] = source + tap_offsets_[std::min(q0 + j, k - 1)];
      kern.gemm_nt_runs_tile(runs, ow, part->run_a.data(), part->run_b.data(), a, b, tile);
      const int cols = std::min(tc, k - q0);
      for (int i = 0; i < rows; ++i) {
        std::copy(tile + i * tc, tile + i * tc + cols,
                  dw + static_cast<std::size_t>(o0 + i) * k + q0);
      }
    }
  }
}

void Conv2d::implicitInputGradient(const float* dy, PartScratch* part, float* grad_input) const {
  const ConvGeometry& g = geometry_;
  const x86::Kernels& kern = x86::kernels();
  const int oh = g.outHeight();
  const int ow = g.outWidth();
  const int pixels = oh * ow;
  const int k = g.patchSize();
  const std::size_t row_len = sourceRowLength();
  const std::size_t size = static_cast<std::size_t>(g.in_channels) * g.in_height * row_len;
  float* target = grad_input;  // the phase-split layout the taps read, or dX itself
  if (g.stride_w > 1) {
    part->grad_phases.resize(size);
    target = part->grad_phases.data();
  }
  std::fill(target, target + size, 0.0F);
  part->dy_rows.resize(g.out_channels);
  for (int o = 0; o < g.out_channels; ++o) {
    part->dy_rows[o] = dy + static_cast<std::size_t>(o) * pixels;
  }
  const int tile_rows = kern.tile_rows;
  const int half = kern.tile_cols / 2;
  const int runs_per_row = (ow + half - 1) / half;
  const int run_count = oh * runs_per_row;
  float* dst[x86::kMaxTileFloats / 16] = {};
  for (int t = 0; t < (run_count + 1) / 2; ++t) {
    x86::GatherRuns runs{{0, 0}, {0, 0}, {0, 0}};
    for (int h = 0; h < 2; ++h) {
      const int run = 2 * t + h;
      if (run >= run_count) break;
      const int oy = run / runs_per_row;
      const int ox = (run - oy * runs_per_row) * half;
      runs.offset[h] = static_cast<std::ptrdiff_t>(oy) * ow + ox;  // in dY's rows
      runs.count[h] = std::min(half, ow - ox);
      runs.pixel[h] = oy * g.stride_h * static_cast<int>(row_len) + ox;  // past each tap's start
    }
    for (int q0 = 0; q0 < k; q0 += tile_rows) {
      const int rows = std::min(tile_rows, k - q0);
      for (int r = 0; r < rows; ++r) dst[r] = target + tap_offsets_[q0 + r];
      kern.scatter_add_tile(
          g.out_channels,
          packed_weight_t_.panels.data() + static_cast<std::size_t>(q0) * g.out_channels,
          part->dy_rows.data(), runs, rows, dst);
    }
  }
  if (g.stride_w > 1) mergePhases(target, g, grad_input);
}

void Conv2d::runImplicit(const float* input, int batch, float* output) {
  const ConvGeometry& g = geometry_;
  const x86::Kernels& kern = x86::kernels();
  const int oh = g.outHeight();
  const int ow = g.outWidth();
  const int pixels = oh * ow;
  const int k = g.patchSize();
  const int tile_rows = kern.tile_rows;
  const int tile_cols = kern.tile_cols;
  const int half = tile_cols / 2;
  const int runs_per_row = (ow + half - 1) / half;
  const int run_count = oh * runs_per_row;
  const int tiles = (run_count + 1) / 2;  // two runs a tile, the last one maybe alone
  const int row_blocks = (g.out_channels + tile_rows - 1) / tile_rows;
  const std::size_t in_size = static_cast<std::size_t>(g.in_channels) * g.in_height * g.in_width;
  const std::size_t out_size = static_cast<std::size_t>(g.out_channels) * pixels;
  const std::size_t row_len = sourceRowLength();
  prepareTapOffsets();
  // Work items (sample, tile) in contiguous runs per thread; one tile computes every row block.
  const long items = static_cast<long>(batch) * tiles;
  const int parts =
      workers_ != nullptr ? static_cast<int>(std::min<long>(workers_->threads(), items)) : 1;
  if (parts_.size() < static_cast<std::size_t>(parts)) parts_.resize(parts);
  for (int p = 0; p < parts; ++p) parts_[p].tap_rows.resize(k);  // on the calling thread
  runParts(workers_, parts, [&](int p) {
    PartScratch& part = parts_[p];
    const long i0 = items * p / parts;
    const long i1 = items * (p + 1) / parts;
    int prepared = -1;
    for (long item = i0; item < i1; ++item) {
      const int n = static_cast<int>(item / tiles);
      const int t = static_cast<int>(item - static_cast<long>(n) * tiles);
      if (n != prepared) {
        const float* sample = input + n * in_size;
        const PatchSource source = preparePatches(sample, g, &part.phases);
        for (int q = 0; q < k; ++q) part.tap_rows[q] = source.data + tap_offsets_[q];
        prepared = n;
        if (n + 1 < batch && (n + 1) * static_cast<long>(tiles) < i1) {
          prefetchAhead(sample + in_size, in_size);  // this thread's next sample
        }
      }
      x86::GatherRuns runs{{0, 0}, {0, 0}, {0, 0}};
      for (int h = 0; h < 2; ++h) {
        const int run = 2 * t + h;
        if (run >= run_count) break;
        const int oy = run / runs_per_row;
        const int ox = (run - oy * runs_per_row) * half;
        runs.offset[h] =
            static_cast<std::ptrdiff_t>(oy) * g.stride_h * static_cast<std::ptrdiff_t>(row_len) +
            ox;
        runs.count[h] = std::min(half, ow - ox);
        runs.pixel[h] = oy * ow + ox;
      }
      float* out = output + n * out_size;
      for (int blk = 0; blk < row_blocks; ++blk) {
        const int o = blk * tile_rows;
        kern.gather_tile(k, packed_weight_.panels.data() + static_cast<std::size_t>(o) * k,
                         part.tap_rows.data(), runs, bias.data() + o,
                         std::min(tile_rows, g.out_channels - o),
                         out + static_cast<std::size_t>(o) * pixels, pixels);
      }
      // A fused ReLU on the sample while it is in cache, when this part computed all of it.
      if (relu_ && t == tiles - 1 && static_cast<long>(n) * tiles >= i0) {
        kern.relu(out_size, out, out);
      }
    }
  });
  if (!relu_) return;
  // The samples whose tiles two parts shared: their ReLU now, once.
  int done = -1;
  for (int p = 1; p < parts; ++p) {
    const long boundary = items * p / parts;
    const int n = static_cast<int>(boundary / tiles);
    if (boundary % tiles == 0 || n == done) continue;
    kern.relu(out_size, output + n * out_size, output + n * out_size);
    done = n;
  }
}

void Conv2d::run(const float* input, int batch, float* output) {
  const ConvGeometry& g = geometry_;
  const int pixels = g.outHeight() * g.outWidth();
  const std::size_t out_size = static_cast<std::size_t>(g.out_channels) * pixels;
  const std::size_t in_size = static_cast<std::size_t>(g.in_channels) * g.in_height * g.in_width;
  // Packed again only when the weights changed since the last pass (a bitwise compare with the
  // copy packed last costs a fraction of the packing, which was 8 % of a batch-1 forward).
  if (packed_from_.size() != weight.size() ||
      std::memcmp(packed_from_.data(), weight.data(), weight.size() * sizeof(float)) != 0) {
    packRows(g.out_channels, g.patchSize(), weight.data(), g.patchSize(), &packed_weight_);
    if (packed_from_.size() == weight.size()) {  // (a Tensor assignment copies the shape)
      std::memcpy(packed_from_.data(), weight.data(), weight.size() * sizeof(float));
    } else {
      packed_from_ = weight;
    }
  }
  if (implicitForward()) {
    runImplicit(input, batch, output);
    return;
  }
  // Chunks of samples side by side: the patch matrices of a chunk's samples form one wide matrix
  // (C*kh*kw x samples * OH*OW), so that the small late layers (16 to 42 output pixels a sample)
  // fill whole GEMM tiles; it is built in its thread's buffer, which stays in L2 while the
  // product reads it. The threads take contiguous runs of chunks.
  const int per_chunk = chunkSamples();
  const int chunks = (batch + per_chunk - 1) / per_chunk;
  const int parts = prepareParts(chunks, false, false);
  WorkerPool* inner = chunks == 1 ? workers_ : nullptr;  // one chunk: the GEMM splits instead
  runParts(workers_, parts, [&](int p) {
    PartScratch& part = parts_[p];
    for (int chunk = chunks * p / parts; chunk < chunks * (p + 1) / parts; ++chunk) {
      const int n0 = chunk * per_chunk;
      const int count = std::min(batch, n0 + per_chunk) - n0;
      const std::size_t wide = static_cast<std::size_t>(count) * pixels;
      chunkColumns(input, n0, count, &part);
      if (chunk + 1 < chunks * (p + 1) / parts) {  // this thread's next chunk
        const int next = std::min(batch, n0 + 2 * per_chunk) - (n0 + per_chunk);
        prefetchAhead(input + (n0 + per_chunk) * in_size, next * in_size);
      }
      if (count == 1) {  // the product lands in place
        float* out = output + n0 * out_size;
        gemmPacked(packed_weight_, pixels, part.columns.data(), pixels, bias.data(), out, pixels,
                   false, &part.gemm, inner);
        if (relu_) x86::kernels().relu(out_size, out, out);
        continue;
      }
      const int n = static_cast<int>(wide);
      gemmPacked(packed_weight_, n, part.columns.data(), n, bias.data(), part.product.data(), n,
                 false, &part.gemm, inner);
      if (relu_) {
        x86::kernels().relu(part.product.size(), part.product.data(), part.product.data());
      }
      // (out, samples * pixels) -> each sample's (out, pixels)
      for (int s = 0; s < count; ++s) {
        for (int o = 0; o < g.out_channels; ++o) {
          const float* src = part.product.data() + o * wide + static_cast<std::size_t>(s) * pixels;
          std::copy(src, src + pixels,
                    output + (n0 + s) * out_size + static_cast<std::size_t>(o) * pixels);
        }
      }
    }
  });
}

namespace {

// Sets a flag for the duration of a call, also when the call throws (a shape it refuses).
class FlagScope {
 public:
  explicit FlagScope(bool* flag) : flag_(flag) { *flag_ = true; }
  ~FlagScope() { *flag_ = false; }
  FlagScope(const FlagScope&) = delete;
  FlagScope& operator=(const FlagScope&) = delete;

 private:
  bool* flag_;
};

}  // namespace

void Conv2d::forwardRelu(const Tensor& input, Tensor* output) {
  const FlagScope fused(&relu_);
  forward(input, output);
}

void Conv2d::forwardBatchRelu(const Tensor& input, Tensor* output) {
  const FlagScope fused(&relu_);
  forwardBatch(input, output);
}

void Conv2d::forward(const Tensor& input, Tensor* output) {
  const std::vector<int> shape = outputShape(input.shape());
  if (output->shape() != shape) output->reshape(shape);
  run(input.data(), 1, output->data());
}

void Conv2d::forwardBatch(const Tensor& input, Tensor* output) {
  const ConvGeometry& g = geometry_;
  if (input.shape().size() != 4 || input.dim(0) <= 0 || input.dim(1) != g.in_channels ||
      input.dim(2) != g.in_height || input.dim(3) != g.in_width) {
    throw misfit("conv2d (batch)", input.shape(),
                 "(N, " + std::to_string(g.in_channels) + ", " + std::to_string(g.in_height) +
                     ", " + std::to_string(g.in_width) + ")");
  }
  const int batch = input.dim(0);
  reshapeBatch(output, batch, {g.out_channels, g.outHeight(), g.outWidth()});
  run(input.data(), batch, output->data());
}

void Conv2d::backward(const Tensor& input, const Tensor& output, const Tensor& grad_output,
                      Tensor* grad_input) {
  (void)output;
  const ConvGeometry& g = geometry_;
  const int pixels = g.outHeight() * g.outWidth();
  const std::size_t out_size = static_cast<std::size_t>(g.out_channels) * pixels;
  const std::size_t in_size = static_cast<std::size_t>(g.in_channels) * g.in_height * g.in_width;
  const int batch = static_cast<int>(grad_output.size() / out_size);
  if (batch == 0 || grad_output.size() != out_size * batch || input.size() != in_size * batch) {
    throw std::invalid_argument("conv2d backward: grad_output " +
                                shapeToString(grad_output.shape()) + " and input " +
                                shapeToString(input.shape()) + " do not fit the layer");
  }
  if (grad_input != nullptr) {
    if (!sameShape(*grad_input, input)) grad_input->reshape(input.shape());
    packRowsTransposed(g.patchSize(), g.out_channels, weight.data(), g.patchSize(),
                       &packed_weight_t_);
  }
  const int per_chunk = chunkSamples();
  const int chunks = (batch + per_chunk - 1) / per_chunk;
  if (chunk_grads_.size() < static_cast<std::size_t>(chunks)) chunk_grads_.resize(chunks);
  for (int c = 0; c < chunks; ++c) {  // sized here, on the calling thread
    ChunkGradient& partial = chunk_grads_[c];
    if (!sameShape(partial.weight_grad, weight)) partial.weight_grad.reshape(weight.shape());
    if (!sameShape(partial.bias_grad, bias)) partial.bias_grad.reshape(bias.shape());
  }
  const int parts = prepareParts(chunks, true, grad_input != nullptr);
  // Without padding and with wide output rows (the layers of implicitForward()), dW comes from
  // dY and the input in place, one run per output row: no patch matrix and no regrouped dY.
  const bool implicit = implicitForward();
  if (implicit) prepareTapOffsets();
  runParts(workers_, parts, [&](int p) {
    PartScratch& part = parts_[p];
    for (int chunk = chunks * p / parts; chunk < chunks * (p + 1) / parts; ++chunk) {
      ChunkGradient& partial = chunk_grads_[chunk];
      const int n0 = chunk * per_chunk;
      const int count = std::min(batch, n0 + per_chunk) - n0;
      const std::size_t wide = static_cast<std::size_t>(count) * pixels;
      const int n = static_cast<int>(wide);
      const float* dy = grad_output.data() + n0 * out_size;
      for (int o = 0; o < g.out_channels; ++o) {
        partial.bias_grad[o] =
            channelSum(dy + static_cast<std::size_t>(o) * pixels, count, out_size, pixels);
      }
      if (chunk + 1 < chunks * (p + 1) / parts) {  // this thread's next chunk
        const int next = std::min(batch, n0 + 2 * per_chunk) - (n0 + per_chunk);
        prefetchAhead(input.data() + (n0 + per_chunk) * in_size, next * in_size);
        prefetchAhead(grad_output.data() + (n0 + per_chunk) * out_size, next * out_size);
      }
      if (implicit) {
        implicitWeightGradient(input.data(), dy, n0, count, &part, partial.weight_grad.data());
        if (grad_input == nullptr) continue;
        for (int s = 0; s < count; ++s) {
          implicitInputGradient(dy + s * out_size, &part, grad_input->data() + (n0 + s) * in_size);
        }
        continue;
      }
      // dY of the chunk as (out_channels, samples * pixels), the layout of its patch matrix.
      if (count > 1) {
        for (int s = 0; s < count; ++s) {
          for (int o = 0; o < g.out_channels; ++o) {
            const float* src = dy + s * out_size + static_cast<std::size_t>(o) * pixels;
            std::copy(src, src + pixels,
                      part.product.data() + o * wide + static_cast<std::size_t>(s) * pixels);
          }
        }
        dy = part.product.data();
      }
      // The chunk's patch matrix again, from the input (cheaper than keeping a batch of them);
      // dW = dY cols^T over the chunk's samples at once (dot products of samples * pixels).
      chunkColumns(input.data(), n0, count, &part);
      gemmNT(g.out_channels, g.patchSize(), n, dy, n, part.columns.data(), n,
             partial.weight_grad.data(), g.patchSize(), false, nullptr);
      if (grad_input == nullptr) continue;
      // dcols = W^T dY, then col2im back onto each input.
      gemmPacked(packed_weight_t_, n, dy, n, nullptr, part.grad_columns.data(), n, false,
                 &part.gemm, nullptr);
      for (int s = 0; s < count; ++s) {
        col2im(part.grad_columns.data() + static_cast<std::size_t>(s) * pixels, g,
               grad_input->data() + (n0 + s) * in_size, &part.phases, wide);
      }
    }
  });
  // The partial sums in chunk order: the same bits for any number of threads.
  for (int c = 0; c < chunks; ++c) {
    const Tensor& dw = chunk_grads_[c].weight_grad;
    for (std::size_t i = 0; i < dw.size(); ++i) weight_grad[i] += dw[i];
    const Tensor& db = chunk_grads_[c].bias_grad;
    for (std::size_t i = 0; i < db.size(); ++i) bias_grad[i] += db[i];
  }
}

// ---- Linear ----------------------------------------------------------------------------------

Linear::Linear(int in_features, int out_features)
    : weight({out_features, in_features}),
      bias({out_features}),
      in_(in_features),
      out_(out_features) {
  if (in_features <= 0 || out_features <= 0) {
    throw std::invalid_argument("linear: features must be > 0, got " + std::to_string(in_features) +
                                " -> " + std::to_string(out_features));
  }
  weight_grad = Tensor(weight.shape());
  bias_grad = Tensor(bias.shape());
}

std::unique_ptr<Layer> Linear::clone() const {
  auto copy = std::make_unique<Linear>(in_, out_);
  copy->weight = weight;
  copy->bias = bias;
  copy->weight_grad = weight_grad;
  copy->bias_grad = bias_grad;
  copy->setPrecision(precision_);
  return copy;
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
  const std::vector<int> shape = outputShape(input.shape());
  if (output->shape() != shape) output->reshape(shape);
  if (precision_ == WeightPrecision::kInt8) {
    gemvInt8(quantized_, input.data(), bias.data(), output->data());
  } else {
    gemv(out_, in_, weight.data(), input.data(), bias.data(), output->data());
  }
}

void Linear::forwardBatch(const Tensor& input, Tensor* output) {
  const int batch = batchOf(input, static_cast<std::size_t>(in_), "linear");
  reshapeBatch(output, batch, {out_});
  if (batch == 1 || precision_ == WeightPrecision::kInt8) {
    for (int n = 0; n < batch; ++n) {
      const float* x = input.data() + static_cast<std::size_t>(n) * in_;
      float* y = output->data() + static_cast<std::size_t>(n) * out_;
      if (precision_ == WeightPrecision::kInt8) {
        gemvInt8(quantized_, x, bias.data(), y);
      } else {
        gemv(out_, in_, weight.data(), x, bias.data(), y);
      }
    }
    return;
  }
  // Y = X W^T: every row of W read once for the whole batch.
  gemmNT(batch, out_, in_, input.data(), in_, weight.data(), in_, output->data(), out_, false,
         workers_);
  for (int n = 0; n < batch; ++n) {
    float* y = output->data() + static_cast<std::size_t>(n) * out_;
    for (int j = 0; j < out_; ++j) y[j] += bias[j];
  }
}

void Linear::backward(const Tensor& input, const Tensor& output, const Tensor& grad_output,
                      Tensor* grad_input) {
  (void)output;
  const int batch = batchOf(input, static_cast<std::size_t>(in_), "linear backward");
  if (grad_output.size() != static_cast<std::size_t>(batch) * out_) {
    throw std::invalid_argument("linear backward: grad_output " +
                                shapeToString(grad_output.shape()) + " does not fit");
  }
  addColumnSums(grad_output.data(), batch, out_, bias_grad.data());
  // dW += dY^T X: A = dY^T packed from dY without a transposed copy.
  PackedRows& packed = packed_;
  packRowsTransposed(out_, batch, grad_output.data(), out_, &packed);
  gemmPacked(packed, in_, input.data(), in_, nullptr, weight_grad.data(), in_, true, &gemm_,
             workers_);
  if (grad_input == nullptr) return;
  if (!sameShape(*grad_input, input)) grad_input->reshape(input.shape());
  // dX = dY W
  packRows(batch, out_, grad_output.data(), out_, &packed);
  gemmPacked(packed, in_, weight.data(), in_, nullptr, grad_input->data(), in_, false, &gemm_,
             workers_);
}

// ---- NoisyLinear -----------------------------------------------------------------------------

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
  weight_mu_grad = Tensor(weight_mu.shape());
  weight_sigma_grad = Tensor(weight_sigma.shape());
  bias_mu_grad = Tensor(bias_mu.shape());
  bias_sigma_grad = Tensor(bias_sigma.shape());
}

std::unique_ptr<Layer> NoisyLinear::clone() const {
  auto copy = std::make_unique<NoisyLinear>(in_, out_);
  copy->weight_mu = weight_mu;
  copy->weight_sigma = weight_sigma;
  copy->bias_mu = bias_mu;
  copy->bias_sigma = bias_sigma;
  copy->weight_mu_grad = weight_mu_grad;
  copy->weight_sigma_grad = weight_sigma_grad;
  copy->bias_mu_grad = bias_mu_grad;
  copy->bias_sigma_grad = bias_sigma_grad;
  copy->noise_in = noise_in;
  copy->noise_out = noise_out;
  copy->noisy_ = noisy_;
  copy->setPrecision(precision_);
  return copy;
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
  const std::vector<int> shape = outputShape(input.shape());
  if (output->shape() != shape) output->reshape(shape);
  if (precision_ == WeightPrecision::kInt8) {
    gemvInt8(quantized_mu_, input.data(), bias_mu.data(), output->data());
  } else {
    gemv(out_, in_, weight_mu.data(), input.data(), bias_mu.data(), output->data());
  }
  if (!noisy_) return;
  // Factorised noise never forms the noisy matrix: sigma_W (f(e_in) * x), scaled by f(e_out).
  if (scaled_input_.size() != static_cast<std::size_t>(in_)) scaled_input_.reshape({in_});
  for (int i = 0; i < in_; ++i) scaled_input_[i] = input[i] * noise_in[i];
  if (sigma_term_.size() != static_cast<std::size_t>(out_)) sigma_term_.reshape({out_});
  gemv(out_, in_, weight_sigma.data(), scaled_input_.data(), bias_sigma.data(), sigma_term_.data());
  for (int j = 0; j < out_; ++j) (*output)[j] += noise_out[j] * sigma_term_[j];
}

void NoisyLinear::forwardBatch(const Tensor& input, Tensor* output) {
  const int batch = batchOf(input, static_cast<std::size_t>(in_), "noisy_linear");
  reshapeBatch(output, batch, {out_});
  if (batch == 1 || precision_ == WeightPrecision::kInt8) {
    Tensor* keep_in = &scaled_input_;
    for (int n = 0; n < batch; ++n) {
      const float* x = input.data() + static_cast<std::size_t>(n) * in_;
      float* y = output->data() + static_cast<std::size_t>(n) * out_;
      if (precision_ == WeightPrecision::kInt8) {
        gemvInt8(quantized_mu_, x, bias_mu.data(), y);
      } else {
        gemv(out_, in_, weight_mu.data(), x, bias_mu.data(), y);
      }
      if (!noisy_) continue;
      if (keep_in->size() != static_cast<std::size_t>(batch) * in_) keep_in->reshape({batch, in_});
      if (sigma_term_.size() != static_cast<std::size_t>(batch) * out_) {
        sigma_term_.reshape({batch, out_});
      }
      float* s = keep_in->data() + static_cast<std::size_t>(n) * in_;
      for (int i = 0; i < in_; ++i) s[i] = x[i] * noise_in[i];
      float* t = sigma_term_.data() + static_cast<std::size_t>(n) * out_;
      gemv(out_, in_, weight_sigma.data(), s, bias_sigma.data(), t);
      for (int j = 0; j < out_; ++j) y[j] += noise_out[j] * t[j];
    }
    return;
  }
  gemmNT(batch, out_, in_, input.data(), in_, weight_mu.data(), in_, output->data(), out_, false,
         workers_);
  for (int n = 0; n < batch; ++n) {
    float* y = output->data() + static_cast<std::size_t>(n) * out_;
    for (int j = 0; j < out_; ++j) y[j] += bias_mu[j];
  }
  if (!noisy_) return;
  if (scaled_input_.size() != static_cast<std::size_t>(batch) * in_) {
    scaled_input_.reshape({batch, in_});
  }
  for (int n = 0; n < batch; ++n) {
    const float* x = input.data() + static_cast<std::size_t>(n) * in_;
    float* s = scaled_input_.data() + static_cast<std::size_t>(n) * in_;
    for (int i = 0; i < in_; ++i) s[i] = x[i] * noise_in[i];
  }
  if (sigma_term_.size() != static_cast<std::size_t>(batch) * out_) {
    sigma_term_.reshape({batch, out_});
  }
  gemmNT(batch, out_, in_, scaled_input_.data(), in_, weight_sigma.data(), in_, sigma_term_.data(),
         out_, false, workers_);
  for (int n = 0; n < batch; ++n) {
    float* y = output->data() + static_cast<std::size_t>(n) * out_;
    const float* t = sigma_term_.data() + static_cast<std::size_t>(n) * out_;
    for (int j = 0; j < out_; ++j) y[j] += noise_out[j] * (t[j] + bias_sigma[j]);
  }
}

void NoisyLinear::backward(const Tensor& input, const Tensor& output, const Tensor& grad_output,
                           Tensor* grad_input) {
  (void)output;
  const int batch = batchOf(input, static_cast<std::size_t>(in_), "noisy_linear backward");
  if (grad_output.size() != static_cast<std::size_t>(batch) * out_) {
    throw std::invalid_argument("noisy_linear backward: grad_output " +
                                shapeToString(grad_output.shape()) + " does not fit");
  }
  const float* dy = grad_output.data();
  addColumnSums(dy, batch, out_, bias_mu_grad.data());
  PackedRows& packed = packed_;
  packRowsTransposed(out_, batch, dy, out_, &packed);
  gemmPacked(packed, in_, input.data(), in_, nullptr, weight_mu_grad.data(), in_, true, &gemm_,
             workers_);
  if (noisy_) {
    // G = dY * f(e_out); dsigma_W += G^T (X * f(e_in)), dsigma_b += sum G.
    if (scaled_grad_.size() != static_cast<std::size_t>(batch) * out_) {
      scaled_grad_.reshape({batch, out_});
    }
    for (int n = 0; n < batch; ++n) {
      const float* src = dy + static_cast<std::size_t>(n) * out_;
      float* dst = scaled_grad_.data() + static_cast<std::size_t>(n) * out_;
      for (int j = 0; j < out_; ++j) dst[j] = src[j] * noise_out[j];
    }
    addColumnSums(scaled_grad_.data(), batch, out_, bias_sigma_grad.data());
    packRowsTransposed(out_, batch, scaled_grad_.data(), out_, &packed);
    gemmPacked(packed, in_, scaled_input_.data(), in_, nullptr, weight_sigma_grad.data(), in_, true,
               &gemm_, workers_);
  }
  if (grad_input == nullptr) return;
  if (!sameShape(*grad_input, input)) grad_input->reshape(input.shape());
  // dX = dY mu_W + (G sigma_W) * f(e_in)
  packRows(batch, out_, dy, out_, &packed);
  gemmPacked(packed, in_, weight_mu.data(), in_, nullptr, grad_input->data(), in_, false, &gemm_,
             workers_);
  if (!noisy_) return;
  if (sigma_input_grad_.size() != static_cast<std::size_t>(batch) * in_) {
    sigma_input_grad_.reshape({batch, in_});
  }
  packRows(batch, out_, scaled_grad_.data(), out_, &packed);
  gemmPacked(packed, in_, weight_sigma.data(), in_, nullptr, sigma_input_grad_.data(), in_, false,
             &gemm_, workers_);
  for (int n = 0; n < batch; ++n) {
    float* dx = grad_input->data() + static_cast<std::size_t>(n) * in_;
    const float* ds = sigma_input_grad_.data() + static_cast<std::size_t>(n) * in_;
    for (int i = 0; i < in_; ++i) dx[i] += ds[i] * noise_in[i];
  }
}

// ---- Relu ------------------------------------------------------------------------------------

void Relu::forward(const Tensor& input, Tensor* output) {
  if (output->shape() != input.shape()) output->reshape(input.shape());
  // (x < 0) ? 0 : x, NaN kept (the dispatched kernel, tested against the portable loop).
  x86::kernels().relu(input.size(), input.data(), output->data());
}

void Relu::forwardBatch(const Tensor& input, Tensor* output) { forward(input, output); }

void Relu::backward(const Tensor& input, const Tensor& output, const Tensor& grad_output,
                    Tensor* grad_input) {
  (void)input;
  if (grad_input == nullptr) return;
  if (!sameShape(*grad_input, output)) grad_input->reshape(output.shape());
  x86::kernels().relu_grad(output.size(), output.data(), grad_output.data(), grad_input->data());
}

// ---- Sequential ------------------------------------------------------------------------------

Sequential::Sequential(const Sequential& other) { *this = other; }

Sequential& Sequential::operator=(const Sequential& other) {
  if (this == &other) return *this;
  layers_.clear();
  for (const auto& layer : other.layers_) layers_.push_back(layer->clone());
  activations_.clear();
  gradients_.clear();
  batch_input_ = nullptr;
  return *this;
}

void Sequential::setWorkers(WorkerPool* pool) {
  for (auto& layer : layers_) layer->setWorkers(pool);
}

Conv2d* Sequential::convBeforeRelu(std::size_t i) const {
  if (i + 1 >= layers_.size() || dynamic_cast<const Relu*>(layers_[i + 1].get()) == nullptr) {
    return nullptr;
  }
  return dynamic_cast<Conv2d*>(layers_[i].get());
}

const Tensor& Sequential::forward(const Tensor& input) {
  if (layers_.empty()) throw std::logic_error("Sequential::forward on an empty layer stack");
  activations_.resize(layers_.size());
  const Tensor* current = &input;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    if (Conv2d* conv = convBeforeRelu(i)) {  // the pair in one pass, into the ReLU's output
      conv->forwardRelu(*current, &activations_[i + 1]);
      current = &activations_[++i];
      continue;
    }
    layers_[i]->forward(*current, &activations_[i]);
    current = &activations_[i];
  }
  batch_input_ = nullptr;  // a single forward is not differentiated
  return *current;
}

const Tensor& Sequential::forwardBatch(const Tensor& input) {
  if (layers_.empty()) throw std::logic_error("Sequential::forwardBatch on an empty layer stack");
  activations_.resize(layers_.size());
  const Tensor* current = &input;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    if (Conv2d* conv = convBeforeRelu(i)) {
      conv->forwardBatchRelu(*current, &activations_[i + 1]);
      current = &activations_[++i];
      continue;
    }
    layers_[i]->forwardBatch(*current, &activations_[i]);
    current = &activations_[i];
  }
  batch_input_ = &input;
  return *current;
}

const Tensor& Sequential::backward(const Tensor& grad_output, bool need_input_grad) {
  if (batch_input_ == nullptr) {
    throw std::logic_error("Sequential::backward without a preceding forwardBatch");
  }
  gradients_.resize(layers_.size());
  for (std::size_t k = layers_.size(); k-- > 0;) {
    const Tensor& input = k == 0 ? *batch_input_ : activations_[k - 1];
    const Tensor& dy = k + 1 == layers_.size() ? grad_output : gradients_[k + 1];
    Tensor* dx = (k == 0 && !need_input_grad) ? nullptr : &gradients_[k];
    layers_[k]->backward(input, activations_[k], dy, dx);
  }
  return need_input_grad ? gradients_[0] : no_gradient_;
}

std::vector<int> Sequential::outputShape(std::vector<int> input) const {
  for (const auto& layer : layers_) input = layer->outputShape(input);
  return input;
}

}  // namespace lidar_active_slam::nn
