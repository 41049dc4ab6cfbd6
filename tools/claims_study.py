#!/usr/bin/env python3
"""The paper's oblique-impact claims at the resolution limit (issue 12, part 7): the Fig. 5
scene's angle curves (impact.angle 15-90 deg in steps of 7.5 deg, 8 aims per point, dt "auto")
on a ladder of lattices refined at d = 2.4 r_s (r_s = 250 um / sqrt(2)^k, on the unbounded
lattice), for mu_a = 0.25, 0.15 and 0.1 (Figs. 5-7 of the paper), and at the paper's lattice
(r_s = 250 um). Per angle, the Richardson limit of three rungs at ratio sqrt(2)
(tools/resolution_study.py's richardson(), with its observed order) of the wear volume, its
normal and scratch parts, COR, the normal restitution and the deviation angle; from them the
paper's claims (WV peak, normal/scratch crossover, COR at 90 deg, COR minimum and deviation
maximum, more wear at lower mu_a). Prints the tables of docs/resolution_study.md (also written
to OUT/tables.md) and draws its figures with gnuplot (PNG and its script, data inline, into
--figures).

    python3 tools/claims_study.py [--wearsim build/bin/wearsim] [--out out/claims]
                                  [--figures docs/figures] [--rungs 8,9,10,11]
                                  [--mu-rungs 8,9,10] [--mu-a 0.1,0.15,0.25]
                                  [--low-angles 7.5,10,12.5] [--aims 8] [--threads N]

Default command (the one docs/resolution_study.md was made with): `python3
tools/claims_study.py`: two sweeps, 1,264 impacts (mu_a = 0.25 at r_s = 250, 15.6, 11, 7.8,
5.5 um; mu_a = 0.15 and 0.1 at 250, 15.6, 11, 7.8 um; 15-90 deg; and mu_a = 0.25 at 7.5, 10,
12.5 deg at its five lattices), about 6 CPU-minutes (docs/resolution_study.md has the
measured time); the rung at 5.5 um is the largest share. mu_a = 0.25 gets two limits: from
the three finest rungs (11, 7.8, 5.5 um; the headline) and from 15.6, 11, 7.8 um (the basis
of the mu_a comparison; their distance is the "+-" of the headline table). The sweeps resume
if interrupted (rerun the same command; tables and figures alone then take a second); remove
OUT to start afresh. Needs only the wearsim binary, python3 and gnuplot (without gnuplot the
figures are skipped with a message).
"""
import argparse
import collections
import math
import os
import shutil
import subprocess
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ in tools/ from the import below
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import resolution_study  # noqa: E402  (its sweep runner)
from resolution_study import REPO, richardson  # noqa: E402  (the ladders' Richardson rule)

SCENE = os.path.join(REPO, "scenes", "paper_fig5_oblique.toml")
ANGLES = [15 + 7.5 * i for i in range(11)]
MU_HEADLINE = 0.25
SPEED = 35.0  # m/s, impact.speed of the Fig. 5 scene (not varied here)
HARDNESS = 6.6e9  # Pa, surface.hardness of the Fig. 5 scene (not varied here)
YOUNGS, POISSON, RADIUS = 200e9, 0.3, 3e-3  # E and nu (surface and particle), R_p of the scene
LOW_ANGLES = [7.5, 10, 12.5]  # mu_a = 0.25 only: where its normal and scratch parts cross
QUANTITIES = ("wear_volume", "wear_volume_normal", "wear_volume_scratch", "cor",
              "deviation_angle_deg")


def flow_overlap(rs):
    """delta_f: the Hertz overlap at which one sphere of the flat lattice (d = 2.4 r_s) carries
    its flow force a_s H (docs/accuracy.md, Resolution)."""
    a_s = math.sqrt(3) / 2 * (2.4 * rs) ** 2
    e_star = YOUNGS / (2 * (1 - POISSON ** 2))
    r_star = rs * RADIUS / (rs + RADIUS)
    return (a_s * HARDNESS / (4 / 3 * e_star * math.sqrt(r_star))) ** (2 / 3)


def rung_radius(k):
    """r_s of rung k: 250 um / sqrt(2)^k (k = 0: the paper's lattice)."""
    return 250e-6 / 2 ** (k / 2)


def unbounded_scene(out):
    """The Fig. 5 scene without surface.rows / surface.columns (the unbounded lattice; r_s and
    d come from the cases), in `out`. At r_s = 250 um it gives the shipped 179 x 28 patch's
    numbers (the crater stays far inside it; docs/model.md section 1)."""
    path = os.path.join(out, "fig5_unbounded.toml")
    with open(SCENE) as f, open(path, "w") as g:
        for line in f:
            if line.split("=")[0].strip() in ("rows", "columns"):
                continue
            g.write(line)
    return path


def write_cases(path, rows):
    """rows: (k, mu_a); the finest (costliest) first, so that the sweep ends on short cases."""
    with open(path, "w") as f:
        f.write("surface.sphere_radius,surface.spacing,surface.shear_hardness_ratio\n")
        for k, m in sorted(set(rows), key=lambda r: (-r[0], r[1])):
            rs = rung_radius(k)
            f.write("%r,%r,%r\n" % (rs, 2.4 * rs, m))


def run_sweep(wearsim, scene, cases, out, angles, aims, threads):
    return resolution_study.sweep(wearsim, scene, cases, out, "impact.angle=%s deg" % angles,
                                  aims, threads)


