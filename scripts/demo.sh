#!/usr/bin/env bash
# make demo: installs what is missing, builds, and runs the simulated Scout-mini exploring the
# default world headless with the whole node stack (launch/sim_explore.launch); leaves the 2D map
# (PGM + PNG with the path), the OctoMap, the trajectory (TUM), the explored-area curve and the
# metrics in build/demo/. The default world is the 22 x 22 m procedural world of seed 3 (450 m^2
# explorable), which the shipped policy explored to rho 0.9 in 59-97 s of sim time (3 of 3 runs,
# 2026-12-18) and the frontier planner in 30 s.
# PLANNER=policy|frontier (policy, the shipped model, by default), POSE_SOURCE=lio|ground_truth
# (the pose the stack maps and plans with; lio, lio_node's estimate, by default),
# LAS_DEMO_TIME (s of sim time), LAS_DEMO_SIZE and LAS_DEMO_SEED (the procedural world's),
# LAS_DEMO_WORLD (a world file instead).
set -euo pipefail
source "$(dirname "$0")/env.sh"
bash "${LAS_ROOT}/scripts/install-deps.sh" build run
bash "${LAS_ROOT}/scripts/build.sh"
set +u; source "${LAS_WS}/devel/setup.bash"; set -u
planner="${PLANNER:-policy}"
if [ "${planner}" = frontier ] && [ ! -x "${LAS_WS}/devel/lib/lidar_active_slam/frontier_node" ]; then
  echo "demo: frontier_node is not built on this branch; running the policy instead"
  planner=policy
fi
time_limit="${LAS_DEMO_TIME:-240}"
out="${LAS_ROOT}/build/demo"
rm -rf "${out}" && mkdir -p "${out}"
echo "demo: planner ${planner}, ${time_limit} s of sim time (stops early at rho >= 0.9); log ${out}/roslaunch.log"
stdbuf -oL -eL roslaunch lidar_active_slam sim_explore.launch output_dir:="${out}" planner:="${planner}" \
  time_limit:="${time_limit}" stop_at_success:=true world_size:="${LAS_DEMO_SIZE:-22}" world_seed:="${LAS_DEMO_SEED:-3}" \
  pose_source:="${POSE_SOURCE:-lio}" \
  ${LAS_DEMO_WORLD:+world:="${LAS_DEMO_WORLD}"} \
  >"${out}/roslaunch.log" 2>&1 &
launch=$!
# Progress lines from monitor_node while it runs (stdbuf: the nodes write their log lines at once,
# not in blocks, although stdout is a file); run.json is its last file, written at the end.
shown=0
while kill -0 "${launch}" 2>/dev/null && [ ! -f "${out}/run.json" ]; do
  sleep 2
  lines=$(grep -c "monitor_node: progress" "${out}/roslaunch.log" || true)
  if [ "${lines}" -gt "${shown}" ]; then
    grep "monitor_node: progress" "${out}/roslaunch.log" | tail -n $((lines - shown)) | sed 's/.*monitor_node: /demo: /; s/\x1b\[[0-9;]*m//g'
    shown=${lines}
  fi
done
# A clean end: SIGINT lets occupancy_node save map.pgm/.yaml and map.bt, the others exit.
kill -INT "${launch}" 2>/dev/null || true
wait "${launch}" || true
if [ ! -f "${out}/run.json" ]; then
  tail -n 30 "${out}/roslaunch.log"
  echo "demo: FAILED, no run.json (log in ${out}/roslaunch.log)"
  exit 1
fi
echo "demo: metrics (${out}/run.json):"
cat "${out}/run.json"; echo
[ -f "${out}/latency.txt" ] && { echo "demo: latency, scan -> /cmd_vel:"; cat "${out}/latency.txt"; }
echo "demo: files in ${out}:"
for f in map.pgm map.yaml map.png map.bt trajectory.tum ground_truth.tum explored_vs_length.png run.csv run.json; do
  if [ -f "${out}/${f}" ]; then echo "  ${f}"; else echo "  ${f} MISSING"; fi
done
