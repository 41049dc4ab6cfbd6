"""wearsim.run against `wearsim run`: summary.json bit for bit (Fig. 4 and Fig. 5), the surface
and history arrays against surface.csv and history.csv, scenes, the observer, the version."""
import math
import os
import warnings

import numpy as np
import pytest

import wearsim
from conftest import CLI, FIG4, FIG5, SCENES, TINY, TINY_SCRATCH, cli, read_csv, read_json


def without_wall_time(d):
    return {k: v for k, v in d.items() if k != "wall_time"}


def same_bits(a, b, path="summary"):
    """a == b with every float compared by its bits (NaN and -0.0 too)."""
    if isinstance(a, dict):  # the attributes' objects are dicts with attributes
        assert isinstance(b, dict), (path, a, b)
        assert list(a) == list(b), path
        for k in a:
            same_bits(a[k], b[k], path + "." + k)
        return
    assert type(a) is type(b), (path, a, b)
    if isinstance(a, list):
        assert len(a) == len(b), path
        for k, (x, y) in enumerate(zip(a, b)):
            same_bits(x, y, "%s[%d]" % (path, k))
    elif isinstance(a, float):
        assert a.hex() == b.hex(), (path, a, b)
    else:
        assert a == b, (path, a, b)


@pytest.mark.parametrize("scene_file,sets", [
    (FIG4, []),
    (FIG5, []),
    (FIG5, [("impact.angle", "30 deg"), ("surface.shear_hardness_ratio", "0.1")]),
    (FIG5, [("surface.elasticity", "half_space")]),
])
def test_summary_equals_the_command_lines_bit_for_bit(work, scene_file, sets):
    cli("run", scene_file, *[a for k, v in sets for a in ("--set", "%s=%s" % (k, v))],
        "--out", work)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wearsim.ResolutionWarning)
        r = wearsim.run(wearsim.load_scene(scene_file, set=dict(sets)))
    file = read_json(os.path.join(work, "summary.json"))
    same_bits(without_wall_time(r.to_dict()), without_wall_time(file))
    # the text too, but for the wall time's line
    with open(os.path.join(work, "summary.json")) as f:
        text = f.read()
    strip = lambda t: [l for l in t.splitlines() if not l.lstrip().startswith('"wall_time"')]
    assert strip(r.summary_json()) == strip(text)
    # every field is an attribute with the file's value
    for name, value in without_wall_time(file).items():
        same_bits(getattr(r, name), value, name)
    assert r.energy_final.total == file["energy_final"]["total"]
    assert r.resolution["under_resolved"] is file["resolution"]["under_resolved"]
    assert r.wall_time > 0

    # surface.csv: the same spheres in the same order, the same doubles
    columns, rows = read_csv(os.path.join(work, "surface.csv"))
    elastic = dict(sets).get("surface.elasticity") == "half_space"
    assert columns == ["index", "x", "y", "z", "z0", "depth"] + \
        (["elastic_depth_at_max_load"] if elastic else [])
    s = r.surface
    assert len(s) == len(rows) and s.x.shape == (len(rows),)
    scene = read_json(os.path.join(work, "summary.json"))["scene"]["surface"]
    assert s.shape == (scene["rows"], scene["columns"])
    assert s.grid("depth").shape == s.shape and s.grid("z")[3, 5] == s.z[3 * s.shape[1] + 5]
    for k, name in enumerate(columns[1:], start=1):
        expected = np.array([float(row[k]) for row in rows])
        assert np.array_equal(getattr(s, name), expected), name
    assert s.depth.max() > 0  # a crater
    assert (s.elastic_depth_at_max_load is not None) == elastic
    if elastic:
        assert s.elastic_depth_at_max_load.max() > 0

    # history.csv: every column, every row
    columns, rows = read_csv(os.path.join(work, "history.csv"))
    h = r.history
    assert list(h) == columns
    for k, name in enumerate(columns):
        kind = int if name in ("step", "contacts", "flowing_vertical", "flowing_lateral") else float
        assert h[name].dtype == (np.int64 if kind is int else np.float64), name
        assert np.array_equal(h[name], np.array([kind(row[k]) for row in rows])), name


def test_surface_arrays_share_the_results_memory_and_are_read_only():
    r = wearsim.run(wearsim.load_scene(TINY))
    s = r.surface
    assert not s.x.flags.owndata and not s.x.flags.writeable
    assert s.x.base is not None
    with pytest.raises(ValueError):
        s.z[0] = 1.0
    assert r.surface is s  # one set of views per result
    depth = s.depth
    assert np.array_equal(depth, s.z0 - s.z)
    del r, s
    assert np.isfinite(depth).all()  # depth is its own array; the views kept the result alive


def test_version_is_the_engines():
    assert wearsim.__version__ == cli("--version").stdout.split()[1]
    assert wearsim.run(wearsim.load_scene(TINY)).wearsim_version == wearsim.__version__


