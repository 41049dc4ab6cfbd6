#!/usr/bin/env python3
"""Runs the wearsim binary once and checks its exit status, stderr and output files.

check_cli.py --status N [--stderr REGEX] [--stdout REGEX] [--out DIR --files F,...]
             [--json-keys K,...] [--json-value KEY=NUMBER ...] -- COMMAND ARGS...

A failing run (status != 0) must print exactly one line on stderr. --out DIR is removed before
the run, so the files checked afterwards were written by this run. JSON keys are dotted paths
into DIR/summary.json ("scene.surface.hardness").

check() does the same from Python (tests/cli/check_bad_corpus.py uses it).
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys


class CheckFailed(Exception):
    """A check failed; the message says which, with the run's status, stdout and stderr."""


def fail(msg, proc=None):
    text = "FAIL: " + msg
    if proc is not None:
        text += "\n--- exit status: %d" % proc.returncode
        text += "\n--- stdout:\n" + proc.stdout
        text += "\n--- stderr:\n" + proc.stderr
    raise CheckFailed(text)


def lookup(doc, dotted):
    for part in dotted.split("."):
        if not isinstance(doc, dict) or part not in doc:
            return None, False
        doc = doc[part]
    return doc, True


def check(command, status, stderr=None, stdout=None, out=None, files=(), json_keys=(),
          json_values=(), timeout=600):
    """Runs `command` and checks it; returns the finished process or raises CheckFailed."""
    if not command:
        fail("no command given")
    if out:
        shutil.rmtree(out, ignore_errors=True)
    try:
        proc = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        fail("did not finish in %d s: %s" % (timeout, " ".join(command)))

    if proc.returncode != status:
        fail("exit status %d, expected %d" % (proc.returncode, status), proc)
    if stderr and not re.search(stderr, proc.stderr):
        fail("stderr does not match /%s/" % stderr, proc)
    if stdout and not re.search(stdout, proc.stdout):
        fail("stdout does not match /%s/" % stdout, proc)
    if status != 0 and len(proc.stderr.splitlines()) != 1:
        fail("a failing run must print exactly one line on stderr", proc)
    if proc.returncode < 0:
        fail("killed by signal %d" % -proc.returncode, proc)

    for name in files:
        path = os.path.join(out, name)
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            fail("missing or empty output file " + path, proc)
    if json_keys or json_values:
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        for key in json_keys:
            value, found = lookup(summary, key)
            if not found:
                fail("summary.json has no key " + key)
            if value is None or (isinstance(value, float) and not math.isfinite(value)):
                fail("summary.json: %s is not finite" % key)
        for item in json_values:
            key, expected = item.split("=", 1)
            value, found = lookup(summary, key)
            if not found or not isinstance(value, (int, float)) or value != float(expected):
                fail("summary.json: %s = %r, expected %s" % (key, value, expected))
    return proc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--status", type=int, required=True)
    ap.add_argument("--stderr")
    ap.add_argument("--stdout")
    ap.add_argument("--out")
    ap.add_argument("--files", default="")
    ap.add_argument("--json-keys", default="")
    ap.add_argument("--json-value", action="append", default=[])
    ap.add_argument("command", nargs=argparse.REMAINDER)
    args = ap.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    try:
        check(command, args.status, stderr=args.stderr, stdout=args.stdout, out=args.out,
              files=list(filter(None, args.files.split(","))),
              json_keys=list(filter(None, args.json_keys.split(","))),
              json_values=args.json_value)
    except CheckFailed as e:
        print(e)
        sys.exit(1)
    print("ok")


if __name__ == "__main__":
    main()
