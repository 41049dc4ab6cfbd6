#!/usr/bin/env python3
"""Erosion by a particle stream (issue 14, item 6; docs/erosion_study.md): the erosion value of
scenes/stream_fig5.toml's stream (Fig. 5's 3 mm glass ball on hard steel, H = 6.6 GPa, speed
+- 1 m/s, angle +- 2 deg) aimed over a small area of the unbounded lattice, on the paper's lattice
(r_s = 250 um, d = 0.6 mm) and on a lattice that resolves the crater (--fine-rs, d = 2.4 r_s):

- against the angle (--angles) at two speeds (--speeds): the steady erosion value of each
  stream, its angle of maximum and normal-to-maximum ratio, beside the closed-form angle
  functions of Finnie, Oka et al. and DNVGL-RP-O501 (tools/erosion_angle_functions.py) and the
  rigid-plastic limit V^2 sin^2(theta) / (2 H);
- against the speed (--exponent-speeds at --exponent-angles): the velocity exponent n of
  erosion value ~ V^n, a least-squares fit in log-log with its standard error;
- against the number of impacts (at 35 m/s, 45 deg; --long-impacts over the --area square,
  --wide over a square wider than the particle): the cumulative and windowed erosion value and
  the roughness over long streams, with each stream's incubation and steady state
  (summary.json);
- the throughput of one stream on 1 and 2 threads (--throughput-runs runs each, interleaved).

The angle and speed streams are one `wearsim sweep` (tools/resolution_study.py's sweep(),
dt = "auto"; a cases file of lattice, impacts, speed and angle); the long streams and the
throughput runs are `wearsim run`. Prints the tables (also OUT/tables.md) and draws the
figures with gnuplot (PNG and script with the data inline, tools/claims_study.py's
gnuplot_figure) into --figures as erosion_*.png.

    python3 tools/erosion_study.py [--wearsim build/bin/wearsim] [--out out/erosion]
                                   [--figures docs/figures] [--quick] [--threads 1] ...

Default command (the one docs/erosion_study.md was made with): r_s = 7.8125 um, a 2 mm
square, 15-90 deg in 7.5 deg steps at 25 and 50 m/s, the exponent at 20-70 m/s at 45 and 90
deg, 400 / 50 impacts per stream (paper / fine), long streams of 4000 / 400 impacts on 2 mm and
20,000 / 400 on 12 mm / 6 mm, 3 throughput runs per thread count: about 20 minutes on 2
cores (docs/erosion_study.md has the measured time; the fine lattice's 28 sweep streams are
most of it).

--quick (CTest tools.erosion_study_quick, a few seconds): a coarse second lattice, three
angles, three speeds, short streams, no throughput runs, figures into OUT/figures; it checks
that every table is made with finite numbers (exit status 1 if not). Rerunning resumes: the
sweep skips its finished cases and a long stream or throughput run with a summary.json is not
run again; remove OUT to start afresh. Needs the wearsim binary, python3 and gnuplot (without
gnuplot the figures are skipped with a message).
"""
import argparse
import csv
import math
import os
import resource
import shutil
import statistics
import subprocess
import sys
import time
import json

sys.dont_write_bytecode = True  # no __pycache__ in tools/ from the imports below
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import erosion_angle_functions as angle_functions  # noqa: E402
import resolution_study  # noqa: E402  (the sweep runner)
from claims_study import (COLOURS, PAPER_COLOUR, HARDNESS, block, extremum,  # noqa: E402
                          flow_overlap, gnuplot_figure)
from resolution_study import REPO  # noqa: E402

SCENE = os.path.join(REPO, "scenes", "stream_fig5.toml")
PAPER_RS, PAPER_D = 250e-6, 0.6e-3  # the scene's lattice (the paper's)
LONG_SPEED, LONG_ANGLE = 35.0, 45.0  # the scene's mean impact (Fig. 5's)
OKA_HARDNESSES = (0.5, 1.8)  # GPa: a soft metal and a steel (the drawn Oka curves)
MM3_PER_G = 1e6  # 1 m^3/kg = 1e6 mm^3/g
HUTCHINGS = "maximum at 20-30 deg, normal incidence about 1/3 of it (Hutchings 1981)"


def parse_list(text):
    """'15:90:7.5' (inclusive range) or '25,50' -> floats."""
    if ":" in text:
        a, b, s = (float(x) for x in text.split(":"))
        return [a + k * s for k in range(int(round((b - a) / s)) + 1)]
    return [float(x) for x in text.split(",") if x]


