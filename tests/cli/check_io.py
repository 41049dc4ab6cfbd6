#!/usr/bin/env python3
"""Output that cannot be written: `wearsim run` and `wearsim sweep` on a full disk, under a file
size limit and with an unwritable output directory (run by CTest, see CMakeLists.txt).

check_io.py WEARSIM SCENE WORKDIR CHECK

CHECK is one of
  size_limit  RLIMIT_FSIZE (ulimit -f) below what the run or sweep writes: status 3, one line
              naming the file and the remedy; a run leaves no summary.json, a sweep no
              points.csv but a results.csv cut in the middle of a line; the sweep rerun without
              the limit resumes and equals an uninterrupted one (the torn row dropped and rerun)
  full_disk   the same on a real full file system (a 8 KiB tmpfs): "No space left on device";
              needs mount(2) (root in a container that allows it), else skipped (status 77)
  read_only   an --out on a read-only file system (a read-only tmpfs; without root, a directory
              of mode 0555): status 3 before any step is run; skipped where neither works

In every case the rule is the one of README.md, "Exit status": status 3, exactly one line on
stderr starting "wearsim: stopped: ", and no file left that claims to be complete.
"""
import csv
import os
import re
import resource
import shutil
import subprocess
import sys
import time

WEARSIM, SCENE, WORK, CHECK = sys.argv[1:5]
REMEDY = "; free space (or choose another --out) and run the same command again"
# The sweep of tests/sweep/check_sweep.py's interrupt check at 24 cases: about 0.3 s.
SWEEP = ["sweep", SCENE, "--vary", "impact.angle=20:90:10 deg", "--set", "run.dt=1 ns",
         "--aims", "3", "--threads", "2", "--quiet"]
RUN = ["run", SCENE, "--set", "run.dt=1 ns"]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def skip(msg):
    print("skipped: " + msg)
    sys.exit(77)


def wearsim(args, limit=None):
    def set_limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return subprocess.run([WEARSIM] + args, capture_output=True, text=True, timeout=600,
                          preexec_fn=set_limit if limit else None)


def expect_stopped(proc, pattern, what):
    if proc.returncode != 3:
        fail("%s: exit status %d, expected 3\nstdout:\n%s\nstderr:\n%s"
             % (what, proc.returncode, proc.stdout, proc.stderr))
    lines = proc.stderr.splitlines()
    if len(lines) != 1 or not re.search(pattern, lines[0]):
        fail("%s: expected one line on stderr matching /%s/, got %r" % (what, pattern, proc.stderr))
    print("%s: %s" % (what, lines[0]))


def fresh(name):
    d = os.path.join(WORK, "io_" + CHECK + "_" + name)
    shutil.rmtree(d, ignore_errors=True)
    return d


def rows_without_wall_time(path):
    with open(path) as f:
        lines = [l for l in f.read().splitlines() if not l.startswith("#")]
    body = list(csv.reader(lines))
    keep = [i for i, c in enumerate(body[0]) if c != "wall_time"]
    return [[r[i] for i in keep] for r in body]


def uninterrupted_sweep():
    whole = fresh("whole")
    proc = wearsim(SWEEP + ["--out", whole])
    if proc.returncode != 0:
        fail("the uninterrupted sweep: status %d: %s" % (proc.returncode, proc.stderr))
    return whole


def check_resumes_to(cut, whole, what):
    """Reruns the sweep in `cut` without any limit: it resumes and equals `whole`."""
    proc = wearsim(SWEEP + ["--out", cut])
    if proc.returncode != 0:
        fail("%s: the rerun: status %d: %s" % (what, proc.returncode, proc.stderr))
    got = rows_without_wall_time(os.path.join(cut, "results.csv"))
    if got != rows_without_wall_time(os.path.join(whole, "results.csv")):
        fail("%s: the resumed results.csv differs from the uninterrupted one" % what)
    with open(os.path.join(cut, "points.csv")) as a, open(os.path.join(whole, "points.csv")) as b:
        if a.read() != b.read():
            fail("%s: the resumed points.csv differs from the uninterrupted one" % what)
    print("%s: resumed to the uninterrupted sweep's tables" % what)


def check_size_limit():
    # A run: history.csv (a row per step) passes 64 KiB long before the end.
    out = fresh("run")
    proc = wearsim(RUN + ["--out", out], limit=64 * 1024)
    expect_stopped(proc, r"^wearsim: stopped: writing .*history\.csv failed: File too large"
                   + re.escape(REMEDY) + "$", "run, 64 KiB limit")
    if os.path.exists(os.path.join(out, "summary.json")):
        fail("a run that could not write its files left a summary.json")
    # A sweep: the table's head alone cut (limits from 300 bytes), then some rows written and the
    # last one cut (from 6 KiB). Where a limit falls on a line's end (the head's length follows
    # the paths in it) the next one, 7 bytes on, is tried: the case wanted is a torn line. Each
    # is resumed without the limit.
    whole = uninterrupted_sweep()
    for first in (300, 6 * 1024):
        for limit in range(first, first + 50, 7):
            cut = fresh("sweep_%d" % limit)
            proc = wearsim(SWEEP + ["--out", cut], limit=limit)
            expect_stopped(proc, r"^wearsim: stopped: writing .*results\.csv failed: File too large"
                           + re.escape(REMEDY) + "$", "sweep, %d-byte limit" % limit)
            if os.path.exists(os.path.join(cut, "points.csv")):
                fail("a sweep that could not write its rows left a points.csv")
            # the write that passed the limit stopped at it
            with open(os.path.join(cut, "results.csv"), "rb") as f:
                written = f.read()
            if len(written) != limit:
                fail("results.csv is %d bytes, not cut at the %d-byte limit" % (len(written), limit))
            if not written.endswith(b"\n"):
                break
            print("sweep, %d-byte limit: the cut fell on a line's end; the next limit" % limit)
        else:
            fail("no limit from %d on cut a line" % first)
        check_resumes_to(cut, whole, "sweep, %d-byte limit (a torn line)" % limit)
    print("ok: file size limits stop the run and the sweep with status 3; the sweep resumes")


