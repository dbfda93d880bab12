#!/usr/bin/env bash
# Runs launch/sim_explore.launch with rviz (config/active_slam.rviz) in a virtual X server and
# takes a screenshot of the whole screen after WAIT seconds: checks the rviz config in a real rviz.
# Usage: scripts/rviz_screenshot.sh OUT.png [WAIT_S] [roslaunch args...]
set -euo pipefail
source "$(dirname "$0")/env.sh"
bash "${LAS_ROOT}/scripts/install-deps.sh" build run view
set +u; source "${LAS_WS}/devel/setup.bash"; set -u
out=$(realpath -m "${1:?usage: rviz_screenshot.sh OUT.png [WAIT_S] [roslaunch args...]}")
wait_s="${2:-60}"
shift; [ $# -gt 0 ] && shift
port=$((11500 + RANDOM % 400))
export ROS_MASTER_URI="http://localhost:${port}"
log=$(mktemp /tmp/rviz_screenshot.XXXX.log)
xvfb-run -a -s "-screen 0 1400x900x24" bash -c "
  roslaunch -p ${port} lidar_active_slam sim_explore.launch rviz:=true output_dir:=/tmp/rviz_screenshot_run $* >${log} 2>&1 &
  launch=\$!
  sleep ${wait_s}
  import -window root '${out}'
  kill -INT \${launch}; wait \${launch} || true
"
echo "rviz_screenshot: ${out} (roslaunch log ${log})"
