#!/usr/bin/env bash
# The main job. For now: a VLP-16 scan of a box room encoded to the paper's depth image, as a PNG.
set -euo pipefail
source "$(dirname "$0")/env.sh"
"${LAS_ROOT}/scripts/install-deps.sh" build run
"${LAS_ROOT}/scripts/build.sh"
source "${LAS_WS}/devel/setup.bash"
mkdir -p "${LAS_ROOT}/build/demo"
rosrun lidar_active_slam depth_image_demo "${LAS_ROOT}/build/demo/depth_image.png"
