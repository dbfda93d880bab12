#!/usr/bin/env bash
# The main job: the simulated Scout-mini explores a procedural world with the whole pipeline
# (launch/demo.launch); the run's map, path and numbers land in build/demo/.
set -euo pipefail
source "$(dirname "$0")/env.sh"
bash "${LAS_ROOT}/scripts/install-deps.sh" build run
bash "${LAS_ROOT}/scripts/build.sh"
set +u; source "${LAS_WS}/devel/setup.bash"; set -u
out="${LAS_ROOT}/build/demo"
rm -rf "${out}" && mkdir -p "${out}"
echo "demo: exploring for ${LAS_DEMO_DURATION:-60} s of sim time (logs in ~/.ros/log/latest)"
roslaunch lidar_active_slam demo.launch output_dir:="${out}" \
  duration:="${LAS_DEMO_DURATION:-60}" >"${out}/roslaunch.log" 2>&1 || true
if [ ! -f "${out}/run.json" ]; then
  tail -n 30 "${out}/roslaunch.log"
  echo "demo: FAILED, no run.json (log in ${out}/roslaunch.log)"
  exit 1
fi
cat "${out}/run.json"
echo "demo: map with the path in ${out}/map.png, explored area over time in ${out}/run.csv"
