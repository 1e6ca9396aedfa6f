//! Criterion benchmarks of the hot paths: the equations of motion, RK4 steps, a whole
//! hole_loaded run and a 100-case sweep. Run with `cargo bench`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use std::path::Path;
use vdyn::integrate::{NoObserver, Rk4};
use vdyn::model::{CornerRecord, Scratch, NSTATE};
use vdyn::sweep::{Axis, AxisKind, Shard, Sweep};
use vdyn::{Scenario, Simulation};

fn hole_loaded() -> Simulation {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/hole_loaded.toml");
    Simulation::prepare(Scenario::from_file(&path).expect("scenario")).expect("prepare")
}

fn benches(c: &mut Criterion) {
    let sim = hole_loaded();
    let y = sim.initial_state;

    c.bench_function("equations_of_motion", |b| {
        let mut dy = [0.0; NSTATE];
        let mut scratch = Scratch::default();
        let mut rec = CornerRecord::default();
        b.iter(|| {
            sim.model.deriv::<false>(
                black_box(0.2),
                black_box(&y),
                &mut dy,
                &mut scratch,
                &mut rec,
            );
            black_box(dy[11])
        })
    });

    let mut g = c.benchmark_group("rk4");
    g.throughput(Throughput::Elements(1000));
    g.bench_function("1000_steps", |b| {
        b.iter(|| {
            let mut rk4 = Rk4 {
                step: 1e-4,
                steps: 1000,
            };
            vdyn::integrate::integrate(&sim.model, &mut rk4, black_box(y), &mut NoObserver, &mut [])
                .expect("run")
        })
    });
    g.finish();

    let mut g = c.benchmark_group("runs");
    g.sample_size(20);
    g.bench_function("hole_loaded_summary", |b| {
        b.iter(|| sim.run_summary().expect("run").0.dofs.0[4].amplitude)
    });
    g.finish();

    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    let grid: Vec<f64> = (0..10).map(|i| 0.7 + 0.06 * i as f64).collect();
    let sweep = Sweep {
        base: sim.scenario.clone(),
        source: None,
        axes: vec![
            Axis::factor(AxisKind::Stiffness, grid.clone()),
            Axis::factor(AxisKind::Damping, grid),
        ],
        shard: Shard::ALL,
        histories: None,
        method: vdyn::sweep::SweepMethod::Time,
        points: vdyn::analysis::spectral::DEFAULT_POINTS,
    };
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    g.throughput(Throughput::Elements(100));
    g.bench_function("hole_loaded_100_cases_all_cores", |b| {
        b.iter(|| {
            sweep
                .run(jobs, &|| {}, None, &mut |_| Ok(()))
                .expect("sweep")
                .done
        })
    });
    g.finish();
}

criterion_group!(core, benches);
criterion_main!(core);
