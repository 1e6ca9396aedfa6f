"""Check that vdyn's outputs load straight into pandas, as docs/outputs.md shows.

Usage: python3 scripts/check_pandas.py PATH/TO/vdyn

Runs hole_loaded with both history formats and a small sweep, then loads every table with the
one-liners of docs/outputs.md and checks them against each other: the npy history must equal
the CSV history exactly (shortest round-trip text parses back to the same doubles).
"""

import json
import pathlib
import subprocess
import sys
import tempfile

import numpy as np
import pandas as pd

vdyn = sys.argv[1]
root = pathlib.Path(__file__).resolve().parent.parent

with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    scenario = root / "scenarios" / "hole_loaded.toml"
    for fmt in ("csv", "npy"):
        subprocess.run(
            [vdyn, "run", "-q", "--history-format", fmt, "-o", tmp / fmt, scenario], check=True
        )
    csv = pd.read_csv(tmp / "csv/hole_loaded/history.csv")
    npy = pd.DataFrame(np.load(tmp / "npy/hole_loaded/history.npy"))
    assert list(npy.columns) == list(csv.columns), (npy.columns, csv.columns)
    assert len(csv) == 3001 and len(csv.columns) == 50, csv.shape
    assert all(str(t) == "float64" for t in npy.dtypes)
    pd.testing.assert_frame_equal(csv, npy, check_exact=True)

    summary = pd.read_csv(tmp / "csv/hole_loaded/summary.csv", index_col="dof")
    meta = json.loads((tmp / "csv/hole_loaded/summary.json").read_text())
    assert list(summary.index) == ["x1", "x2", "x3", "x4", "xp", "theta1", "theta2"]
    for dof in summary.index:
        assert summary.loc[dof, "amplitude"] == meta["dofs"][dof]["amplitude"], dof
        # The history is sampled every 10th step, the summary every step.
        assert summary.loc[dof, "max"] >= csv[dof].max()
        assert summary.loc[dof, "min"] <= csv[dof].min()

    subprocess.run(
        [vdyn, "sweep", "--quiet", "--stiffness", "0.9,1.1", "--damping", "1.0", "-o", tmp / "sw"],
        check=True,
    )
    sweep = pd.read_csv(tmp / "sw/sweep.csv")
    assert len(sweep) == 2 and list(sweep["status"]) == ["ok", "ok"], sweep
    assert list(sweep["stiffness"]) == [0.9, 1.1]
    assert (sweep["xp_amplitude"] > 0).all()
    # Each case's warnings: a count and the distinct kinds, right after `message` (the paper's
    # dampers are extrapolated over the hole); sweep.json has the objects.
    cols = list(sweep.columns)
    assert cols[cols.index("message") + 1 : cols.index("message") + 3] == ["warnings", "warning_kinds"], cols
    assert list(sweep["warning_kinds"]) == ["extrapolation", "extrapolation"], sweep["warning_kinds"]
    cases = json.loads((tmp / "sw/sweep.json").read_text())["cases"]
    assert list(sweep["warnings"]) == [len(c["warnings"]) for c in cases]
    assert all(w["kind"] == "extrapolation" for c in cases for w in c["warnings"])
    # The paper's bilateral tyres report where they pulled; json_normalize names the summary's
    # wheel figures as the sweep columns are named.
    assert (sweep["wheels.4.max_tension_n"] > 0).all()
    flat = pd.json_normalize(meta)
    assert flat.loc[0, "wheels.4.max_tension_n"] == summary.loc["x4", "max_tension_n"]

    # A seat point: comfort in the summary, the seat's accelerations in the history.
    ride = root / "scenarios" / "iso8608_class_c_loaded.toml"
    subprocess.run([vdyn, "run", "-q", "-o", tmp / "ride", ride], check=True)
    history = pd.read_csv(tmp / "ride/iso8608_class_c_loaded/history.csv")
    assert {"a_driver_x", "a_driver_y", "a_driver_z"} <= set(history.columns)
    road = pd.read_csv(tmp / "ride/iso8608_class_c_loaded/road.csv")
    assert list(road.columns) == ["distance_m", "left_m", "right_m"]
    ride_meta = pd.json_normalize(
        json.loads((tmp / "ride/iso8608_class_c_loaded/summary.json").read_text())
    )
    assert ride_meta.loc[0, "comfort.driver.av"] > 0

print("pandas loads history.csv, history.npy (identical), summary.csv, summary.json, sweep.csv and road.csv")