def stream_scene(out, area_mm, tolerance):
    """The stream scene over area_mm x area_mm, with the resolution flag at `tolerance` (so
    that under_resolved_impacts counts the impacts whose estimated error exceeds it)."""
    path = os.path.join(out, "stream.toml")
    with open(SCENE) as f, open(path, "w") as g:
        for line in f:
            key = line.split("=")[0].strip()
            if key == "area":
                line = 'area = ["%g mm", "%g mm"]\n' % (area_mm, area_mm)
            g.write(line)
            if line.strip() == "[run]":
                g.write("resolution_tolerance = %r\n" % tolerance)
    return path


class Lattice:
    def __init__(self, name, rs, d, impacts, long_impacts):
        self.name, self.rs, self.d = name, rs, d
        self.impacts, self.long_impacts = impacts, long_impacts

    def label(self):
        return "r_s = %.3g um%s" % (self.rs * 1e6, " (paper)" if self.name == "paper" else "")

    def glabel(self):
        return "r_s = %.3g μm%s" % (self.rs * 1e6, " (paper)" if self.name == "paper" else "")

    def delta_f(self):
        return flow_overlap(self.rs)

    def colour(self):
        return PAPER_COLOUR if self.name == "paper" else COLOURS[0]


def limit_ev(speed, angle_deg):
    """The rigid-plastic limit of the erosion value, m V^2 sin^2(theta) / (2 H) per mass m
    [m^3/kg] (docs/resolution_study.md: WV at the resolution limit is 0.92-1.08 of it)."""
    return speed ** 2 * math.sin(math.radians(angle_deg)) ** 2 / (2 * HARDNESS)


# ---- the sweep of angles and speeds ---------------------------------------------------------

def write_cases(path, lattices, angles, speeds, exp_angles, exp_speeds):
    """One row per stream: every (speed, angle) of the angle curves and of the exponent fits,
    per lattice; the finest lattice first (the costliest cases start first)."""
    rows = []
    for lat in sorted(lattices, key=lambda l: l.rs):
        pts = [(v, a) for v in speeds for a in angles] + \
              [(v, a) for a in exp_angles for v in exp_speeds]
        for v, a in sorted(set(pts), key=lambda p: (-p[0], p[1])):
            rows.append("%r,%r,%d,%r,%r deg\n" % (lat.rs, lat.d, lat.impacts, v, a))
    with open(path, "w") as f:
        f.write("surface.sphere_radius,surface.spacing,stream.impacts,stream.speed,stream.angle\n")
        f.writelines(rows)
    return len(rows)


def read_rows(path):
    lines = [line for line in open(path) if not line.startswith("#")]
    return list(csv.DictReader(lines))


class Points:
    """The sweep's streams by (lattice name, speed, angle in deg)."""

    def __init__(self, points, lattices):
        self.data = {}
        for p in points:
            rs = float(p["surface.sphere_radius"])
            lat = min(lattices, key=lambda l: abs(math.log(l.rs / rs)))
            key = (lat.name, round(float(p["stream.speed"]), 6),
                   round(math.degrees(float(p["stream.angle"])), 6))
            if p["ok"] != p["cases"]:
                print("warning: the stream at %s, %g m/s, %g deg failed" % ((lat.label(),) + key[1:]))
                continue
            self.data[key] = {q: float(p[q + ".mean"]) for q in (
                "erosion_value", "steady_erosion_value", "steady_erosion_value_se",
                "incubation_impacts", "under_resolved_impacts", "impacts", "ra", "steps")}

    def get(self, lat, v, a, q="steady_erosion_value"):
        d = self.data.get((lat, round(v, 6), round(a, 6)))
        return d[q] if d else float("nan")


