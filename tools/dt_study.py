#!/usr/bin/env python3
"""Time-step ladders across lattices: the flow-rule error constant c of dt = "auto".

For each scene and lattice (r_s, d = 2.4 r_s, the unbounded lattice), one `wearsim sweep` of
8 aims (the same fractional aim points on every lattice) at dt = 2^k dt_ref, k from --coarse
(default 5) down to --fine (default -2), where dt_ref = tol delta_f / V is the flow term of the
impact time step with c = 1 and tol = 1e-3 (the rungs are the same multiples of it on every
lattice). The limit is the Richardson extrapolation of the three finest rungs (order p from
their differences, kept for a monotone sequence with 0.3 < p < 4, else the finest rung), and
every rung's measured constant is

    c = |WV(dt) / WV_limit - 1| / (V dt / delta_f)

Then the engine's own dt = "auto" on the same aims: the rule's c (dt_ref / dt_auto), the error
of its 8-aim mean against the ladder's limit, and which term of the min() sets it
(docs/accuracy.md, "dt = auto on fine lattices"; engine/src/model/material.cpp,
impact_flow_error_constant). Prints one row per rung and a summary per ladder; appends to
dt_study.csv in --out.

    python3 tools/dt_study.py [--wearsim build/bin/wearsim] [--out out/dt_study]
                              [--ladders fig5_45,fig5_90,fig4 | study] [--lattices 15.6,7.8]
                              [--threads 1]

A ladder is a name of LADDERS or fig5_a<deg>[_v<m/s>][_h<GPa>][_m<mu_a>][_f<mu>] /
fig4[_v<m/s>][_h<GPa>] (that scene at that angle, speed, hardness, shear hardness ratio,
friction). `--ladders study` runs every ladder of docs/accuracy.md (about 40 minutes on one
core; fig5_45 and fig5_90 alone about a minute each). Needs only the wearsim binary and python3.
"""
import argparse
import csv
import math
import os
import subprocess

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# name: (scene file, overrides, lattices r_s [m])
LADDERS = {
    "fig5_45": ("paper_fig5_oblique.toml", [], [250e-6, 125e-6, 62.5e-6, 31.25e-6, 15.625e-6, 7.8125e-6]),
    "fig5_90": ("paper_fig5_oblique.toml", ['impact.angle="90 deg"'],
                [250e-6, 125e-6, 62.5e-6, 31.25e-6, 15.625e-6, 7.8125e-6]),
    "fig4": ("paper_fig4_normal.toml", [], [250e-6, 125e-6, 62.5e-6]),
}


# The ladders of docs/accuracy.md, "dt = auto on fine lattices": (name, lattices [um], coarse).
FINE = [15.625, 7.8125]
STUDY = ([("fig5_45", None, 5), ("fig5_90", None, 5)]
         + [(f"fig5_a{a}", FINE, 5) for a in ("15", "22.5", "30", "37.5", "52.5", "60", "67.5",
                                               "75", "82.5")]
         + [("fig4", [250, 125, 62.5], 5), ("fig4_v15", [250, 125, 62.5], 5),
            ("fig4_v5", [125, 62.5, 31.25], 5)]
         + [(f"fig5_a{a}_{x}", [31.25, 7.8125], 5) for a, x in
            (("45", "v15"), ("90", "v15"), ("45", "v70"), ("90", "v70"), ("45", "h2"),
             ("90", "h2"), ("45", "h13"), ("90", "h13"), ("45", "m0.1"), ("45", "f0"),
             ("90", "f0"))]
         + [(f"fig5_a{a}", [7.8125], 5) for a in ("5", "10", "87.5", "89")]
         + [("fig5_45", [5.524, 3.90625], 4), ("fig5_90", [5.524, 3.90625], 4)])


