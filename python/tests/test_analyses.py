"""The analyses from Python against the commands: `vdyn.check`, `vdyn.modes`, `vdyn.frf`,
`vdyn.spectral`, `vdyn.road` and `vdyn.comfort` give the values of the files (or, for `check`,
the text) that `vdyn check`, `modes`, `frf`, `spectral`, `road` and `comfort` write, and their
messages. The binary is $VDYN_BIN (default: target/release/vdyn of the checkout)."""

import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import vdyn

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("VDYN_BIN", str(ROOT / "target" / "release" / "vdyn"))
HOLE = ROOT / "scenarios" / "hole_loaded.toml"
RANDOM = ROOT / "scenarios" / "iso8608_class_c_loaded.toml"
NONLINEAR = ROOT / "scenarios" / "cobblestone_loaded_nonlinear.toml"


def cli(*args, cwd=None):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, cwd=cwd)


def read_csv(path):
    # The files hold the shortest text that reads back to each double: read it back exactly
    # (pandas 3 always does; before it, on request).
    if int(pd.__version__.split(".")[0]) >= 3:
        return pd.read_csv(path)
    return pd.read_csv(path, float_precision="round_trip")


def six_digits(x):
    """`x` as the commands' terminal text rounds it (6 significant digits), as a number."""
    return float(f"{x:.5e}")


@pytest.mark.parametrize("scenario", [HOLE, NONLINEAR, RANDOM], ids=lambda p: p.stem)
def test_check_gives_what_the_command_prints(scenario):
    done = cli("check", scenario)
    assert done.returncode == 0, done.stderr
    r = vdyn.check(scenario)
    lines = done.stdout.splitlines()
    k = lines.index("static equilibrium (m, rad):")
    for j, (name, q) in enumerate(zip(r["dofs"], r["equilibrium"])):
        assert lines[k + 1 + j].split() == [name, f"{q:.6f}"]
    k = lines.index("at rest (static equilibrium), per wheel:") + 2
    gap = lambda g: "no stop" if g is None else f"{g:.4f}"
    assert len(r["wheels"]) == 4
    for j, w in enumerate(r["wheels"]):
        line = lines[k + j]
        cells, at = [], 2
        for width in (12, 14, 16, 16, 18, 18):
            cells.append(line[at : at + width].strip())
            at += width + 1
        assert cells[0] == w["wheel"]
        assert float(cells[1]) == six_digits(w["load_n"])
        assert cells[2] == f"{w['deflection_m']:.4f}"
        assert cells[3] == gap(w["to_bump_m"]) and cells[4] == gap(w["to_rebound_m"])
        assert float(cells[5]) == six_digits(w["spring_rate_n_per_m"])
    st = r["stability"]
    stability = [l for l in lines if l.startswith("stability: ")]
    assert stability == [
        f"stability: largest |lambda| = {st['lambda_max_per_s']:.1f} 1/s, RK4 step limit "
        + f"{st['step_limit_s']:.3e} s (step is {st['step_percent_of_limit']:.1f}% of it)"
        .replace("e-0", "e-")
    ]
    assert f"({r['rk4_steps']} steps)" in done.stdout and r["road_breakpoints"] is None
    warned = [l[len("warning: ") :] for l in done.stderr.splitlines() if l.startswith("warning: ")]
    assert warned == [w["message"] for w in r["warnings"]]


def test_check_with_set_and_of_an_adaptive_run(tmp_path):
    done = cli("check", HOLE, "--set", "run.speed_kmh=25", "--set", "vehicle.sprung_mass=9000")
    assert done.returncode == 0, done.stderr
    r = vdyn.check(HOLE, set={"run.speed_kmh": 25, "vehicle.sprung_mass": 9000})
    lines = done.stdout.splitlines()
    k = lines.index("static equilibrium (m, rad):")
    assert lines[k + 1].split() == [r["dofs"][0], f"{r['equilibrium'][0]:.6f}"]
    # The set keys reach the model: the body settles elsewhere.
    xp = r["dofs"].index("xp")
    assert r["equilibrium"][xp] != vdyn.check(HOLE)["equilibrium"][xp]
    path = tmp_path / "adaptive.toml"
    path.write_text(HOLE.read_text().replace("[run]", '[run]\nintegrator = "dopri5"'))
    done = cli("check", path)
    assert done.returncode == 0, done.stderr
    a = vdyn.check(path)
    assert a["stability"] is None and a["rk4_steps"] is None
    assert f", {a['road_breakpoints']} road breakpoints)" in done.stdout
    assert "stability: the adaptive method controls its own steps" in done.stdout
    assert vdyn.check(HOLE, set={"run.integrator": "dopri5"}) == a


