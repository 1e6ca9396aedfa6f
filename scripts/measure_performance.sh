#!/usr/bin/env bash
# Reproduce the figures of docs/performance.md: whole-process medians of release builds.
#   usage: scripts/measure_performance.sh PATH/TO/rk4_ref.c [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
src=${1:?path to rk4_ref.c}
runs=${2:-5}
cargo build --release --quiet
bin=target/release/vdyn
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "machine: $(nproc) cores, $(uname -m)"

echo "== vdyn vs the C reference (300 s hole_loaded, 3 M steps)"
scripts/bench_vs_c.sh "$src" "$runs"

median() { python3 -c 'import statistics,sys; print(f"{statistics.median(map(float, sys.argv[1:])):.3f}")' "$@"; }
wall() { /usr/bin/time -f %e "$@" 2>&1 >/dev/null | tail -1; }
rss() { /usr/bin/time -f %M "$@" 2>&1 >/dev/null | tail -1; }

echo "== output cost: 30 s hole_loaded, history every step vs only the two end rows"
sed 's/duration = 300.0/duration = 30.0/; s/output_step = 0.1/output_step = 1.0e-4/; s/hole_loaded_300s/every_step/' \
    benches/hole_loaded_300s.toml > "$work/every.toml"
sed 's/duration = 300.0/duration = 30.0/; s/output_step = 0.1/output_step = 30.0/; s/hole_loaded_300s/no_output/' \
    benches/hole_loaded_300s.toml > "$work/none.toml"
te=(); tn=()
for _ in $(seq "$runs"); do
    tn+=("$(wall "$bin" run -q "$work/none.toml" -o "$work/out")")
    te+=("$(wall "$bin" run -q "$work/every.toml" -o "$work/out")")
done
me=$(median "${te[@]}"); mn=$(median "${tn[@]}")
echo "every step: median $me s (${te[*]}); no output: median $mn s (${tn[*]}); ratio $(python3 -c "print(f'{$me/$mn:.1f}')")"
ls -l "$work/out/every_step/history.csv" | awk '{print "history.csv written every step:", $5, "bytes"}'

echo "== memory: one hour simulated (36 M steps, 360 001 history rows)"
echo "peak RSS $(rss "$bin" run -q benches/one_hour.toml -o "$work/out") KiB"

echo "== scaling: 2,000-case sweep (stiffness x damping, 40 x 50, default hole_loaded case)"
t1=(); t2=()
for _ in $(seq 3); do
    t1+=("$(wall "$bin" sweep -q --stiffness 0.6..1.38:0.02 --damping 0.51..1.5:0.02 --jobs 1 -o "$work/j1")")
    t2+=("$(wall "$bin" sweep -q --stiffness 0.6..1.38:0.02 --damping 0.51..1.5:0.02 --jobs 2 -o "$work/j2")")
done
m1=$(median "${t1[@]}"); m2=$(median "${t2[@]}")
cmp "$work/j1/sweep.csv" "$work/j2/sweep.csv" && echo "sweep.csv identical for --jobs 1 and 2"
echo "--jobs 1: median $m1 s (${t1[*]}); --jobs 2: median $m2 s (${t2[*]}); speed-up $(python3 -c "print(f'{$m1/$m2:.2f}')")"

echo "== memory: 100,000-case sweep (stiffness x damping, 400 x 250, default hole_loaded case)"
echo "peak RSS $(rss "$bin" sweep -q --stiffness 0.5..2.495:0.005 --damping 0.5..2.99:0.01 -o "$work/big") KiB"
wc -l < "$work/big/sweep.csv" | awk '{print "sweep.csv lines:", $1}'
