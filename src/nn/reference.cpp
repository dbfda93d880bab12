#include "lidar_active_slam/nn/reference.hpp"

#include <algorithm>
#include <stdexcept>

namespace lidar_active_slam::nn::reference {

Tensor conv2d(const Tensor& input, const Tensor& weight, const Tensor& bias,
              const ConvGeometry& g) {
  const int oh = g.outHeight();
  const int ow = g.outWidth();
  Tensor out({g.out_channels, oh, ow});
  for (int o = 0; o < g.out_channels; ++o) {
    for (int y = 0; y < oh; ++y) {
      for (int x = 0; x < ow; ++x) {
        double sum = bias[o];
        for (int c = 0; c < g.in_channels; ++c) {
          for (int i = 0; i < g.kernel_h; ++i) {
            for (int j = 0; j < g.kernel_w; ++j) {
              const int iy = y * g.stride_h - g.pad_h + i;
              const int ix = x * g.stride_w - g.pad_w + j;
              if (iy < 0 || iy >= g.in_height || ix < 0 || ix >= g.in_width) continue;
              const std::size_t wi =
                  ((static_cast<std::size_t>(o) * g.in_channels + c) * g.kernel_h + i) *
                      g.kernel_w +
                  j;
              const std::size_t ii =
                  (static_cast<std::size_t>(c) * g.in_height + iy) * g.in_width + ix;
              sum += static_cast<double>(weight[wi]) * input[ii];
            }
          }
        }
        out[(static_cast<std::size_t>(o) * oh + y) * ow + x] = static_cast<float>(sum);
      }
    }
  }
  return out;
}

Tensor linear(const Tensor& input, const Tensor& weight, const Tensor& bias) {
  const int rows = weight.dim(0);
  const int cols = weight.dim(1);
  if (input.size() != static_cast<std::size_t>(cols)) {
    throw std::invalid_argument("reference::linear: input size does not match the weight");
  }
  Tensor out({rows});
  for (int r = 0; r < rows; ++r) {
    double sum = bias[r];
    for (int c = 0; c < cols; ++c) {
      sum += static_cast<double>(weight[static_cast<std::size_t>(r) * cols + c]) * input[c];
    }
    out[r] = static_cast<float>(sum);
  }
  return out;
}

Tensor noisyLinear(const Tensor& input, const Tensor& weight_mu, const Tensor& weight_sigma,
                   const Tensor& bias_mu, const Tensor& bias_sigma, const Tensor& noise_in,
                   const Tensor& noise_out) {
  const int rows = weight_mu.dim(0);
  const int cols = weight_mu.dim(1);
  Tensor w({rows, cols});
  Tensor b({rows});
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      w[i] = weight_mu[i] + weight_sigma[i] * noise_out[r] * noise_in[c];
    }
    b[r] = bias_mu[r] + bias_sigma[r] * noise_out[r];
  }
  return linear(input, w, b);
}

Tensor relu(const Tensor& input) {
  Tensor out(input.shape());
  for (std::size_t i = 0; i < input.size(); ++i) out[i] = input[i] > 0.0F ? input[i] : 0.0F;
  return out;
}

Tensor concat(const std::vector<const Tensor*>& inputs) {
  std::size_t total = 0;
  for (const Tensor* t : inputs) total += t->size();
  Tensor out({static_cast<int>(total)});
  std::size_t at = 0;
  for (const Tensor* t : inputs) {
    for (std::size_t i = 0; i < t->size(); ++i) out[at++] = (*t)[i];
  }
  return out;
}

std::vector<float> dueling(float value, const std::vector<float>& advantage) {
  double mean = 0.0;
  for (const float a : advantage) mean += a;
  mean /= static_cast<double>(advantage.size());
  std::vector<float> q;
  for (const float a : advantage) q.push_back(static_cast<float>(value + a - mean));
  return q;
}

}  // namespace lidar_active_slam::nn::reference
