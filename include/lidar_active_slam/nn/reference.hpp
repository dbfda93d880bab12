#pragma once

#include <vector>

#include "lidar_active_slam/nn/kernels.hpp"
#include "lidar_active_slam/nn/tensor.hpp"

/// Plain, obviously-correct implementations: the oracles the fast layers are tested against.
/// Straight loops over the definitions, double accumulators, no blocking, no vectors.
namespace lidar_active_slam::nn::reference {

/// out[o][y][x] = b[o] + sum_{c,i,j} w[o][c][i][j] in[c][y*sh - ph + i][x*sw - pw + j].
Tensor conv2d(const Tensor& input, const Tensor& weight, const Tensor& bias, const ConvGeometry& g);

/// out[j] = b[j] + sum_i w[j][i] x[i] over the flattened input.
Tensor linear(const Tensor& input, const Tensor& weight, const Tensor& bias);

/// Forms W = mu_W + sigma_W * outer(f_out, f_in), b = mu_b + sigma_b * f_out explicitly (eq. 4).
Tensor noisyLinear(const Tensor& input, const Tensor& weight_mu, const Tensor& weight_sigma,
                   const Tensor& bias_mu, const Tensor& bias_sigma, const Tensor& noise_in,
                   const Tensor& noise_out);

Tensor relu(const Tensor& input);

/// The flattened inputs one after another.
Tensor concat(const std::vector<const Tensor*>& inputs);

/// Eq. 3: Q_i = V + A_i - mean(A_i).
std::vector<float> dueling(float value, const std::vector<float>& advantage);

}  // namespace lidar_active_slam::nn::reference