def mount_tmpfs(where, options):
    os.makedirs(where, exist_ok=True)
    return subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", where],
                          capture_output=True, text=True).returncode == 0


def umount(where):
    subprocess.run(["umount", where], capture_output=True)


def check_full_disk():
    disk = os.path.join(WORK, "io_full_disk_mount")
    umount(disk)
    if os.geteuid() != 0 or not mount_tmpfs(disk, "size=8k"):
        skip("cannot mount a tmpfs here (needs root and a container that allows mount)")
    try:
        whole = uninterrupted_sweep()
        # A run fills the disk with its history.
        proc = wearsim(RUN + ["--out", os.path.join(disk, "run")])
        expect_stopped(proc, r"^wearsim: stopped: writing .*history\.csv failed: No space left on device"
                       + re.escape(REMEDY) + "$", "run, full disk")
        if os.path.exists(os.path.join(disk, "run", "summary.json")):
            fail("a run on a full disk left a summary.json")
        # The disk now full, a sweep cannot even write the head of its table.
        proc = wearsim(SWEEP + ["--out", os.path.join(disk, "sweep_full")])
        expect_stopped(proc, r"^wearsim: stopped: (writing .*results\.csv failed|cannot write in the "
                       r"output directory --out = .*): No space left on device", "sweep, disk already full")
        shutil.rmtree(os.path.join(disk, "run"))
        # With 8 KiB free, the sweep writes rows until the disk is full.
        cut_on_disk = os.path.join(disk, "sweep")
        proc = wearsim(SWEEP + ["--out", cut_on_disk])
        if proc.returncode == 0:
            fail("the sweep fitted on the 8 KiB disk: make the disk smaller")
        expect_stopped(proc, r"^wearsim: stopped: writing .*(results\.csv|\.tmp) failed: No space "
                       r"left on device" + re.escape(REMEDY) + "$", "sweep, full disk")
        if os.path.exists(os.path.join(cut_on_disk, "points.csv")):
            fail("a sweep on a full disk left a points.csv")
        cut = fresh("sweep")
        shutil.copytree(cut_on_disk, cut)
    finally:
        umount(disk)
    check_resumes_to(cut, whole, "sweep, full disk")
    print("ok: a full disk stops the run and the sweep with status 3; the sweep resumes")


def check_read_only():
    root = os.path.join(WORK, "io_read_only_mount")
    umount(root)
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(root)
    if os.geteuid() == 0:
        # An empty directory made first, then the file system remounted read-only.
        if not mount_tmpfs(root, "size=64k"):
            skip("cannot mount a tmpfs here (needs a container that allows mount)")
        os.makedirs(os.path.join(root, "empty"))
        if subprocess.run(["mount", "-o", "remount,ro", root], capture_output=True).returncode != 0:
            umount(root)
            skip("cannot remount the tmpfs read-only")
        reason = "Read-only file system"
    else:
        os.makedirs(os.path.join(root, "empty"))
        os.chmod(os.path.join(root, "empty"), 0o555)
        os.chmod(root, 0o555)
        reason = "Permission denied"
    try:
        for args, what in ((RUN, "run"), (SWEEP, "sweep")):
            began = time.time()
            proc = wearsim(args + ["--out", os.path.join(root, "new")])
            expect_stopped(proc, r"^wearsim: stopped: cannot create the output directory --out = "
                           r".*new: " + reason + re.escape(REMEDY) + "$", what + ", new directory")
            proc = wearsim(args + ["--out", os.path.join(root, "empty")])
            expect_stopped(proc, r"^wearsim: stopped: cannot write in the output directory --out = "
                           r".*empty: " + reason + re.escape(REMEDY) + "$", what + ", existing directory")
            if time.time() - began > 5:
                fail("%s: the unwritable --out was found only after the run" % what)
    finally:
        if os.geteuid() == 0:
            umount(root)
        else:
            os.chmod(root, 0o755)
            os.chmod(os.path.join(root, "empty"), 0o755)
    print("ok: an unwritable --out stops run and sweep with status 3 before they start")


{"size_limit": check_size_limit, "full_disk": check_full_disk, "read_only": check_read_only}[CHECK]()
