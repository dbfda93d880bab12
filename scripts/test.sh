#!/usr/bin/env bash
# Builds, runs every gtest and rostest, the format check, catkin_lint and the package-list check,
# and ends with one line "N passed, N failed" counting test cases. SANITIZE=1 runs every gtest and
# rostest in the ASan + UBSan workspace (build/ws-asan) instead, and fails on any sanitizer report.
set -uo pipefail
source "$(dirname "$0")/env.sh"
purposes=(build test)
if [ "${LAS_SANITIZE}" = 1 ]; then purposes+=(sanitize); fi
bash "${LAS_ROOT}/scripts/install-deps.sh" "${purposes[@]}" || exit 1
# The results of an earlier run go first, so that a failed build cannot leave them to be counted
# (.ci/run counts both workspaces' results at its end).
results="${LAS_WS}/build/test_results"
rm -rf "${results}"
if ! bash "${LAS_ROOT}/scripts/build.sh"; then
  mkdir -p "${results}/lidar_active_slam"
  build_log="${LAS_ROOT}/build/build.log"
  if [ "${LAS_SANITIZE}" = 1 ]; then build_log="${LAS_ROOT}/build/build-asan.log"; fi
  /usr/bin/python3 "${LAS_ROOT}/scripts/junit.py" check "${results}/lidar_active_slam/check-build.xml" \
    build 0 "${build_log}"
  /usr/bin/python3 "${LAS_ROOT}/scripts/junit.py" count "${results}"
  exit 1
fi
set +u; source "${LAS_WS}/devel/setup.bash"; set -u
mkdir -p "${results}/lidar_active_slam"
test_log="${LAS_ROOT}/build/test.log"
if [ "${LAS_SANITIZE}" = 1 ]; then
  test_log="${LAS_ROOT}/build/test-asan.log"
  # Every process (gtests, nodes under rostest) writes its reports to files here; one file is a
  # failed run even where the process's exit status is lost (a node killed by roslaunch).
  reports="${LAS_WS}/sanitizer-reports"
  rm -rf "${reports}"
  mkdir -p "${reports}"
  suppressions="${LAS_ROOT}/test/sanitizers"
  export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:log_path=${reports}/asan:suppressions=${suppressions}/asan.supp"
  export LSAN_OPTIONS="suppressions=${suppressions}/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=${reports}/ubsan:suppressions=${suppressions}/ubsan.supp"
  # The rostests whose stack must come up before they check anything (respawn.test,
  # respawn_policy.test) wait up to 3 times as long for it, and their time limits are 3 times
  # theirs: sanitized, respawn.test's stack was not driving 120 s after its start while
  # full_stack.test ran beside it (load 12-14, 2026-12-18). What they check is unchanged.
  export LAS_TEST_TIME_SCALE=3
fi
cd "${LAS_WS}"
# What catkin_make run_tests does, in three steps: build every test, run the gtests (LAS_JOBS at a
# time: they compute), then the rostests (scripts/run_rostests.py: LAS_ROSTEST_JOBS at a time,
# 3 by default, since they mostly wait on their clocks; the ones that launch the whole simulated
# stack one at a time). A run of both suites took 7.4 + 11.5 min of testing with catkin_make's
# two at a time, most of it rostests waiting (2026-12-18). The steps exit 0 when tests fail (their
# results say so) but not when a test fails to build.
run_ok=1
# catkin_make, not make: it configures the workspace again, and that is needed in a fresh one. The
# first configure (build.sh's) wrote catkin_generated/setup_cached.sh, the environment every test
# runs in, before devel/lib/python3/dist-packages existed, so without its Python path: with plain
# make every Python rostest failed "No module named 'lidar_active_slam'" (a fresh clone,
# 2026-12-18 20:00).
catkin_make -k tests -j"${LAS_JOBS}" >"${test_log}" 2>&1 || run_ok=0
make -C "${LAS_WS}/build" -k -j"${LAS_JOBS}" run_tests_lidar_active_slam_gtest \
  run_tests_lidar_active_slam_roslaunch-check >>"${test_log}" 2>&1 || run_ok=0
/usr/bin/python3 "${LAS_ROOT}/scripts/run_rostests.py" "${LAS_WS}/build" \
  "${LAS_ROSTEST_JOBS:-3}" "${test_log}" || run_ok=0
echo "tests: log in ${test_log#"${LAS_ROOT}/"}"
if [ "${LAS_SANITIZE}" = 1 ]; then
  unset ASAN_OPTIONS LSAN_OPTIONS UBSAN_OPTIONS LAS_TEST_TIME_SCALE
  checks="${results}/lidar_active_slam"
  report_log="${LAS_ROOT}/build/sanitizer-reports.log"
  : >"${report_log}"
  for report in "${reports}"/*; do
    [ -f "${report}" ] && { echo "== ${report}"; cat "${report}"; } >>"${report_log}"
  done
  # GCC's UBSan, linked beside ASan, ignores log_path and writes to stderr (checked 2026-12-18,
  # GCC 12): a node's report reaches only the rostest output in the test log, so that is searched
  # too, for the first line of every sanitizer's report.
  if grep -nE ': runtime error: |ERROR: (Address|Leak)Sanitizer|SUMMARY: (Address|Leak|UndefinedBehavior)Sanitizer' \
      "${test_log}" >"${report_log}.stderr"; then
    { echo "== reports printed in ${test_log#"${LAS_ROOT}/"}"; cat "${report_log}.stderr"; } >>"${report_log}"
  fi
  rm -f "${report_log}.stderr"
  sanitizer_ok=1
  if [ -s "${report_log}" ]; then
    sanitizer_ok=0
    echo "sanitizers: reports in ${report_log#"${LAS_ROOT}/"}"
  fi
  /usr/bin/python3 "${LAS_ROOT}/scripts/junit.py" check "${checks}/check-run-tests.xml" \
    build_and_run_tests_sanitized "${run_ok}" "${test_log}"
  /usr/bin/python3 "${LAS_ROOT}/scripts/junit.py" check "${checks}/check-sanitizers.xml" \
    sanitizer_reports "${sanitizer_ok}" "${report_log}"
  /usr/bin/python3 "${LAS_ROOT}/scripts/junit.py" count "${results}"
  exit $?
fi

# The checks that are not gtests write JUnit results beside them, so one count covers all.
checks="${results}/lidar_active_slam"
cd "${LAS_ROOT}"
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null || find src include test bench -name '*.[ch]pp')
if clang-format --dry-run --Werror "${sources[@]}" >"${LAS_ROOT}/build/format.log" 2>&1; then
  format_ok=1
else
  format_ok=0
fi
if catkin_lint -W1 --strict --explain "${LAS_ROOT}" >"${LAS_ROOT}/build/catkin_lint.log" 2>&1; then
  lint_ok=1
else
  lint_ok=0
fi
/usr/bin/python3 scripts/junit.py check "${checks}/check-run-tests.xml" build_and_run_tests "${run_ok}" build/test.log
/usr/bin/python3 scripts/junit.py check "${checks}/check-clang-format.xml" clang_format "${format_ok}" build/format.log
/usr/bin/python3 scripts/junit.py check "${checks}/check-catkin-lint.xml" catkin_lint "${lint_ok}" build/catkin_lint.log
/usr/bin/python3 test/deps/package_list_check.py --junit "${checks}/check-package-list.xml"
/usr/bin/python3 test/system/multi_host_check.py --junit "${checks}/check-multi-host.xml"

/usr/bin/python3 scripts/junit.py count "${results}"
