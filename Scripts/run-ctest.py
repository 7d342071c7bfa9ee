#!/usr/bin/env python3
"""Runs ctest once and retries only tests that failed on a refused X connection.

    python3 Scripts/run-ctest.py BUILD_DIR [ctest arguments...]

A test whose output contains VTK's "bad X server connection" (XOpenDisplay returned NULL: the X
server dropped the client, see Scripts/xvfb.sh) is run again, at most twice; every retry is
printed with the test's name and the reason, and listed again at the end. Any other failure is
final and is never retried, so a real failure cannot hide behind a retry. Exit status: 0 when
every test passed (at the first run or at a retry), 1 otherwise.
"""
import os
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

# The one failure that is retried: VTK's message when XOpenDisplay fails (vtkXOpenGLRenderWindow).
RETRIED_FAILURE = "bad X server connection"
RETRIES = 2


def run_ctest(build_dir, arguments, junit):
    command = ["ctest", "--test-dir", build_dir, "--output-junit", junit] + arguments
    print("run-ctest: " + " ".join(command), flush=True)
    return subprocess.call(command)


def failed_tests(junit):
    """(name, output) of each failed test in ctest's JUnit file."""
    if not os.path.exists(junit):
        return None
    failed = []
    for case in ElementTree.parse(junit).getroot().iter("testcase"):
        if case.get("status") in ("fail", "failed") or case.find("failure") is not None:
            output = "".join(case.find(tag).text or "" for tag in ("system-out", "failure")
                             if case.find(tag) is not None)
            failed.append((case.get("name"), output))
    return failed


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    build_dir, arguments = argv[1], argv[2:]
    junit = os.path.join(os.path.abspath(build_dir), "Testing", "run-ctest-junit.xml")
    status = run_ctest(build_dir, arguments, junit)
    retried = []
    for attempt in range(1, RETRIES + 1):
        if status == 0:
            break
        failed = failed_tests(junit)
        if not failed:  # ctest itself failed (no JUnit file, or no failed test in it)
            break
        final = [name for name, output in failed if RETRIED_FAILURE not in output]
        if final:
            print("run-ctest: not retried (failed for other reasons): " + ", ".join(final))
            break
        names = [name for name, _ in failed]
        for name in names:
            print("run-ctest: RETRY %d of %d: %s: its output has '%s' (the X server dropped "
                  "the connection)" % (attempt, RETRIES, name, RETRIED_FAILURE), flush=True)
        retried += names
        # Keep every argument but the test selection, and select exactly the failed tests.
        selection = "^(" + "|".join(name.replace(".", "\\.") for name in names) + ")$"
        status = run_ctest(build_dir, strip_selection(arguments) + ["-R", selection], junit)
    if retried:
        print("run-ctest: retried for a dropped X connection: " + ", ".join(retried))
    return 0 if status == 0 else 1


def strip_selection(arguments):
    """The ctest arguments without -R/-E/-L/-LE and their values."""
    kept, skip = [], False
    for argument in arguments:
        if skip:
            skip = False
        elif argument in ("-R", "-E", "-L", "-LE", "--tests-regex", "--exclude-regex"):
            skip = True
        else:
            kept.append(argument)
    return kept


if __name__ == "__main__":
    sys.exit(main(sys.argv))