def ladder_spec(name):
    """A ladder by name: one of LADDERS, or fig5_a<deg>[_v<m/s>][_h<GPa>] / fig4[_v<m/s>][_h<GPa>]
    (the Fig. 5 or Fig. 4 scene at that angle, speed, hardness; the default lattices)."""
    if name in LADDERS:
        return LADDERS[name]
    parts = name.split("_")
    scene = {"fig5": "paper_fig5_oblique.toml", "fig4": "paper_fig4_normal.toml"}[parts[0]]
    sets = []
    for p in parts[1:]:
        key = {"a": "impact.angle", "v": "impact.speed", "h": "surface.hardness",
               "m": "surface.shear_hardness_ratio", "f": "surface.friction"}[p[0]]
        unit = {"a": " deg", "v": " m/s", "h": " GPa", "m": "", "f": ""}[p[0]]
        sets.append(f'{key}="{p[1:]}{unit}"' if unit else f"{key}={p[1:]}")
    return scene, sets, [250e-6, 125e-6, 62.5e-6, 31.25e-6, 15.625e-6, 7.8125e-6]


def unbounded_scene(out, scene):
    """The scene file without surface.rows / surface.columns (the unbounded lattice)."""
    path = os.path.join(out, "unbounded_" + scene)
    with open(os.path.join(REPO, "scenes", scene)) as f, open(path, "w") as g:
        for line in f:
            if line.split("=")[0].strip() in ("rows", "columns"):
                continue
            g.write(line)
    return path


def read_scene(path):
    """The few scene keys the time-step rule needs, SI (tomllib where present, else a minimal
    parse of the "number unit" strings of the paper scenes)."""
    units = {"mm": 1e-3, "um": 1e-6, "cm": 1e-2, "m": 1.0, "GPa": 1e9, "MPa": 1e6, "Pa": 1.0,
             "m/s": 1.0, "kg/m^3": 1.0, "g/cm^3": 1e3, "deg": math.pi / 180, "ns": 1e-9}
    vals, section = {}, ""
    for line in open(path):
        line = line.split("#")[0].strip()
        if line.startswith("["):
            section = line.strip("[]")
            continue
        if "=" not in line:
            continue
        k, v = (x.strip() for x in line.split("=", 1))
        v = v.strip('"')
        parts = v.split()
        try:
            x = float(parts[0]) * (units[parts[1]] if len(parts) > 1 else 1.0)
        except (ValueError, KeyError):
            continue
        vals[section + "." + k] = x
    return vals


def override(vals, sets):
    units = {"deg": math.pi / 180, "m/s": 1.0, "GPa": 1e9}
    sets = [x for x in sets if not x.startswith(("surface.shear", "surface.friction"))]
    for s in sets:
        k, v = s.split("=", 1)
        parts = v.strip('"').split()
        vals[k] = float(parts[0]) * (units[parts[1]] if len(parts) > 1 else 1.0)
    return vals


def time_step_terms(v, rs):
    """The three terms of impact_time_step (engine/src/model/material.cpp) with c = 1, tol = 1e-3,
    and delta_f, for lattice r_s, d = 2.4 r_s."""
    d = 2.4 * rs
    E, nu = v["surface.youngs_modulus"], v["surface.poisson_ratio"]
    H, Rp = v["surface.hardness"], v["projectile.radius"]
    V = v["impact.speed"]
    estar = 1.0 / (2 * (1 - nu * nu) / E)
    rstar = Rp * rs / (Rp + rs)
    a_s = math.sqrt(3) / 2 * d * d
    delta_f = (a_s * H / (4.0 / 3.0 * estar * math.sqrt(rstar))) ** (2.0 / 3.0)
    m = v["projectile.density"] * 4.0 / 3.0 * math.pi * Rp ** 3
    # Hertz contact time on one fixed sphere: 2.868 (m^2 / (R* E*^2 V))^(1/5) with the
    # effective mass m (the sphere is fixed).
    t_c = 2.0 * 1.4716 * (15.0 * m / (16.0 * estar * math.sqrt(rstar))) ** 0.4 * V ** -0.2
    return {"t_c/1000": t_c / 1000, "flow": 1e-3 * delta_f / V, "0.05 r_s/V": 0.05 * rs / V}, delta_f


