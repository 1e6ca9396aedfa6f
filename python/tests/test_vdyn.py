"""The Python module against the command line: the same numbers, the same files, the same
messages. The `vdyn` binary to compare with is $VDYN_BIN (default: target/release/vdyn of the
checkout)."""

import json
import os
import re
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import vdyn

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.toml"))
BIN = os.environ.get("VDYN_BIN", str(ROOT / "target" / "release" / "vdyn"))


def cli(*args, cwd=None):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, cwd=cwd)


@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda p: p.stem)
def test_run_equals_the_cli_value_for_value(scenario, tmp_path):
    done = cli("run", scenario, "-q", "-o", tmp_path / "cli")
    assert done.returncode == 0, done.stderr
    out = tmp_path / "cli" / scenario.stem
    r = vdyn.run(scenario)
    assert r.summary == json.loads((out / "summary.json").read_text())
    assert r.warnings == r.summary["warnings"]
    h = pd.read_csv(out / "history.csv")
    assert list(r.history.columns) == list(h.columns)
    pd.testing.assert_frame_equal(r.history, h, check_exact=True)
    # Written out, the files are the command's, byte for byte.
    r.to_dir(tmp_path / "py")
    for f in sorted(p.name for p in out.iterdir() if not p.name.startswith(".")):
        assert (tmp_path / "py" / f).read_bytes() == (out / f).read_bytes(), f


def test_set_and_integrator_are_the_cli_flags(tmp_path):
    s = ROOT / "scenarios" / "hole_loaded.toml"
    done = cli("run", s, "-q", "--set", "run.speed_kmh=60", "--integrator", "dopri5", "-o", tmp_path)
    assert done.returncode == 0, done.stderr
    r = vdyn.run(s, set={"run.speed_kmh": 60}, integrator="dopri5", history=False)
    want = json.loads((tmp_path / "hole_loaded" / "summary.json").read_text())
    # The adaptive method's summary comes from its dense output; the history's grid is sampled
    # from it on top: a run without a history makes fewer output evaluations, and only that
    # count differs.
    got_outputs = r.summary["integrator"].pop("output_evaluations")
    want_outputs = want["integrator"].pop("output_evaluations")
    assert got_outputs < want_outputs
    assert r.summary == want
    assert r.history is None


def test_sweep_equals_sweep_csv(tmp_path):
    s = ROOT / "scenarios" / "speed_bump_loaded.toml"
    done = cli("sweep", s, "-q", "--set", "run.speed_kmh=20..40:10", "--damping", "0.8,1.2", "-o", tmp_path)
    assert done.returncode == 0, done.stderr
    expected = pd.read_csv(tmp_path / "sweep.csv")
    for jobs in (1, 2):
        got = vdyn.sweep(s, set={"run.speed_kmh": "20..40:10"}, damping=[0.8, 1.2], jobs=jobs, progress=False)
        pd.testing.assert_frame_equal(got, expected, check_exact=True)