def limit(values):
    """Richardson limit of the last three values: (limit, order, note). note: "" (a limit),
    "const" (three equal values: that value), "nm" (not monotone: the finest value, no limit)."""
    if values[-1] == values[-2] == values[-3]:
        return values[-1], float("nan"), "const"
    lim, order = richardson(values)
    return lim, order, ("nm" if math.isnan(order) else "")


def crossings(angles, normal, scratch):
    """Angles where normal - scratch changes sign, by linear interpolation between neighbouring
    angles of the grid that wear (angles without wear are skipped)."""
    pts = [(a, n - s) for a, n, s in zip(angles, normal, scratch) if n + s > 0]
    out = []
    for (a0, f0), (a1, f1) in zip(pts, pts[1:]):
        if f0 == 0:
            out.append(a0)
        elif f0 * f1 < 0:
            out.append(a0 + (a1 - a0) * f0 / (f0 - f1))
    return out


def extremum(angles, values, sign):
    """The grid angle of the maximum (sign +1) or minimum (-1), and the vertex of the parabola
    through it and its neighbours (None at the grid's edge)."""
    v = [sign * x for x in values]
    i = max(range(len(v)), key=lambda j: v[j])
    if i == 0 or i == len(v) - 1:
        return angles[i], None
    y0, y1, y2 = v[i - 1], v[i], v[i + 1]
    h = angles[i + 1] - angles[i]
    den = y0 - 2 * y1 + y2
    return angles[i], (angles[i] + 0.5 * h * (y0 - y2) / den if den != 0 else angles[i])


def fmt_extremum(e):
    grid, vertex = e
    return "%.1f deg (edge of the grid)" % grid if vertex is None else \
        "%.1f deg (parabola %.1f)" % (grid, vertex)


class Curves:
    """Means and standard errors per (mu_a, rung k) and angle, with two derived quantities: the
    normal and tangential restitution e_n = v_z' / (V sin theta), e_t = v_x' / (V cos theta)
    (the mean rebound velocity over the impact velocity's components; COR^2 = e_n^2 sin^2 theta
    + e_t^2 cos^2 theta for the means)."""

    def __init__(self, points):
        self.data = collections.defaultdict(dict)  # (mu, k) -> angle -> {quantity: (mean, se)}
        for p in points:
            mu = round(float(p["surface.shear_hardness_ratio"]), 6)
            k = round(2 * math.log2(250e-6 / float(p["surface.sphere_radius"])))
            angle = round(float(p["impact.angle"]) * 180 / math.pi, 6)
            if p["ok"] != p["cases"]:
                print("warning: %s of %s cases failed at mu_a %g, r_s %.3g um, %g deg" % (
                    int(p["cases"]) - int(p["ok"]), p["cases"], mu, rung_radius(k) * 1e6, angle))
            d = {q: (float(p[q + ".mean"]), float(p[q + ".se"])) for q in QUANTITIES}
            th = angle * math.pi / 180
            vn, vt = SPEED * math.sin(th), SPEED * math.cos(th)
            z, zse = float(p["rebound_velocity.z.mean"]), float(p["rebound_velocity.z.se"])
            x, xse = float(p["rebound_velocity.x.mean"]), float(p["rebound_velocity.x.se"])
            d["e_n"] = (z / vn, zse / vn)
            d["e_t"] = (x / vt, xse / vt) if angle < 90 else (float("nan"), float("nan"))
            # Eq. 16 with the normal velocity, m V^2 sin^2(theta) / (2 H)
            d["eq16"] = (float(p["energy_initial.kinetic_translational.mean"]) *
                         math.sin(th) ** 2 / HARDNESS, 0.0)
            self.data[(mu, k)][angle] = d

    def mean(self, mu, k, q, angles=ANGLES):
        return [self.data[(mu, k)][a][q][0] for a in angles]

    def se(self, mu, k, q, angles=ANGLES):
        return [self.data[(mu, k)][a][q][1] for a in angles]

    def limits(self, mu, ks, q, angles=ANGLES):
        """Per angle: (limit, order, note) from the rungs ks (three or more; the last three)."""
        cols = [self.mean(mu, k, q, angles) for k in ks]
        return [limit([c[i] for c in cols]) for i in range(len(angles))]

    def values(self, mu, ks, q, angles=ANGLES):
        """One rung's means (ks one rung) or the limits of the rungs ks."""
        if len(ks) == 1:
            return self.mean(mu, ks[0], q, angles)
        return [l[0] for l in self.limits(mu, ks, q, angles)]


def um(k):
    return "%.3g" % (rung_radius(k) * 1e6)


def cell(lim, scale=1.0, digits=4, order=True):
    """A limit as table text: its value, then its observed order; nm: not monotone (the finest
    rung stands in), const: three equal rungs, slow: order below 0.5 (the extrapolation is more
    than 5 times the last step)."""
    v, o, note = lim
    s = "%.*g" % (digits, v * scale)
    if note:
        return s + " (%s)" % note
    if not order:
        return s + (" (slow)" if o < 0.5 else "")
    return s + (" (%.2f, slow)" % o if o < 0.5 else " (%.2f)" % o)


def fraction(n, w):
    return "%.2f" % (n / w) if w else "-"


def trusted_limit(lim):
    return lim[2] == "const" or (not lim[2] and lim[1] >= 0.5)


