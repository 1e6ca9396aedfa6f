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
# Wall time of one process, to 0.1 ms.
wall() {
    python3 -c 'import subprocess, sys, time
t = time.perf_counter()
subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL)
print(f"{time.perf_counter() - t:.4f}")' "$@"
}
rss() { /usr/bin/time -f %M "$@" 2>&1 >/dev/null | tail -1; }

echo "== output cost: 30 s hole_loaded, history every step (csv, npy) vs only the two end rows"
for f in csv npy; do
    sed "s/duration = 300.0/duration = 30.0/; s/output_step = 0.1/output_step = 1.0e-4/; s/hole_loaded_300s/every_$f/; s/^initial/history_format = \"$f\"\ninitial/" \
        benches/hole_loaded_300s.toml > "$work/every_$f.toml"
done
sed 's/duration = 300.0/duration = 30.0/; s/output_step = 0.1/output_step = 30.0/; s/hole_loaded_300s/no_output/' \
    benches/hole_loaded_300s.toml > "$work/none.toml"
# Each run replaces the previous run's files ("rerun"); the fresh-directory figure removes them
# first (outside the timing).
for mode in rerun fresh; do
    tn=(); tc=(); tp=()
    for _ in $(seq "$runs"); do
        [ "$mode" = fresh ] && rm -rf "$work/out"
        tn+=("$(wall "$bin" run -q "$work/none.toml" -o "$work/out")")
        [ "$mode" = fresh ] && rm -rf "$work/out"
        tc+=("$(wall "$bin" run -q "$work/every_csv.toml" -o "$work/out")")
        [ "$mode" = fresh ] && rm -rf "$work/out"
        tp+=("$(wall "$bin" run -q "$work/every_npy.toml" -o "$work/out")")
    done
    mn=$(median "${tn[@]}"); mc=$(median "${tc[@]}"); mp=$(median "${tp[@]}")
    echo "$mode: no output median $mn s (${tn[*]})"
    echo "$mode: csv every step median $mc s (${tc[*]}); ratio $(python3 -c "print(f'{$mc/$mn:.2f}')")"
    echo "$mode: npy every step median $mp s (${tp[*]}); ratio $(python3 -c "print(f'{$mp/$mn:.2f}')")"
done
ls -l "$work/out/every_npy/history.npy" | awk '{print "history.npy written every step:", $5, "bytes"}'
"$bin" run -q "$work/every_csv.toml" -o "$work/out"
ls -l "$work/out/every_csv/history.csv" | awk '{print "history.csv written every step:", $5, "bytes"}'

echo "== memory: one hour simulated (36 M steps, 360 001 history rows)"
echo "peak RSS $(rss "$bin" run -q benches/one_hour.toml -o "$work/out") KiB"

echo "== scaling: 2,000-case sweep (stiffness x damping, 40 x 50, default hole_loaded case)"
t1=(); t2=()
for _ in $(seq 3); do
    t1+=("$(wall "$bin" sweep -q --stiffness 0.6..1.38:0.02 --damping 0.52..1.5:0.02 --jobs 1 -o "$work/j1")")
    t2+=("$(wall "$bin" sweep -q --stiffness 0.6..1.38:0.02 --damping 0.52..1.5:0.02 --jobs 2 -o "$work/j2")")
done
m1=$(median "${t1[@]}"); m2=$(median "${t2[@]}")
cmp "$work/j1/sweep.csv" "$work/j2/sweep.csv" && echo "sweep.csv identical for --jobs 1 and 2"
echo "--jobs 1: median $m1 s (${t1[*]}); --jobs 2: median $m2 s (${t2[*]}); speed-up $(python3 -c "print(f'{$m1/$m2:.2f}')")"

echo "== memory: 100,000-case sweep (stiffness x damping, 400 x 250, default hole_loaded case)"
echo "peak RSS $(rss "$bin" sweep -q --stiffness 0.5..2.495:0.005 --damping 0.5..2.99:0.01 -o "$work/big") KiB"
wc -l < "$work/big/sweep.csv" | awk '{print "sweep.csv lines:", $1}'
