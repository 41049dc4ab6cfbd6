#!/usr/bin/env python3
"""Resolution ladders: the paper's impact scenes as r_s and d are refined together (d = 2.4 r_s,
r_s / sqrt(2) per rung), each rung a `wearsim sweep` point averaged over the same aim points,
the limit of each ladder by Richardson extrapolation of its three finest rungs, and the
resolution rule of every rung (summary.json "resolution": estimated_error = delta_f / max_depth)
against the measured distance to that limit. Prints the tables of docs/accuracy.md,
"Resolution", and the check of surface.sphere_radius = "auto" against each ladder's limit
(docs/accuracy.md, "Automatic resolution": the same scene with the automatic lattice on the
unbounded surface, at each of --auto-tolerances, the same aims).

    python3 tools/resolution_study.py [--wearsim build/bin/wearsim] [--out out/resolution]
                                      [--rungs 11] [--aims 8] [--no-fig4]
                                      [--auto-tolerances 0.1,0.05]

The ladders take about 2.5 minutes on 2 cores (Fig. 4, to r_s = 15.6 um, is half of them;
--no-fig4 leaves it out); the auto check at 10 % and 5 % adds about 10 minutes (the 5 % runs at
15 and 30 deg, r_s 1.7-3.2 um, most of it; --auto-tolerances '' leaves it out). Needs only the
wearsim binary and python3.
"""
import argparse
import collections
import csv
import math
import os
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def write_ladder(path, half_x, half_y, rungs):
    """One case per rung: r_s = 250 um / sqrt(2)^k, d = 2.4 r_s, a patch of 2 half_x by
    2 half_y (rows along x are d sqrt(3)/2 apart)."""
    with open(path, "w") as f:
        f.write("surface.sphere_radius,surface.spacing,surface.rows,surface.columns\n")
        for k in range(rungs):
            rs = 250e-6 / 2 ** (k / 2)
            d = 2.4 * rs
            rows = math.ceil(2 * half_x / (d * math.sqrt(3) / 2)) + 3
            cols = math.ceil(2 * half_y / d) + 3
            f.write(f"{rs!r},{d!r},{rows},{cols}\n")