def checked(lf, lc):
    """A limit checked against the limit of the next coarser triple: (limit, order, note,
    spread). note "" (trusted: both triples monotone with order >= 0.5; spread |lf - lc|),
    "const" (trusted, three equal rungs), "nm" or "slow" (the finest triple), "check nm" or
    "check slow" (the coarser triple)."""
    v, o, note = lf
    if note == "const" or (not note and o < 0.5):
        return v, o, note or "slow", float("nan")
    if note:
        return v, o, note, float("nan")
    if lc is None:
        return v, o, "", float("nan")
    if not trusted_limit(lc):
        return v, o, "check " + (lc[2] or "slow"), float("nan")
    return v, o, "", abs(v - lc[0])


def is_trusted(c):
    return c[2] in ("", "const")


def checked_cell(c, scale, digits):
    v, o, note, spread = c
    if note in ("nm", "const"):
        return "%.*g (%s)" % (digits, v * scale, note)
    if note == "slow":
        return "%.*g (%.2f, slow)" % (digits, v * scale, o)
    if note:
        return "%.*g (%.2f; %s)" % (digits, v * scale, o, note)
    if math.isnan(spread):
        return "%.*g (%.2f)" % (digits, v * scale, o)
    return "%.*g +- %.2g (%.2f)" % (digits, v * scale, spread * scale, o)


def lim_fraction(n, w):
    """The normal fraction from two limits; * when either is not trusted (nm or slow)."""
    return fraction(n[0], w[0]) + ("" if trusted_limit(n) and trusted_limit(w) else "*")


def crossover(curves, mu, ks, angles):
    """The angles where the normal part equals the scratch part (of one rung or the limit)."""
    return crossings(angles, curves.values(mu, ks, "wear_volume_normal", angles),
                     curves.values(mu, ks, "wear_volume_scratch", angles))


def claims(curves, mu, ks, label, out, angles_parts):
    """The paper's claims measured on one rung (ks = [k]) or the limit of the rungs ks; appends
    lines to out."""
    val = {q: curves.values(mu, ks, q) for q in QUANTITIES + ("e_n",)}
    flags = {}
    if len(ks) > 1:
        for q in QUANTITIES + ("e_n",):
            lims = curves.limits(mu, ks, q)
            flags[q] = ["%g" % a for a, l in zip(ANGLES, lims) if l[2] == "nm" or l[1] < 0.5]
    wv = val["wear_volume"]
    rising = all(b > a for a, b in zip(wv, wv[1:]))
    cross = crossover(curves, mu, ks, angles_parts)
    i45 = ANGLES.index(45)
    out.append("- %s:" % label)
    eq = curves.mean(mu, ks[-1], "eq16")
    r16 = [w / e for w, e in zip(wv, eq)]
    out.append("  - WV peak at %s; %s; WV(90)/WV(45) = %.3f; WV / Eq. 16 (V_z) %.3f-%.3f" % (
        fmt_extremum(extremum(ANGLES, wv, +1)),
        "rises monotonically over the grid" if rising else "not monotone over the grid",
        wv[-1] / wv[i45] if wv[i45] else float("nan"), min(r16), max(r16)))
    wn = curves.values(mu, ks, "wear_volume_normal", angles_parts)
    wa = curves.values(mu, ks, "wear_volume", angles_parts)
    shown = list(dict.fromkeys((angles_parts[0], 15, 45, 67.5, 90)))
    out.append("  - normal = scratch at %s (%g-90 deg; normal fraction %s at %s deg)" % (
        ", ".join("%.1f deg" % c for c in cross) or "no angle", angles_parts[0],
        ", ".join(fraction(wn[angles_parts.index(a)], wa[angles_parts.index(a)]) for a in shown),
        ", ".join("%g" % a for a in shown)))
    out.append("  - COR at 90 deg %.3f (e_n %.3f); COR minimum at %s (%.3f)" % (
        val["cor"][-1], val["e_n"][-1], fmt_extremum(extremum(ANGLES, val["cor"], -1)),
        min(val["cor"])))
    dev = val["deviation_angle_deg"]
    out.append("  - deviation maximum at %s (%.2f deg), minimum at %s (%.2f deg); "
               "at 15 deg %.2f, at 90 deg %.2f" % (
                   fmt_extremum(extremum(ANGLES, dev, +1)), max(dev),
                   fmt_extremum(extremum(ANGLES, dev, -1)), min(dev), dev[0], dev[-1]))
    for q in flags:
        if flags[q]:
            out.append("  - %s: no trustworthy limit (not monotone, or order < 0.5) at %s deg" % (
                q, ", ".join(flags[q])))
    return val


