"""`vdyn psd` against an independent Welch estimate: scipy.signal.welch with the conventions
docs/model.md states (Hann, 50 % overlap, mean removed per segment, one-sided density), value
for value. The binary is $VDYN_BIN (default: target/release/vdyn of the checkout)."""

import csv
import json
import os
import subprocess
from pathlib import Path

import pytest

np = pytest.importorskip("numpy")
signal = pytest.importorskip("scipy.signal")

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("VDYN_BIN", str(ROOT / "target" / "release" / "vdyn"))


@pytest.mark.parametrize("fs,segment_s,n", [(1000.0, 1.0, 12_345), (128.0, 2.0, 4_000), (50.0, 0.5, 999)])
def test_psd_equals_scipy_welch(tmp_path, fs, segment_s, n):
    rng = np.random.default_rng(20261222)
    t = np.arange(n) / fs
    # A sine, coloured noise and an offset, in two columns.
    a = 0.3 * np.sin(2 * np.pi * 7.3 * t) + rng.normal(0.0, 0.1, n) + 1.5
    b = np.cumsum(rng.normal(0.0, 1.0, n)) * 1e-3
    path = tmp_path / "rec.csv"
    with open(path, "w") as f:
        f.write("time,a,b\n")
        for row in zip(t, a, b):
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    out = tmp_path / "out.csv"
    r = subprocess.run(
        [BIN, "psd", str(path), "--time-column", "time", "--column", "a", "--column", "b",
         "--segment", str(segment_s), "-o", str(out)],
        capture_output=True, text=True,
    )
    assert r.returncode == 0, r.stderr
    with open(out) as f:
        rows = list(csv.DictReader(f))
    nperseg = int(round(segment_s * fs))
    meta = json.loads((tmp_path / "out.json").read_text())
    assert meta["segment_samples"] == nperseg
    assert meta["df_hz"] == pytest.approx(fs / nperseg, rel=1e-12)
    for col, x in (("a", a), ("b", b)):
        f_ref, g_ref = signal.welch(
            x, fs, window="hann", nperseg=nperseg, noverlap=nperseg // 2, detrend="constant"
        )
        f_got = np.array([float(r["f_hz"]) for r in rows])
        g_got = np.array([float(r[f"{col}_psd"]) for r in rows])
        assert len(g_got) == len(g_ref)
        np.testing.assert_allclose(f_got, f_ref, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(g_got, g_ref, rtol=1e-9, atol=1e-12 * g_ref.max())