def worst_aims(out):
    """Per rung (dt, largest first), the largest relative error of a single aim against that
    aim's own Richardson limit (the 8-aim mean hides the jitter of single runs)."""
    rows = [line for line in open(os.path.join(out, "results.csv")) if not line.startswith("#")]
    by_aim = {}
    for r in csv.DictReader(rows):
        by_aim.setdefault(int(r["aim"]), []).append((float(r["dt"]), float(r["wear_volume"])))
    worst = {}
    for runs in by_aim.values():
        runs.sort(key=lambda x: -x[0])
        lim, _ = richardson([w for _, w in runs])
        for dt, w in runs:
            if lim:
                worst[dt] = max(worst.get(dt, 0.0), abs(w / lim - 1))
    return worst


def spheres_across(v, rs):
    """N = 2 a / d, a = min(sqrt(2 R_p h), R_p) with the plastic penetration
    h = V sin(theta) sqrt(m / (2 pi R_p H)) (engine/src/model/material.cpp)."""
    Rp = v["projectile.radius"]
    m = v["projectile.density"] * 4.0 / 3.0 * math.pi * Rp ** 3
    h = (v["impact.speed"] * math.sin(v.get("impact.angle", math.pi / 2))
         * math.sqrt(m / (2 * math.pi * Rp * v["surface.hardness"])))
    return 2 * min(math.sqrt(2 * Rp * h), Rp) / (2.4 * rs)


