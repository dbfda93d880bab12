#!/usr/bin/env python3
"""JUnit helpers for scripts/test.sh.

  junit.py check OUT.xml NAME OK LOG   write a one-case result (OK is 1 or 0, LOG the evidence)
  junit.py count DIR [DIR...]           count the test cases of every result file under each DIR,
                                        name the failures with the first lines of their reasons, print "N passed, N failed"; exit 1 on
                                        any failure or when nothing ran
"""
import os
import re
import sys
import xml.etree.ElementTree as ET
from xml.sax.saxutils import escape


def xml_text(text):
    """`text` escaped for XML 1.0, without the characters it cannot hold (a log's colour codes)."""
    return escape(re.sub("[\x00-\x08\x0b\x0c\x0e-\x1f]", "", text))


def write_check(out, name, ok, log):
    text = ""
    if os.path.exists(log):
        with open(log, errors="replace") as handle:
            text = handle.read()[-20000:]
    failure = "" if ok else '<failure message="%s failed">%s</failure>' % (name, xml_text(text))
    with open(out, "w") as handle:
        handle.write('<?xml version="1.0"?>\n<testsuite name="checks" tests="1" failures="%d">'
                     '<testcase classname="checks" name="%s">%s</testcase></testsuite>\n'
                     % (0 if ok else 1, name, failure))


def why(problem):
    """The first lines of a failure's message and text, indented: CI shows only the end of the
    output, so the reason must be printed beside the name, not left in a result file."""
    text = "\n".join(part for part in (problem.get("message", ""), problem.text or "") if part)
    lines = [line.rstrip() for line in text.splitlines() if line.strip()]
    if len(lines) > 8:  # a traceback ends with the assertion: its head and its tail
        lines = lines[:3] + ["..."] + lines[-4:]
    return "".join("\n    " + line[:300] for line in lines)


def count(directories):
    passed, failed, skipped, failures = 0, 0, 0, []
    walks = [entry for directory in directories for entry in os.walk(directory)]
    for root, _, files in walks:
        for file_name in sorted(files):
            if not file_name.endswith(".xml"):
                continue
            path = os.path.join(root, file_name)
            try:
                tree = ET.parse(path)
            except ET.ParseError as error:
                failed += 1
                failures.append("%s: unreadable result (%s)" % (path, error))
                continue
            for case in tree.iter("testcase"):
                name = "%s.%s" % (case.get("classname", "?"), case.get("name", "?"))
                problem = case.find("failure")
                if problem is None:
                    problem = case.find("error")
                if problem is not None:
                    failed += 1
                    failures.append("%s (%s)%s" % (name, file_name, why(problem)))
                elif case.find("skipped") is not None or case.get("status") == "notrun":
                    skipped += 1
                else:
                    passed += 1
    for failure in failures:
        print("FAILED: " + failure)
    line = "%d passed, %d failed" % (passed, failed)
    if skipped:
        line += ", %d skipped" % skipped
    print(line)
    return 0 if failed == 0 and passed > 0 else 1


def main(argv):
    if len(argv) == 6 and argv[1] == "check":
        write_check(argv[2], argv[3], argv[4] == "1", argv[5])
        return 0
    if len(argv) >= 3 and argv[1] == "count":
        return count(argv[2:])
    sys.stderr.write(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
