#!/usr/bin/env bash
# Whole-process speed of vdyn against the plain C reference implementation of the same case
# (loaded truck, nonlinear curves, 1 m x 0.15 m hole on the right at 40 km/h, 300 s = 3 M RK4
# steps), run back to back, medians of RUNS runs each.
#   usage: scripts/bench_vs_c.sh PATH/TO/rk4_ref.c [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
src=${1:?path to rk4_ref.c}
runs=${2:-5}
curves=curves
# Same program, final state and peak printed with 12 decimals so they can be compared to 1e-9.
sed -e "s/%.9f/%.12f/g; s/%.9e/%.12e/g; s/peak %.6f/peak %.12f/" "$src" > target/rk4_ref.c
cc -O3 -march=native -o target/rk4_ref target/rk4_ref.c -lm
cargo build --release --quiet
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python3 - "$runs" "$out" "$curves" <<'PY'
import json, statistics, subprocess, sys, time
runs, out, curves = int(sys.argv[1]), sys.argv[2], sys.argv[3]
steps = 3_000_000
c_cmd = ["target/rk4_ref", "300", "1e-4", curves]
v_cmd = ["target/release/vdyn", "run", "-q", "benches/hole_loaded_300s.toml", "-o", out]
tc, tv, c_line = [], [], ""
for _ in range(runs):
    t = time.perf_counter(); c_line = subprocess.run(c_cmd, check=True, capture_output=True, text=True).stdout; tc.append(time.perf_counter() - t)
    t = time.perf_counter(); subprocess.run(v_cmd, check=True); tv.append(time.perf_counter() - t)
mc, mv = statistics.median(tc), statistics.median(tv)
print(f"C reference : median {mc:.3f} s  {steps / mc / 1e6:.2f} Msteps/s  (runs: {', '.join(f'{x:.3f}' for x in tc)})")
print(f"vdyn        : median {mv:.3f} s  {steps / mv / 1e6:.2f} Msteps/s  (runs: {', '.join(f'{x:.3f}' for x in tv)})")
print(f"ratio       : vdyn runs {mc / mv:.2f}x the C program's steps/s")
f = c_line.split()
c_xp, c_peak = float(f[f.index("xp") + 1]), float(f[f.index("peak") + 1])
c_th2 = float(f[f.index("th2") + 1])
s = json.load(open(f"{out}/hole_loaded_300s/summary.json"))
with open(f"{out}/hole_loaded_300s/history.csv") as h:
    last = h.readlines()[-1].split(",")
v_xp, v_th2 = float(last[9]), float(last[11])
v_peak = max(abs(s["dofs"]["xp"]["min"]), abs(s["dofs"]["xp"]["max"]))
print(f"final xp    : C {c_xp:.12f}  vdyn {v_xp:.12f}  |diff| {abs(c_xp - v_xp):.1e} m")
print(f"final theta2: C {c_th2:.12e}  vdyn {v_th2:.12e}  |diff| {abs(c_th2 - v_th2):.1e} rad")
print(f"peak |xp|   : C {c_peak:.12f}  vdyn {v_peak:.12f}  |diff| {abs(c_peak - v_peak):.1e} m ")
PY
