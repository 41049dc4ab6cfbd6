#!/usr/bin/env python3
"""surface.sphere_radius = "limit" against "auto" on the resolution study's ladders
(docs/accuracy.md, "sphere_radius = limit"): each ladder's scene on the unbounded lattice, one
impact (the sphere-centred aim), once with sphere_radius = "limit" and once with "auto", at
run.resolution_tolerance --tolerance, each `wearsim run` pinned to one core (taskset -c CPU);
its CPU time (user + system of the child), its wear volume against the ladder's limit (the
Richardson limits of docs/resolution_study.md and docs/accuracy.md, "Resolution"), and the
limit's stated uncertainty.

    python3 tools/limit_study.py [--wearsim build/bin/wearsim] [--out out/limit]
                                 [--tolerance 0.02] [--cpu 1] [--only K,...] [--no-auto]
    python3 tools/limit_study.py --reference [--first 11] [--rungs 4] [--cpu 0] [--only K,...]

--reference extends each ladder instead: `wearsim converge` of the scene on the unbounded
lattice from r_s = 250 um / sqrt(2)^first, --rungs rungs finer by sqrt(2) each, one aim (the
sphere-centred one: the aim noise is 1e-5 to 1e-4 of WV on these lattices), and prints the
Richardson limit of its three finest rungs and of the three before (their difference: the
reference's own uncertainty).
"""
import argparse
import json
import os
import resource
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # resolution_study

# name, scene, --set overrides, the ladder's limit [mm^3] and where it comes from
LADDERS = [
    ("Fig. 5, 15 deg", "paper_fig5_oblique.toml", ['impact.angle="15 deg"'], 1.906e-3, "11-5.5 um"),
    ("Fig. 5, 30 deg", "paper_fig5_oblique.toml", ['impact.angle="30 deg"'], 6.66e-3, "11-5.5 um"),
    ("Fig. 5, 45 deg", "paper_fig5_oblique.toml", [], 12.96e-3, "11-5.5 um"),
    ("Fig. 5, 60 deg", "paper_fig5_oblique.toml", ['impact.angle="60 deg"'], 18.35e-3, "11-5.5 um"),
    ("Fig. 5, 90 deg", "paper_fig5_oblique.toml", ['impact.angle="90 deg"'], 26.07e-3, "11-5.5 um"),
    ("Fig. 5 45 deg, 15 m/s", "paper_fig5_oblique.toml", ['impact.speed="15 m/s"'], 2.401e-3, "15.6-7.8 um"),
    ("Fig. 5 45 deg, 70 m/s", "paper_fig5_oblique.toml", ['impact.speed="70 m/s"'], 50.88e-3, "15.6-7.8 um"),
    ("Fig. 5 45 deg, H 2 GPa", "paper_fig5_oblique.toml", ['surface.hardness="2 GPa"'], 41.5e-3, "7.8 um rung (not monotone)"),
    ("Fig. 5 45 deg, H 13 GPa", "paper_fig5_oblique.toml", ['surface.hardness="13 GPa"'], 6.595e-3, "15.6-7.8 um"),
    ("Fig. 4", "paper_fig4_normal.toml", [], 19.41, "88-15.6 um"),
]


def lattice_scene(out, scene, radius):
    """The scene file with sphere_radius = radius on the unbounded lattice."""
    from resolution_study import auto_scene
    return auto_scene(out, scene, radius)


def run(wearsim, scene, sets, out, cpu):
    cmd = ["taskset", "-c", str(cpu), wearsim, "run", scene, "--out", out]
    for s in sets:
        cmd += ["--set", s]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu_s = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f), cpu_s, " ".join(cmd)


