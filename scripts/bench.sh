#!/usr/bin/env bash
# Builds and runs every Google Benchmark program on one core; JSON lands in build/bench/ and a
# table of medians (with the ratios to the references measured in the same run) is printed.
set -euo pipefail
source "$(dirname "$0")/env.sh"
bash "${LAS_ROOT}/scripts/install-deps.sh" build
bash "${LAS_ROOT}/scripts/build.sh"
out="${LAS_ROOT}/build/bench"
mkdir -p "${out}"
core=$(( $(nproc) - 1 ))
for program in "${LAS_WS}"/devel/lib/lidar_active_slam/*_bench; do
  name=$(basename "${program}")
  echo "bench: ${name} (core ${core})"
  taskset -c "${core}" "${program}" --benchmark_repetitions="${LAS_BENCH_REPETITIONS:-15}" \
    --benchmark_report_aggregates_only=true --benchmark_out="${out}/${name}.json" \
    --benchmark_out_format=json >/dev/null
done
/usr/bin/python3 "${LAS_ROOT}/scripts/bench_table.py" "${out}"
