#!/usr/bin/env bash
# make fuzz: builds the libFuzzer targets of cmake/fuzz.cmake with clang in build/ws-fuzz (ASan +
# UBSan + fuzzer coverage) and runs each for LAS_FUZZ_SECONDS (default 60) from its committed seed
# corpus test/fuzz/corpus/<name>/ (new inputs go to build/fuzz/corpus/<name>/, never to test/).
# LAS_FUZZ_TARGETS="a b" runs only those. A crash, leak, hang (> 10 s) or OOM (> 2 GB) fails the
# run; its input is left in build/fuzz/artifacts/ to be turned into a unit-test regression case.
# Ends with a table: target, executions, executions per second, corpus size, result.
set -uo pipefail
source "$(dirname "$0")/env.sh"
bash "${LAS_ROOT}/scripts/install-deps.sh" build fuzz || exit 1
seconds="${LAS_FUZZ_SECONDS:-60}"
ws="${LAS_ROOT}/build/ws-fuzz"
package="${ws}/src/lidar_active_slam"
mkdir -p "${package}"
find "${package}" -maxdepth 1 -type l -delete
for entry in "${LAS_ROOT}"/*; do
  name=$(basename "${entry}")
  [ "${name}" = build ] || ln -s "../../../../${name}" "${package}/${name}"
done
launcher=()
if command -v ccache >/dev/null 2>&1; then
  export CCACHE_BASEDIR="${LAS_ROOT}"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
# -Wno-unknown-warning-option: GCC-only warning names in pragmas (nn/kernels_x86.cpp) are no error.
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
flags="${flags} -Wno-unknown-warning-option"
log="${LAS_ROOT}/build/build-fuzz.log"
# LAS_FUZZ_TARGETS builds only those targets (and the libraries they link), not every fuzzer.
build_targets=(las_fuzzers)
if [ -n "${LAS_FUZZ_TARGETS:-}" ]; then
  build_targets=()
  for name in ${LAS_FUZZ_TARGETS}; do build_targets+=("fuzz_${name}"); done
fi
cd "${ws}"
if ! catkin_make -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DLAS_FUZZ=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    "-DCMAKE_CXX_FLAGS=${flags}" "-DCMAKE_C_FLAGS=${flags}" \
    "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
    "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON "${launcher[@]}" \
    -j"${LAS_JOBS}" "${build_targets[@]}" >"${log}" 2>&1; then
  tail -n 60 "${log}"
  echo "fuzz: build FAILED (full log in ${log})"
  exit 1
fi
set +u; source "${ws}/devel/setup.bash"; set -u
bin="${ws}/devel/lib/lidar_active_slam"
out="${LAS_ROOT}/build/fuzz"
mkdir -p "${out}/artifacts" "${out}/logs"
targets="${LAS_FUZZ_TARGETS:-$(cd "${LAS_ROOT}/test/fuzz/corpus" && ls)}"
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1"
failed=0
table="${out}/summary.txt"
printf '%-18s %10s %10s %8s %s\n' target execs exec/s corpus result >"${table}"
for name in ${targets}; do
  binary="${bin}/fuzz_${name}"
  if [ ! -x "${binary}" ]; then
    echo "fuzz: no target fuzz_${name} for test/fuzz/corpus/${name}"
    failed=1
    continue
  fi
  mkdir -p "${out}/corpus/${name}"
  rm -f "${out}/artifacts/${name}-"*
  "${binary}" -max_total_time="${seconds}" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -print_final_stats=1 -artifact_prefix="${out}/artifacts/${name}-" \
    "${out}/corpus/${name}" "${LAS_ROOT}/test/fuzz/corpus/${name}" \
    >"${out}/logs/${name}.log" 2>&1
  status=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "${out}/logs/${name}.log" | grep -o '[0-9]*$')
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "${out}/logs/${name}.log" | grep -o '[0-9]*$')
  corpus=$(find "${out}/corpus/${name}" -type f | wc -l)
  result=ok
  if [ "${status}" -ne 0 ] || compgen -G "${out}/artifacts/${name}-*" >/dev/null; then
    result="FAILED ($(ls "${out}/artifacts/" | grep "^${name}-" | head -1))"
    failed=1
  fi
  printf '%-18s %10s %10s %8s %s\n' "${name}" "${execs:-?}" "${rate:-?}" "${corpus}" "${result}" \
    | tee -a "${table}"
done
echo "fuzz: ${seconds} s a target; summary in build/fuzz/summary.txt, logs in build/fuzz/logs/"
exit "${failed}"