def sweep(wearsim, scene, sets, rs, dts, aims, threads, out):
    cmd = [wearsim, "sweep", scene, "--set", f"surface.sphere_radius={rs!r}",
           "--set", f"surface.spacing={2.4 * rs!r}", "--aims", str(aims), "-j", str(threads),
           "-q", "--out", out, "--vary", "run.dt=" + ",".join(repr(x) for x in dts)]
    for s in sets:
        cmd += ["--set", s]
    print("$", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    rows = [line for line in open(os.path.join(out, "points.csv")) if not line.startswith("#")]
    return list(csv.DictReader(rows))


def auto_rung(wearsim, scene, sets, rs, aims, threads, out):
    """The engine's dt = "auto" on this lattice, the same aims as the ladder."""
    cmd = [wearsim, "sweep", scene, "--set", f"surface.sphere_radius={rs!r}",
           "--set", f"surface.spacing={2.4 * rs!r}", "--set", "run.dt=auto", "--aims", str(aims),
           "-j", str(threads), "-q", "--out", out]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    rows = [line for line in open(os.path.join(out, "points.csv")) if not line.startswith("#")]
    return list(csv.DictReader(rows))[0]


def richardson(xs, ratio=2.0):
    x1, x2, x3 = xs[-3:]
    d12, d23 = x1 - x2, x2 - x3
    if d12 != 0 and d23 != 0 and (d12 > 0) == (d23 > 0):
        p = math.log(abs(d12 / d23)) / math.log(ratio)
        if 0.3 < p < 4:
            return x3 + (x3 - x2) / (ratio ** p - 1), p
    return x3, float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wearsim", default=os.path.join(REPO, "build", "bin", "wearsim"))
    ap.add_argument("--out", default="out/dt_study")
    ap.add_argument("--ladders", default="fig5_45,fig5_90,fig4")
    ap.add_argument("--lattices", default="", help="r_s in um, comma-separated (default: the ladder's)")
    ap.add_argument("--coarse", type=int, default=5, help="coarsest rung: 2^coarse dt_ref")
    ap.add_argument("--fine", type=int, default=-2, help="finest rung: 2^fine dt_ref")
    ap.add_argument("--aims", type=int, default=8)
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    table = []
    if a.ladders == "study":
        runs = STUDY
    else:
        fixed = [float(x) for x in a.lattices.split(",")] if a.lattices else None
        runs = [(name, fixed, a.coarse) for name in a.ladders.split(",")]
    for name, fixed, coarse in runs:
        scene_file, sets, lattices = ladder_spec(name)
        if fixed:
            lattices = [x * 1e-6 for x in fixed]
        scene = unbounded_scene(a.out, scene_file)
        vals = override(read_scene(scene), sets)
        V = vals["impact.speed"]
        for rs in lattices:
            terms, delta_f = time_step_terms(vals, rs)
            ref = terms["flow"]
            auto = auto_rung(a.wearsim, scene, sets, rs, a.aims, a.threads,
                             os.path.join(a.out, f"{name}_{rs*1e6:.4g}_auto"))
            engine_dt = float(auto["dt.mean"])
            which = min(terms, key=terms.get)
            ks = list(range(coarse, a.fine - 1, -1))
            dts = [ref * 2.0 ** k for k in ks]
            pts = sweep(a.wearsim, scene, sets, rs, dts, a.aims, a.threads,
                        os.path.join(a.out, f"{name}_{rs*1e6:.4g}"))
            pts.sort(key=lambda p: -float(p["dt.mean"]))
            worst = worst_aims(os.path.join(a.out, f"{name}_{rs*1e6:.4g}"))
            wv = [float(p["wear_volume.mean"]) for p in pts]
            lim, order = richardson(wv)
            for k, dt, p in zip(ks, dts, pts):
                err = abs(float(p["wear_volume.mean"]) / lim - 1) if lim else float("nan")
                x = V * dt / delta_f
                row = dict(ladder=name, r_s_um=rs * 1e6, N=spheres_across(vals, rs),
                           delta_f_um=delta_f * 1e6,
                           delta_f_over_rs=delta_f / rs, dt_auto_ns=engine_dt * 1e9,
                           dt_term=which, t_c_term_ns=terms["t_c/1000"] * 1e9,
                           rs_term_ns=terms["0.05 r_s/V"] * 1e9, k=k, dt_ns=dt * 1e9,
                           V_dt_over_delta_f=x, wear_volume=float(p["wear_volume.mean"]),
                           wear_volume_se=float(p["wear_volume.se"]), limit=lim, order=order,
                           error=err, c=err / x,
                           c_worst_aim=worst[min(worst, key=lambda t: abs(t - dt))] / x,
                           cor=float(p["cor.mean"]),
                           deviation_deg=float(p["deviation_angle_deg.mean"]),
                           steps=float(p["steps.mean"]), max_contacts=float(p["max_contacts.mean"]),
                           max_depth_um=float(p["max_depth.mean"]) * 1e6,
                           spheres_across=float(p["resolution.spheres_across_contact.mean"]),
                           estimated_error=float(p["resolution.estimated_error.mean"]),
                           max_flowing_vertical=float(p["max_flowing_vertical.mean"]),
                           max_flowing_lateral=float(p["max_flowing_lateral.mean"]),
                           wear_volume_normal=float(p["wear_volume_normal.mean"]))
                table.append(row)
                print(f"{name:9s} r_s {rs*1e6:7.3f} um  N {row['N']:5.1f}  dF/rs {delta_f/rs:.3f}  k {k:+d}  dt {dt*1e9:8.4f} ns"
                      f"  WV {row['wear_volume']:.6e}  err {err:.2e}  c {err/x:.3f} (worst aim {row['c_worst_aim']:.3f})"
                      f"  steps {row['steps']:.0f}"
                      f"  COR {row['cor']:.4f}  dev {row['deviation_deg']:+.3f}", flush=True)
            auto_error = abs(float(auto["wear_volume.mean"]) / lim - 1)
            new_terms = dict(terms, flow=engine_dt)
            which_new = min(new_terms, key=new_terms.get)
            for row in table:
                if row["ladder"] == name and row["r_s_um"] == rs * 1e6:
                    row["c_rule"] = ref / engine_dt
                    row["error_at_auto"] = auto_error
                    row["dt_term_auto"] = which_new
            print(f"  -> limit {lim:.6e} (order {order:.2f}); engine auto dt {engine_dt*1e9:.4f} ns"
                  f" = {engine_dt/ref:.6f} x the c = 1 flow term (the rule's c = {ref/engine_dt:.3f}),"
                  f" its error {auto_error:.2e}, set by {which_new}; the c = 1 step is set by {which}; t_c/1000"
                  f" {terms['t_c/1000']*1e9:.3g} ns, 0.05 r_s/V {terms['0.05 r_s/V']*1e9:.3g} ns", flush=True)
    with open(os.path.join(a.out, "dt_study.csv"), "a") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0].keys()))
        if f.tell() == 0:
            w.writeheader()
        w.writerows(table)


if __name__ == "__main__":
    main()
