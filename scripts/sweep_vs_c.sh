#!/usr/bin/env bash
# The 10 201-case stiffness x damping study with the adaptive method on all cores, against the
# time the plain C reference would take for the same cases at its fixed 1e-4 s step on one core
# (cases x 30 000 steps at the C program's measured steps/s), run back to back, medians of RUNS.
#   usage: scripts/sweep_vs_c.sh PATH/TO/rk4_ref.c [RUNS] [INTEGRATOR]
set -euo pipefail
cd "$(dirname "$0")/.."
src=${1:?path to rk4_ref.c}
runs=${2:-3}
integrator=${3:-dopri5}
cc -O3 -march=native -o target/rk4_ref "$src" -lm
cargo build --release --quiet
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python3 - "$runs" "$out" "$integrator" <<'PY'
import statistics, subprocess, sys, time
runs, out, integrator = int(sys.argv[1]), sys.argv[2], sys.argv[3]
cases, steps_per_case, c_steps = 101 * 101, 30_000, 3_000_000
c_cmd = ["target/rk4_ref", "300", "1e-4", "curves"]
v_cmd = ["target/release/vdyn", "sweep", "--stiffness", "0.5..1.5:0.01", "--damping",
         "0.5..1.5:0.01", "--integrator", integrator, "-q", "-o", out]
tc, tv = [], []
for _ in range(runs):
    t = time.perf_counter(); subprocess.run(c_cmd, check=True, capture_output=True); tc.append(time.perf_counter() - t)
    t = time.perf_counter(); subprocess.run(v_cmd, check=True); tv.append(time.perf_counter() - t)
mc, mv = statistics.median(tc), statistics.median(tv)
rate = c_steps / mc
c_total = cases * steps_per_case / rate
print(f"C reference : median {mc:.3f} s for {c_steps} steps, {rate / 1e6:.2f} Msteps/s (runs: {', '.join(f'{x:.3f}' for x in tc)})")
print(f"C, {cases} cases x {steps_per_case} steps: {c_total:.1f} s")
print(f"vdyn sweep ({integrator}): median {mv:.2f} s (runs: {', '.join(f'{x:.2f}' for x in tv)})")
print(f"ratio       : {c_total / mv:.1f}x faster than the C program would be")
PY