@pytest.mark.parametrize("scenario", [HOLE, NONLINEAR], ids=lambda p: p.stem)
def test_modes_equal_the_json_file(scenario, tmp_path):
    done = cli("modes", scenario, "--json", tmp_path / "modes.json", "--set", "run.speed_kmh=30")
    assert done.returncode == 0, done.stderr
    got = vdyn.modes(scenario, set={"run.speed_kmh": 30})
    assert got == json.loads((tmp_path / "modes.json").read_text())
    # The undamped frequencies come out in increasing order, one per DOF.
    f = [m["natural_frequency_hz"] for m in got["modes"]]
    assert len(f) == 7 and f == sorted(f)


@pytest.mark.parametrize(
    "options",
    [{}, {"input": "wheel3", "fmin": 0.5, "fmax": 30.0, "points": 200}, {"no_delay": True}],
    ids=["road", "wheel3", "no_delay"],
)
def test_frf_equals_frf_csv(options, tmp_path):
    flags = []
    for k, v in options.items():
        flag = "--" + k.replace("_", "-")
        flags += [flag] if v is True else [flag, v]
    done = cli("frf", HOLE, "-o", tmp_path, *flags)
    assert done.returncode == 0, done.stderr
    expected = read_csv(tmp_path / "hole_loaded" / "frf.csv")
    got = vdyn.frf(HOLE, **options)
    pd.testing.assert_frame_equal(got, expected, check_exact=True)
    assert len(got) == options.get("points", 400)


def test_spectral_equals_its_files(tmp_path):
    done = cli("spectral", RANDOM, "-o", tmp_path, "--points", 300, "--set", "run.speed_kmh=50")
    assert done.returncode == 0, done.stderr
    out = tmp_path / RANDOM.stem
    report, psd = vdyn.spectral(RANDOM, points=300, set={"run.speed_kmh": 50})
    assert report == json.loads((out / "spectral.json").read_text())
    pd.testing.assert_frame_equal(psd, read_csv(out / "spectral_psd.csv"), check_exact=True)
    r = vdyn.spectral(RANDOM, points=300, set={"run.speed_kmh": 50})
    assert r.report == report and len(r.psd) == 300


