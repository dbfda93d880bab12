#!/usr/bin/env bash
# A Release catkin workspace under build/ws whose src/ links to the repository root.
set -euo pipefail
source "$(dirname "$0")/env.sh"
bash "${LAS_ROOT}/scripts/install-deps.sh" build
# The package folder of the workspace links to every top-level entry of the repository except
# build/ (a link to the root itself would put the workspace inside its own package, and roslaunch,
# rosrun and rostest, which walk the package following links, would loop). Links are made anew on
# every build, so new top-level folders appear.
package="${LAS_WS}/src/lidar_active_slam"
if [ -L "${package}" ]; then rm -f "${package}"; fi
mkdir -p "${package}"
find "${package}" -maxdepth 1 -type l -delete
for entry in "${LAS_ROOT}"/*; do
  name=$(basename "${entry}")
  [ "${name}" = build ] || ln -s "../../../../${name}" "${package}/${name}"
done
cd "${LAS_WS}"
# ccache (installed with the build packages, so CI has it too) shares compiled objects between
# clones, worktrees and runs (paths are taken relative to the repository root).
launcher=()
if command -v ccache >/dev/null 2>&1; then
  export CCACHE_BASEDIR="${LAS_ROOT}"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
build_type=(-DCMAKE_BUILD_TYPE=Release)
log="${LAS_ROOT}/build/build.log"
if [ "${LAS_SANITIZE}" = 1 ]; then
  # -O1 keeps the sanitized build and its tests quick; -g1 gives reports file:line; a first report
  # ends the program (-fno-sanitize-recover), so that no report can pass unnoticed.
  sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
  build_type=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
              "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_CXX_FLAGS=${sanitize}"
              "-DCMAKE_C_FLAGS=${sanitize}" "-DCMAKE_EXE_LINKER_FLAGS=${sanitize}"
              "-DCMAKE_SHARED_LINKER_FLAGS=${sanitize}")
  log="${LAS_ROOT}/build/build-asan.log"
  # Only what the tests run: the gtests (catkin's `tests` target) and the nodes the rostests
  # launch; no benchmarks (Google Benchmark is not looked for) and no tools (and so not the PCL
  # registration library only lio_offline links), which the Release workspace builds and tests.
  build_type+=(-DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON)
  if [ $# -eq 0 ]; then
    set -- tests
    for node in "${LAS_ROOT}"/src/nodes/*.cpp; do set -- "$@" "$(basename "${node}" .cpp)"; done
  fi
fi
if ! catkin_make "${build_type[@]}" -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DCATKIN_ENABLE_TESTING=ON "${launcher[@]}" -j"${LAS_JOBS}" "$@" >"${log}" 2>&1; then
  tail -n 60 "${log}"
  echo "build: FAILED (full log in ${log})"
  exit 1
fi
echo "build: ok (source build/ws/devel/setup.bash)"
