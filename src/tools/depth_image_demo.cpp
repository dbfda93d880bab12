// Encodes a VLP-16 scan of a box room and writes the depth image as a PNG: the demo until the
// simulator drives the robot. Usage: depth_image_demo OUTPUT.png
#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/encoding/depth_image_encoder.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT.png\n", argv[0]);
    return 2;
  }
  namespace las = lidar_active_slam;
  const las::common::LidarScan scan =
      las::common::scanBoxRoom(las::common::BoxRoom{-8.0, 14.0, -5.0, 7.0, 3.0},
                               las::common::SpinningLidarPattern{}, 0.0, 0.0, 0.45);
  const las::encoding::DepthImageConfig config;
  las::encoding::DepthImageEncoder encoder(config);
  las::encoding::DepthImage image;
  encoder.encode(scan, &image);

  // Near is bright: 255 at 0 m down to 0 at 20 m and beyond, each pixel drawn 6 x 4.
  cv::Mat range(image.height, image.width, CV_32FC1, image.range.data());
  cv::Mat grey;
  range.convertTo(grey, CV_8UC1, -255.0 / 20.0, 255.0);
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_INFERNO);
  cv::Mat large;
  cv::resize(colour, large, cv::Size(image.width * 4, image.height * 6), 0, 0, cv::INTER_NEAREST);
  if (!cv::imwrite(argv[1], large)) {
    std::fprintf(stderr, "cannot write %s\n", argv[1]);
    return 1;
  }
  std::printf("depth image %d x %d of %zu points written to %s\n", image.height, image.width,
              scan.points.size(), argv[1]);
  return 0;
}