def reference(a, only):
    from resolution_study import richardson  # the study's own extrapolation
    print("| ladder | r_s [um] | WV [mm^3] per rung | limit of the 3 finest (order) | of the 3 before (order) |")
    print("|---|---|---|---|---|")
    for k, (name, scene, sets, ref, source) in enumerate(LADDERS):
        if (only and str(k) not in only) or scene != "paper_fig5_oblique.toml":
            continue
        rs = 250e-6 / 2 ** (a.first / 2)
        path = lattice_scene(a.out, scene, "%.17g" % rs)
        with open(path) as f:
            text = f.read().replace('sphere_radius = "%.17g"' % rs,
                                    "sphere_radius = %.17g\nspacing = %.17g" % (rs, 2.4 * rs))
        with open(path, "w") as f:
            f.write(text)
        out = os.path.join(a.out, "reference_%d" % k)
        cmd = ["taskset", "-c", str(a.cpu), a.wearsim, "converge", path, "--dt-levels", "0",
               "--resolution-levels", str(a.rungs), "--aims", "0", "--threads", "1",
               "--no-plot", "--out", out] + sum((["--set", x] for x in sets + ['run.dt="auto"']), [])
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "converge.csv")) as f:
            import csv
            rows = [r for r in csv.DictReader(f) if r["ladder"] == "resolution"]
        wv = [float(r["wear_volume"]) for r in rows]
        radii = [float(r["sphere_radius"]) for r in rows]
        fine, o1 = richardson(wv)
        before, o2 = richardson(wv[:-1]) if len(wv) >= 4 else (float("nan"), float("nan"))
        print("| %s | %s | %s | %.5g (%.2f) | %.5g (%.2f) |" % (
            name, ", ".join("%.3g" % (r * 1e6) for r in radii),
            ", ".join("%.5g" % (w * 1e9) for w in wv), fine * 1e9, o1, before * 1e9, o2),
            flush=True)
    print("\n$ " + " ".join(sys.argv))
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wearsim", default=os.path.join(REPO, "build", "bin", "wearsim"))
    ap.add_argument("--out", default="out/limit")
    ap.add_argument("--tolerance", type=float, default=0.02)
    ap.add_argument("--cpu", type=int, default=1)
    ap.add_argument("--only", default="")
    ap.add_argument("--no-auto", action="store_true")
    ap.add_argument("--reference", action="store_true")
    ap.add_argument("--first", type=int, default=11)
    ap.add_argument("--rungs", type=int, default=4)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    only = [s.strip() for s in a.only.split(",") if s.strip()]
    if a.reference:
        return reference(a, only)
    print("| ladder | ladder limit [mm^3] (rungs) | limit [mm^3] | +- | distance | within +-? | order | rungs r_s [um] | CPU limit [s] | auto r_s [um] | auto WV distance | CPU auto [s] | limit / auto CPU |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    for k, (name, scene, sets, ref, source) in enumerate(LADDERS):
        if only and str(k) not in only:
            continue
        sets = sets + ['run.dt="auto"', "run.resolution_tolerance=%r" % a.tolerance]
        ref_m3 = ref * 1e-9
        lj, lcpu, lcmd = run(a.wearsim, lattice_scene(a.out, scene, "limit"), sets,
                             os.path.join(a.out, "limit_%d" % k), a.cpu)
        lim = lj["resolution"]["limit"]
        wv, u = lj["wear_volume"], lim["uncertainty"]
        dist = wv / ref_m3 - 1
        row = {"ladder": name, "ref": ref_m3, "limit": wv, "uncertainty": u, "distance": dist,
               "order": lim["order"], "order_method": lim["order_method"],
               "rungs": [g["sphere_radius"] for g in lim["rungs"]],
               "rung_wv": [g["wear_volume"] for g in lim["rungs"]],
               "contact_steps": [g["contact_steps"] for g in lim["rungs"]],
               "cpu_limit": lcpu, "command_limit": lcmd}
        auto = "| - | - | - | - |"
        if not a.no_auto:
            aj, acpu, acmd = run(a.wearsim, lattice_scene(a.out, scene, "auto"), sets,
                                 os.path.join(a.out, "auto_%d" % k), a.cpu)
            row.update({"auto_rs": aj["resolution"]["sphere_radius"], "auto_wv": aj["wear_volume"],
                        "cpu_auto": acpu, "command_auto": acmd})
            auto = "| %.3g | %+.4f | %.3g | %.2f |" % (
                aj["resolution"]["sphere_radius"] * 1e6, aj["wear_volume"] / ref_m3 - 1, acpu,
                lcpu / acpu)
        rows.append(row)
        print("| %s | %.4g (%s) | %.4g | %.2g | %+.4f | %s | %.2f%s | %s | %.3g %s" % (
            name, ref, source, wv * 1e9, u * 1e9, dist, "yes" if abs(wv - ref_m3) <= u else "no",
            lim["order"], "" if lim["order_method"].startswith("measured") else " (assumed)",
            ", ".join("%.3g" % (g["sphere_radius"] * 1e6) for g in lim["rungs"]), lcpu, auto),
            flush=True)
    with open(os.path.join(a.out, "limit_study.json"), "w") as f:
        json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
