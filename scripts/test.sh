#!/usr/bin/env bash
# Builds, runs every gtest and rostest, the format check, catkin_lint and the package-list check,
# and ends with one line "N passed, N failed" counting test cases.
set -uo pipefail
source "$(dirname "$0")/env.sh"
bash "${LAS_ROOT}/scripts/install-deps.sh" build test || exit 1
bash "${LAS_ROOT}/scripts/build.sh" || { echo "0 passed, 1 failed"; exit 1; }
set +u; source "${LAS_WS}/devel/setup.bash"; set -u

results="${LAS_WS}/build/test_results"
rm -rf "${results}"
mkdir -p "${results}/lidar_active_slam"
cd "${LAS_WS}"
# run_tests exits 0 when tests fail (their results say so) but not when a test fails to build.
if catkin_make -k run_tests -j"${LAS_JOBS}" >"${LAS_ROOT}/build/test.log" 2>&1; then
  run_ok=1
else
  run_ok=0
fi
echo "tests: log in build/test.log"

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

/usr/bin/python3 scripts/junit.py count "${results}"
