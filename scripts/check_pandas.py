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
    assert len(csv) == 3001 and len(csv.columns) == 38, csv.shape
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

print("pandas loads history.csv, history.npy (identical), summary.csv and sweep.csv")
