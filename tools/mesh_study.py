#!/usr/bin/env python3
"""The validation of surface.shape = "mesh" (docs/shapes.md, "Impacts on a mesh"): impacts of the
paper's Fig. 4 particle on STL meshes written by tools/mesh_stl.py, against the flat lattice and
the analytic cylinder. About 10 s.

  python3 tools/mesh_study.py [--wearsim build/bin/wearsim] [--out out/mesh_study]
"""
import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCENE = os.path.join(ROOT, "scenes", "paper_fig4_normal.toml")
D, REACH = 0.6e-3, 0.01 + 0.25e-3


def stl(out, *args):
    subprocess.run([sys.executable, os.path.join(HERE, "mesh_stl.py"), *args, "--out", out],
                   check=True, stderr=subprocess.DEVNULL)
    return out


def run(wearsim, out, sets):
    cmd = [wearsim, "run", SCENE, "--out", out, "--set", "surface.rows=", "--set", "surface.columns="]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        j = json.load(f)
    with open(os.path.join(out, "history.csv")) as f:
        f.readline()
        start = [float(v) for v in f.readline().split(",")[2:5]]
    return j, start


def tube_rows(R, b):
    around = 2 * math.pi * R / (D * math.sqrt(3) / 2)
    n = 2 * math.floor(around / 2 + 0.5)
    step = 2 * math.pi / n
    return round(math.asin(b / (R + REACH)) / step), step


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--wearsim", default=os.path.join(ROOT, "build", "bin", "wearsim"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "mesh_study"))
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    w = lambda name: os.path.join(a.out, name)
    rel = lambda x, y: x / y - 1.0

    print("## Flat plate (vertices on the flat lattice) against the flat\n")
    print("| angle | aim | loop | WV flat [m^3] | plate / flat - 1 | COR plate / flat - 1 | steps flat, plate |")
    print("|---|---|---|---|---|---|---|")
    plate = stl(w("plate.stl"), "plate", "--rows", "121", "--columns", "61", "--row-from", "-40")
    for angle, aim in [(90, "0 mm"), (45, "0 mm"), (90, "0.13 mm")]:
        for loop in ["reference", "neighbour_list"]:
            base = ['impact.angle="%d deg"' % angle, 'impact.aim=["%s", "0.2 mm"]' % aim if aim != "0 mm" else 'impact.aim=["0 mm", "0 mm"]',
                    'run.step_loop="%s"' % loop]
            f, _ = run(a.wearsim, w("flat"), base)
            m, _ = run(a.wearsim, w("plate"), base + ['surface.shape="mesh"', 'surface.mesh="%s"' % plate])
            print("| %d | (%s, %s) | %s | %.6e | %+.1e | %+.1e | %d, %d |" % (
                angle, aim, "0 mm" if aim == "0 mm" else "0.2 mm", loop, f["wear_volume"],
                rel(m["wear_volume"], f["wear_volume"]), rel(m["cor"], f["cor"]), f["steps"], m["steps"]))

    print("\n## STL cylinder (vertices on the analytic cylinder's sites) against the analytic cylinder\n")
    print("| R [m] | b [m] | local angle analytic, mesh [deg] | WV analytic [m^3] | mesh / analytic - 1 | "
          "COR mesh / analytic - 1 | rebound angle diff [deg] | start dz [m] | same start: WV, COR |")
    print("|---|---|---|---|---|---|---|---|---|")
    for R, b in [(0.2, 0.0), (1.0, 0.1), (1.0, 0.3), (1.0, 0.6)]:
        ib, step = tube_rows(R, b)
        i0, rows = (-25, 51) if b == 0 else (ib - 30, 100)
        tube = stl(w("tube_%g_%g.stl" % (R, b)), "cylinder", "--radius", repr(R), "--rows", str(rows),
                   "--columns", "51", "--row-from", str(i0))
        base = ['impact.aim=["%r m", "0 m"]' % b]
        m, sm = run(a.wearsim, w("tube"), base + ['surface.shape="mesh"', 'surface.mesh="%s"' % tube])
        c, sc = run(a.wearsim, w("cyl"), base + ['surface.shape="cylinder"', 'surface.radius="%r m"' % R])
        dz = sm[2] - sc[2]
        s, _ = run(a.wearsim, w("cyl_same"), base + ['surface.shape="cylinder"', 'surface.radius="%r m"' % R,
                                                      'run.start_gap=%r' % (10e-6 + dz)])
        print("| %g | %g | %.4f, %.4f | %.6e | %+.1e | %+.1e | %+.4f | %.1e | %+.1e, %+.1e |" % (
            R, b, c["shape"]["local_angle_deg"], m["shape"]["local_angle_deg"], c["wear_volume"],
            rel(m["wear_volume"], c["wear_volume"]), rel(m["cor"], c["cor"]),
            m["rebound_angle_deg"] - c["rebound_angle_deg"], dz,
            rel(m["wear_volume"], s["wear_volume"]), rel(m["cor"], s["cor"])))

    print("\n## The time step's phase: the analytic cylinder (R = 1 m, b = 0.3 m), start gap over one step\n")
    print("| start_gap [um] | WV [m^3] | COR | rebound angle [deg] |")
    print("|---|---|---|---|")
    for g in [10.0, 10.09, 10.18, 10.27, 10.36]:
        c, _ = run(a.wearsim, w("cyl"), ['impact.aim=["0.3 m", "0 m"]', 'surface.shape="cylinder"',
                                         'surface.radius="1 m"', 'run.start_gap="%g um"' % g])
        print("| %g | %.6e | %.6f | %.4f |" % (g, c["wear_volume"], c["cor"], c["rebound_angle_deg"]))


if __name__ == "__main__":
    main()
