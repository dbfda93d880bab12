#include "opencv_network.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace lidar_active_slam::nn::testing {

namespace {

cv::Mat matOf(const Tensor& t) {
  std::vector<int> sizes(t.shape().begin(), t.shape().end());
  cv::Mat m(static_cast<int>(sizes.size()), sizes.data(), CV_32F);
  std::copy(t.data(), t.data() + t.size(), m.ptr<float>());
  return m;
}

// Adds the layers of one stack after (from_id, from_output); returns the id of the last layer.
int addStack(cv::dnn::Net& net, const std::string& prefix, Sequential& stack, int from_id,
             int from_output) {
  int previous = from_id;
  int output = from_output;
  for (std::size_t i = 0; i < stack.layers().size(); ++i) {
    Layer& layer = *stack.layers()[i];
    cv::dnn::LayerParams params;
    params.name = prefix + "." + std::to_string(i);
    if (auto* conv = dynamic_cast<Conv2d*>(&layer)) {
      const ConvGeometry& g = conv->geometry();
      params.type = "Convolution";
      params.set("kernel_h", g.kernel_h);
      params.set("kernel_w", g.kernel_w);
      params.set("stride_h", g.stride_h);
      params.set("stride_w", g.stride_w);
      params.set("pad_h", g.pad_h);
      params.set("pad_w", g.pad_w);
      params.set("num_output", g.out_channels);
      params.set("bias_term", true);
      params.blobs = {matOf(conv->weight), matOf(conv->bias).reshape(1, 1)};
    } else if (auto* linear = dynamic_cast<Linear*>(&layer)) {
      params.type = "InnerProduct";
      params.set("num_output", linear->outFeatures());
      params.set("bias_term", true);
      params.set("axis", 1);
      params.blobs = {matOf(linear->weight), matOf(linear->bias).reshape(1, 1)};
    } else if (auto* noisy = dynamic_cast<NoisyLinear*>(&layer)) {
      params.type = "InnerProduct";  // mean weights: acting without noise
      params.set("num_output", noisy->outFeatures());
      params.set("bias_term", true);
      params.set("axis", 1);
      params.blobs = {matOf(noisy->weight_mu), matOf(noisy->bias_mu).reshape(1, 1)};
    } else if (dynamic_cast<Relu*>(&layer) != nullptr) {
      params.type = "ReLU";
    } else {
      throw std::invalid_argument("buildOpenCvNetwork: unknown layer " + layer.type());
    }
    const int id = net.addLayer(params.name, params.type, params);
    net.connect(previous, output, id, 0);
    previous = id;
    output = 0;
  }
  return previous;
}

// Q_i = V + A_i - mean(A): a fixed linear map of [V, A_1..A_n] with rows [1, e_i - 1/n].
int addDueling(cv::dnn::Net& net, const std::string& name, int value_id, int advantage_id, int n) {
  cv::dnn::LayerParams concat;
  concat.set("axis", 1);
  const int joined = net.addLayer(name + ".va", "Concat", concat);
  net.connect(value_id, 0, joined, 0);
  net.connect(advantage_id, 0, joined, 1);
  cv::Mat weight(n, n + 1, CV_32F, cv::Scalar(0.0F));
  for (int i = 0; i < n; ++i) {
    weight.at<float>(i, 0) = 1.0F;
    for (int j = 0; j < n; ++j) {
      weight.at<float>(i, j + 1) = (i == j ? 1.0F : 0.0F) - 1.0F / static_cast<float>(n);
    }
  }
  cv::dnn::LayerParams dueling;
  dueling.set("num_output", n);
  dueling.set("bias_term", false);
  dueling.set("axis", 1);
  dueling.blobs = {weight};
  const int id = net.addLayer(name, "InnerProduct", dueling);
  net.connect(joined, 0, id, 0);
  return id;
}

}  // namespace

cv::dnn::Net buildOpenCvNetwork(DualBranchQNetwork& network) {
  cv::dnn::Net net;
  net.setInputsNames({"depth", "map"});
  const int depth = addStack(net, "depth", network.depthBranch(), 0, 0);
  const int map = addStack(net, "map", network.mapBranch(), 0, 1);
  cv::dnn::LayerParams concat;
  concat.set("axis", 1);
  const int joint = net.addLayer("features", "Concat", concat);
  net.connect(depth, 0, joint, 0);
  net.connect(map, 0, joint, 1);
  const int value = addStack(net, "value", network.valueStream(), joint, 0);
  const int a1 = addStack(net, "linear_advantage", network.linearAdvantageStream(), joint, 0);
  const int a2 = addStack(net, "angular_advantage", network.angularAdvantageStream(), joint, 0);
  addDueling(net, "q_linear", value, a1, static_cast<int>(network.card().linear_actions.size()));
  addDueling(net, "q_angular", value, a2, static_cast<int>(network.card().angular_actions.size()));
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return net;
}

cv::Mat toBlob(const Tensor& tensor) {
  std::vector<int> sizes = {1};
  sizes.insert(sizes.end(), tensor.shape().begin(), tensor.shape().end());
  cv::Mat blob(static_cast<int>(sizes.size()), sizes.data(), CV_32F);
  std::copy(tensor.data(), tensor.data() + tensor.size(), blob.ptr<float>());
  return blob;
}

QValues forwardOpenCv(cv::dnn::Net& net, const Tensor& depth, const Tensor& map) {
  net.setInput(toBlob(depth), "depth");
  net.setInput(toBlob(map), "map");
  std::vector<cv::Mat> outputs;
  net.forward(outputs, std::vector<cv::String>{"q_linear", "q_angular"});
  QValues q;
  q.linear.assign(outputs[0].ptr<float>(), outputs[0].ptr<float>() + outputs[0].total());
  q.angular.assign(outputs[1].ptr<float>(), outputs[1].ptr<float>() + outputs[1].total());
  return q;
}

}  // namespace lidar_active_slam::nn::testing
