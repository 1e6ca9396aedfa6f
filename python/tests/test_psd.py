"""`vdyn.psd` against `vdyn psd`: the Welch PSDs of a file's columns, and of the same columns in
memory (a DataFrame or a dict, timed by their time column or by a rate), are the command's
psd.csv and psd.json; bad input raises ScenarioError with the command's message. The binary is
$VDYN_BIN (default: target/release/vdyn of the checkout)."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import vdyn

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("VDYN_BIN", str(ROOT / "target" / "release" / "vdyn"))
RANDOM = ROOT / "scenarios" / "iso8608_class_c_loaded.toml"


def cli(*args, cwd=None):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, cwd=cwd)


def read_csv(path):
    # The files hold the shortest text that reads back to each double: read it back exactly.
    if int(pd.__version__.split(".")[0]) >= 3:
        return pd.read_csv(path)
    return pd.read_csv(path, float_precision="round_trip")


@pytest.fixture(scope="module")
def history(tmp_path_factory):
    """A run's history.csv (a class C road at 60 km/h, 60 m of it)."""
    out = tmp_path_factory.mktemp("run")
    done = cli("run", RANDOM, "-q", "-o", out, "--set", "road.length=60")
    assert done.returncode == 0, done.stderr
    return out / RANDOM.stem / "history.csv"


def command_psd(history, out, *flags):
    """psd.json (a dict) and psd.csv (a DataFrame) of `vdyn psd history flags -o out`."""
    done = cli("psd", history, *flags, "-o", out)
    assert done.returncode == 0, done.stderr
    return json.loads(out.with_suffix(".json").read_text()), read_csv(out)


FLAGS = ["--column", "z1", "--column", "a_driver_z", "--segment", "2", "--speed-kmh", "60"]
KWARGS = {"segment": 2.0, "speed_kmh": 60.0}


def test_psd_of_a_file_equals_psd_csv_and_psd_json(history, tmp_path):
    report, table = command_psd(history, tmp_path / "psd.csv", *FLAGS)
    got = vdyn.psd(history, ["z1", "a_driver_z"], **KWARGS)
    assert got.report == report
    pd.testing.assert_frame_equal(got.psd, table, check_exact=True)
    assert list(got.psd.columns) == [
        "f_hz", "z1_psd", "a_driver_z_psd", "n_cycles_per_m", "z1_psd_spatial"
    ]
    # A str path, one column by name, the default segment and no speed.
    report, table = command_psd(history, tmp_path / "one.csv", "--column", "xp")
    r, psd = vdyn.psd(str(history), "xp")
    assert r == report
    pd.testing.assert_frame_equal(psd, table, check_exact=True)


def test_psd_of_columns_in_memory_equals_the_files(history, tmp_path):
    report, table = command_psd(history, tmp_path / "psd.csv", *FLAGS)
    frame = read_csv(history)
    for data in [frame, {name: frame[name].to_numpy() for name in frame.columns}]:
        got = vdyn.psd(data, ["z1", "a_driver_z"], **KWARGS)
        assert got.report == report
        pd.testing.assert_frame_equal(got.psd, table, check_exact=True)
    # Timed by a rate instead of the time column: the command's rate, read from psd.json.
    columns = {"z1": list(frame["z1"]), "a_driver_z": frame["a_driver_z"].to_numpy()}
    got = vdyn.psd(columns, ["z1", "a_driver_z"], rate=report["rate_hz"], **KWARGS)
    assert got.report == report
    pd.testing.assert_frame_equal(got.psd, table, check_exact=True)
    # A time column by another name.
    renamed = frame.rename(columns={"t": "time_s"})
    got = vdyn.psd(renamed, ["z1", "a_driver_z"], time_column="time_s", **KWARGS)
    assert got.report == report