def test_a_spectral_sweep_equals_sweep_csv_and_vdyn_spectral_of_each_case(tmp_path):
    s = ROOT / "scenarios" / "iso8608_class_c_loaded.toml"
    args = ("--set", "suspension.damping_factor=0.8,1.25", "--rear-stiffness", "1,1.1")
    done = cli("sweep", s, "-q", "--method", "spectral", "--points", "400", *args, "-o", tmp_path)
    assert done.returncode == 0, done.stderr
    expected = pd.read_csv(tmp_path / "sweep.csv")
    got = vdyn.sweep(
        s,
        set={"suspension.damping_factor": [0.8, 1.25]},
        factors={"rear_stiffness": [1.0, 1.1]},
        method="spectral",
        points=400,
        progress=False,
    )
    pd.testing.assert_frame_equal(got, expected, check_exact=True)
    assert "xp_amplitude" not in got.columns and "warnings" not in got.columns
    # The rows of rear stiffness factor 1 are vdyn.spectral of their cases: its report
    # flattened with dots.
    for damping in (0.8, 1.25):
        report = vdyn.spectral(s, set={"suspension.damping_factor": damping}, points=400).report
        row = got[(got["suspension.damping_factor"] == damping) & (got["rear_stiffness"] == 1.0)]
        assert len(row) == 1
        row = row.iloc[0]
        assert row["status"] == "ok"
        assert row["comfort.driver.av"] == report["comfort"]["driver"]["av"]
        for group in ("rms", "static_load_n", "dynamic_load_coefficient"):
            for key, value in report[group].items():
                assert row[f"{group}.{key}"] == value, (group, key)
        # A stiffer rear is another case.
        assert row["rms.x2"] != got[got["rear_stiffness"] == 1.1].iloc[0]["rms.x2"]
    with pytest.raises(vdyn.ScenarioError, match="ISO 8608"):
        vdyn.sweep(ROOT / "scenarios" / "hole_loaded.toml", damping=[1.0], method="spectral", progress=False)
    with pytest.raises(vdyn.ScenarioError, match="spectral"):
        vdyn.sweep(s, damping=[1.0], points=100, progress=False)
    with pytest.raises(vdyn.ScenarioError, match="integrator"):
        vdyn.sweep(s, damping=[1.0], method="spectral", integrator="dopri5", progress=False)
    with pytest.raises(vdyn.ScenarioError, match="unknown sweep method"):
        vdyn.sweep(s, damping=[1.0], method="frequency", progress=False)


def test_dict_and_string_scenarios_equal_the_file():
    import tomllib

    path = ROOT / "scenarios" / "speed_bump_unloaded.toml"
    text = path.read_text()
    from_file = vdyn.run(path, history=False).summary
    from_text = vdyn.run(text, history=False).summary
    table = tomllib.loads(text)
    from_dict = vdyn.run(table, history=False).summary
    for s in (from_text, from_dict):
        assert s["dofs"] == from_file["dofs"]
        assert s["peak_platform_acceleration"] == from_file["peak_platform_acceleration"]