def rung_table(add, curves, mu, ks, fine, check, angles, q, title, scale, digits):
    """One quantity rung by rung (mean +- standard error) with its limits."""
    head = "| angle [deg] | " + " | ".join("%s um" % um(k) for k in [0] + ks) + \
        " | limit %s um |" % ", ".join(um(k) for k in fine)
    if check:
        head += " limit %s um |" % ", ".join(um(k) for k in check)
    add("%s:\n" % title)
    add(head)
    add("|---" * (head.count("|") - 1) + "|")
    if q == "normal_fraction":
        def lim_cell(kk):
            n = curves.values(mu, kk, "wear_volume_normal", angles)
            w = curves.values(mu, kk, "wear_volume", angles)
            return [fraction(a, b) for a, b in zip(n, w)]
        lf = lim_cell(fine)
        lc = lim_cell(check) if check else None
    else:
        lf = [cell(l, scale, digits) for l in curves.limits(mu, fine, q, angles)]
        lc = [cell(l, scale, digits) for l in curves.limits(mu, check, q, angles)] if check else None
    for i, a in enumerate(angles):
        if q == "normal_fraction":
            row = [fraction(curves.mean(mu, k, "wear_volume_normal", angles)[i],
                            curves.mean(mu, k, "wear_volume", angles)[i]) for k in [0] + ks]
        else:
            row = ["%.*g +- %.2g" % (digits, curves.mean(mu, k, q, angles)[i] * scale,
                                      curves.se(mu, k, q, angles)[i] * scale) for k in [0] + ks]
        add("| %g | " % a + " | ".join(row) + " | %s |" % lf[i] + (" %s |" % lc[i] if check else ""))
    add("")


