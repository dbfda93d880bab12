#!/usr/bin/env python3
"""Checks that the shipped launch files and configs assume no single host, so the stack can run
split across machines (nodes on the robot, rviz and rosbag on a base station):

- no parameter, arg or config value names localhost, a loopback address or a ROS master URI;
- no node is handed an absolute file path of this machine (files come from $(find ...) - the
  package, installed on each host - or are written by the node that owns them into a folder given
  by an arg);
- no launch file sets ROS_MASTER_URI / ROS_IP / ROS_HOSTNAME (that is the user's environment).

With --junit FILE the verdict is also written as a one-case JUnit file.
"""
import glob
import os
import re
import sys
import xml.etree.ElementTree as ET
from xml.sax.saxutils import escape

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LOOPBACK = re.compile(r"localhost|127\.0\.0\.1|::1\b|http://[^ ]+:\d+")
ENV_NAMES = ("ROS_MASTER_URI", "ROS_IP", "ROS_HOSTNAME")


def launch_problems(path):
    name = os.path.relpath(path, ROOT)
    for element in ET.parse(path).getroot().iter():
        for key in ("value", "default", "args", "command", "textfile"):
            value = element.get(key)
            if value is None:
                continue
            if LOOPBACK.search(value):
                yield "%s: <%s %s=\"%s\"> names one host" % (name, element.tag, key, value)
            # An absolute path written literally is a file of this machine only.
            for word in value.split():
                if word.startswith("/") and re.search(r"\.(ya?ml|pgm|png|bt|tum|safetensors|bag|world|sdf|pcd)$", word):
                    yield "%s: <%s %s> hands a node this machine's file %s" % (name, element.tag, key, word)
        if element.tag == "env" and element.get("name") in ENV_NAMES:
            yield "%s: sets %s (leave it to the user's environment)" % (name, element.get("name"))
        if element.tag in ("machine",):
            yield "%s: <machine> ties nodes to a host" % name


def config_problems(path):
    name = os.path.relpath(path, ROOT)
    with open(path) as handle:
        for number, line in enumerate(handle, 1):
            content = line.split("#", 1)[0]
            if LOOPBACK.search(content):
                yield "%s:%d: names one host: %s" % (name, number, content.strip())
            for env in ENV_NAMES:
                if env in content:
                    yield "%s:%d: sets %s" % (name, number, env)


def problems():
    launches = sorted(glob.glob(os.path.join(ROOT, "launch", "*.launch")))
    if not launches:
        yield "no launch files found under %s/launch" % ROOT
    for path in launches:
        yield from launch_problems(path)
    for path in sorted(glob.glob(os.path.join(ROOT, "config", "*.yaml"))):
        yield from config_problems(path)


def main(argv):
    found = list(problems())
    for problem in found:
        print(problem)
    if len(argv) == 3 and argv[1] == "--junit":
        failure = ("<failure message=\"single-host assumption\">%s</failure>"
                   % escape("\n".join(found))) if found else ""
        with open(argv[2], "w") as handle:
            handle.write('<?xml version="1.0"?>\n<testsuite name="checks" tests="1">'
                         '<testcase classname="checks" name="multi_host">%s</testcase>'
                         '</testsuite>\n' % failure)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