BAD = {
    "syntax": "[vehicle\npreset = 1\n",
    "unknown key": '[vehicle]\npreset = "light-truck-loaded"\nsprung_mas = 3\n',
    "out of range": '[vehicle]\npreset = "light-truck-loaded"\n[road]\nkind = "hole"\nlength = 1.0\ndepth = 0.1\n[run]\nspeed_kmh = -1.0\nduration = 1.0\n',
    "missing vehicle": "[run]\nduration = 1.0\n",
    "unknown preset": '[vehicle]\npreset = "bus"\n',
    "missing curve": '[vehicle]\npreset = "light-truck-loaded"\n[suspension]\nmodel = "nonlinear"\nfront.spring = "nowhere.csv"\n',
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_raises_scenario_error_with_the_cli_message(name, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(BAD[name])
    done = cli("run", path, "-q", "-o", tmp_path / "out")
    assert done.returncode == 2, done.stderr
    with pytest.raises(vdyn.ScenarioError) as e:
        vdyn.run(path)
    assert isinstance(e.value, ValueError)
    message = str(e.value)
    assert message, name
    # The command prints `error: <message>`, perhaps over several lines.
    assert message in done.stderr, (message, done.stderr)


def test_a_sweep_without_axes_or_with_an_unknown_factor_is_bad_input():
    s = ROOT / "scenarios" / "hole_loaded.toml"
    with pytest.raises(vdyn.ScenarioError, match="no sweep axis"):
        vdyn.sweep(s, progress=False)
    with pytest.raises(vdyn.ScenarioError, match="not a sweep axis"):
        vdyn.sweep(s, factors={"stifness": [1.0]}, progress=False)
    with pytest.raises(vdyn.ScenarioError, match="run.speed_kmh"):
        vdyn.sweep(s, set={"run.speed_kmh": [20, -5]}, progress=False)


@pytest.mark.parametrize("progress", [False, True])
def test_ctrl_c_during_a_sweep_raises_keyboard_interrupt_and_the_next_call_runs(progress, tmp_path):
    script = tmp_path / "long.py"
    script.write_text(
        textwrap.dedent(
            f"""
            import sys, time, vdyn
            s = {str(ROOT / "scenarios" / "hole_loaded.toml")!r}
            print("started", flush=True)
            try:
                vdyn.sweep(s, set={{"run.speed_kmh": "10..100:0.01"}}, progress={progress})
                print("finished")
            except KeyboardInterrupt:
                print("interrupted", flush=True)
            r = vdyn.run(s, history=False)
            print("next run", r.summary["scenario"], flush=True)
            """
        )
    )
    child = subprocess.Popen(
        [sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.0)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    # 9 001 cases take minutes: ending within the timeout means the sweep stopped.
    out, err = child.communicate(timeout=120)
    latency = time.monotonic() - sent
    assert child.returncode == 0, err
    assert out.split("\n")[:2] == ["interrupted", "next run hole_loaded"], (out, err)
    # Reported, not asserted (shared machines): the time from Ctrl-C to the end of the script.
    print(f"progress={progress}: script ended {latency:.3f} s after SIGINT")


def test_sweep_text_is_sweep_csv_byte_for_byte_with_fixed_keys(tmp_path):
    s = ROOT / "scenarios" / "speed_bump_unloaded.toml"
    done = cli("sweep", s, "-q", "--integrator", "dopri5", "--set", "run.speed_kmh=20,40", "-o", tmp_path)
    assert done.returncode == 0, done.stderr
    # A string that is not a range, and a number, set every case (not axes).
    got = vdyn.sweep(s, set={"run.integrator": "dopri5", "run.speed_kmh": [20, 40]}, progress=False)
    pd.testing.assert_frame_equal(got, pd.read_csv(tmp_path / "sweep.csv"), check_exact=True)
    text, file, folder = vdyn._source(s)
    axes = json.dumps([["run.speed_kmh", [20.0, 40.0]]])
    native = vdyn._native.sweep(text, file, folder, axes, json.dumps({"run.integrator": "dopri5"}))
    assert native == (tmp_path / "sweep.csv").read_text()


def test_factors_must_be_positive_and_jobs_bounded():
    s = ROOT / "scenarios" / "hole_loaded.toml"
    with pytest.raises(vdyn.ScenarioError, match="must be > 0"):
        vdyn.sweep(s, damping=[0.0, 1.0], progress=False)
    with pytest.raises(vdyn.ScenarioError):
        vdyn.sweep(s, stiffness="-1..1", progress=False)
    with pytest.raises(vdyn.ScenarioError, match="at most 1024 threads"):
        vdyn.sweep(s, stiffness=[1.0], jobs=5000, progress=False)


def test_set_takes_the_command_lines_route():
    s = ROOT / "scenarios" / "hole_loaded.toml"
    # A number on a curve key is refused, as --set refuses it.
    with pytest.raises(vdyn.ScenarioError) as e:
        vdyn.run(s, set={"vehicle.front.spring": 1e5})
    done = cli("run", s, "-q", "--set", "vehicle.front.spring=100000", "-o", "/nonexistent/x")
    assert done.returncode == 2
    assert str(e.value).splitlines()[-1] in done.stderr, (str(e.value), done.stderr)
    with pytest.raises(vdyn.ScenarioError, match="not a finite number"):
        vdyn.run(s, set={"run.speed_kmh": float("nan")})


def test_history_arrays_are_writable():
    r = vdyn.run(ROOT / "scenarios" / "speed_bump_unloaded.toml")
    a = np.frombuffer(r._native.history_column(0), dtype="<f8")
    assert a.flags.writeable
    a[0] = 1.0


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@pytest.mark.skipif(not Path("/proc/self/statm").exists(), reason="needs /proc")
def test_no_memory_growth_over_a_thousand_runs():
    s = (ROOT / "scenarios" / "speed_bump_unloaded.toml").read_text()
    s = re.sub(r"duration = [0-9.]+", "duration = 0.2", s)
    for _ in range(100):
        vdyn.run(s).history
    before = rss_bytes()
    for _ in range(1000):
        r = vdyn.run(s)
        assert len(r.history) > 0
    grown = rss_bytes() - before
    # A leak of one history per run (about 200 rows x 50 columns x 8 bytes = 80 kB) would
    # grow the process by 80 MB.
    assert grown < 8 << 20, f"grew by {grown / 2**20:.1f} MiB over 1000 runs"
