#!/usr/bin/env python3
"""Checks that package.xml and scripts/debian-packages.txt name the same dependencies.

Every dependency in package.xml must appear in the list under its rosdep key, and every rosdep key
of the list must be declared in package.xml, so that the scripts install exactly what the package
says it needs. With --junit FILE the verdict is also written as a one-case JUnit file.
"""
import os
import sys
import xml.etree.ElementTree as ET
from xml.sax.saxutils import escape

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEPENDENCY_TAGS = ("depend", "build_depend", "build_export_depend", "exec_depend", "test_depend",
                   "buildtool_depend", "doc_depend")


def problems():
    declared = set()
    for tag in DEPENDENCY_TAGS:
        in_tag = set()
        for element in ET.parse(os.path.join(ROOT, "package.xml")).getroot().iter(tag):
            key = element.text.strip()
            if key in in_tag:
                yield "package.xml has <%s>%s</%s> twice" % (tag, key, tag)
            in_tag.add(key)
            declared.add(key)
    listed = set()
    packages = set()
    with open(os.path.join(ROOT, "scripts", "debian-packages.txt")) as handle:
        for number, line in enumerate(handle, 1):
            if line.startswith("#") or not line.strip():
                continue
            columns = line.split()
            if len(columns) < 3:
                yield "debian-packages.txt:%d: needs package, rosdep key and purposes" % number
                continue
            if columns[0] in packages:
                yield "debian-packages.txt:%d: '%s' is listed twice" % (number, columns[0])
            packages.add(columns[0])
            if columns[1] != "-":
                listed.add(columns[1])
    for key in sorted(declared - listed):
        yield "package.xml declares '%s' but scripts/debian-packages.txt installs nothing for it" % key
    for key in sorted(listed - declared):
        yield "scripts/debian-packages.txt lists rosdep key '%s' that package.xml does not declare" % key


def main(argv):
    found = list(problems())
    for problem in found:
        print(problem)
    if len(argv) == 3 and argv[1] == "--junit":
        failure = ("<failure message=\"package list disagrees\">%s</failure>"
                   % escape("\n".join(found))) if found else ""
        with open(argv[2], "w") as handle:
            handle.write('<?xml version="1.0"?>\n<testsuite name="checks" tests="1">'
                         '<testcase classname="checks" name="package_list">%s</testcase>'
                         '</testsuite>\n' % failure)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