def tables(curves, mus, ks25, ksmu, out, low):
    lines = []
    add = lines.append
    fine = ks25[-3:]
    check = ks25[-4:-1] if len(ks25) >= 4 else None
    all25 = sorted(low + ANGLES)
    lim = {q: curves.limits(MU_HEADLINE, fine, q, all25) for q in QUANTITIES + ("e_n",)}
    chk = {q: curves.limits(MU_HEADLINE, check, q, all25) if check else [None] * len(all25)
           for q in QUANTITIES + ("e_n",)}
    add("### mu_a = %g at the resolution limit (Richardson of r_s = %s um)\n" % (
        MU_HEADLINE, ", ".join(um(k) for k in fine)))
    add("Limit +- its distance to the limit of r_s = %s um, then the observed order; nm: not "
        "monotone (the finest rung stands in); const: equal on the three rungs; slow: order "
        "< 0.5 (an extrapolation of more than 5 times the last step); check nm / slow: the "
        "coarser triple is. WV / Eq. 16: the WV limit over m V^2 sin^2(theta) / (2 H), Eq. 16 "
        "with the normal velocity. Normal fraction: the normal part's limit over WV's (*: from "
        "a limit with a mark). e_n: the normal restitution v_z'/(V sin theta).\n" % (
            ", ".join(um(k) for k in check) if check else "-"))
    add("| angle [deg] | WV limit [1e-3 mm^3] | WV / Eq. 16 | normal fraction | normal limit "
        "| scratch limit | COR limit | e_n limit | deviation limit [deg] |")
    add("|---|---|---|---|---|---|---|---|---|")
    eq16 = curves.mean(MU_HEADLINE, fine[-1], "eq16", all25)

    def cc(q, i, scale, digits):
        return checked_cell(checked(lim[q][i], chk[q][i]), scale, digits)
    for i, a in enumerate(all25):
        add("| %g | %s | %.3f | %s | %s | %s | %s | %s | %s |" % (
            a, cc("wear_volume", i, 1e12, 4), lim["wear_volume"][i][0] / eq16[i],
            fraction(lim["wear_volume_normal"][i][0], lim["wear_volume"][i][0]) + (
                "" if is_trusted(checked(lim["wear_volume_normal"][i], chk["wear_volume_normal"][i]))
                and is_trusted(checked(lim["wear_volume"][i], chk["wear_volume"][i])) else "*"),
            cc("wear_volume_normal", i, 1e12, 4), cc("wear_volume_scratch", i, 1e12, 4),
            cc("cor", i, 1, 3), cc("e_n", i, 1, 3), cc("deviation_angle_deg", i, 1, 3)))
    add("")

    add("### mu_a = %g, rung by rung (mean of the aims +- standard error)\n" % MU_HEADLINE)
    for q, title, scale, digits, angles in (
            ("wear_volume", "WV [1e-3 mm^3]", 1e12, 4, all25),
            ("normal_fraction", "normal fraction of WV", 1, 2, all25),
            ("cor", "COR", 1, 3, ANGLES),
            ("e_n", "normal restitution e_n", 1, 3, ANGLES),
            ("deviation_angle_deg", "deviation [deg]", 1, 3, ANGLES)):
        rung_table(add, curves, MU_HEADLINE, ks25, fine, check, angles, q, title, scale, digits)

    add("### The paper's lattice (r_s = 250 um, d = 0.6 mm; mean of the aims +- standard error)\n")
    others = [m for m in mus if m != MU_HEADLINE]
    head = "| angle [deg] | WV [1e-3 mm^3] | normal fraction | COR | deviation [deg] | " + \
        " | ".join("WV at mu_a %g" % m for m in others) + " |"
    add(head)
    add("|---" * (head.count("|") - 1) + "|")
    for i, a in enumerate(ANGLES):
        w = curves.mean(MU_HEADLINE, 0, "wear_volume")[i]
        add("| %g | %.4g +- %.2g | %s | %.3f | %.2f | %s |" % (
            a, w * 1e12, curves.se(MU_HEADLINE, 0, "wear_volume")[i] * 1e12,
            fraction(curves.mean(MU_HEADLINE, 0, "wear_volume_normal")[i], w),
            curves.mean(MU_HEADLINE, 0, "cor")[i],
            curves.mean(MU_HEADLINE, 0, "deviation_angle_deg")[i],
            " | ".join("%.4g" % (curves.mean(m, 0, "wear_volume")[i] * 1e12) for m in others)))
    add("")

    add("### mu_a at the resolution limit (Richardson of r_s = %s um, every mu_a)\n" %
        ", ".join(um(k) for k in ksmu[-3:]))
    head = "| angle [deg] | " + " | ".join("WV, mu_a %g" % m for m in mus) + " | " + \
        " | ".join("normal fraction, %g" % m for m in mus) + " | " + \
        " | ".join("COR, %g" % m for m in mus) + " | " + \
        " | ".join("deviation, %g" % m for m in mus) + " |"
    add(head)
    add("|---" * (head.count("|") - 1) + "|")
    ml = {(m, q): curves.limits(m, ksmu, q) for m in mus for q in QUANTITIES}
    for i, a in enumerate(ANGLES):
        add("| %g | " % a + " | ".join(cell(ml[(m, "wear_volume")][i], 1e12) for m in mus) +
            " | " + " | ".join(lim_fraction(ml[(m, "wear_volume_normal")][i],
                                            ml[(m, "wear_volume")][i]) for m in mus) +
            " | " + " | ".join(cell(ml[(m, "cor")][i], 1, 3, False) for m in mus) +
            " | " + " | ".join(cell(ml[(m, "deviation_angle_deg")][i], 1, 3, False) for m in mus) +
            " |")
    add("")

    add("### WV at lower mu_a over WV at mu_a = %g, rung by rung and at the limit\n" % MU_HEADLINE)
    head = "| angle [deg] | " + " | ".join(
        "mu_a %g, %s" % (m, ("%s um" % um(k)) if k is not None else "limit")
        for m in others for k in [0] + ksmu + [None]) + " |"
    add(head)
    add("|---" * (head.count("|") - 1) + "|")
    for i, a in enumerate(ANGLES):
        row = []
        for m in others:
            for k in [0] + ksmu + [None]:
                kk = ksmu if k is None else [k]
                x = curves.values(m, kk, "wear_volume")[i]
                y = curves.values(MU_HEADLINE, kk, "wear_volume")[i]
                row.append("%.3f" % (x / y) if y > 0 else ("-" if x == 0 else "inf"))
        add("| %g | " % a + " | ".join(row) + " |")
    add("")

    add("### The claims, measured\n")
    cl = []
    claims(curves, MU_HEADLINE, [0], "mu_a %g at the paper's lattice (250 um)" % MU_HEADLINE,
           cl, all25)
    for k in ks25:
        claims(curves, MU_HEADLINE, [k], "mu_a %g at r_s = %s um" % (MU_HEADLINE, um(k)), cl, all25)
    for kk in (fine, check) if check else (fine,):
        claims(curves, MU_HEADLINE, kk, "mu_a %g, limit of %s um" % (
            MU_HEADLINE, ", ".join(um(k) for k in kk)), cl, all25)
    cross = [crossover(curves, MU_HEADLINE, [k], all25) for k in ks25]
    if all(len(c) == 1 for c in cross[-3:]):
        lim_c, order_c, note_c = limit([c[0] for c in cross])
        cl.append("- mu_a %g: the crossover angle rung by rung (%s um): %s; its Richardson limit "
                  "%s deg%s" % (MU_HEADLINE, ", ".join(um(k) for k in ks25),
                                ", ".join("%.2f" % c[0] if len(c) == 1 else "?" for c in cross),
                                "%.1f" % lim_c, " (order %.2f)" % order_c if not note_c
                                else " (%s)" % note_c))
    en90 = [curves.mean(MU_HEADLINE, k, "e_n")[-1] for k in ks25]
    cl.append("- mu_a %g: e_n at 90 deg rung by rung (%s um): %s; each over the previous: %s "
              "(a constant ratio q is e_n ~ r_s^p with p = 2 log2(1/q) and limit 0: p = %s)" % (
                  MU_HEADLINE, ", ".join(um(k) for k in ks25), ", ".join("%.4f" % e for e in en90),
                  ", ".join("%.4f" % (b / a) for a, b in zip(en90, en90[1:])),
                  ", ".join("%.2f" % (2 * math.log2(a / b)) for a, b in zip(en90, en90[1:]))))
    # Normal incidence, fully plastic: every contact at its flow force F_i and overlap delta_f
    # stores (2/5) F_i delta_f, in all (2/5) F delta_f with F = 2 pi R_p H h at the plastic
    # depth h (m V^2 / 2 = pi R_p H h^2); the rebound returns it: e_n^2 = (4/5) delta_f / h.
    ke = curves.mean(MU_HEADLINE, ks25[-1], "eq16")[-1] * HARDNESS  # m V^2 / 2 at 90 deg
    h = math.sqrt(ke / (math.pi * RADIUS * HARDNESS))
    cl.append("- mu_a %g: e_n at 90 deg against sqrt(0.8 delta_f / h) (h = %.1f um): %s" % (
        MU_HEADLINE, h * 1e6, ", ".join("%s um %.4f vs %.4f" % (
            um(k), e, math.sqrt(0.8 * flow_overlap(rung_radius(k)) / h))
            for k, e in zip(ks25, en90))))
    for m in others:
        claims(curves, m, [0], "mu_a %g at the paper's lattice" % m, cl, ANGLES)
        claims(curves, m, ksmu, "mu_a %g, limit of %s um" % (
            m, ", ".join(um(k) for k in ksmu[-3:])), cl, ANGLES)
    lines += cl
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "tables.md"), "w") as f:
        f.write(text)
    print("\n" + text)


