#!/usr/bin/env bash
# A Release catkin workspace under build/ws whose src/ links to the repository root.
set -euo pipefail
source "$(dirname "$0")/env.sh"
purposes=(build)
if [ "${LAS_SANITIZE}" = 1 ]; then purposes+=(sanitize); fi
bash "${LAS_ROOT}/scripts/install-deps.sh" "${purposes[@]}"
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
  # clang-14, not GCC: it compiles the sanitized objects about twice as fast (a test 7.0 s of CPU
  # against 15.6 s, a Ceres object 23 s against 30 s, measured 2026-12-18), and its UBSan honours
  # log_path. -O1 keeps the libraries and nodes quick under the sanitizers; cmake/sanitize.cmake
  # (LAS_SANITIZE) compiles the test sources at -O0, which halves their compile time again, and
  # LAS_UNITY_BUILD compiles each library a batch of sources at a time. -g1 gives reports
  # file:line; a first report ends the program (-fno-sanitize-recover), so that no report can pass
  # unnoticed. -Wno-unknown-warning-option: GCC-only warning names in pragmas (nn/kernels_x86.cpp)
  # are no error. lld links a sanitized test in a quarter of GNU ld's CPU time (0.26 s, 0.96 s).
  sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
  build_type=(-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DLAS_SANITIZE=ON
              -DLAS_UNITY_BUILD=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
              "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
              "-DCMAKE_CXX_FLAGS=${sanitize} -Wno-unknown-warning-option"
              "-DCMAKE_C_FLAGS=${sanitize}" "-DCMAKE_EXE_LINKER_FLAGS=${sanitize} -fuse-ld=lld-14"
              "-DCMAKE_SHARED_LINKER_FLAGS=${sanitize} -fuse-ld=lld-14")
  log="${LAS_ROOT}/build/build-asan.log"
  # A workspace configured with another compiler (GCC, before 2026-12-18) is configured afresh:
  # CMake does not change the compiler of an existing build folder.
  cache="${LAS_WS}/build/CMakeCache.txt"
  if [ -f "${cache}" ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++-14$' "${cache}"; then
    rm -rf "${LAS_WS}/build" "${LAS_WS}/devel"
  fi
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
