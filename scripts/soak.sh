#!/usr/bin/env bash
# Soak run: the full simulated stack (launch/sim_explore.launch: LAS_SOAK_PLANNER policy|frontier,
# LAS_SOAK_POSE ground_truth|lio) for LAS_SOAK_SECONDS of sim time
# (default 3600) as fast as it runs (LAS_SOAK_RTF, default 0 = no pacing), sampling every node's
# resident memory and the main topics' rates. Writes build/soak/soak.csv, soak.png and summary.txt:
# memory growth after warm-up (flat means within 5 %) and each topic's rate per sim second.
set -euo pipefail
source "$(dirname "$0")/env.sh"
bash "${LAS_ROOT}/scripts/install-deps.sh" build run soak
bash "${LAS_ROOT}/scripts/build.sh"
set +u; source "${LAS_WS}/devel/setup.bash"; set -u
seconds="${LAS_SOAK_SECONDS:-3600}"
out="${LAS_ROOT}/build/soak"
rm -rf "${out}" && mkdir -p "${out}"
export ROS_MASTER_URI="http://localhost:${LAS_SOAK_PORT:-11411}"
echo "soak: ${seconds} s of sim time, real_time_factor ${LAS_SOAK_RTF:-0} (logs in ${out})"
# sim_explore.launch without stop_at_success (demo.launch ends the run at rho >= 0.9, long before
# an hour): the stack keeps running for the whole time limit.
roslaunch -p "${ROS_MASTER_URI##*:}" lidar_active_slam sim_explore.launch output_dir:="${out}/run" \
  time_limit:="${seconds}" stop_at_success:=false real_time_factor:="${LAS_SOAK_RTF:-0}" \
  planner:="${LAS_SOAK_PLANNER:-policy}" pose_source:="${LAS_SOAK_POSE:-ground_truth}" \
  world_size:="${LAS_SOAK_WORLD_SIZE:-60.0}" >"${out}/roslaunch.log" 2>&1 &
launch=$!
trap 'kill ${launch} 2>/dev/null || true' EXIT
# The sampler ends the launch at the time limit (monitor_node ends itself there, but the other
# nodes keep running) and on SIGINT/SIGTERM to itself (an early end, with a report).
/usr/bin/python3 "${LAS_ROOT}/scripts/soak_sampler.py" --out "${out}" --launch-pid "${launch}" \
  --period "${LAS_SOAK_SAMPLE_PERIOD:-5}" --seconds "${seconds}"
wait "${launch}" || true
trap - EXIT
cat "${out}/summary.txt"