# ---- figures --------------------------------------------------------------------------------

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"]
PAPER_COLOUR = "#7f7f7f"


def block(columns, angles=ANGLES):
    """Data rows for a gnuplot datablock: one row per angle, the columns as given (NaN: no
    value, which breaks a line)."""
    return "".join("%g %s\n" % (a, " ".join("%.10g" % c[i] for c in columns))
                   for i, a in enumerate(angles))


def gnuplot_figure(figures, name, title, ylabel, blocks, curves, key="top left",
                   size="800,540", xrange="5:92", extra=""):
    """blocks: name -> datablock rows; curves: (block, using, style, title). Writes
    FIGURES/NAME.gp (data inline, as wearsim plot does) and runs it into FIGURES/NAME.png."""
    png = os.path.join(figures, name + ".png")
    gp = os.path.join(figures, name + ".gp")
    cwd = REPO if os.path.abspath(png).startswith(REPO + os.sep) else None
    shown = os.path.relpath(png, REPO) if cwd else os.path.abspath(png)
    with open(gp, "w") as f:
        f.write("# Written by tools/%s; run: gnuplot %s\n" % (
            os.path.basename(sys.argv[0]), os.path.relpath(gp, REPO) if cwd else os.path.abspath(gp)))
        f.write('set terminal pngcairo size %s enhanced font "DejaVu Sans,12"\n' % size)
        f.write('set encoding utf8\nset output "%s"\nset title "%s"\n' % (shown, title))
        f.write('set xlabel "impact angle θ [deg]"\nset ylabel "%s"\n' % ylabel)
        f.write('set grid lc rgb "#d8d8d8"\nset bars small\n')
        f.write("set xrange [%s]\nset xtics 0,15,90\nset mxtics 2\n%s" % (xrange, extra))
        f.write("set key %s spacing 1.1 font \",11\"\n" % key)
        for b, rows in blocks.items():
            f.write("$%s << EOD\n%sEOD\n" % (b, rows))
        f.write("plot " + ", \\\n     ".join(
            '$%s using %s %s title "%s"' % (b, u, st, t) for b, u, st, t in curves) + "\n")
    subprocess.run(["gnuplot", os.path.abspath(gp)], check=True, cwd=cwd)
    return png


FIG_QUANTITIES = QUANTITIES + ("e_n",)
SCALE = {"wear_volume": 1e12, "wear_volume_normal": 1e12, "wear_volume_scratch": 1e12,
         "cor": 1, "deviation_angle_deg": 1, "e_n": 1}


def trusted(lims):
    """The limits with a monotone approach of order >= 0.5 (or three equal rungs); nan else."""
    return [l[0] if trusted_limit(l) else float("nan") for l in lims]