def fit_power(xs, ys):
    """Least squares of ln y = ln c + n ln x over the positive y: (n, se of n, c, points used).
    se: the slope's standard error from the scatter about the line (nan with two points)."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if y > 0 and not math.isnan(y)]
    k = len(pts)
    if k < 2:
        return float("nan"), float("nan"), float("nan"), k
    mx = sum(p[0] for p in pts) / k
    my = sum(p[1] for p in pts) / k
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    n = sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx
    lnc = my - n * mx
    if k < 3:
        return n, float("nan"), math.exp(lnc), k
    ssr = sum((p[1] - lnc - n * p[0]) ** 2 for p in pts)
    return n, math.sqrt(ssr / (k - 2) / sxx), math.exp(lnc), k


# ---- long streams and throughput ------------------------------------------------------------

def run_stream(wearsim, scene, out, sets, threads=1):
    """`wearsim run` of the stream (skipped when out/summary.json exists): (summary, rows,
    (CPU seconds of the run, the 1-minute load average at its start), kept in out/cpu_load,
    or None if unknown)."""
    done = os.path.join(out, "summary.json")
    cpu_file = os.path.join(out, "cpu_load")
    cpu = tuple(float(x) for x in open(cpu_file).read().split()) if os.path.exists(cpu_file) else None
    if not os.path.exists(done):
        load = os.getloadavg()[0]
        cmd = [wearsim, "run", scene, "--out", out, "--threads", str(threads)]
        for s in sets:
            cmd += ["--set", s]
        print("$", " ".join(cmd), flush=True)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = ((after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), load)
        with open(cpu_file, "w") as f:
            f.write("%r %r\n" % cpu)
    summary = json.load(open(done))
    rows = read_rows(os.path.join(out, "stream.csv"))
    return summary, rows, cpu


def lattice_sets(lat):
    return ["surface.sphere_radius=%r" % lat.rs, "surface.spacing=%r" % lat.d,
            'run.dt="auto"']


def windows(rows, count):
    """The stream cut into `count` windows of equal impacts (the last takes the remainder): per
    window (last impact, erosion value = its wear over its mass [m^3/kg], Ra at its end)."""
    n = len(rows)
    size = max(n // count, 1)
    out = []
    for w in range(0, n, size):
        part = rows[w:w + size] if w + 2 * size <= n else rows[w:]
        wear = sum(float(r["wear_volume"]) for r in part)
        mass = sum(float(r["mass"]) for r in part)
        out.append((int(part[-1]["impact"]), wear / mass, float(part[-1]["ra"])))
        if w + 2 * size > n:
            break
    return out


def throughput(wearsim, lattices, out, runs, fine_impacts):
    """`runs` runs of one stream per lattice and thread count (interleaved 1, 2, 1, 2, ...):
    the shipped scene (2000 impacts over 4 mm x 4 mm) on the paper's lattice, and the same
    stream of fine_impacts impacts on the fine lattice. Returns table rows."""
    table = []
    for lat in lattices:
        sets = lattice_sets(lat) if lat.name != "paper" else []
        if lat.name != "paper":
            sets.append("stream.impacts=%d" % fine_impacts)
        walls = {1: [], 2: []}
        cpus = {1: [], 2: []}
        loads = []
        for k in range(runs):
            for t in (1, 2):
                d = os.path.join(out, "throughput_%s_t%d_%d" % (lat.name, t, k))
                s, rows, cpu = run_stream(wearsim, SCENE, d, sets, threads=t)
                walls[t].append(s["stream"]["wall_time"])
                if cpu is not None:
                    cpus[t].append(cpu[0])
                    loads.append(cpu[1])
                impacts = s["stream"]["impacts"]
        same = all(open(os.path.join(out, "throughput_%s_t1_0" % lat.name, f)).read() ==
                   open(os.path.join(out, "throughput_%s_t2_%d" % (lat.name, k), f)).read()
                   for k in range(runs) for f in ("stream.csv", "surface.csv"))
        for t in (1, 2):
            med = statistics.median(walls[t])
            table.append((lat.label(), impacts, t, med, min(walls[t]), max(walls[t]),
                          impacts / med, statistics.median(cpus[t]) if cpus[t] else float("nan"),
                          statistics.median(loads) if loads else float("nan"), same))
    return table


# ---- tables ---------------------------------------------------------------------------------

def fmt(x, digits=4):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else "%.*g" % (digits, x)


def tables(a, lattices, pts, longs, tp, out):
    lines = []

    def add(s=""):
        print(s)
        lines.append(s)

    curves = [(lat, v) for lat in lattices for v in a.speeds]
    add("### Erosion value against angle (steady erosion value +- se, mm^3/g; in brackets: "
        "over its curve's maximum)\n")
    add("| angle [deg] | " + " | ".join("%s, %g m/s" % (lat.label(), v) for lat, v in curves) +
        " | " + " | ".join("limit V^2 sin^2 / 2H, %g m/s" % v for v in a.speeds) + " |")
    add("|---" * (1 + len(curves) + len(a.speeds)) + "|")
    tops = {(lat.name, v): max([pts.get(lat.name, v, x) for x in a.angles] + [0])
            for lat, v in curves}
    for x in a.angles:
        cells = []
        for lat, v in curves:
            ev, se = pts.get(lat.name, v, x), pts.get(lat.name, v, x, "steady_erosion_value_se")
            top = tops[(lat.name, v)]
            cells.append("%s +- %s (%s)" % (fmt(ev * MM3_PER_G), fmt(se * MM3_PER_G, 2),
                                            fmt(ev / top, 3) if top > 0 else "-"))
        cells += [fmt(limit_ev(v, x) * MM3_PER_G) for v in a.speeds]
        add("| %g | %s |" % (x, " | ".join(cells)))

    add("\n### Angle of maximum erosion and normal-incidence erosion over the maximum\n")
    add("| curve | angle of maximum | E(90 deg) / E(max) | E(90 deg) / E(45 deg) |")
    add("|---|---|---|---|")
    summary_rows = []
    for lat, v in curves:
        ys = [pts.get(lat.name, v, x) for x in a.angles]
        if all(math.isnan(y) for y in ys):
            continue
        grid, vertex = extremum(a.angles, [0 if math.isnan(y) else y for y in ys], +1)
        top = max(y for y in ys if not math.isnan(y))
        e90 = pts.get(lat.name, v, 90.0)
        e45 = pts.get(lat.name, v, 45.0)
        where = "%g deg (grid edge)" % grid if vertex is None else \
            "%g deg (parabola %.1f)" % (grid, vertex)
        add("| model, %s, %g m/s | %s | %s | %s |" % (lat.label(), v, where,
                                                     fmt(e90 / top, 3) if top > 0 else "-",
                                                     fmt(e90 / e45, 3) if e45 > 0 else "-"))
        summary_rows.append((lat, v, grid, vertex, e90 / top if top > 0 else float("nan")))
    for label, f in angle_functions.curves(a.oka_hardness):
        x, top = angle_functions.maximum(f)
        add("| %s | %.1f deg | %.3f | %.3f |" % (label, math.degrees(x), f(math.pi / 2) / top,
                                                 f(math.pi / 2) / f(math.pi / 4)))
    add("| rigid-plastic limit, sin^2(theta) | 90 deg | 1 | 2 |")
    add("| ductile metals (Hutchings 1981) | 20-30 deg | about 1/3 | - |")

    add("\n### Velocity exponent n of erosion value ~ V^n (steady erosion value, mm^3/g)\n")
    add("| lattice, angle | " + " | ".join("%g m/s" % v for v in a.exponent_speeds) +
        " | n +- se (points) | local n between successive speeds | EV / limit at %g and %g m/s |" %
        (a.exponent_speeds[0], a.exponent_speeds[-1]))
    add("|---" * (len(a.exponent_speeds) + 4) + "|")
    fits = []
    for lat in lattices:
        for x in a.exponent_angles:
            ys = [pts.get(lat.name, v, x) for v in a.exponent_speeds]
            n, se, c, k = fit_power(a.exponent_speeds, ys)
            local = []
            for (v0, y0), (v1, y1) in zip(zip(a.exponent_speeds, ys), zip(a.exponent_speeds[1:], ys[1:])):
                local.append(fmt(math.log(y1 / y0) / math.log(v1 / v0), 3) if y0 > 0 and y1 > 0 else "-")
            ratio = [ys[0] / limit_ev(a.exponent_speeds[0], x), ys[-1] / limit_ev(a.exponent_speeds[-1], x)]
            add("| %s, %g deg | %s | %s +- %s (%d) | %s | %s, %s |" % (
                lat.label(), x, " | ".join(fmt(y * MM3_PER_G) for y in ys), fmt(n, 3), fmt(se, 2), k,
                ", ".join(local), fmt(ratio[0], 3), fmt(ratio[1], 3)))
            fits.append((lat, x, n, se, c, k))
    add("\nThe rigid-plastic limit V^2 sin^2(theta) / (2 H) per erodent mass has n = 2 "
        "(and n = 0 per unit of kinetic energy); metals: 2.3-3 in the literature.")

    add("\n### Resolution of the streams (flag at run.resolution_tolerance = %g)\n" % a.tolerance)
    add("| lattice | delta_f [um] | impacts flagged, over every stream of the sweep | "
        "streams with flagged impacts (speed, angle: impacts) | delta_f / max_depth of the "
        "first impact at %g m/s, %g deg (flat surface) |" % (LONG_SPEED, LONG_ANGLE))
    add("|---|---|---|---|---|")
    for lat in lattices:
        flagged = sum(d["under_resolved_impacts"] for k, d in pts.data.items() if k[0] == lat.name)
        total = sum(d["impacts"] for k, d in pts.data.items() if k[0] == lat.name)
        which = ["%g m/s, %g deg: %d" % (k[1], k[2], d["under_resolved_impacts"])
                 for k, d in sorted(pts.data.items()) if k[0] == lat.name and d["under_resolved_impacts"]]
        if len(which) == len(pts.data) / len(lattices):
            which = ["all"]
        first = next(l.rows for l in longs if l.lat is lat)[0]
        # max_depth is below the initial plane: on a worn surface the estimate is no longer
        # delta_f over the crater's depth, so only the first impact's is shown
        add("| %s | %.3g | %d of %d | %s | %s |" % (
            lat.label(), lat.delta_f() * 1e6, flagged, total, "; ".join(which) or "none",
            fmt(min(lat.delta_f() / float(first["max_depth"]), 1.0), 3)))

    add("\n### Erosion value against number of impacts (%g m/s, %g deg)\n" % (
        LONG_SPEED, LONG_ANGLE))
    add("| lattice, area | impacts | impacts per mm^2 | first impact EV | first window (10 %) | erosion value of the "
        "stream | steady EV +- se | incubation impacts | steady / first window | Ra at the end [um] "
        "| limit |")
    add("|---|---|---|---|---|---|---|---|---|---|---|")
    inc_rows = []
    for ls in longs:
        lat, rows, st = ls.lat, ls.rows, ls.summary["stream"]
        first = float(rows[0]["wear_volume"]) / float(rows[0]["mass"])
        w = windows(rows, 10)
        steady = st["steady_erosion_value"]
        add("| %s | %d | %.4g | %s | %s | %s | %s +- %s | %s | %s | %s | %s |" % (
            ls.label(), st["impacts"], st["impacts"] / ls.area ** 2, fmt(first * MM3_PER_G),
            fmt(w[0][1] * MM3_PER_G),
            fmt(st["erosion_value"] * MM3_PER_G), fmt(steady * MM3_PER_G),
            fmt(st["steady_erosion_value_se"] * MM3_PER_G, 2), st["incubation_impacts"],
            fmt(steady / w[0][1], 3) if w[0][1] > 0 else "-", fmt(st["ra"] * 1e6, 3),
            fmt(limit_ev(LONG_SPEED, LONG_ANGLE) * MM3_PER_G)))
        inc_rows.append((ls, first, w, st))
    add("\nWindows of a tenth of the stream (erosion value in mm^3/g; Ra in um at the window's "
        "end):\n")
    add("| window | " + " | ".join("%s: EV | Ra" % ls.label() for ls in longs) + " |")
    add("|---" * (1 + 2 * len(longs)) + "|")
    for i in range(max(len(r[2]) for r in inc_rows)):
        cells = []
        for ls, first, w, st in inc_rows:
            cells += [fmt(w[i][1] * MM3_PER_G), fmt(w[i][2] * 1e6, 3)] if i < len(w) else ["-", "-"]
        add("| %d | %s |" % (i + 1, " | ".join(cells)))

    if tp:
        add("\n### Throughput: impacts per second on one evolving surface\n")
        add("| stream | impacts | threads | wall, median (min-max) [s] | impacts/s | CPU, "
            "median [s] | load average at the starts | stream.csv, surface.csv same on 1 and 2 threads |")
        add("|---|---|---|---|---|---|---|---|")
        for r in tp:
            add("| %s | %d | %d | %.3g (%.3g-%.3g) | %.4g | %s | %.2f | %s |" % (
                r[0], r[1], r[2], r[3], r[4], r[5], r[6], fmt(r[7], 3), r[8], "yes" if r[9] else "NO"))
    with open(os.path.join(out, "tables.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    return summary_rows, fits, inc_rows


# ---- figures --------------------------------------------------------------------------------

def model_curves(curves, fast, prefix):
    """Block "model" columns 2 + 2j (value) and 3 + 2j (se) of curve j = (lattice, speed): solid
    lines and filled points at the speed `fast`, dashed and open at the other."""
    return [("model", "1:%d:%d" % (2 + 2 * j, 3 + 2 * j),
             'with yerrorlines lw 2.5 lc rgb "%s" dt %d pt %d ps 1' % (
                 lat.colour(), 1 if v == fast else 2, 7 if v == fast else 6),
             "%s%s, %g m/s" % (prefix, lat.glabel(), v)) for j, (lat, v) in enumerate(curves)]


def figures(a, lattices, pts, fits, inc_rows, figdir):
    if not shutil.which("gnuplot"):
        print("gnuplot not found: figures skipped")
        return []
    os.makedirs(figdir, exist_ok=True)
    curves = [(lat, v) for lat in lattices for v in a.speeds]
    fine_angles = [0.5 * i for i in range(1, 181)]
    closed = angle_functions.curves(a.oka_hardness)
    blocks = {"closed": block([angle_functions.normalised(f, [math.radians(x) for x in fine_angles])
                               for _, f in closed] +
                              [[math.sin(math.radians(x)) ** 2 for x in fine_angles]], fine_angles)}
    model = []
    for lat, v in curves:
        ys = [pts.get(lat.name, v, x) for x in a.angles]
        ses = [pts.get(lat.name, v, x, "steady_erosion_value_se") for x in a.angles]
        top = max([y for y in ys if not math.isnan(y)] + [0]) or float("nan")
        model += [[y / top for y in ys], [s / top for s in ses]]
    blocks["model"] = block(model, a.angles)
    styles = ["lw 2 dt 1", "lw 2 dt 4", "lw 2 dt 5", "lw 2 dt 3"]
    cs = model_curves(curves, a.speeds[-1], "model, ")
    for j, (label, _) in enumerate(closed):
        cs.append(("closed", "1:%d" % (2 + j), 'with lines %s lc rgb "%s"' % (
            styles[j % len(styles)], COLOURS[(j + 1) % len(COLOURS)]), label))
    cs.append(("closed", "1:%d" % (2 + len(closed)), 'with lines lw 2 dt 2 lc rgb "black"',
               "rigid-plastic limit, sin^2 θ"))
    made = [gnuplot_figure(
        figdir, "erosion_vs_angle",
        "Stream of Fig. 5 particles: erosion value over its maximum, against angle",
        "erosion value / its maximum", blocks, cs, key="below maxrows 5", size="1000,760",
        xrange="0:92", extra="set yrange [0:1.15]\n")]

    # absolute values with the limit
    absb = {"model": block(sum(([[pts.get(lat.name, v, x) * MM3_PER_G for x in a.angles],
                                 [pts.get(lat.name, v, x, "steady_erosion_value_se") * MM3_PER_G
                                  for x in a.angles]] for lat, v in curves), []), a.angles),
            "limit": block([[limit_ev(v, x) * MM3_PER_G for x in fine_angles] for v in a.speeds],
                           fine_angles)}
    cs = model_curves(curves, a.speeds[-1], "")
    for j, v in enumerate(a.speeds):
        cs.append(("limit", "1:%d" % (2 + j), 'with lines lw 1.5 dt %d lc rgb "black"' % (
            1 if v == a.speeds[-1] else 2), "V^2 sin^2 θ / (2H), %g m/s" % v))
    made.append(gnuplot_figure(
        figdir, "erosion_value_vs_angle",
        "Stream of Fig. 5 particles: steady erosion value against angle",
        "erosion value [mm^3/g]", absb, cs, key="top left", size="900,600", xrange="0:92",
        extra='set key font ",10"\n'))

    # speed
    sp = a.exponent_speeds
    vline = [sp[0] * (sp[-1] / sp[0]) ** (i / 40) for i in range(41)]
    sb, cs, fitcols = {}, [], []
    data = []
    for j, (lat, x, n, se, c, k) in enumerate(fits):
        data += [[pts.get(lat.name, v, x) * MM3_PER_G for v in sp],
                 [pts.get(lat.name, v, x, "steady_erosion_value_se") * MM3_PER_G for v in sp]]
        fitcols.append([c * v ** n * MM3_PER_G if not math.isnan(n) else float("nan")
                        for v in vline])
        colour = lat.colour()
        pt = 7 if x == a.exponent_angles[-1] else 5
        cs.append(("speed", "1:%d:%d" % (2 + 2 * j, 3 + 2 * j),
                   'with yerrorbars lw 1.5 lc rgb "%s" pt %d ps 1.2' % (colour, pt),
                   "%s, %g deg: n = %s ± %s" % (lat.glabel(), x, fmt(n, 3), fmt(se, 2))))
        cs.append(("fit", "1:%d" % (2 + j), 'with lines lw 1.5 lc rgb "%s" dt %d' % (
            colour, 1 if x == a.exponent_angles[-1] else 2), ""))
    for x in a.exponent_angles:
        fitcols.append([limit_ev(v, x) * MM3_PER_G for v in vline])
        cs.append(("fit", "1:%d" % (1 + len(fitcols)), 'with lines lw 1 lc rgb "black" dt %d' % (
            1 if x == a.exponent_angles[-1] else 2), "limit V^2 sin^2 θ / (2H), %g deg (n = 2)" % x))
    sb["speed"] = block(data, sp)
    sb["fit"] = block(fitcols, vline)
    made.append(gnuplot_figure(
        figdir, "erosion_vs_speed", "Stream of Fig. 5 particles: steady erosion value against speed",
        "erosion value [mm^3/g]", sb, cs, key="bottom right",
        size="900,600", xrange="%g:%g" % (sp[0] * 0.9, sp[-1] * 1.1),
        extra='set logscale xy\nset xlabel "mean speed V [m/s]"\nset xtics (%s)\nset mxtics 1\n'
        'set format y "10^{%%L}"\n' % ", ".join("%g" % v for v in sp)))

    # impacts
    ib, cs, arrows = {}, [], ""
    # x: impacts per mm^2 of the aimed square (the dose), log scale
    for j, (ls, first, w, st) in enumerate(inc_rows):
        rows, per = ls.rows, 1 / ls.area ** 2
        step = max(len(rows) // 400, 1)
        sel = rows[::step]
        ib["cum%d" % j] = block([[float(r["erosion_value"]) * MM3_PER_G for r in sel],
                                 [float(r["ra"]) * 1e6 for r in sel]],
                                [int(r["impact"]) * per for r in sel])
        w20 = windows(rows, 20)
        centres = [((w20[i - 1][0] if i else 0) + w20[i][0]) / 2 * per for i in range(len(w20))]
        ib["win%d" % j] = block([[x[1] * MM3_PER_G for x in w20]], centres)
        style = 'lc rgb "%s" dt %d' % (ls.lat.colour(), 1 if ls.wide else 2)
        cs.append(("cum%d" % j, "1:2", "with lines lw 2.5 " + style, "%s: cumulative" % ls.glabel()))
        cs.append(("win%d" % j, "1:2", "with points %s pt %d ps 0.9" % (style, 7 if ls.wide else 6),
                   "per twentieth of the stream"))
    made.append(gnuplot_figure(
        figdir, "erosion_vs_impacts",
        "Streams of Fig. 5 particles (%g m/s, %g deg): erosion value against impacts" % (
            LONG_SPEED, LONG_ANGLE),
        "erosion value [mm^3/g]", ib, cs, key="bottom left", size="900,600",
        xrange="*:*", extra='set xlabel "impacts per mm^2 of the aimed square"\nset xtics auto\n'
        'set logscale xy\nset format x "10^{%L}"\nset key font ",10"\n'))
    cs = [("cum%d" % j, "1:3", 'with lines lw 2.5 lc rgb "%s" dt %d' % (
        ls.lat.colour(), 1 if ls.wide else 2), ls.glabel()) for j, (ls, _, _, _) in enumerate(inc_rows)]
    made.append(gnuplot_figure(
        figdir, "erosion_roughness", "Streams of Fig. 5 particles: roughness Ra of the aimed square",
        "Ra [μm]", ib, cs, key="top left", size="900,500", xrange="*:*",
        extra='set xlabel "impacts per mm^2 of the aimed square"\nset xtics auto\n'
        'set logscale x\nset format x "10^{%L}"\n'))
    print("figures:", " ".join(made))
    return made


class LongStream:
    """One long stream at 35 m/s, 45 deg: a lattice, the side of its aimed square [mm] and its
    impacts; after run(), its summary and stream.csv rows."""

    def __init__(self, lat, area, impacts, wide):
        self.lat, self.area, self.impacts, self.wide = lat, area, impacts, wide

    def label(self):
        return "%s, %g mm" % (self.lat.label(), self.area)

    def glabel(self):
        return "%s, %g mm x %g mm" % (self.lat.glabel(), self.area, self.area)

    def run(self, wearsim, scene, out):
        sets = lattice_sets(self.lat) + ["stream.impacts=%d" % self.impacts,
                                         'stream.area=["%g mm", "%g mm"]' % (self.area, self.area)]
        name = ("wide_" if self.wide else "long_") + self.lat.name
        self.summary, self.rows, _ = run_stream(wearsim, scene, os.path.join(out, name), sets)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wearsim", default=os.path.join(REPO, "build", "bin", "wearsim"))
    ap.add_argument("--out", default="out/erosion")
    ap.add_argument("--figures", default=None,
                    help="where the PNGs and their gnuplot scripts go (default docs/figures; "
                         "with --quick OUT/figures)")
    ap.add_argument("--quick", action="store_true", help="the short smoke version (CTest)")
    ap.add_argument("--fine-rs", type=float, default=7.8125e-6,
                    help="r_s [m] of the lattice that resolves the crater (d = 2.4 r_s)")
    ap.add_argument("--area", type=float, default=2.0, help="side of the aimed square [mm]")
    ap.add_argument("--angles", default="15:90:7.5", help="angles [deg] of the angle curves")
    ap.add_argument("--speeds", default="25,50", help="speeds [m/s] of the angle curves")
    ap.add_argument("--exponent-speeds", default="20,25,35,50,70")
    ap.add_argument("--exponent-angles", default="45,90")
    ap.add_argument("--impacts", default="400,50",
                    help="impacts per stream of the sweep: paper lattice, fine lattice")
    ap.add_argument("--long-impacts", default="4000,400",
                    help="impacts of the long stream over --area: paper lattice, fine lattice")
    ap.add_argument("--wide", default="12:20000,6:400",
                    help="side [mm]:impacts of a second long stream over a square wider than "
                         "the particle: paper lattice, fine lattice ('' for none)")
    ap.add_argument("--tolerance", type=float, default=0.1,
                    help="run.resolution_tolerance of the streams (the under-resolved flag)")
    ap.add_argument("--throughput-runs", type=int, default=3,
                    help="runs per lattice and thread count (0: none)")
    ap.add_argument("--throughput-fine-impacts", type=int, default=40)
    ap.add_argument("--threads", type=int, default=1, help="sweep threads")
    a = ap.parse_args()
    if a.quick:
        a.fine_rs, a.angles, a.speeds = 62.5e-6, "30:90:30", "25,50"
        a.exponent_speeds, a.exponent_angles = "25,35,50", "90"
        a.impacts, a.long_impacts, a.throughput_runs = "25,25", "60,40", 0
        a.wide = "6:100,4:30"
    a.figures = a.figures or (os.path.join(a.out, "figures") if a.quick else
                              os.path.join(REPO, "docs", "figures"))
    a.angles, a.speeds = parse_list(a.angles), parse_list(a.speeds)
    a.exponent_speeds, a.exponent_angles = parse_list(a.exponent_speeds), parse_list(a.exponent_angles)
    a.oka_hardness = OKA_HARDNESSES
    if 90.0 not in a.angles or 45.0 not in a.angles and not a.quick:
        ap.error("--angles must include 90 (and 45) deg")
    imp, lng = [int(x) for x in a.impacts.split(",")], [int(x) for x in a.long_impacts.split(",")]
    lattices = [Lattice("paper", PAPER_RS, PAPER_D, imp[0], lng[0]),
                Lattice("fine", a.fine_rs, 2.4 * a.fine_rs, imp[1], lng[1])]
    start = time.time()
    os.makedirs(a.out, exist_ok=True)
    scene = stream_scene(a.out, a.area, a.tolerance)
    cases = os.path.join(a.out, "cases.csv")
    n = write_cases(cases, lattices, a.angles, a.speeds, a.exponent_angles, a.exponent_speeds)
    print("%d streams in the sweep" % n)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    points = resolution_study.sweep(a.wearsim, scene, cases, os.path.join(a.out, "sweep"),
                                    threads=a.threads)
    cpu_sweep = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - before.ru_utime
    pts = Points(points, lattices)
    t_sweep = time.time() - start
    longs = [LongStream(lat, a.area, lat.long_impacts, False) for lat in lattices]
    for lat, w in zip(lattices, [x for x in a.wide.split(",") if x]):
        side, impacts = w.split(":")
        longs.append(LongStream(lat, float(side), int(impacts), True))
    for ls in longs:
        ls.run(a.wearsim, scene, a.out)
    t_long = time.time() - start - t_sweep
    tp = throughput(a.wearsim, lattices, a.out, a.throughput_runs, a.throughput_fine_impacts) \
        if a.throughput_runs > 0 else []
    t_tp = time.time() - start - t_sweep - t_long
    print("\nsweep %.0f s (%.0f s CPU this run), long streams %.0f s, throughput %.0f s\n" % (
        t_sweep, cpu_sweep, t_long, t_tp))
    summary_rows, fits, inc_rows = tables(a, lattices, pts, longs, tp, a.out)
    made = figures(a, lattices, pts, fits, inc_rows, a.figures)
    print("erosion_study: %.0f s" % (time.time() - start))
    if a.quick:
        # the second lattice wears at every point (the paper's may not at low speed)
        bad = [f for f in fits if f[0].name == "fine" and math.isnan(f[2])] + \
              [r for r in summary_rows if r[0].name == "fine" and math.isnan(r[4])] + \
              [r for r in inc_rows if not r[3]["steady_erosion_value"] > 0] + \
              ([] if len(inc_rows) == 4 else ["a long stream missing"])
        if bad or len(pts.data) != n or (shutil.which("gnuplot") and len(made) != 5):
            print("erosion_study --quick: FAILED: %d bad rows, %d of %d streams, %d figures" % (
                len(bad), len(pts.data), n, len(made)))
            return 1
        print("erosion_study --quick: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
