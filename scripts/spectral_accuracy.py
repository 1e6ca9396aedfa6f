#!/usr/bin/env python3
"""The spectral method against the time domain on a long ISO 8608 class C road.

For the loaded and the unloaded truck (the shipped class C scenarios, nonlinear curves,
unilateral tyres) on 1 km of the road at 40, 60 and 90 km/h: a `vdyn run` over the road
window (`duration = "road"`, `[metrics] window = "road"`) and `vdyn spectral` with
`[spectral] linearisation = "tangent"` and `"statistical"`. Prints a Markdown table of the
time-domain values and the spectral ones' relative errors, and, for reading the misses, the
time-domain excess kurtosis of each suspension deflection and the share of time on a stop.

    usage: scripts/spectral_accuracy.py [VDYN] [LENGTH_M]
"""
import csv
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VDYN = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target/release/vdyn")
LENGTH = float(sys.argv[2]) if len(sys.argv) > 2 else 1000.0
SPEEDS = [40.0, 60.0, 90.0]
LOADS = ["loaded", "unloaded"]
AXES = ["x", "y", "z", "roll", "pitch"]


def scenario(load, work, linearisation):
    """The shipped scenario with the window and the linearisation set."""
    text = (ROOT / f"scenarios/iso8608_class_c_{load}.toml").read_text()
    # Named after the file: each variant writes its own output directory.
    text = "\n".join(l for l in text.splitlines() if not l.startswith("name ="))
    text = text.replace("[road]", f'[metrics]\nwindow = "road"\n\n[spectral]\nlinearisation = "{linearisation}"\n\n[road]', 1)
    path = work / f"{load}_{linearisation}.toml"
    path.write_text(text)
    return path


def sets(speed):
    return ["--set", f"road.length={LENGTH}", "--set", f"run.speed_kmh={speed}"]


def time_domain(path, speed, out):
    subprocess.run([VDYN, "run", str(path), *sets(speed), "-o", str(out)], check=True, capture_output=True)
    d = out / path.stem
    s = json.loads((d / "summary.json").read_text())
    v = {}
    c = s["comfort"]["driver"]
    for a in AXES:
        v[f"aw_{a}"] = c[a]["aw"]
    v["av"] = c["av"]
    for q in ["xp", "theta1", "theta2"]:
        v[f"rms_{q}"] = s["dofs"][q]["rms"]
    for i in "1234":
        v[f"travel{i}"] = s["travel"][i]["rms_m"]
        v[f"dlc{i}"] = s["wheels"][i]["dynamic_load_coefficient"]
    window = s["window"]
    span = window["to_s"] - window["from_s"]
    stop = {i: (s["travel"][i]["bump_stop_s"] + s["travel"][i]["rebound_stop_s"]) / span for i in "1234"}
    kurt = kurtosis(d / "history.csv", window["from_s"], window["to_s"])
    lifts = sum(s["wheels"][i]["lift_offs"] for i in "1234")
    return v, stop, kurt, lifts


def kurtosis(history, t0, t1):
    """Excess kurtosis of susp_defl1..4 over [t0, t1]."""
    cols = {f"susp_defl{i}": [] for i in "1234"}
    with open(history) as f:
        for row in csv.DictReader(f):
            t = float(row["t"])
            if t0 <= t <= t1:
                for k in cols:
                    cols[k].append(float(row[k]))
    out = {}
    for k, x in cols.items():
        n = len(x)
        m = sum(x) / n
        m2 = sum((y - m) ** 2 for y in x) / n
        m4 = sum((y - m) ** 4 for y in x) / n
        out[k[-1]] = m4 / (m2 * m2) - 3.0
    return out


def spectral(path, speed, out):
    subprocess.run([VDYN, "spectral", str(path), *sets(speed), "-o", str(out)], check=True, capture_output=True)
    s = json.loads((out / path.stem / "spectral.json").read_text())
    v = {}
    c = s["comfort"]["driver"]
    for a in AXES:
        v[f"aw_{a}"] = c[a]
    v["av"] = c["av"]
    for q in ["xp", "theta1", "theta2"]:
        v[f"rms_{q}"] = s["rms"][q]
    for i in "1234":
        v[f"travel{i}"] = s["rms"][f"susp_defl{i}"]
        v[f"dlc{i}"] = s["dynamic_load_coefficient"][i]
    return v, s["iterations"], max(s["lift_off_probability"].values())


def main():
    keys = [f"aw_{a}" for a in AXES] + ["av", "rms_xp", "rms_theta1", "rms_theta2"]
    keys += [f"travel{i}" for i in "1234"] + [f"dlc{i}" for i in "1234"]
    goal = {k: (15.0 if k.startswith("dlc") else 10.0) for k in keys}
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for load in LOADS:
            for speed in SPEEDS:
                td, stop, kurt, lifts = time_domain(scenario(load, work, "tangent"), speed, work / "td")
                tan, _, _ = spectral(scenario(load, work, "tangent"), speed, work / "tan")
                sta, iters, p_lift = spectral(scenario(load, work, "statistical"), speed, work / "sta")
                rows.append((load, speed, td, tan, sta, iters, p_lift, stop, kurt, lifts))
    print(f"Road: ISO 8608 class C, {LENGTH:g} m, seed 1, isotropic tracks; driver seat; errors of the spectral values against the time domain, %.")
    print("Goal: within 10 % (15 % for the dynamic load coefficients). tan = tangent, stat = statistical.\n")
    head = "| quantity | " + " | ".join(f"{l} {s:g} km/h: time / tan / stat" for l, s, *_ in rows) + " |"
    print(head)
    print("|" + "---|" * (1 + len(rows)))
    for k in keys:
        cells = []
        for _, _, td, tan, sta, *_ in rows:
            e = lambda v: 100.0 * (v[k] - td[k]) / td[k]
            mark = lambda v: "" if abs(e(v)) <= goal[k] else " ✗"
            cells.append(f"{td[k]:.4g} / {e(tan):+.1f}{mark(tan)} / {e(sta):+.1f}{mark(sta)}")
        print(f"| {k} | " + " | ".join(cells) + " |")
    print("\n| case | iterations | max lift-off probability | time-domain lift-offs | excess kurtosis susp_defl 1..4 | share of time on a stop 1..4 |")
    print("|---|---|---|---|---|---|")
    for load, speed, td, tan, sta, iters, p_lift, stop, kurt, lifts in rows:
        k = " ".join(f"{kurt[i]:+.2f}" for i in "1234")
        s = " ".join(f"{stop[i]:.3f}" for i in "1234")
        print(f"| {load} {speed:g} km/h | {iters} | {p_lift:.2e} | {lifts} | {k} | {s} |")
    worst = {name: max(abs(100.0 * (r[idx][k] - r[2][k]) / r[2][k]) for r in rows for k in keys) for name, idx in [("tangent", 3), ("statistical", 4)]}
    print(f"\nlargest error: tangent {worst['tangent']:.1f} %, statistical {worst['statistical']:.1f} %")


if __name__ == "__main__":
    main()