@pytest.mark.parametrize("scenario", [RANDOM, HOLE], ids=lambda p: p.stem)
def test_road_equals_its_files(scenario, tmp_path):
    done = cli("road", scenario, "-o", tmp_path)
    assert done.returncode == 0, done.stderr
    out = tmp_path / scenario.stem
    report, profile = vdyn.road(scenario)
    assert report == json.loads((out / "road.json").read_text())
    pd.testing.assert_frame_equal(profile, read_csv(out / "road.csv"), check_exact=True)
    # The report's r.m.s. is that of the profile's samples (independently computed here).
    rms = np.sqrt(np.mean(profile["left_m"].to_numpy() ** 2))
    assert report["left"]["rms_m"] == pytest.approx(rms, rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("column,axis", [("a_driver_z", "z"), ("a_driver_x", "x"), ("a_theta1", "roll")])
def test_comfort_of_a_signal_equals_the_commands_json(column, axis, tmp_path):
    done = cli("run", RANDOM, "-q", "-o", tmp_path, "--set", "road.length=60")
    assert done.returncode == 0, done.stderr
    history = tmp_path / RANDOM.stem / "history.csv"
    json_file = tmp_path / "comfort.json"
    done = cli("comfort", history, "--column", column, "--axis", axis, "--json", json_file)
    assert done.returncode == 0, done.stderr
    h = read_csv(history)
    rate = 1.0 / (h["t"][1] - h["t"][0])
    got = vdyn.comfort(h[column], rate, axis)
    assert got == json.loads(json_file.read_text())
    # The same from a list and from a NumPy array.
    assert vdyn.comfort(list(h[column]), rate, axis) == got
    assert vdyn.comfort(h[column].to_numpy(), rate, axis) == got


def test_comfort_of_a_sine_is_its_weighted_rms():
    # A 1 Hz sine of amplitude 1 m/s^2 for 10 s at 2 kHz: unweighted r.m.s. 1/sqrt(2); Wd
    # passes 1 Hz nearly unchanged (ISO 2631-1 Table 3: 1.01 at 1 Hz).
    t = np.arange(20001) / 2000.0
    got = vdyn.comfort(np.sin(2 * np.pi * t), 2000.0, "x")
    assert got["duration_s"] == pytest.approx(20001 / 2000.0)
    assert got["aw"] == pytest.approx(1.0 / np.sqrt(2.0), rel=0.03)


BAD = [
    ("frf", ["--points", "1"], {"points": 1}),
    ("frf", ["--fmin", "5", "--fmax", "1"], {"fmin": 5.0, "fmax": 1.0}),
    ("frf", ["--input", "wheel5"], {"input": "wheel5"}),
    ("spectral", ["--points", "1"], {"points": 1}),
    ("modes", ["--set", "vehicle.sprung_mass=-1"], {"set": {"vehicle.sprung_mass": -1}}),
    ("check", ["--set", "vehicle.sprung_mass=-1"], {"set": {"vehicle.sprung_mass": -1}}),
]


@pytest.mark.parametrize("command,flags,kwargs", BAD, ids=lambda x: str(x))
def test_bad_options_raise_scenario_error_with_the_commands_message(command, flags, kwargs, tmp_path):
    done = cli(command, HOLE, *flags, *(["-o", tmp_path] if command in ("frf", "spectral") else []))
    assert done.returncode == 2, done.stderr
    with pytest.raises(vdyn.ScenarioError) as e:
        getattr(vdyn, command)(HOLE, **kwargs)
    assert str(e.value) and str(e.value) in done.stderr, (str(e.value), done.stderr)


@pytest.mark.parametrize("command", ["frf", "spectral"])
def test_a_negative_point_count_is_a_scenario_error(command):
    # A Python int that no count can be: refused like a count out of range, not OverflowError.
    with pytest.raises(vdyn.ScenarioError, match="--points -1: expected 2"):
        getattr(vdyn, command)(HOLE, points=-1)


def test_a_road_that_is_not_random_is_refused_by_spectral_as_by_the_command(tmp_path):
    done = cli("spectral", HOLE, "-o", tmp_path)
    assert done.returncode == 2
    with pytest.raises(vdyn.ScenarioError) as e:
        vdyn.spectral(HOLE)
    assert str(e.value) in done.stderr and "iso8608" in str(e.value)


def test_a_bad_signal_raises_scenario_error():
    with pytest.raises(vdyn.ScenarioError, match="at least 1 s"):
        vdyn.comfort(np.zeros(500), 1000.0, "z")
    with pytest.raises(vdyn.ScenarioError, match="not a finite"):
        vdyn.comfort([0.0] * 1500 + [float("nan")], 1000.0, "z")
    with pytest.raises(vdyn.ScenarioError, match="unknown axis"):
        vdyn.comfort(np.zeros(2000), 1000.0, "w")
    with pytest.raises(vdyn.ScenarioError, match="sample rate"):
        vdyn.comfort(np.zeros(2000), float("inf"), "z")


def test_a_diverging_run_raises_simulation_error_as_the_command_exits_1(tmp_path):
    # A spring that turns absurdly stiff past 0.25 m of compression, reached over a speed bump:
    # the stability check at rest cannot see it, the run diverges.
    (tmp_path / "stiff.csv").write_text("deflection_m,force_n\n-0.26,-1e12\n-0.25,-22087.5\n0.3,26505\n")
    (tmp_path / "case.toml").write_text(
        '[vehicle]\npreset = "light-truck-loaded"\nfront.spring = "stiff.csv"\n'
        '[road]\nkind = "speed_bump"\nlength = 1.0\nheight = 0.2\n'
        "[run]\nspeed_kmh = 20.0\nduration = 1.0\n"
    )
    done = cli("run", "case.toml", "-o", "out", cwd=tmp_path)
    assert done.returncode == 1, done.stderr
    with pytest.raises(vdyn.SimulationError) as e:
        vdyn.run(tmp_path / "case.toml")
    assert isinstance(e.value, RuntimeError) and not isinstance(e.value, ValueError)
    assert "diverged at t =" in str(e.value)
    assert str(e.value) in done.stderr


def test_without_pandas_the_tables_are_dicts_of_numpy_arrays(monkeypatch):
    with_pandas = vdyn.frf(HOLE, points=50)
    run_with = vdyn.run(ROOT / "scenarios" / "speed_bump_unloaded.toml").history
    # Hidden: `import pandas` raises ImportError, as when it is not installed.
    monkeypatch.setitem(sys.modules, "pandas", None)
    importlib.reload(vdyn)
    with pytest.raises(ImportError):
        import pandas  # noqa: F401
    table = vdyn.frf(HOLE, points=50)
    assert isinstance(table, dict) and list(table) == list(with_pandas.columns)
    for name, column in table.items():
        assert isinstance(column, np.ndarray) and column.dtype == np.float64
        assert np.array_equal(column, with_pandas[name].to_numpy()), name
    report, profile = vdyn.road(RANDOM)
    assert isinstance(profile, dict) and list(profile) == ["distance_m", "left_m", "right_m"]
    history = vdyn.run(ROOT / "scenarios" / "speed_bump_unloaded.toml").history
    assert isinstance(history, dict)
    for name, column in history.items():
        assert np.array_equal(column, run_with[name].to_numpy()), name
    monkeypatch.undo()
    importlib.reload(vdyn)
