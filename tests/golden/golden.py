#!/usr/bin/env python3
"""Golden outputs: every file the command line writes for a set of scenes (both step loops, a
clump, the elastic half-space, a stream, a scratch study, a sweep), compared bit for bit with
tests/data/golden/manifest.json, made before the step loops were rewritten.

Each output file is normalised (summary.json: the wall-time entries removed; every file: its
bytes otherwise as written) and hashed (SHA-256); the normalised summaries are also stored
whole, so a failure names the numbers that moved.

Usage: golden.py WEARSIM [--only CASE ...] [--update]
  --update  rewrite the manifest (only when a change of results is intended and explained in
            its commit and CHANGELOG.md)
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MANIFEST = os.path.join(ROOT, "tests", "data", "golden", "manifest.json")
S = os.path.join(ROOT, "scenes")
CLI = os.path.join(ROOT, "tests", "cli")

FIG4 = os.path.join(S, "paper_fig4_normal.toml")
FIG5 = os.path.join(S, "paper_fig5_oblique.toml")
REF = ["--set", 'run.step_loop="reference"']

# name -> (subcommand, scene, extra arguments)
CASES = {
    "fig4": ("run", FIG4, []),
    "fig4_ref": ("run", FIG4, REF),
    "fig5": ("run", FIG5, []),
    "fig5_ref": ("run", FIG5, REF),
    "fig5_no_energy": ("run", FIG5, ["--set", "run.energy_balance=false"]),
    "fig5_frictionless": ("run", FIG5, ["--set", 'contact.tangential="none"']),
    "fig5_frictionless_ref": ("run", FIG5, ["--set", 'contact.tangential="none"'] + REF),
    "fig5_return_map": ("run", FIG5, ["--set", 'wear.flow_rule="return_map"']),
    "fig5_return_map_ref": ("run", FIG5, ["--set", 'wear.flow_rule="return_map"'] + REF),
    "fig5_unbounded": ("run", FIG5, ["--set", "surface.rows=", "--set", "surface.columns="]),
    "fig5_unbounded_ref": ("run", FIG5, ["--set", "surface.rows=", "--set", "surface.columns="] + REF),
    "fig5_aimed": ("run", FIG5, ["--set", 'impact.aim=["0.17 mm", "0.09 mm"]']),
    "fig4_aimed_ref": ("run", FIG4, ["--set", 'impact.aim=["0.17 mm", "0.09 mm"]'] + REF),
    "fig5_dimer": ("run", FIG5, ["--set", 'projectile.shape="dimer"']),
    "fig5_dimer_ref": ("run", FIG5, ["--set", 'projectile.shape="dimer"'] + REF),
    "fig5_tetrahedron": ("run", FIG5, ["--set", 'projectile.shape="tetrahedron"']),
    "fig5_tetrahedron_ref": ("run", FIG5, ["--set", 'projectile.shape="tetrahedron"'] + REF),
    "fig5_half_space": ("run", FIG5, ["--set", 'surface.elasticity="half_space"']),
    "fig4_half_space": ("run", FIG4, ["--set", 'surface.elasticity="half_space"']),
    "stream": ("run", os.path.join(CLI, "tiny_stream.toml"), ["--threads", "2"]),
    "stream_ref": ("run", os.path.join(CLI, "tiny_stream.toml"), ["--threads", "1"] + REF),
    "scratch": ("run", os.path.join(CLI, "tiny_scratch.toml"), []),
    "scratch_ref": ("run", os.path.join(CLI, "tiny_scratch.toml"), REF),
    "sweep": ("sweep", FIG5, ["--vary", "impact.angle=30:90:30 deg", "--aims", "2", "-j", "2"]),
}

TIME_KEYS = ("wall_time",)


def strip_times(value):
    if isinstance(value, dict):
        return {k: strip_times(v) for k, v in value.items()
                if not any(k.startswith(t) for t in TIME_KEYS)}
    if isinstance(value, list):
        return [strip_times(v) for v in value]
    return value


def normalised(path, out):
    """The file's bytes without what differs from run to run or checkout to checkout: the
    wall-time entries and columns, the paths of the checkout and of the output directory, and
    (results.csv of a sweep, written as cases finish) the order of the rows."""
    data = open(path, "rb").read()
    if path.endswith(".state"):
        return data, None
    text = data.decode().replace(out, "<out>").replace(ROOT, "<root>")
    if path.endswith(".json"):
        text = json.dumps(strip_times(json.loads(text)), indent=1, sort_keys=True)
        return text.encode(), json.loads(text)
    if path.endswith(".csv"):
        lines = text.splitlines()
        comments = [l for l in lines if l.startswith("#")]
        rows = [l.split(",") for l in lines if not l.startswith("#")]
        if rows:
            keep = [i for i, c in enumerate(rows[0]) if not c.startswith(TIME_KEYS)]
            rows = [[r[i] for i in keep if i < len(r)] for r in rows]
            body = rows[1:]
            if os.path.basename(path) == "results.csv":
                body.sort(key=lambda r: int(r[0]))
            rows = [rows[0]] + body
        text = "\n".join(comments + [",".join(r) for r in rows]) + "\n"
    return text.encode(), None


def run_case(wearsim, name, work):
    sub, scene, extra = CASES[name]
    out = os.path.join(work, name)
    cmd = [wearsim, sub, scene, "--out", out] + extra
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"golden: {name}: {' '.join(cmd)} exited {proc.returncode}:\n{proc.stderr}")
    files, summaries = {}, {}
    for dirpath, _, names in os.walk(out):
        for n in sorted(names):
            full = os.path.join(dirpath, n)
            rel = os.path.relpath(full, out)
            if n.startswith(".") or n.endswith(".log"):
                continue
            data, summary = normalised(full, out)
            files[rel] = hashlib.sha256(data).hexdigest()
            if summary is not None:
                summaries[rel] = summary
    return {"command": [sub, os.path.relpath(scene, ROOT)] + extra, "files": files,
            "summaries": summaries}


def differences(want, got, path=""):
    if isinstance(want, dict) and isinstance(got, dict):
        for k in sorted(set(want) | set(got)):
            if k not in got:
                yield f"{path}.{k}: missing"
            elif k not in want:
                yield f"{path}.{k}: new"
            else:
                yield from differences(want[k], got[k], f"{path}.{k}")
    elif want != got:
        yield f"{path}: {want!r} -> {got!r}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("wearsim")
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--update", action="store_true")
    args = ap.parse_args()
    names = args.only or list(CASES)
    with tempfile.TemporaryDirectory(prefix="wearsim_golden_") as work:
        results = {n: run_case(args.wearsim, n, work) for n in names}
    if args.update:
        manifest = json.load(open(MANIFEST)) if os.path.exists(MANIFEST) else {}
        manifest.update(results)
        os.makedirs(os.path.dirname(MANIFEST), exist_ok=True)
        with open(MANIFEST, "w") as f:
            json.dump(manifest, f, indent=1, sort_keys=True)
            f.write("\n")
        print(f"golden: wrote {len(results)} cases to {MANIFEST}")
        return 0
    manifest = json.load(open(MANIFEST))
    failed = 0
    for n in names:
        if n not in manifest:
            print(f"golden: {n}: no golden entry (run with --update)")
            failed += 1
            continue
        diff = list(differences(manifest[n]["files"], results[n]["files"], "files"))
        diff += list(differences(manifest[n]["summaries"], results[n]["summaries"], "summary"))
        if diff:
            failed += 1
            print(f"golden: {n} differs from the golden outputs:")
            for d in diff[:40]:
                print("   ", d)
        else:
            print(f"golden: {n}: {len(results[n]['files'])} files identical")
    print(f"{len(names) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