def sweep(wearsim, scene, cases, out, vary=None, aims=0, threads=None, extra=(), dt="auto"):
    """`wearsim sweep` of the scene file (a path, or a name in scenes/) over the cases at
    dt = "auto" (dt=None: the scene's or the cases' run.dt; extra: more sweep arguments, e.g.
    ["--orientations", "8"]); its points.csv as dicts."""
    if not os.path.exists(scene):
        scene = os.path.join(REPO, "scenes", scene)
    cmd = [wearsim, "sweep", scene, "--cases", cases] + \
        (["--set", 'run.dt="%s"' % dt] if dt else []) + ["--out", out]
    if vary:
        cmd += ["--vary", vary]
    if aims:
        cmd += ["--aims", str(aims)]
    if threads:
        cmd += ["--threads", str(threads)]
    cmd += list(extra)
    print("$", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    rows = [line for line in open(os.path.join(out, "points.csv")) if not line.startswith("#")]
    return list(csv.DictReader(rows))


def auto_scene(out, scene, radius="auto"):
    """The scene file with sphere_radius = radius ("auto", or "limit": tools/limit_study.py)
    on the unbounded lattice (its spacing, rows and columns left out), in `out`."""
    path = os.path.join(out, radius + "_" + scene)
    with open(os.path.join(REPO, "scenes", scene)) as f, open(path, "w") as g:
        for line in f:
            key = line.split("=")[0].strip()
            if key in ("spacing", "rows", "columns"):
                continue
            if key == "sphere_radius":
                line = 'sphere_radius = "%s"\n' % radius
            g.write(line)
    return path


def auto_sweep(wearsim, scene, tolerances, out, vary=None, aims=0):
    """The automatic lattice at each tolerance: one sweep, the tolerance as a case column."""
    cases = os.path.join(out + ".cases.csv")
    with open(cases, "w") as f:
        f.write("run.resolution_tolerance\n" + "".join("%r\n" % t for t in tolerances))
    return sweep(wearsim, scene, cases, out, vary, aims)


def ladders_of(points, label, keys):
    """Group the points of one sweep into ladders (one per value of the varied keys)."""
    out = collections.OrderedDict()
    for p in points:
        name = label + "".join(
            ", %s %s" % (k.split(".")[-1],
                         "%.4g deg" % (float(p[k]) * 180 / math.pi) if k == "impact.angle"
                         else "%.4g" % float(p[k]))
            for k in keys if k in p)
        out.setdefault(name, []).append(p)
    for name in out:
        out[name].sort(key=lambda p: -float(p["surface.sphere_radius"]))
    return out


def richardson(values):
    a, b, c = values[-3:]
    if b == a:
        return c, float("nan")
    ratio = (c - b) / (b - a)
    if not 0 < ratio < 1:
        return c, float("nan")  # not monotone: the finest rung stands for the limit
    return c + (c - b) * ratio / (1 - ratio), math.log(1 / ratio) / math.log(math.sqrt(2))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wearsim", default=os.path.join(REPO, "build", "bin", "wearsim"))
    ap.add_argument("--out", default="out/resolution")
    ap.add_argument("--rungs", type=int, default=11)
    ap.add_argument("--aims", type=int, default=8)
    ap.add_argument("--no-fig4", action="store_true")
    ap.add_argument("--auto-tolerances", default="0.1,0.05",
                    help="run.resolution_tolerance values of the auto check ('' for none)")
    a = ap.parse_args()
    tolerances = [float(t) for t in a.auto_tolerances.split(",") if t]
    os.makedirs(a.out, exist_ok=True)
    fig5_cases = os.path.join(a.out, "fig5_ladder.csv")
    write_ladder(fig5_cases, 5e-3, 2.5e-3, a.rungs)
    ladders = collections.OrderedDict()
    ladders.update(ladders_of(sweep(a.wearsim, "paper_fig5_oblique.toml", fig5_cases,
                                    os.path.join(a.out, "fig5_angles"),
                                    "impact.angle=15,30,45,60,90 deg", a.aims),
                              "Fig. 5", ["impact.angle"]))
    ladders.update(ladders_of(sweep(a.wearsim, "paper_fig5_oblique.toml", fig5_cases,
                                    os.path.join(a.out, "fig5_speeds"),
                                    "impact.speed=15,70 m/s", a.aims),
                              "Fig. 5 45 deg", ["impact.speed"]))
    ladders.update(ladders_of(sweep(a.wearsim, "paper_fig5_oblique.toml", fig5_cases,
                                    os.path.join(a.out, "fig5_hardness"),
                                    "surface.hardness=2,13 GPa", a.aims),
                              "Fig. 5 45 deg", ["surface.hardness"]))
    autos = collections.OrderedDict()  # ladder name -> points of the auto sweep
    if tolerances:
        f5 = auto_scene(a.out, "paper_fig5_oblique.toml")
        for vary, label, keys, sub in (
                ("impact.angle=15,30,45,60,90 deg", "Fig. 5", ["impact.angle"], "auto_fig5_angles"),
                ("impact.speed=15,70 m/s", "Fig. 5 45 deg", ["impact.speed"], "auto_fig5_speeds"),
                ("surface.hardness=2,13 GPa", "Fig. 5 45 deg", ["surface.hardness"], "auto_fig5_hardness")):
            pts = auto_sweep(a.wearsim, f5, tolerances, os.path.join(a.out, sub), vary, a.aims)
            for p in pts:
                p["surface.sphere_radius"] = p.get("resolution.sphere_radius.mean", "nan")
            autos.update(ladders_of(pts, label, keys))
        if not a.no_fig4:
            pts = auto_sweep(a.wearsim, auto_scene(a.out, "paper_fig4_normal.toml"), tolerances,
                             os.path.join(a.out, "auto_fig4"))
            for p in pts:
                p["surface.sphere_radius"] = p.get("resolution.sphere_radius.mean", "nan")
            autos.update(ladders_of(pts, "Fig. 4", []))
    if not a.no_fig4:
        fig4_cases = os.path.join(a.out, "fig4_ladder.csv")
        write_ladder(fig4_cases, 6e-3, 6e-3, min(a.rungs, 9))
        ladders.update(ladders_of(sweep(a.wearsim, "paper_fig4_normal.toml", fig4_cases,
                                        os.path.join(a.out, "fig4")),
                                  "Fig. 4", []))

    print("\n| ladder | WV limit [mm^3] | order | WV at 250 um | at 7.8 um | measured / estimated error, rungs with a measured error > 1 % |")
    print("|---|---|---|---|---|---|")
    for name, ps in ladders.items():
        wv = [float(p["wear_volume.mean"]) for p in ps]
        limit, order = richardson(wv)
        ratios = []
        for p, w in zip(ps[:-2], wv[:-2]):
            measured = (limit - w) / limit
            est = float(p["resolution.estimated_error.mean"])
            if measured > 0.01 and measured < 0.5:
                ratios.append(measured / est)
        finest = "%.4g" % (wv[-1] * 1e9) if len(ps) == a.rungs else "-"
        span = "%.2f-%.2f" % (min(ratios), max(ratios)) if ratios else "-"
        if math.isnan(order):
            span += " (not monotone: no limit)"
        print("| %s | %.4g | %.2f | %.4g | %s | %s |" % (
            name, limit * 1e9, order, wv[0] * 1e9, finest, span))

    print("\n| ladder | r_s [um] | spheres across | WV [mm^3] | normal part | COR | deviation [deg] | estimated error | measured |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, ps in ladders.items():
        if not name.startswith("Fig. 5,"):
            continue
        wv = [float(p["wear_volume.mean"]) for p in ps]
        limit, _ = richardson(wv)
        for p, w in zip(ps, wv):
            print("| %s | %.3g | %.3g | %.4g | %.2f | %.3f | %.1f | %.3f | %.3f |" % (
                name, float(p["surface.sphere_radius"]) * 1e6,
                float(p["resolution.spheres_across_contact.mean"]), w * 1e9,
                float(p["wear_volume_normal.mean"]) / w if w > 0 else float("nan"),
                float(p["cor.mean"]), float(p["deviation_angle_deg.mean"]),
                float(p["resolution.estimated_error.mean"]), (limit - w) / limit))
    if autos:
        print("\n| ladder | tolerance | auto r_s [um] | WV [mm^3] | distance to the ladder's limit | estimated error |")
        print("|---|---|---|---|---|---|")
        for name, ps in ladders.items():
            limit, _ = richardson([float(p["wear_volume.mean"]) for p in ps])
            for p in sorted(autos.get(name, []), key=lambda p: -float(p["run.resolution_tolerance"])):
                w = float(p["wear_volume.mean"])
                print("| %s | %.3g | %.3g | %.4g | %.3f | %.3f |" % (
                    name, float(p["run.resolution_tolerance"]),
                    float(p["resolution.sphere_radius.mean"]) * 1e6, w * 1e9,
                    (limit - w) / limit, float(p["resolution.estimated_error.mean"])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
