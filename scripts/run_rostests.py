#!/usr/bin/python3
"""Runs every rostest of the package's catkin workspace, several at a time (scripts/test.sh).

  run_rostests.py BUILD_DIR JOBS LOG

The rostests wait on their clocks far more than they compute, so JOBS of them run at once; but
those that launch the whole simulated stack (the ones whose .test includes sim_explore.launch:
the simulator, LIO and every node, busy on both cores) run one at a time, in a lane of their own,
since two of them together starved each other (a sanitized full_stack.test got /cmd_vel at 4 Hz
beside respawn.test, 2026-12-18). The other lanes take the rest, longest first by their last
recorded wall time (BUILD_DIR/rostest_times.json, written after every run; a first run goes by
name); the whole-stack lane takes the rest too once its own are done. Each test is run
by its catkin target (`make <target>/fast`: everything is built before), which writes its JUnit
result as `catkin_make run_tests` does (a missing result is a failure there, and here a target
that did not even get that far). Each test's output
is appended to LOG whole, with its wall time. The exit status is 0: the results say what failed.
"""
import json
import os
import re
import subprocess
import sys
import threading
import time

from junit import xml_text  # scripts/junit.py, beside this file

PACKAGE = "lidar_active_slam"


def rostest_targets(build_dir):
    """(target, .test path, result file) of every rostest target in the workspace."""
    listing = subprocess.run(["make", "-C", build_dir, "help"], capture_output=True, text=True,
                             check=True).stdout
    prefix = "run_tests_%s_rostest_" % PACKAGE
    targets = []
    for line in listing.splitlines():
        match = re.match(r"^\.\.\. (%s\S+)$" % prefix, line)
        if not match:
            continue
        target = match.group(1)
        build_make = os.path.join(build_dir, PACKAGE, "CMakeFiles", target + ".dir", "build.make")
        with open(build_make) as handle:
            text = handle.read()
        test_file = re.search(r"(\S+\.test) \"", text)
        result = re.search(r"run_tests\.py (\S+\.xml)", text)
        if not test_file or not result:
            raise SystemExit("run_rostests: no .test or result file in %s" % build_make)
        targets.append((target, test_file.group(1), result.group(1)))
    if not targets:
        raise SystemExit("run_rostests: no rostest target in %s" % build_dir)
    return targets


def whole_stack(test_file):
    with open(test_file) as handle:
        return "sim_explore.launch" in handle.read()


def recorded_times(path):
    try:
        with open(path) as handle:
            return {k: float(v) for k, v in json.load(handle).items()}
    except (OSError, ValueError, AttributeError):
        return {}


def main(argv):
    if len(argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    build_dir, jobs, log = argv[1], max(1, int(argv[2])), argv[3]
    targets = rostest_targets(build_dir)
    times_file = os.path.join(build_dir, "rostest_times.json")
    times = recorded_times(times_file)
    targets.sort(key=lambda t: (-times.get(t[0], 0.0), t[0]))
    heavy = [t for t in targets if whole_stack(t[1])]
    light = [t for t in targets if not whole_stack(t[1])]
    lock = threading.Lock()

    def run(target):
        start = time.time()
        done = subprocess.run(["make", "-s", "-C", os.path.join(build_dir, PACKAGE),
                               target[0] + "/fast"], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)
        seconds = time.time() - start
        if not os.path.exists(target[2]):
            # Not even catkin's runner ran (it writes a failure result for a test that wrote
            # none): the test is counted as failed, never left out.
            os.makedirs(os.path.dirname(target[2]), exist_ok=True)
            with open(target[2], "w") as handle:
                handle.write('<?xml version="1.0"?>\n<testsuite name="%s" tests="1" failures="1">'
                             '<testcase classname="rostest" name="%s"><failure message="no result'
                             ' (exit %d)">%s</failure></testcase></testsuite>\n' % (
                                 target[0], target[0], done.returncode,
                                 xml_text(done.stdout[-4000:])))
        with lock, open(log, "a") as handle:
            times[target[0]] = seconds
            handle.write("==== %s (%s): %.0f s, exit %d\n%s\n" % (
                target[0], os.path.basename(target[1]), seconds, done.returncode, done.stdout))

    def take(queue):
        with lock:
            return queue.pop(0) if queue else None

    def lane(queues):
        for queue in queues:
            while True:
                target = take(queue)
                if target is None:
                    break
                run(target)

    lanes = [threading.Thread(target=lane, args=([heavy, light],))]
    lanes += [threading.Thread(target=lane, args=([light],)) for _ in range(jobs - 1)]
    for thread in lanes:
        thread.start()
    for thread in lanes:
        thread.join()
    with open(times_file + ".tmp", "w") as handle:
        json.dump(times, handle, indent=1, sort_keys=True)
    os.replace(times_file + ".tmp", times_file)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
