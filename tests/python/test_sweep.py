"""wearsim.sweep against `wearsim sweep`: row for row, resumable across the two, Ctrl-C, the GIL
released while it runs, scenes from dicts, failed cases."""
import os
import signal
import subprocess
import sys
import threading
import time
import warnings

import numpy as np
import pytest

import wearsim
from conftest import FIG4, FIG5, TINY, cli, read_csv

VARY = {"impact.angle": "30,60,90 deg", "surface.shear_hardness_ratio": "0.25,0.1"}
CLI_VARY = ["--vary", "impact.angle=30,60,90 deg", "--vary", "surface.shear_hardness_ratio=0.25,0.1"]


def rows_without_wall_time(path):
    columns, rows = read_csv(path)
    w = columns.index("wall_time")
    return columns, [r[:w] + r[w + 1:] for r in rows]


def head(path):
    with open(path) as f:
        return [l for l in f if l.startswith("#")]


def assert_table_is_the_csv(table, path):
    """Every field of the table is the CSV's, read exactly: ints, doubles (bits), text."""
    columns, rows = read_csv(path)
    assert list(table.dtype.names) == columns and len(table) == len(rows)
    for k, name in enumerate(columns):
        col = table[name]
        for row, value in zip(rows, col):
            if col.dtype == np.int64:
                assert value == int(row[k]), name
            elif col.dtype == np.float64:
                x = float(row[k]) if row[k] else float("nan")
                assert np.float64(x).tobytes() == value.tobytes(), (name, row[k], value)
            else:
                assert value == row[k], name


def test_a_sweep_equals_the_command_lines_row_for_row(work):
    cli_dir, py_dir = os.path.join(work, "cli"), os.path.join(work, "py")
    cli("sweep", FIG5, *CLI_VARY, "--aims", "2", "--set", "impact.speed=40",
        "--quiet", "--out", cli_dir)
    scene = wearsim.load_scene(FIG5)
    table = wearsim.sweep(scene, vary=VARY, aims=2, set={"impact.speed": 40}, out=py_dir)
    for name in ("results.csv", "points.csv"):
        assert head(os.path.join(py_dir, name)) == head(os.path.join(cli_dir, name))
    assert rows_without_wall_time(os.path.join(py_dir, "results.csv")) == \
        rows_without_wall_time(os.path.join(cli_dir, "results.csv"))
    with open(os.path.join(py_dir, "points.csv")) as a, open(os.path.join(cli_dir, "points.csv")) as b:
        assert a.read() == b.read()
    # the table is results.csv, every number exactly (wall_time: the Python run's)
    assert_table_is_the_csv(table, os.path.join(py_dir, "results.csv"))
    assert table["case"].tolist() == list(range(12)) and (table["status"] == "ok").all()
    assert table["steps"].dtype == np.int64 and table["impact.angle"].dtype == np.float64
    # and a case is a run: case 7 (60 deg, 0.1, aim 1)
    c = table[7]
    r = wearsim.run(scene.set({"impact.speed": 40, "impact.angle": "60 deg",
                               "surface.shear_hardness_ratio": "0.1",
                               "impact.aim": [float(c["aim_x"]), float(c["aim_y"])]}))
    assert r.wear_volume == c["wear_volume"] and r.cor == c["cor"]
    assert r.energy_final.total == c["energy_final.total"]
    # points.csv and results.csv read back
    points = wearsim.read_sweep(py_dir, "points")
    assert len(points) == 6 and points["cases"].tolist() == [2] * 6
    assert np.isclose(points["wear_volume.mean"][3], table["wear_volume"][6:8].mean(), rtol=1e-15)
    assert_table_is_the_csv(wearsim.read_sweep(py_dir), os.path.join(py_dir, "results.csv"))


