#!/usr/bin/env python3
"""Side by side with LAMMPS: one impact scene through wearsim and through LAMMPS.

    python3 bench/lammps/compare.py SCENE.toml [--set key=value ...] [--wearsim build/bin/wearsim]
                                    [--lmp lmp] [--keep DIR] [--zone auto|full] [--repeat N]

What it does, in one go on the same machine, both programs pinned to one core (taskset -c 0
when taskset exists; LAMMPS with one MPI rank and OMP_NUM_THREADS=1):

1. installs LAMMPS (`apt-get install -y lammps`, Debian package; as root, else through sudo)
   when `lmp` is not on PATH; it says so and prints the command;
2. runs `wearsim run SCENE --set ...` and reads the scene as run (SI units, the scene-file key
   names) from summary.json; that run writes no per-step history (run.history_every is set
   to the step cap), so its wall time is the impact loop alone;
3. writes its own LAMMPS data file (the lattice of docs/model.md section 1, from the scene's
   rows, columns, spacing and sphere_radius, positions computed with the engine's operation
   order; the particle as the last atom with its start velocity) and input script (the same
   dt, start gap, aim, particle, materials, contact law, wear law and stop rule, see
   `input_script` below), and runs `lmp` on it;
4. prints wear volume (normal and scratch parts), COR and rebound angle from both, their
   relative differences, the wall time of each and the ratio LAMMPS/wearsim, and a one-line
   summary.

The LAMMPS model is the paper's method (Capozza et al. 2022): pair granular
`hertz/material ... tangential mindlin` without damping (an explicit 1-2 coefficient with
E12 = E, nu12 = nu gives E* = E/(2(1-nu^2)) and G* = G/(2(2-nu)), a particle of the surface's
material; other particle materials are mapped to the E12, nu12 that give the scene's E* and
G*); velocity Verlet with `fix nve/sphere` on the particle; wear through per-atom variables
(cached each step with `fix ave/atom 1 1 1`) and `fix move` with a per-atom velocity variable
vz = -dz_i/dt, so the increments decided at the end of step n move the spheres during step
n+1. The wear variables and fix move act on a static block of spheres around the impact
(`--zone auto`, the default), sized from a second wearsim run that records the trajectory:
the union of the discs that the particle can reach on the sphere layer, plus one lattice
spacing. A guard (`fix halt`, every step) aborts LAMMPS if any sphere outside the block ever
carries a contact force; the tool then reruns LAMMPS with the variables over every sphere, as
the paper did (`--zone full` asks for that directly). Outside the block nothing can move, so
the block only saves LAMMPS time; it does not change a result.

Exit status: 0 when every relative difference (wear volume and its parts, COR, rebound angle)
is below --tol (1 %; a wear volume below 1e-15 m * a_s on both sides counts as zero and is
compared absolute); 1 when one is not; 2 on an error (bad scene, wearsim or lmp failed, a
[scratch] scene). SI units throughout; the table prints volumes in m^3.
"""
import argparse
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HISTORY_OFF = 2 ** 31 - 1        # run.history_every for the timed run: first and last sample only
VOLUME_ZERO_DEPTH = 1e-15       # a wear volume below a_s * 1 fm counts as zero (compared absolute)


class Fail(Exception):
    """An error that ends the comparison with exit status 2 and a one-paragraph message."""


def say(msg=""):
    print(msg, flush=True)


def show_cmd(cmd):
    say("  $ " + " ".join(_quote(c) for c in cmd))


def _quote(s):
    return s if re.fullmatch(r"[A-Za-z0-9_./=:,+-]+", s) else "'" + s.replace("'", "'\\''") + "'"


def tail(path, n=30):
    try:
        with open(path, errors="replace") as f:
            lines = f.readlines()
    except OSError:
        return "(no %s)" % path
    return "".join(lines[-n:])


# ---------------------------------------------------------------------------------------
# set-up: which scene, which programs
# ---------------------------------------------------------------------------------------

def check_impact_scene(scene_path, sets):
    """Refuse a scratch scene before anything runs (the comparison is for impacts only)."""
    if not os.path.isfile(scene_path):
        raise Fail("scene file %s not found" % scene_path)
    tables = set()
    try:
        import tomllib
        with open(scene_path, "rb") as f:
            tables = set(tomllib.load(f).keys())
    except ImportError:                                  # Python < 3.11: look for headers
        with open(scene_path) as f:
            tables = set(re.findall(r"^\s*\[\s*([A-Za-z_]+)", f.read(), re.M))
    except Exception as e:                               # wearsim will say what is wrong
        say("note: could not pre-read %s (%s); wearsim checks it" % (scene_path, e))
    if "scratch" in tables or "indentation" in tables:
        raise Fail("%s is a scratch scene ([scratch] table): compare.py compares impacts only "
                   "(the LAMMPS scratch protocol is not generated)" % scene_path)
    for s in sets:
        if s.split("=", 1)[0].strip().split(".")[0] in ("scratch", "indentation"):
            raise Fail("--set %s: compare.py compares impacts only" % s)


