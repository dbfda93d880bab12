#!/usr/bin/env bash
# A Release catkin workspace under build/ws whose src/ links to the repository root.
set -euo pipefail
source "$(dirname "$0")/env.sh"
bash "${LAS_ROOT}/scripts/install-deps.sh" build
mkdir -p "${LAS_WS}/src"
ln -sfn ../../.. "${LAS_WS}/src/lidar_active_slam"
cd "${LAS_WS}"
log="${LAS_ROOT}/build/build.log"
if ! catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DCATKIN_ENABLE_TESTING=ON -j"${LAS_JOBS}" "$@" >"${log}" 2>&1; then
  tail -n 60 "${log}"
  echo "build: FAILED (full log in ${log})"
  exit 1
fi
echo "build: ok (source build/ws/devel/setup.bash)"