def test_python_and_the_command_line_resume_each_others_sweeps(work):
    d = os.path.join(work, "sweep")
    cli("sweep", FIG5, *CLI_VARY, "--aims", "2", "--quiet", "--out", d)
    with open(os.path.join(d, "results.csv")) as f:
        before = f.read()
    done = []
    table = wearsim.sweep(FIG5, vary=VARY, aims=2, out=d, progress=done.append)
    assert done == []  # nothing ran: every case was found finished
    with open(os.path.join(d, "results.csv")) as f:
        assert f.read() == before
    assert_table_is_the_csv(table, os.path.join(d, "results.csv"))
    # a half-finished Python sweep: the command line finishes it
    d2 = os.path.join(work, "half")
    lines = before.splitlines(keepends=True)
    os.makedirs(d2)
    with open(os.path.join(d2, "results.csv"), "w") as f:
        f.writelines(lines[:len(lines) - 5])
    out = cli("sweep", FIG5, *CLI_VARY, "--aims", "2", "--out", d2).stdout
    assert "5 run now, 7 from an earlier run" in out
    assert rows_without_wall_time(os.path.join(d2, "results.csv"))[1][:7] == \
        rows_without_wall_time(os.path.join(d, "results.csv"))[1][:7]
    # another sweep's directory is refused, with the command line's message
    with pytest.raises(wearsim.InputError) as e:
        wearsim.sweep(FIG5, vary={"impact.angle": "30,45 deg"}, aims=2, out=d)
    assert e.value.key == "--out" and "this sweep writes" in e.value.expected


def test_the_gil_is_released_while_a_sweep_runs():
    """A Python thread keeps counting while a one-thread sweep runs: with the GIL held for the
    whole call it could not count at all."""
    ticks, stop = [], threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        time.sleep(0.02)
        start = time.perf_counter()
        table = wearsim.sweep(FIG4, vary={"impact.speed": "20:100:1"}, aims=0, threads=1)
        end = time.perf_counter()
    finally:
        stop.set()
        t.join()
    assert len(table) == 81 and (table["status"] == "ok").all()
    during = [x for x in ticks if start < x < end]
    assert end - start > 0.05, "the sweep is too short to tell"
    # at most one tick per ms; a held GIL would leave at most one or two in the whole call
    assert len(during) > 0.25 * (end - start) / 0.001, (len(during), end - start)


INTERRUPTED = r"""
import json, sys
import wearsim
try:
    wearsim.sweep(sys.argv[1], vary={"impact.speed": "20:100:1"}, aims=0, threads=1, out=sys.argv[2])
    print(json.dumps({"complete": True}))
except wearsim.Interrupted as e:
    print(json.dumps({"done": e.done, "total": e.total, "out": e.out, "message": str(e)}))
"""


def test_ctrl_c_stops_a_sweep_cleanly_and_the_same_call_resumes(work):
    import json
    d = os.path.join(work, "sweep")
    proc = subprocess.Popen([sys.executable, "-c", INTERRUPTED, FIG4, d], stdout=subprocess.PIPE,
                            text=True)
    results = os.path.join(d, "results.csv")
    deadline = time.time() + 60
    while time.time() < deadline:
        if os.path.exists(results) and len(read_csv(results)[1]) >= 3:
            break
        time.sleep(0.005)
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 0, out
    report = json.loads(out)
    assert "complete" not in report, "the sweep ended before the signal"
    assert 3 <= report["done"] < report["total"] == 81 and report["out"] == d
    assert report["message"] == ("interrupted: %d of 81 cases done, kept in %s; call again to "
                                 "resume" % (report["done"], results))
    assert len(read_csv(results)[1]) == report["done"]
    assert not os.path.exists(os.path.join(d, "points.csv"))
    # the same call finishes it: every case once, as an uninterrupted sweep
    table = wearsim.sweep(FIG4, vary={"impact.speed": "20:100:1"}, aims=0, threads=1, out=d)
    assert table["case"].tolist() == list(range(81))
    whole = os.path.join(work, "whole")
    cli("sweep", FIG4, "--vary", "impact.speed=20:100:1", "--quiet", "--out", whole)
    assert rows_without_wall_time(results) == rows_without_wall_time(os.path.join(whole, "results.csv"))
    # Python's own Ctrl-C handler is back
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_sweep_of_a_dict_scene_keeps_its_scene_file(work):
    scene = wearsim.Scene.from_dict(wearsim.load_scene(TINY).to_dict())
    d = os.path.join(work, "sweep")
    table = wearsim.sweep(scene, vary={"impact.speed": [30, 40.5]}, aims=0, out=d)
    assert table["impact.speed"].tolist() == [30, 40.5]
    assert wearsim.load_scene(os.path.join(d, "scene.toml")) == scene
    # resumed by the same call; the file-based sweep of the same text is the same sweep
    again = wearsim.sweep(scene, vary={"impact.speed": [30, 40.5]}, aims=0, out=d)
    assert again["wear_volume"].tolist() == table["wear_volume"].tolist()
    with pytest.raises(wearsim.InputError) as e:
        wearsim.sweep(scene.set({"impact.speed": 50}), vary={"impact.angle": "30 deg"}, aims=0, out=d)
    assert e.value.key == "--out" and "another scene" in e.value.expected
    # in memory: nothing left behind
    t = wearsim.sweep(scene, vary={"impact.speed": "30,40.5"}, aims=0)
    assert t["wear_volume"].tolist() == table["wear_volume"].tolist()