def test_the_psd_of_a_sine_integrates_to_its_mean_square():
    # A 3 Hz sine of amplitude 2 at 100 Hz over 40 s: sum(G df) = 2^2 / 2 (Parseval, Hann
    # leakage kept within the band).
    rate = 100.0
    t = np.arange(4000) / rate
    report, psd = vdyn.psd({"t": t, "x": 2.0 * np.sin(2 * np.pi * 3.0 * t)}, "x")
    assert report["rate_hz"] == pytest.approx(rate)
    assert float(psd["x_psd"].sum()) * report["df_hz"] == pytest.approx(2.0, rel=1e-3)
    assert float(psd["f_hz"][psd["x_psd"].idxmax()]) == pytest.approx(3.0)


BAD = [
    (["--column", "nope"], {"column": "nope"}),
    (["--column", "z1", "--column", "z1"], {"column": ["z1", "z1"]}),
    (["--column", "z1", "--segment", "600"], {"column": "z1", "segment": 600.0}),
    (["--column", "z1", "--segment", "0.001"], {"column": "z1", "segment": 0.001}),
    (["--column", "z1", "--segment=-1"], {"column": "z1", "segment": -1.0}),
    (["--column", "z1", "--speed-kmh", "0"], {"column": "z1", "speed_kmh": 0.0}),
    (["--column", "z1", "--time-column", "time"], {"column": "z1", "time_column": "time"}),
]


@pytest.mark.parametrize("flags,kwargs", BAD, ids=lambda x: str(x))
def test_bad_input_raises_scenario_error_with_the_commands_message(history, flags, kwargs, tmp_path):
    done = cli("psd", history, *flags, "-o", tmp_path / "psd.csv")
    assert done.returncode == 2, done.stderr
    with pytest.raises(vdyn.ScenarioError) as e:
        vdyn.psd(history, **kwargs)
    assert str(e.value) and str(e.value) in done.stderr, (str(e.value), done.stderr)
    # In memory: the same message, the columns named `data` where the command names the file.
    with pytest.raises(vdyn.ScenarioError) as e:
        vdyn.psd(read_csv(history), **kwargs)
    message = str(e.value)
    if message.startswith("data: "):
        message = f"{history}: " + message[len("data: ") :]
    assert message in done.stderr, (message, done.stderr)


def test_bad_samples_in_memory_raise_scenario_error(tmp_path):
    t = np.arange(1000) / 100.0
    x = np.sin(t)
    # The same values in a file, for the command's messages.
    uneven = t.copy()
    uneven[500] += 0.005
    path = tmp_path / "rec.csv"
    pd.DataFrame({"t": uneven, "x": x}).to_csv(path, index=False)
    done = cli("psd", path, "--column", "x", "--segment", "1")
    assert done.returncode == 2
    with pytest.raises(vdyn.ScenarioError, match="`t` is not uniform") as e:
        vdyn.psd({"t": uneven, "x": x}, "x", segment=1.0)
    # The file's message names its line; the one in memory is the same after it.
    assert str(e.value).split(": ", 1)[1] in done.stderr, (str(e.value), done.stderr)
    with pytest.raises(vdyn.ScenarioError, match=r"row 10 \(counted from 1\), column `x`: NaN"):
        vdyn.psd({"t": t, "x": np.where(np.arange(1000) == 9, np.nan, x)}, "x", segment=1.0)
    with pytest.raises(vdyn.ScenarioError, match="column `x` has 999 values, the first 1000"):
        vdyn.psd({"t": t, "x": x[:999]}, "x", segment=1.0)
    with pytest.raises(vdyn.ScenarioError, match="rate 0: expected a sample rate > 0 Hz"):
        vdyn.psd({"x": x}, "x", rate=0.0)
    with pytest.raises(vdyn.ScenarioError, match="not both"):
        vdyn.psd({"t": t, "x": x}, "x", rate=100.0, time_column="t")
    with pytest.raises(vdyn.ScenarioError, match="rate is for columns in memory"):
        vdyn.psd(path, "x", rate=100.0)
    with pytest.raises(vdyn.ScenarioError, match="column `x`: not numbers"):
        vdyn.psd({"t": t, "x": ["a"] * 1000}, "x")
    with pytest.raises(vdyn.ScenarioError, match="no column `y`; the columns are: t, x"):
        vdyn.psd({"t": t, "x": x}, "y")