def ensure_lmp(lmp):
    found = shutil.which(lmp)
    if found:
        return found
    if lmp != "lmp":
        raise Fail("LAMMPS binary %s not found (leave out --lmp to let compare.py install the "
                   "Debian package lammps)" % lmp)
    say("LAMMPS (lmp) is not installed: installing the Debian package lammps with apt-get")
    if os.geteuid() == 0:
        pre = []
    elif shutil.which("sudo"):
        pre = ["sudo"]
    else:
        raise Fail("lmp is missing and installing it needs root: run `apt-get install -y lammps` "
                   "as root, or pass --lmp PATH")
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    install = pre + ["apt-get", "install", "-y", "lammps"]
    show_cmd(install)
    r = subprocess.run(install, env=env)
    if r.returncode != 0:
        say("apt-get install failed; refreshing the package lists and trying again")
        show_cmd(pre + ["apt-get", "update"])
        subprocess.run(pre + ["apt-get", "update"], env=env)
        show_cmd(install)
        r = subprocess.run(install, env=env)
    found = shutil.which("lmp")
    if r.returncode != 0 or not found:
        raise Fail("could not install LAMMPS (apt-get install -y lammps, exit status %d); "
                   "install it by hand or pass --lmp PATH" % r.returncode)
    say("installed %s" % found)
    return found


def pin_prefix(core):
    if core < 0:
        return []
    if shutil.which("taskset"):
        return ["taskset", "-c", str(core)]
    say("note: taskset not found: the runs are not pinned to one core")
    return []


# ---------------------------------------------------------------------------------------
# wearsim
# ---------------------------------------------------------------------------------------

def run_wearsim(wearsim, scene_path, sets, out_dir, history_every, pin, verbose=True):
    cmd = pin + [wearsim, "run", scene_path]
    for s in sets:
        cmd += ["--set", s]
    if history_every is not None:
        cmd += ["--set", "run.history_every=%d" % history_every]
    cmd += ["--out", out_dir]
    if verbose:
        show_cmd(cmd)
    t0 = time.perf_counter()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise Fail("wearsim failed (exit status %d):\n%s%s" % (r.returncode, r.stdout[-2000:],
                                                               r.stderr[-2000:]))
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    if "cor" not in summary or "impact" not in summary.get("scene", {}):
        raise Fail("%s did not run as an impact (no cor in summary.json): compare.py compares "
                   "impacts only" % scene_path)
    return summary, wall


def read_history_xyz(path):
    with open(path) as f:
        head = f.readline().strip().split(",")
        ix, iy, iz = head.index("x"), head.index("y"), head.index("z")
        rows = []
        for line in f:
            v = line.split(",")
            if len(v) == len(head):
                rows.append((float(v[ix]), float(v[iy]), float(v[iz])))
    return rows


# ---------------------------------------------------------------------------------------
# the scene as LAMMPS sees it
# ---------------------------------------------------------------------------------------