def test_failed_cases_are_rows_with_their_error_and_all_failing_raises(work):
    table = wearsim.sweep(TINY, vary={"impact.speed": "30,-1"}, aims=0)
    assert table["status"][0] == "ok" and table["status"][1].startswith("error: impact.speed = -1")
    assert table["steps"].dtype == np.float64 and np.isnan(table["steps"][1])  # no value: NaN
    assert table["steps"][0] > 0
    with pytest.raises(wearsim.RunError) as e:
        wearsim.sweep(TINY, vary={"impact.speed": "-1,-2"}, aims=0)
    assert str(e.value).startswith("every case of the sweep failed; the first, case 0: error: ")
    with pytest.raises(wearsim.InputError) as e:
        wearsim.sweep(TINY, vary={"impact.angle": "15:90"}, aims=0)
    assert e.value.key == "--vary" and "it has 2 parts separated by ':', not 3" in e.value.expected


def test_a_sweep_as_a_dataframe_when_pandas_is_installed():
    pandas = pytest.importorskip("pandas")
    wearsim.table_type = "pandas"
    df = wearsim.sweep(TINY, vary={"impact.speed": "30,40"}, aims=2)
    assert isinstance(df, pandas.DataFrame) and len(df) == 4
    assert df.groupby("impact.speed")["wear_volume"].count().tolist() == [2, 2]


def test_a_sweep_of_clump_orientations_equals_the_command_lines(work):
    """orientations= is --orientations: the same cases, orientations and numbers."""
    cli_dir, py_dir = os.path.join(work, "cli"), os.path.join(work, "py")
    cli("sweep", FIG5, "--vary", "impact.angle=45,90 deg", "--aims", "2", "--orientations", "2",
        "--set", "projectile.shape=dimer", "--quiet", "--out", cli_dir)
    table = wearsim.sweep(wearsim.load_scene(FIG5), vary={"impact.angle": "45,90 deg"}, aims=2,
                          orientations=2, set={"projectile.shape": "dimer"}, out=py_dir)
    assert len(table) == 8 and (table["status"] == "ok").all()
    assert rows_without_wall_time(os.path.join(py_dir, "results.csv")) == \
        rows_without_wall_time(os.path.join(cli_dir, "results.csv"))
    with open(os.path.join(py_dir, "points.csv")) as a, open(os.path.join(cli_dir, "points.csv")) as b:
        assert a.read() == b.read()


def test_a_sweep_of_a_limit_scene_has_the_runs_limits(work):
    """surface.sphere_radius = "limit" in a sweep: wear_volume is each case's limit (as
    wearsim.run gives it), resolution.sphere_radius the finest rung's."""
    d = {
        "surface": {"sphere_radius": "limit", "hardness": "6.6 GPa", "youngs_modulus": "200 GPa",
                    "poisson_ratio": 0.3, "friction": 0.5, "shear_hardness_ratio": 0.25},
        "projectile": {"radius": "3 mm", "density": "2500 kg/m^3"},
        "impact.speed": "35 m/s", "impact.angle": "90 deg",
        "run": {"dt": "auto", "resolution_tolerance": 0.1},
    }
    scene = wearsim.Scene.from_dict(d)
    table = wearsim.sweep(scene, vary={"impact.angle": "45,90 deg"}, aims=0, threads=1)
    for k, angle in enumerate(("45 deg", "90 deg")):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # (an uncertainty above 10 %: under-resolved)
            r = wearsim.run(scene.set({"impact.angle": angle}))
        assert table["wear_volume"].tolist()[k] == r.resolution["limit"]["wear_volume"]
        assert table["resolution.sphere_radius"].tolist()[k] == r.resolution["sphere_radius"]
        assert table["resolution.estimated_error"].tolist()[k] == r.resolution["estimated_error"]