def test_scene_round_trips_and_from_dict_equals_the_file(work):
    scene = wearsim.load_scene(FIG5, set={"impact.angle": "30 deg", "surface.hardness": 3e9})
    assert scene["impact.angle"] == math.radians(30) and scene["surface.hardness"] == 3e9
    again = wearsim.Scene.from_dict(scene.to_dict())
    assert again == scene and again.to_dict() == scene.to_dict()
    # a dict with the scene file's own strings, nested and dotted, is the file's scene
    d = {
        "surface": {"sphere_radius": "0.25 mm", "spacing": "0.6 mm", "rows": 179, "columns": 28,
                    "hardness": "6.6 GPa", "youngs_modulus": "200 GPa", "poisson_ratio": 0.3,
                    "friction": 0.5, "shear_hardness_ratio": 0.25},
        "projectile": {"radius": "3 mm", "density": "2500 kg/m^3"},
        "impact.speed": "35 m/s", "impact.angle": "45 deg",
        "run": {"dt": "10 ns"},
    }
    path = os.path.join(work, "scene.toml")
    with open(path, "w") as f:
        f.write(wearsim.Scene.from_dict(d).to_toml())
    assert wearsim.load_scene(path) == wearsim.Scene.from_dict(d)
    assert wearsim.Scene.from_dict(d) != scene
    assert wearsim.Scene.from_dict(d).set({"impact.angle": "30 deg",
                                            "surface.shear_hardness_ratio": 0.25,
                                            "surface.hardness": "3 GPa"}) == scene.set({})
    # set() keeps the file and its overrides
    s2 = scene.set({"impact.speed": "40 m/s"})
    assert s2.path == scene.path and s2.overrides[-1] == ("impact.speed", "40 m/s")
    assert s2["impact.speed"] == 40 and s2["impact.angle"] == scene["impact.angle"]


def test_scene_kind_of_each_scene_type():
    stream = wearsim.load_scene(os.path.join(SCENES, "stream_fig5.toml"))
    for scene, kind in [(wearsim.load_scene(TINY), "impact"), (wearsim.load_scene(FIG5), "impact"),
                        (wearsim.load_scene(TINY, set={"projectile.shape": "dimer"}), "impact"),
                        (wearsim.load_scene(TINY_SCRATCH), "scratch"), (stream, "stream")]:
        assert scene.kind == kind
        assert scene.is_scratch == (kind == "scratch") and scene.is_stream == (kind == "stream")
        assert "(%s)" % kind in repr(scene)
        assert wearsim.Scene.from_dict(scene.to_dict()).kind == kind
    with pytest.raises(wearsim.InputError, match="a scratch scene"):
        wearsim.scratch_study(wearsim.load_scene(TINY))


def test_observer_sees_every_sample_and_its_exception_stops_the_run():
    scene = wearsim.load_scene(TINY)
    samples = []
    r = wearsim.run(scene, observer=samples.append)
    assert len(samples) == len(r.history["step"]) > 10
    assert list(samples[0]) == list(r.history)
    assert [s["wear_volume"] for s in samples] == list(r.history["wear_volume"])

    class Stop(Exception):
        pass

    def stop_at_five(sample):
        if sample["step"] == 5:
            raise Stop("step 5")

    with pytest.raises(Stop, match="step 5"):
        wearsim.run(scene, observer=stop_at_five)
    assert len(wearsim.run(scene, history=False).history["step"]) == 0


def test_warnings_as_the_command_line_prints_them():
    with pytest.warns(wearsim.ResolutionWarning) as w:
        r = wearsim.run(wearsim.load_scene(FIG5))
    err = cli("run", FIG5, "--out", os.path.join(os.environ["WEARSIM_TEST_WORK"], "warn")).stderr
    assert "wearsim: warning: " + str(w[0].message) in err.splitlines()
    assert r.resolution.under_resolved and r.warning == str(w[0].message)


def test_history_as_a_dataframe_when_pandas_is_installed():
    pandas = pytest.importorskip("pandas")
    wearsim.table_type = "pandas"
    r = wearsim.run(wearsim.load_scene(TINY))
    assert isinstance(r.history, pandas.DataFrame)
    wearsim.table_type = "numpy"
    assert np.array_equal(r.history["time"], wearsim.run(wearsim.load_scene(TINY)).history["time"])


def test_limit_radius_runs_like_the_cli(work):
    """surface.sphere_radius = "limit": the Python run is the CLI's summary.json bit for bit,
    wear_volume is resolution.limit's, and the rungs are there."""
    d = {
        "surface": {"sphere_radius": "limit", "hardness": "6.6 GPa", "youngs_modulus": "200 GPa",
                    "poisson_ratio": 0.3, "friction": 0.5, "shear_hardness_ratio": 0.25},
        "projectile": {"radius": "3 mm", "density": "2500 kg/m^3"},
        "impact.speed": "35 m/s", "impact.angle": "90 deg",
        "run": {"dt": "auto", "resolution_tolerance": 0.1},
    }
    path = os.path.join(work, "limit.toml")
    with open(path, "w") as f:
        f.write(wearsim.Scene.from_dict(d).to_toml())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # (the limit's uncertainty is above 10 % here)
        r = wearsim.run(wearsim.load_scene(path))
    limit = r.resolution["limit"]
    assert r.wear_volume == limit["wear_volume"]
    assert len(limit["rungs"]) == 3 and limit["rungs"][-1]["wear_volume"] < r.wear_volume
    assert r.resolution["sphere_radius"] == limit["rungs"][-1]["sphere_radius"]
    out = os.path.join(work, "out")
    cli("run", path, "--out", out)
    mine = without_wall_time(r.to_dict())
    theirs = without_wall_time(read_json(os.path.join(out, "summary.json")))
    for d_ in (mine, theirs):  # the rungs' wall times differ from run to run
        for g in d_["resolution"]["limit"]["rungs"]:
            g.pop("wall_time")
    same_bits(mine, theirs)
