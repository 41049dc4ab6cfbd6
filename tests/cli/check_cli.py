#!/usr/bin/env python3
"""Runs the wearsim binary once and checks its exit status, stderr and output files.

check_cli.py --status N [--stderr REGEX] [--stdout REGEX] [--out DIR --files F,...]
             [--json-keys K,...] [--json-value KEY=NUMBER ...] -- COMMAND ARGS...

A failing run (status != 0) must print exactly one line on stderr. --out DIR is removed before
the run, so the files checked afterwards were written by this run. JSON keys are dotted paths
into DIR/summary.json ("scene.surface.hardness").
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys


def fail(msg, proc=None):
    print("FAIL: " + msg)
    if proc is not None:
        print("--- exit status: %d" % proc.returncode)
        print("--- stdout:\n" + proc.stdout)
        print("--- stderr:\n" + proc.stderr)
    sys.exit(1)


def lookup(doc, dotted):
    for part in dotted.split("."):
        if not isinstance(doc, dict) or part not in doc:
            return None, False
        doc = doc[part]
    return doc, True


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
    if not command:
        fail("no command given")

    if args.out:
        shutil.rmtree(args.out, ignore_errors=True)
    proc = subprocess.run(command, capture_output=True, text=True, timeout=600)

    if proc.returncode != args.status:
        fail("exit status %d, expected %d" % (proc.returncode, args.status), proc)
    if args.stderr and not re.search(args.stderr, proc.stderr):
        fail("stderr does not match /%s/" % args.stderr, proc)
    if args.stdout and not re.search(args.stdout, proc.stdout):
        fail("stdout does not match /%s/" % args.stdout, proc)
    if args.status != 0 and len(proc.stderr.splitlines()) != 1:
        fail("a failing run must print exactly one line on stderr", proc)
    if proc.returncode < 0:
        fail("killed by signal %d" % -proc.returncode, proc)

    for name in filter(None, args.files.split(",")):
        path = os.path.join(args.out, name)
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            fail("missing or empty output file " + path, proc)
    if args.json_keys or args.json_value:
        with open(os.path.join(args.out, "summary.json")) as f:
            summary = json.load(f)
        for key in filter(None, args.json_keys.split(",")):
            value, found = lookup(summary, key)
            if not found:
                fail("summary.json has no key " + key)
            if value is None or (isinstance(value, float) and not math.isfinite(value)):
                fail("summary.json: %s is not finite" % key)
        for item in args.json_value:
            key, expected = item.split("=", 1)
            value, found = lookup(summary, key)
            if not found or not isinstance(value, (int, float)) or value != float(expected):
                fail("summary.json: %s = %r, expected %s" % (key, value, expected))
    print("ok")


if __name__ == "__main__":
    main()