def figures(curves, mus, ks25, ksmu, figdir, low):
    if not shutil.which("gnuplot"):
        print("gnuplot not found: figures skipped")
        return
    os.makedirs(figdir, exist_ok=True)
    fine = ks25[-3:]
    all25 = sorted(low + ANGLES)
    # mu_a 0.25, one block per lattice: 1 angle, 2+2j mean and 3+2j se of FIG_QUANTITIES[j];
    # the limit block: 2+j the limit of FIG_QUANTITIES[j] where it is trusted.
    lat = {}
    for k in [0] + ks25:
        lat["rs%d" % k] = block(sum(([curves.mean(MU_HEADLINE, k, q, all25),
                                      curves.se(MU_HEADLINE, k, q, all25)]
                                     for q in FIG_QUANTITIES), []), all25)
    check = ks25[-4:-1] if len(ks25) >= 4 else None

    def checked_limits(q):
        """The limits of the finest triple where they and the coarser triple's are trusted."""
        lf = curves.limits(MU_HEADLINE, fine, q, all25)
        lc = curves.limits(MU_HEADLINE, check, q, all25) if check else [None] * len(lf)
        return [c[0] if is_trusted(c) else float("nan") for c in map(checked, lf, lc)]
    lat["limit"] = block([checked_limits(q) for q in FIG_QUANTITIES], all25)
    limit_title = "limit (%s μm)" % ", ".join(um(k) for k in fine)

    def lattice_curves(q):
        j, s = FIG_QUANTITIES.index(q), SCALE[q]
        cs = [("rs0", "1:($%d*%g):($%d*%g)" % (2 + 2 * j, s, 3 + 2 * j, s),
               'with yerrorlines lw 2 lc rgb "%s" dt 2 pt 6 ps 0.8' % PAPER_COLOUR,
               "r_s = 250 μm (paper)")]
        for c, k in enumerate(ks25):
            cs.append(("rs%d" % k, "1:($%d*%g):($%d*%g)" % (2 + 2 * j, s, 3 + 2 * j, s),
                       'with yerrorlines lw 2 lc rgb "%s" dt 1 pt 7 ps 0.7' % COLOURS[c],
                       "r_s = %s μm" % um(k)))
        cs.append(("limit", "1:($%d*%g)" % (2 + j, s),
                   'with linespoints lw 3 lc rgb "black" dt 1 pt 5 ps 0.8', limit_title))
        return cs

    made = [gnuplot_figure(
        figdir, "claims_wv_vs_angle",
        "Fig. 5 scene, μ_a = 0.25: wear volume at each lattice (d = 2.4 r_s)",
        "wear volume [10^{-3} mm^3]", lat, lattice_curves("wear_volume"))]
    parts = []
    for q, dash, word in (("wear_volume_normal", 1, "normal"),
                          ("wear_volume_scratch", 2, "scratch")):
        j = FIG_QUANTITIES.index(q)
        for k, colour, pt, title in ((0, PAPER_COLOUR, 6, "r_s = 250 μm (paper)"),
                                     (ks25[0], COLOURS[0], 7, "r_s = %s μm" % um(ks25[0])),
                                     (ks25[-1], COLOURS[len(ks25) - 1], 7,
                                      "r_s = %s μm" % um(ks25[-1]))):
            parts.append(("rs%d" % k, "1:($%d*1e12):($%d*1e12)" % (2 + 2 * j, 3 + 2 * j),
                          'with yerrorlines lw 2 lc rgb "%s" dt %d pt %d ps 0.7'
                          % (colour, dash, pt), "%s, %s" % (word, title)))
        parts.append(("limit", "1:($%d*1e12)" % (2 + j),
                      'with linespoints lw 3 lc rgb "black" dt %d pt 5 ps 0.8' % dash,
                      "%s, %s" % (word, limit_title)))
    made.append(gnuplot_figure(
        figdir, "claims_wear_parts",
        "Fig. 5 scene, μ_a = 0.25: normal (solid) and scratch (dashed) wear",
        "wear volume [10^{-3} mm^3]", lat, parts))
    # The normal fraction of WV: where it crosses 1/2 the scratch part takes over.
    fr = {}
    for k in [0] + ks25:
        n = curves.mean(MU_HEADLINE, k, "wear_volume_normal", all25)
        w = curves.mean(MU_HEADLINE, k, "wear_volume", all25)
        fr["rs%d" % k] = block([[x / y if y > 0 else float("nan") for x, y in zip(n, w)]], all25)
    n, w = checked_limits("wear_volume_normal"), checked_limits("wear_volume")
    fr["limit"] = block([[x / y if y > 0 else float("nan") for x, y in zip(n, w)]], all25)
    fc = [("rs0", "1:2", 'with linespoints lw 2 lc rgb "%s" dt 2 pt 6 ps 0.8' % PAPER_COLOUR,
           "r_s = 250 μm (paper)")]
    fc += [("rs%d" % k, "1:2", 'with linespoints lw 2 lc rgb "%s" dt 1 pt 7 ps 0.7'
            % COLOURS[c], "r_s = %s μm" % um(k)) for c, k in enumerate(ks25)]
    fc.append(("limit", "1:2", 'with linespoints lw 3 lc rgb "black" dt 1 pt 5 ps 0.8',
               limit_title))
    made.append(gnuplot_figure(
        figdir, "claims_normal_fraction",
        "Fig. 5 scene, μ_a = 0.25: normal part of the wear volume (1/2: the crossover)",
        "normal part / wear volume", fr, fc, key="bottom right",
        extra="set yrange [0:1.05]\nset arrow from graph 0, first 0.5 to graph 1, first 0.5 "
              "nohead lc rgb \"#888888\" dt 3\n"))
    made.append(gnuplot_figure(
        figdir, "claims_cor_vs_angle",
        "Fig. 5 scene, μ_a = 0.25: coefficient of restitution (limit where it exists)",
        "coefficient of restitution COR", lat, lattice_curves("cor"), key="bottom left"))
    made.append(gnuplot_figure(
        figdir, "claims_restitution_normal",
        "Fig. 5 scene, μ_a = 0.25: normal restitution e_n = v_z'/(V sin θ)",
        "normal restitution e_n", lat, lattice_curves("e_n"), key="center right",
        extra="set yrange [-0.02:1.1]\n"))
    made.append(gnuplot_figure(
        figdir, "claims_deviation_vs_angle",
        "Fig. 5 scene, μ_a = 0.25: deviation angle (limit where it exists)",
        "deviation angle Δθ [deg]", lat, lattice_curves("deviation_angle_deg"),
        key="bottom right", extra="set yrange [-55:15]\n"))
    # mu_a: the limit of the common rungs (solid), the finest common rung (dashed), the paper's
    # lattice (dotted).
    mb, mc = {}, []
    for c, m in enumerate(mus):
        b = "mu%d" % round(m * 100)
        mb[b] = block([trusted(curves.limits(m, ksmu, "wear_volume")),
                       curves.mean(m, ksmu[-1], "wear_volume"),
                       curves.se(m, ksmu[-1], "wear_volume"),
                       curves.mean(m, 0, "wear_volume"), curves.se(m, 0, "wear_volume")])
        mc.append((b, "1:($2*1e12)", 'with linespoints lw 3 lc rgb "%s" dt 1 pt 5 ps 0.8'
                   % COLOURS[c], "μ_a = %g, limit (%s μm)" % (
                       m, ", ".join(um(k) for k in ksmu[-3:]))))
        mc.append((b, "1:($3*1e12):($4*1e12)",
                   'with yerrorlines lw 2 lc rgb "%s" dt 2 pt 7 ps 0.6' % COLOURS[c],
                   "μ_a = %g, r_s = %s μm" % (m, um(ksmu[-1]))))
        mc.append((b, "1:($5*1e12):($6*1e12)",
                   'with yerrorlines lw 1.5 lc rgb "%s" dt 3 pt 6 ps 0.6' % COLOURS[c],
                   "μ_a = %g, r_s = 250 μm" % m))
    made.append(gnuplot_figure(
        figdir, "claims_wv_mu_a", "Fig. 6 scene: wear volume against angle for three μ_a",
        "wear volume [10^{-3} mm^3]", mb, mc, key="outside right top", size="1100,540",
        xrange="12:92"))
    # The ratio WV(mu_a) / WV(0.25) at each common rung and at the limit.
    rb, rc = {}, []
    ref = {k: curves.mean(MU_HEADLINE, k, "wear_volume") for k in ksmu}
    ref_lim = curves.values(MU_HEADLINE, ksmu, "wear_volume")
    for c, m in enumerate(x for x in mus if x != MU_HEADLINE):
        b = "r%d" % round(m * 100)
        cols = [[x / y for x, y in zip(curves.mean(m, k, "wear_volume"), ref[k])] for k in ksmu]
        cols.append([x / y for x, y in zip(curves.values(m, ksmu, "wear_volume"), ref_lim)])
        rb[b] = block(cols)
        for j, k in enumerate(ksmu):
            rc.append((b, "1:%d" % (2 + j), 'with linespoints lw 1.5 lc rgb "%s" dt %d pt 7 ps 0.6'
                       % (COLOURS[c], 1 + len(ksmu) - j), "μ_a = %g, r_s = %s μm" % (m, um(k))))
        rc.append((b, "1:%d" % (2 + len(ksmu)), 'with linespoints lw 3 lc rgb "%s" dt 1 pt 5 ps 0.8'
                   % COLOURS[c], "μ_a = %g, limit (%s μm)" % (m, ", ".join(um(k) for k in ksmu[-3:]))))
    made.append(gnuplot_figure(
        figdir, "claims_wv_mu_a_ratio",
        "Fig. 6 scene: wear volume at lower μ_a over that at μ_a = 0.25",
        "WV(μ_a) / WV(0.25)", rb, rc, key="top right", xrange="12:92",
        extra="set arrow from graph 0, first 1 to graph 1, first 1 nohead lc rgb \"#888888\" dt 3\n"))
    print("figures:", " ".join(made))


