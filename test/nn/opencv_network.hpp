#pragma once

#include <opencv2/dnn.hpp>

#include "lidar_active_slam/nn/dual_branch_network.hpp"

namespace lidar_active_slam::nn::testing {

/// The same dual-branch D3QN built independently in OpenCV's dnn module from layer parameters and
/// the network's mean weights (Convolution, ReLU, InnerProduct, Concat; eq. 3 as a fixed
/// InnerProduct over [V, A]). Inputs "depth" and "map" (NCHW, N = 1); outputs "q_linear" and
/// "q_angular". Used by the cross-check test and as the benchmark's reference.
cv::dnn::Net buildOpenCvNetwork(DualBranchQNetwork& network);

/// A (1, C, H, W) blob holding a (C, H, W) tensor.
cv::Mat toBlob(const Tensor& tensor);

/// Runs the OpenCV net; returns {Q1, Q2}.
QValues forwardOpenCv(cv::dnn::Net& net, const Tensor& depth, const Tensor& map);

}  // namespace lidar_active_slam::nn::testing