class Setup:
    """Everything the LAMMPS files need, derived from summary.json's scene (SI)."""

    def __init__(self, summary):
        sc = summary["scene"]
        s, p, im, run = sc["surface"], sc["projectile"], sc["impact"], sc["run"]
        self.rs = float(s["sphere_radius"])
        self.d = float(s["spacing"])
        if "rows" not in s or "columns" not in s:
            sys.exit("compare.py: LAMMPS needs a finite patch; give the scene surface.rows and "
                     "surface.columns (the unbounded lattice gives the same numbers as a patch "
                     "that holds the crater)")
        self.rows = int(s["rows"])
        self.columns = int(s["columns"])
        self.H = float(s["hardness"])
        self.E = float(s["youngs_modulus"])
        self.nu = float(s["poisson_ratio"])
        self.mu = float(s["friction"])
        self.mua = float(s["shear_hardness_ratio"])
        self.Rp = float(p["radius"])
        self.rho = float(p["density"])
        self.rigid = p.get("youngs_modulus") == "rigid"
        self.Ep = math.inf if self.rigid else float(p.get("youngs_modulus", self.E))
        self.nup = float(p.get("poisson_ratio", self.nu))
        self.V = float(im["speed"])
        self.theta = float(im["angle"])
        self.aim = [float(a) for a in im.get("aim", [0.0, 0.0])]
        self.dt = float(summary["dt"])                 # the step used (also for dt = "auto")
        self.gap = float(run["start_gap"])
        self.max_steps = int(run["max_steps"])
        self.tangential = sc.get("contact", {}).get("tangential", "mindlin")
        flow_rule = sc.get("wear", {}).get("flow_rule", "paper")
        if flow_rule != "paper":
            raise Fail("wear.flow_rule = %s: the LAMMPS input implements the paper's flow rule "
                       "only" % flow_rule)
        if self.tangential not in ("mindlin", "none"):
            raise Fail("contact.tangential = %s: no LAMMPS counterpart written" % self.tangential)
        self.r = self.Rp + self.rs                     # contact distance R_p + r_s
        self.a_s = math.sqrt(3.0) / 2.0 * self.d * self.d
        self.mass = self.rho * 4.0 / 3.0 * math.pi * self.Rp ** 3
        # start state, as the engine sets it (docs/model.md section 4)
        normal = abs(self.theta - math.pi / 2) < 1e-12
        cot = 0.0 if normal else math.cos(self.theta) / math.sin(self.theta)
        self.x0 = (self.aim[0] - self.gap * cot, self.aim[1], self.r + self.gap)
        self.v0 = (0.0 if normal else self.V * math.cos(self.theta), 0.0,
                   -self.V * math.sin(self.theta))
        self.E12, self.nu12 = self.pair_material()

    def lattice(self):
        """docs/model.md section 1, in the engine's operation order (bit-identical positions)."""
        nx, ny, d = self.rows, self.columns, self.d
        pitch = d * math.sqrt(3.0) / 2.0
        pos = []
        for i in range(nx):
            ri = i - nx // 2
            shift = d / 2.0 if ri % 2 != 0 else 0.0
            for j in range(ny):
                pos.append((ri * pitch, (j - ny // 2) * d + shift))
        return pos

    def pair_material(self):
        """E12, nu12 of the explicit 1-2 `hertz/material` coefficient.

        For an explicitly set pair this LAMMPS (29 Sep 2021) uses
          normal coefficient 4/3 E12/(2(1-nu12^2)),  Mindlin k_t = 8 E12/(4(2-nu12)(1+nu12)) a,
        i.e. it mixes the pair's one material with itself. The scene's E*, G* (docs/model.md
        section 2) follow from E12 = E, nu12 = nu when the particle has the surface's material;
        otherwise E* = E12/(2(1-nu12^2)) and G* = E12/(4(2-nu12)(1+nu12)) are solved for
        nu12 = (4 G* - E*)/(2 G* - E*), E12 = 2 (1 - nu12^2) E*.
        """
        if not self.rigid and self.Ep == self.E and self.nup == self.nu:
            return self.E, self.nu
        G = lambda e, n: e / (2.0 * (1.0 + n))
        pe = 0.0 if self.rigid else (1.0 - self.nup ** 2) / self.Ep
        pg = 0.0 if self.rigid else (2.0 - self.nup) / G(self.Ep, self.nup)
        Es = 1.0 / ((1.0 - self.nu ** 2) / self.E + pe)
        Gs = 1.0 / ((2.0 - self.nu) / G(self.E, self.nu) + pg)
        nu12 = (4.0 * Gs - Es) / (2.0 * Gs - Es)
        E12 = 2.0 * (1.0 - nu12 ** 2) * Es
        if not (0.0 <= nu12 <= 0.5):
            raise Fail("the particle's material gives E* = %.6g Pa, G* = %.6g Pa, which one "
                       "LAMMPS hertz/material pair coefficient cannot represent (it needs "
                       "nu12 = %.4f, outside [0, 0.5])" % (Es, Gs, nu12))
        return E12, nu12

    def zone_from_trajectory(self, xyz, history_every):
        """Block [x0, x1] x [y0, y1] holding every sphere the particle can touch.

        A sphere that never moved has z = 0, so it touches the particle at (xp, yp, zp) only
        if its centre is within rho = sqrt(r^2 - zp^2) of (xp, yp) horizontally; the union of
        these discs over the run, padded by one spacing (and by the distance flown between
        history samples), contains every contacted sphere. The LAMMPS guard checks it.
        """
        pad = self.d + 2.0 * self.V * self.dt * history_every
        box = None
        for (x, y, z) in xyz:
            zz = max(z, 0.0)
            if zz >= self.r:
                continue
            rho = math.sqrt(self.r * self.r - zz * zz)
            b = (x - rho, x + rho, y - rho, y + rho)
            box = b if box is None else (min(box[0], b[0]), max(box[1], b[1]),
                                         min(box[2], b[2]), max(box[3], b[3]))
        if box is None:                                # never came near: a block at the aim
            box = (self.aim[0], self.aim[0], self.aim[1], self.aim[1])
        return (box[0] - pad, box[1] + pad, box[2] - pad, box[3] + pad)

    def box(self, steps):
        """Simulation box (fixed boundaries): the patch, and everywhere the particle's centre
        can be within the run (speed never exceeds V), with margin."""
        pos = self.lattice()
        xs = [p[0] for p in pos]
        ys = [p[1] for p in pos]
        reach = self.V * self.dt * (2 * steps + 1000) + self.r
        m = 2.0 * self.d
        return (min(min(xs), self.x0[0] - reach) - m, max(max(xs), self.x0[0] + reach) + m,
                min(min(ys), self.x0[1] - reach) - m, max(max(ys), self.x0[1] + reach) + m,
                -2.0 * (self.rs + self.Rp) - m, self.r + self.gap + self.Rp + m)


def g(v):
    """A float as LAMMPS reads it back exactly."""
    return "%.17g" % v


def write_data_file(path, st, box):
    pos = st.lattice()
    n = len(pos)
    with open(path, "w") as f:
        f.write("wearsim compare.py: %d x %d lattice (r_s %s m, d %s m) and the particle\n\n"
                % (st.rows, st.columns, g(st.rs), g(st.d)))
        f.write("%d atoms\n2 atom types\n\n" % (n + 1))
        f.write("%s %s xlo xhi\n%s %s ylo yhi\n%s %s zlo zhi\n\n" % tuple(g(b) for b in box))
        f.write("Atoms # sphere\n\n")
        # atom-ID type diameter density x y z. The surface spheres' density does not enter:
        # they move only by fix move and the contact has no damping.
        for k, (x, y) in enumerate(pos):
            f.write("%d 1 %s 7800 %s %s 0\n" % (k + 1, g(2 * st.rs), g(x), g(y)))
        f.write("%d 2 %s %s %s %s %s\n" % (n + 1, g(2 * st.Rp), g(st.rho), g(st.x0[0]),
                                           g(st.x0[1]), g(st.x0[2])))
        f.write("\nVelocities\n\n")
        for k in range(n):
            f.write("%d 0 0 0 0 0 0\n" % (k + 1))
        f.write("%d %s %s %s 0 0 0\n" % (n + 1, g(st.v0[0]), g(st.v0[1]), g(st.v0[2])))
    return n


def input_script(st, n_surface, zone, max_run):
    """The LAMMPS input for the impact. `zone` is None (every sphere) or (x0, x1, y0, y1)."""
    P = n_surface + 1
    if st.tangential == "mindlin":
        tang = "tangential mindlin NULL 0.0 %s" % g(st.mu)
    else:
        tang = "tangential linear_nohistory 0.0 0.0"
    if zone is None:
        zone_cmds = "group zone type 1                       # wear variables on every sphere"
    else:
        zone_cmds = ("region zoneR block %s %s %s %s %s %s units box\n"
                     "group zin region zoneR\n"
                     "group zone intersect zin surf             # wear variables on this block\n"
                     "group outer subtract surf zone" % (g(zone[0]), g(zone[1]), g(zone[2]),
                                                         g(zone[3]), g(-st.rs), g(st.rs)))
    guard = "" if zone is None else """
# Guard: a contact force on any sphere outside the block stops LAMMPS with an error (then
# compare.py reruns with every sphere). Checked every step.
compute outf outer reduce sumsq fx fy fz
variable nout equal c_outf[1]+c_outf[2]+c_outf[3]
fix guard all halt 1 v_nout > 0.0 error hard message yes
"""
    return f"""# Generated by wearsim bench/lammps/compare.py: one impact, the wear model of docs/model.md
# (Capozza et al. 2022) done the paper's way. SI units. Do not edit; rerun compare.py.
units        si
atom_style   sphere
atom_modify  map array
dimension    3
boundary     f f f
newton       on
comm_modify  vel yes
read_data    surface.data                # {n_surface} spheres (type 1) + particle (type 2, ID {P})

group surf     type 1
group particle type 2
{zone_cmds}

# Contact (docs/model.md section 2): Hertz, no damping, Mindlin with history, Coulomb mu.
# The 1-2 pair is set explicitly (this LAMMPS does not mix hertz/material + mindlin):
# E12, nu12 give E* = {g(st.E12 / (2 * (1 - st.nu12 ** 2)))} Pa.
pair_style   granular
pair_coeff   1 1 hertz/material {g(st.E)} 0.0 {g(st.nu)} {tang}
pair_coeff   2 2 hertz/material {g(st.E12)} 0.0 {g(st.nu12)} {tang}
pair_coeff   1 2 hertz/material {g(st.E12)} 0.0 {g(st.nu12)} {tang}
neigh_modify exclude type 1 1            # surface spheres never interact
neighbor     {g(0.8 * st.rs)} multi
neigh_modify delay 0 every 1 check yes
timestep     {g(st.dt)}

# Particle state (equal-style, by atom ID)
variable xp  equal x[{P}]
variable yp  equal y[{P}]
variable zp  equal z[{P}]
variable vxp equal vx[{P}]
variable vyp equal vy[{P}]
variable vzp equal vz[{P}]
variable vh  equal sqrt(v_vxp^2+v_vyp^2)
variable dzv equal (v_vzp<0)*(-v_vzp)*dt   # Eq. 4: |V_z| dt while the particle moves down
variable dxh equal v_vh*dt                 # dx = |V_h| dt

# Wear (docs/model.md section 3, Eqs. 4-9), from this step's forces, positions and full-step
# velocity, at the end of the step. Each stage is cached with fix ave/atom 1 1 1 (one sample:
# the value itself) because LAMMPS re-evaluates nested atom-style variables on every use.
#  stage 1: gap g = z_p - z_i (= r - h_i), F_z,i (down), F_x,i (along the particle's V_h)
variable gi  atom (v_zp-z)+((v_zp-z)<1e-12)*1e-12
variable fzi atom -fz
variable fxi atom (fx*v_vxp+fy*v_vyp)/(v_vh+(v_vh==0))
fix W1 zone ave/atom 1 1 1 v_gi v_fzi v_fxi
#  stage 2: effective area a_i = a_s r/g (Eq. A.1), depth h_i = r - g (>= 0)
variable ai  atom {g(st.a_s)}*{g(st.r)}/f_W1[1]
variable hi  atom ({g(st.r)}-f_W1[1])*(({g(st.r)}-f_W1[1])>0)
fix W2 zone ave/atom 1 1 1 v_ai v_hi
#  stage 3: dz iV (Eqs. 4, 7) and dz_x iL (Eqs. 5, 8), Eq. 5 as S/(sqrt(g^2+S)+g),
#           S = 2 sqrt(h(2r-h)) dx (the same number as h-r+sqrt((r-h)^2+S), without cancellation)
variable dni atom v_dzv*(f_W1[2]>f_W2[1]*{g(st.H)})
variable sxi atom 2*sqrt(f_W2[2]*(2*{g(st.r)}-f_W2[2]))*v_dxh
variable dsi atom (f_W1[3]>f_W2[1]*{g(st.mua * st.H)})*v_sxi/(sqrt(f_W1[1]^2+v_sxi)+f_W1[1])
fix W3 zone ave/atom 1 1 1 v_dni v_dsi
#  Eq. 9: the sphere moves down by dz iV + dz_x iL during the next step: fix move with the
#  velocity -dz/dt (x, y velocities 0: a NULL/NULL component would be force-integrated)
variable vzs  atom -(f_W3[1]+f_W3[2])/dt
variable zero equal 0.0
fix wear  zone move variable NULL NULL NULL v_zero v_zero v_vzs units box
fix integ particle nve/sphere            # velocity Verlet, with rotation

# Normal and scratch parts of the wear (sums of this step's increments) and the particle height
compute split zone reduce sum f_W3[1] f_W3[2]
fix steps all ave/time 1 1 1 c_split[1] c_split[2] v_zp file steps.dat format ' %.17g'
{guard}
# Stop (docs/model.md section 4): the particle has left all contacts and moves away from the surface
variable incont equal (fx[{P}]^2+fy[{P}]^2+fz[{P}]^2)>0
variable done   equal (v_vzp>0)*(v_incont==0)
fix stop all halt 1 v_done > 0.5 error continue message yes

thermo       1000
thermo_style custom step v_xp v_zp v_vxp v_vzp v_incont cpu
thermo_modify norm no lost error
run          {max_run}

write_dump zone custom final_surface.dump id x y z modify format float %.17g
write_dump particle custom final_particle.dump id x y z vx vy vz omegax omegay omegaz modify format float %.17g
"""


# ---------------------------------------------------------------------------------------
# LAMMPS run and its results
# ---------------------------------------------------------------------------------------

def run_lmp(lmp, work, pin):
    cmd = pin + [lmp, "-in", "in.impact", "-log", "log.lammps", "-screen", "none",
                 "-echo", "none", "-nocite"]
    env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    for f in ("log.lammps", "steps.dat", "final_surface.dump", "final_particle.dump"):
        if os.path.exists(os.path.join(work, f)):
            os.remove(os.path.join(work, f))
    show_cmd(cmd)
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - t0
    log = os.path.join(work, "log.lammps")
    text = open(log, errors="replace").read() if os.path.exists(log) else ""
    return r, wall, text


def read_dump(path):
    with open(path) as f:
        lines = f.read().splitlines()
    step = int(lines[lines.index("ITEM: TIMESTEP") + 1])
    k = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    rows = [dict(zip(cols, map(float, l.split()))) for l in lines[k + 1:] if l.strip()]
    return step, rows


def lammps_results(work, st, log):
    step, surf = read_dump(os.path.join(work, "final_surface.dump"))
    _, part = read_dump(os.path.join(work, "final_particle.dump"))
    p = part[0]
    wn = ws = 0.0
    zmin = math.inf
    seen = set()
    with open(os.path.join(work, "steps.dat")) as f:
        for line in f:
            if line.startswith("#"):
                continue
            v = line.split()
            if len(v) != 4 or int(v[0]) in seen:
                continue
            seen.add(int(v[0]))
            wn += float(v[1])
            ws += float(v[2])
            if int(v[0]) > 0:
                zmin = min(zmin, float(v[3]))
    vx, vy, vz = p["vx"], p["vy"], p["vz"]
    theta_r = math.degrees(math.atan2(vz, math.hypot(vx, vy)))
    loops = [(float(m.group(1)), int(m.group(2)))
             for m in re.finditer(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", log)]
    parts = {}
    for name in ("Pair", "Neigh", "Modify", "Output", "Other"):
        m = re.search(r"^%s\s*\|.*\|\s*([0-9.]+)\s*$" % name, log, re.M)
        if m:
            parts[name] = float(m.group(1))
    return dict(
        wear_volume=st.a_s * sum(-row["z"] for row in surf),
        wear_volume_normal=st.a_s * wn,
        wear_volume_scratch=st.a_s * ws,
        cor=math.sqrt(vx * vx + vy * vy + vz * vz) / st.V,
        rebound_angle_deg=theta_r,
        deviation_angle_deg=theta_r - math.degrees(st.theta),
        max_depth=st.r - zmin,
        crater_depth=max([0.0] + [-row["z"] for row in surf]),
        steps=step,
        loop_time=sum(t for t, _ in loops),
        loop_breakdown_percent=parts,
        zone_spheres=len(surf),
    )


def lammps_run(lmp, work, st, n_surface, zone, max_run, pin):
    with open(os.path.join(work, "in.impact"), "w") as f:
        f.write(input_script(st, n_surface, zone, max_run))
    r, wall, log = run_lmp(lmp, work, pin)
    if r.returncode != 0 or "ERROR" in log:
        if "fix-id guard" in log:                     # contact outside the block
            os.replace(os.path.join(work, "log.lammps"), os.path.join(work, "log_guard.lammps"))
            return None, wall
        raise Fail("lmp failed (exit status %d). Tail of %s/log.lammps:\n%s%s" % (
            r.returncode, work, tail(os.path.join(work, "log.lammps")),
            ("\nlmp output:\n" + r.stdout[-2000:]) if r.stdout.strip() else ""))
    for f in ("final_surface.dump", "final_particle.dump", "steps.dat"):
        if not os.path.exists(os.path.join(work, f)):
            raise Fail("lmp ran but wrote no %s. Tail of the log:\n%s" % (
                f, tail(os.path.join(work, "log.lammps"))))
    if "fix-id stop" not in log:
        raise Fail("LAMMPS did not finish the impact within %d steps (the particle had not left "
                   "the surface). Tail of the log:\n%s" % (max_run,
                                                           tail(os.path.join(work, "log.lammps"))))
    res = lammps_results(work, st, log)
    res["process_wall_time"] = wall
    return res, wall


# ---------------------------------------------------------------------------------------
# comparison
# ---------------------------------------------------------------------------------------

ROWS = [  # key, label, unit, kind ("vol": zero floor applies, "rel", "abs": info only)
    ("wear_volume", "wear volume", "m^3", "vol"),
    ("wear_volume_normal", "  normal part", "m^3", "vol"),
    ("wear_volume_scratch", "  scratch part", "m^3", "vol"),
    ("cor", "COR", "", "rel"),
    ("rebound_angle_deg", "rebound angle", "deg", "rel"),
    ("deviation_angle_deg", "deviation angle (info)", "deg", "abs"),
    ("max_depth", "max depth (info)", "m", "info"),
    ("crater_depth", "crater depth (info)", "m", "info"),
    ("steps", "steps (info)", "", "info"),
]


def difference(a, b, kind, vol_zero):
    """(text, value compared with the tolerance or None)."""
    if kind == "abs":
        return "%+.2e abs" % (b - a), None
    if kind == "vol" and abs(a) <= vol_zero and abs(b) <= vol_zero:
        return "%.1e abs" % abs(b - a), 0.0      # both zero: compared absolute, passes
    den = max(abs(a), abs(b))
    rel = 0.0 if den == 0 else abs(b - a) / den
    return "%.2e" % rel, (rel if kind != "info" else None)


def fmt(v):
    return str(v) if isinstance(v, int) else "%.10g" % v


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="Run one impact scene through wearsim and through LAMMPS (the paper's "
                    "tool) on one core and compare wear volume, COR, rebound angle and wall "
                    "time.",
        epilog="Exit status: 0 all relative differences below --tol, 1 not, 2 error.")
    ap.add_argument("scene", help="an impact scene file (TOML)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a scene key, as for `wearsim run` (repeatable)")
    ap.add_argument("--wearsim", default=os.path.join(REPO, "build", "bin", "wearsim"),
                    help="the wearsim binary (default: build/bin/wearsim of this repository)")
    ap.add_argument("--lmp", default="lmp", help="the LAMMPS binary (default: lmp; installed "
                    "with apt-get when missing)")
    ap.add_argument("--keep", metavar="DIR", help="work in DIR and keep every file (data file, "
                    "input script, logs, wearsim output, compare.json)")
    ap.add_argument("--zone", choices=("auto", "full"), default="auto",
                    help="auto: wear variables on a guarded block around the impact (default); "
                         "full: on every sphere, as the paper did (slower, same results)")
    ap.add_argument("--repeat", type=int, default=1, metavar="N",
                    help="time each program N times and report the median wall time (1)")
    ap.add_argument("--tol", type=float, default=0.01, help="relative tolerance (0.01)")
    ap.add_argument("--core", type=int, default=0,
                    help="core to pin both programs to with taskset (0; -1: no pinning)")
    a = ap.parse_args(argv)
    try:
        return compare(a)
    except Fail as e:
        print("compare.py: error: %s" % e, file=sys.stderr, flush=True)
        return 2


def compare(a):
    if a.repeat < 1:
        raise Fail("--repeat must be at least 1")
    check_impact_scene(a.scene, a.set)
    wearsim = shutil.which(a.wearsim) or (a.wearsim if os.access(a.wearsim, os.X_OK) else None)
    if not wearsim:
        raise Fail("wearsim binary %s not found: build it (bash tools/build.sh) or pass "
                   "--wearsim PATH" % a.wearsim)
    wearsim = os.path.abspath(wearsim)
    lmp = ensure_lmp(a.lmp)
    pin = pin_prefix(a.core)

    if a.keep:
        work = os.path.abspath(a.keep)
        os.makedirs(work, exist_ok=True)
        cleanup = None
    else:
        work = cleanup = tempfile.mkdtemp(prefix="wearsim_lammps_")
    try:
        result = _compare(a, wearsim, lmp, pin, work)
    except Fail as e:
        if cleanup:                                    # keep the files of a failed comparison
            raise Fail("%s\n(files kept in %s)" % (e, work)) from None
        raise
    if cleanup:
        shutil.rmtree(cleanup, ignore_errors=True)
    return result


def _compare(a, wearsim, lmp, pin, work):
    scene_name = os.path.basename(a.scene)
    say("compare.py: %s%s" % (a.scene, "".join(" --set " + s for s in a.set)))
    say("work directory: %s%s" % (work, "" if a.keep else " (temporary; --keep DIR keeps it)"))

    # 1. wearsim: the timed run (no per-step history) and, for the block, a trajectory run
    say("wearsim, timed run (no per-step history):")
    ws_dir = os.path.join(work, "wearsim")
    ws, ws_walls, ws_proc = None, [], []
    for k in range(a.repeat):
        summary, proc = run_wearsim(wearsim, a.scene, a.set, ws_dir, HISTORY_OFF, pin, k == 0)
        ws = ws or summary
        ws_walls.append(float(summary["wall_time"]))
        ws_proc.append(proc)
    st = Setup(ws)
    zone = None
    if a.zone == "auto":
        say("wearsim, trajectory run (per-step history, to size the LAMMPS wear block):")
        tr_dir = os.path.join(work, "wearsim_trajectory")
        run_wearsim(wearsim, a.scene, a.set, tr_dir, 1, pin)
        zone = st.zone_from_trajectory(read_history_xyz(os.path.join(tr_dir, "history.csv")), 1)

    # 2. LAMMPS files
    lw = os.path.join(work, "lammps")
    os.makedirs(lw, exist_ok=True)
    box = st.box(int(ws["steps"]))
    n_surface = write_data_file(os.path.join(lw, "surface.data"), st, box)
    max_run = min(st.max_steps, 2 * int(ws["steps"]) + 10000)
    say("LAMMPS (%s), %s:" % (lmp, "wear block x [%.4g, %.4g] mm, y [%.4g, %.4g] mm, guarded"
                              % tuple(1e3 * z for z in zone) if zone else "every sphere"))
    lm, lm_proc = None, []
    for k in range(a.repeat):
        res, proc = lammps_run(lmp, lw, st, n_surface, zone, max_run, pin)
        if res is None:
            say("  the guard fired: a sphere outside the block was touched; rerunning LAMMPS "
                "with the wear variables on every sphere")
            zone = None
            res, proc = lammps_run(lmp, lw, st, n_surface, zone, max_run, pin)
        if lm is None:
            lm = res
            lm["loop_times"] = []
        lm["loop_times"].append(res["loop_time"])
        lm_proc.append(proc)

    # 3. table
    vol_zero = VOLUME_ZERO_DEPTH * st.a_s
    say()
    say("%s: R_p %.4g mm, rho %.4g kg/m^3, V %.4g m/s, theta %.4g deg, H %.4g GPa, mu_a %.3g, "
        "dt %.4g s, %d x %d spheres" % (scene_name, 1e3 * st.Rp, st.rho, st.V,
                                        math.degrees(st.theta), st.H / 1e9, st.mua, st.dt,
                                        st.rows, st.columns))
    head = "%-24s %-4s %20s %20s %14s" % ("quantity", "unit", "wearsim", "LAMMPS", "rel. diff")
    say(head)
    say("-" * len(head))
    worst, worst_key, fails = 0.0, "", []
    table = []
    for key, label, unit, kind in ROWS:
        wv, lv = ws[key], lm[key]
        if key == "steps":
            wv, lv = int(wv), int(lv)
        text, rel = difference(float(wv), float(lv), kind, vol_zero)
        table.append(dict(quantity=key, wearsim=wv, lammps=lv, difference=text))
        if rel is not None:
            if rel >= worst:
                worst, worst_key = rel, key
            if rel >= a.tol:
                fails.append(key)
        say("%-24s %-4s %20s %20s %14s" % (label, unit, fmt(wv), fmt(lv), text))
    t_ws = statistics.median(ws_walls)
    t_lm = statistics.median(lm["loop_times"])
    p_ws, p_lm = statistics.median(ws_proc), statistics.median(lm_proc)
    steps = int(ws["steps"])
    say("-" * len(head))
    say("%-24s %-4s %20.6g %20.6g %14s" % ("wall time, impact loop", "s", t_ws, t_lm,
                                           "ratio %.4g" % (t_lm / t_ws if t_ws > 0 else math.inf)))
    say("%-24s %-4s %20.6g %20.6g %14s" % ("  per step", "s", t_ws / steps,
                                           t_lm / int(lm["steps"]), ""))
    say("%-24s %-4s %20.6g %20.6g %14s" % ("wall time, whole process", "s", p_ws, p_lm,
                                           "ratio %.4g" % (p_lm / p_ws)))
    bd = lm["loop_breakdown_percent"]
    say("LAMMPS: %s, %d spheres carry the wear variables; loop time %s"
        % ("block" if zone else "every sphere", lm["zone_spheres"],
           ", ".join("%s %.1f %%" % (k, v) for k, v in bd.items()) or "(no breakdown)"))
    if a.repeat > 1:
        say("timings: median of %d runs (wearsim %s s; LAMMPS %s s); fastest runs: ratio %.4g"
            % (a.repeat, " ".join("%.4g" % t for t in ws_walls),
               " ".join("%.4g" % t for t in lm["loop_times"]),
               min(lm["loop_times"]) / min(ws_walls)))
    verdict = "PASS" if not fails else "FAIL"
    with open(os.path.join(work, "compare.json"), "w") as f:
        json.dump(dict(scene=a.scene, sets=a.set, wearsim=ws, lammps=lm, table=table,
                       wall_time=dict(wearsim_loop=t_ws, lammps_loop=t_lm, wearsim_process=p_ws,
                                      lammps_process=p_lm, ratio_loop=t_lm / t_ws),
                       zone=zone, tolerance=a.tol, verdict=verdict), f, indent=1)
    say("%s %s: max rel. diff %.2e (%s)%s; wall LAMMPS %.3g s / wearsim %.3g s = %.0fx" % (
        verdict, scene_name + "".join(" " + s for s in a.set), worst, worst_key,
        "" if not fails else ", above %g in %s" % (a.tol, ", ".join(fails)), t_lm, t_ws,
        t_lm / t_ws))
    return 0 if not fails else 1


if __name__ == "__main__":
    sys.exit(main())
