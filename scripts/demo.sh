#!/usr/bin/env bash
# The main job. For now: a VLP-16 scan of a box room encoded to the paper's depth image, as a PNG.
set -euo pipefail
source "$(dirname "$0")/env.sh"
bash "${LAS_ROOT}/scripts/install-deps.sh" build run
bash "${LAS_ROOT}/scripts/build.sh"
set +u; source "${LAS_WS}/devel/setup.bash"; set -u
mkdir -p "${LAS_ROOT}/build/demo"
"${LAS_WS}/devel/lib/lidar_active_slam/depth_image_demo" "${LAS_ROOT}/build/demo/depth_image.png"