def study_arguments(doc, out):
    """The arguments every study tool takes: the binary, the output directory, the figures'."""
    ap = argparse.ArgumentParser(description=doc.split("\n")[0])
    ap.add_argument("--wearsim", default=os.path.join(REPO, "build", "bin", "wearsim"))
    ap.add_argument("--out", default=out)
    ap.add_argument("--figures", default=os.path.join(REPO, "docs", "figures"),
                    help="where the PNGs and their gnuplot scripts (data inline) go")
    return ap


def main():
    ap = study_arguments(__doc__, "out/claims")
    ap.add_argument("--rungs", default="8,9,10,11",
                    help="rungs k (r_s = 250 um / sqrt(2)^k) of mu_a = 0.25; the last three "
                         "set the limit (default 15.6, 11, 7.8, 5.5 um)")
    ap.add_argument("--mu-rungs", default="8,9,10",
                    help="rungs of every mu_a for the mu_a comparison (the last three set its "
                         "limits; default 15.6, 11, 7.8 um)")
    ap.add_argument("--mu-a", default="0.1,0.15,0.25")
    ap.add_argument("--low-angles", default=",".join("%g" % x for x in LOW_ANGLES),
                    help="angles below 15 deg for mu_a = 0.25, every rung ('' for none): "
                         "where its normal and scratch parts cross at fine lattices")
    ap.add_argument("--aims", type=int, default=8)
    ap.add_argument("--threads", type=int, default=0, help="sweep threads (default: all cores)")
    a = ap.parse_args()
    ks25 = sorted(int(k) for k in a.rungs.split(","))
    ksmu = sorted(int(k) for k in a.mu_rungs.split(","))
    mus = sorted(float(m) for m in a.mu_a.split(","))
    if len(ks25) < 3 or len(ksmu) < 3 or 0 in ks25 + ksmu or MU_HEADLINE not in mus:
        ap.error("three or more rungs k > 0 each, and mu_a %g among --mu-a" % MU_HEADLINE)
    low = [float(x) for x in a.low_angles.split(",") if x]
    start = time.time()
    os.makedirs(a.out, exist_ok=True)
    scene = unbounded_scene(a.out)
    cases = os.path.join(a.out, "cases.csv")
    write_cases(cases, [(k, m) for m in mus for k in [0] + ksmu] +
                [(k, MU_HEADLINE) for k in [0] + ks25])
    points = run_sweep(a.wearsim, scene, cases, os.path.join(a.out, "sweep"), "15:90:7.5",
                       a.aims, a.threads)
    if low:
        low_cases = os.path.join(a.out, "cases_low.csv")
        write_cases(low_cases, [(k, MU_HEADLINE) for k in [0] + ks25])
        points += run_sweep(a.wearsim, scene, low_cases, os.path.join(a.out, "sweep_low"),
                            ",".join("%g" % x for x in low), a.aims, a.threads)
    print("sweeps: %.0f s" % (time.time() - start))
    curves = Curves(points)
    tables(curves, mus, ks25, ksmu, a.out, low)
    figures(curves, mus, ks25, ksmu, a.figures, low)
    print("claims_study: %.0f s" % (time.time() - start))
    return 0


if __name__ == "__main__":
    sys.exit(main())
