#!/usr/bin/env bash
# Builds and runs every Google Benchmark program on one core; JSON lands in build/bench/ and a
# table of medians (with the ratios to the references measured in the same run) is printed.
set -euo pipefail
source "$(dirname "$0")/env.sh"
bash "${LAS_ROOT}/scripts/install-deps.sh" build bench
bash "${LAS_ROOT}/scripts/build.sh"
out="${LAS_ROOT}/build/bench"
mkdir -p "${out}"
core=$(( $(nproc) - 1 ))
for program in "${LAS_WS}"/devel/lib/lidar_active_slam/*_bench; do
  name=$(basename "${program}")
  echo "bench: ${name} (core ${core})"
  taskset -c "${core}" "${program}" --benchmark_repetitions="${LAS_BENCH_REPETITIONS:-15}" \
    --benchmark_filter=-TwoThreads \
    --benchmark_report_aggregates_only=true --benchmark_out="${out}/${name}.json" \
    --benchmark_out_format=json >/dev/null
done
# The learner's two-thread option needs both cores.
echo "bench: nn_bench two-thread update (cores 0-$(( $(nproc) - 1 )))"
"${LAS_WS}/devel/lib/lidar_active_slam/nn_bench" --benchmark_filter=TwoThreads \
  --benchmark_repetitions="${LAS_BENCH_REPETITIONS:-15}" --benchmark_report_aggregates_only=true \
  --benchmark_out="${out}/nn_bench_two_threads.json" --benchmark_out_format=json >/dev/null
# The PyTorch reference of the nn engine's double-DQN update (one thread, Debian's OpenBLAS build;
# the OpenBLAS core-type overrides of the environment are dropped for this one command only).
echo "bench: torch_ddqn_update (core ${core})"
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 \
  taskset -c "${core}" /usr/bin/python3 "${LAS_ROOT}/bench/torch_ddqn_update.py" \
  --repetitions "${LAS_BENCH_REPETITIONS:-15}" --out "${out}/torch_ddqn_update.json" >/dev/null
/usr/bin/python3 "${LAS_ROOT}/scripts/bench_table.py" "${out}"
