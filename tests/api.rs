//! The in-memory API (`vdyn::run`, `vdyn::sweep`) gives what the command line writes: the same
//! files byte for byte when written out, the same `sweep.csv`.

use crate::common::{read, shipped, shipped_names, vdyn};
use std::path::Path;
use vdyn::output::HistoryFormat;
use vdyn::sweep::{Axis, AxisKind, Shard, Sweep};
use vdyn::{RunOptions, Scenario, SweepOptions};

/// The names of the files in `dir` (not the hidden lock file), sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    names
}

/// Every shipped scenario run in memory and written out gives the files of `vdyn run`, byte
/// for byte; the history kept in memory holds the values `history.csv` holds.
#[test]
fn a_run_in_memory_writes_the_files_of_vdyn_run() {
    let tmp = tempfile::TempDir::new().unwrap();
    for name in shipped_names() {
        let file = shipped(&format!("{name}.toml"));
        vdyn()
            .args(["run", file.to_str().unwrap(), "-q", "-o"])
            .arg(tmp.path().join("cli"))
            .assert()
            .success();
        let sc = Scenario::from_file(&file).unwrap();
        let out = vdyn::run(&sc, &RunOptions::default()).unwrap();
        let dir = tmp.path().join("api").join(&name);
        out.write_dir(&dir, HistoryFormat::Csv).unwrap();
        let cli = tmp.path().join("cli").join(&name);
        let files = listing(&cli);
        assert_eq!(listing(&dir), files, "{name}");
        for f in &files {
            assert!(
                std::fs::read(cli.join(f)).unwrap() == std::fs::read(dir.join(f)).unwrap(),
                "{name}/{f} differs"
            );
        }
        // The columns in memory are the file's numbers.
        let h = out.history.as_ref().unwrap();
        let text = read(&cli.join("history.csv"));
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(h.names(), header.as_slice(), "{name}");
        let rows: Vec<&str> = lines.collect();
        assert_eq!(h.rows(), rows.len(), "{name}");
        for k in [0, rows.len() / 2, rows.len() - 1] {
            let cells: Vec<f64> = rows[k].split(',').map(|c| c.parse().unwrap()).collect();
            for (j, v) in cells.iter().enumerate() {
                assert_eq!(h.columns()[j][k].to_bits(), v.to_bits(), "{name} row {k}");
            }
        }
        assert_eq!(out.warnings, out.summary.warnings);
    }
}

/// Without a history the summary is the same.
#[test]
fn a_run_without_history_has_the_same_summary() {
    let sc = Scenario::from_file(&shipped("hole_loaded.toml")).unwrap();
    let with = vdyn::run(&sc, &RunOptions::default()).unwrap();
    let without = vdyn::run(
        &sc,
        &RunOptions {
            history: false,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(without.history.is_none());
    assert_eq!(
        serde_json::to_string(&with.summary).unwrap(),
        serde_json::to_string(&without.summary).unwrap()
    );
}

/// A scenario given as a string is read as its file is, and bad input is an input error
/// naming the key.
#[test]
fn a_scenario_string_is_read_as_its_file_would_be() {
    let path = shipped("hole_loaded.toml");
    let text = read(&path);
    let from_str = Scenario::from_toml_str(&text, path.parent().unwrap()).unwrap();
    let a = vdyn::run(
        &from_str,
        &RunOptions {
            history: false,
            ..Default::default()
        },
    )
    .unwrap();
    let b = vdyn::run(
        &Scenario::from_file(&path).unwrap(),
        &RunOptions {
            history: false,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(a.summary.dofs, b.summary.dofs);
    let missing = Scenario::from_toml_str("[run]\nduration = 1.0\n", Path::new("."));
    let e = missing.expect_err("a scenario without a vehicle is refused");
    assert!(e.is_input(), "{e}");
    assert!(e.to_string().contains("vehicle.sprung_mass"), "{e}");
}

/// `vdyn::sweep` gives the `sweep.csv` of `vdyn sweep` for the same axes, at any number of
/// threads.
#[test]
fn a_sweep_in_memory_gives_the_sweep_csv_of_vdyn_sweep() {
    let tmp = tempfile::TempDir::new().unwrap();
    let file = shipped("speed_bump_loaded.toml");
    vdyn()
        .args([
            "sweep",
            file.to_str().unwrap(),
            "-q",
            "--stiffness",
            "0.8,1.2",
        ])
        .args(["--set", "run.speed_kmh=20,40", "-o"])
        .arg(tmp.path().join("sw"))
        .assert()
        .success();
    let source =
        vdyn::scenario::ScenarioSource::new(read(&file), &file, file.parent().unwrap()).unwrap();
    let plan = Sweep {
        base: source.scenario().unwrap(),
        source: Some(std::sync::Arc::new(source)),
        axes: vec![
            Axis::key("run.speed_kmh", vec![20.0, 40.0]),
            Axis::factor(AxisKind::Stiffness, vec![0.8, 1.2]),
        ],
        shard: Shard::ALL,
        histories: None,
        method: vdyn::sweep::SweepMethod::Time,
        points: vdyn::analysis::spectral::DEFAULT_POINTS,
    };
    let expected = read(&tmp.path().join("sw/sweep.csv"));
    for jobs in [1, 3] {
        let out = vdyn::sweep(
            &plan,
            &SweepOptions {
                jobs,
                keep_cases: true,
                cancel: None,
            },
        )
        .unwrap();
        assert_eq!(out.csv, expected, "jobs = {jobs}");
        assert_eq!(out.cases.len(), 4);
        assert_eq!(out.outcome.done, 4);
        assert!(out.outcome.missing.is_empty());
    }
}

/// A sweep of `speed_bump_loaded` over `n` stiffness factors.
fn stiffness_sweep(n: usize) -> Sweep {
    let file = shipped("speed_bump_loaded.toml");
    let source =
        vdyn::scenario::ScenarioSource::new(read(&file), &file, file.parent().unwrap()).unwrap();
    Sweep {
        base: source.scenario().unwrap(),
        source: Some(std::sync::Arc::new(source)),
        axes: vec![Axis::factor(
            AxisKind::Stiffness,
            (0..n).map(|i| 0.8 + 0.4 * i as f64 / n as f64).collect(),
        )],
        shard: Shard::ALL,
        histories: None,
        method: vdyn::sweep::SweepMethod::Time,
        points: vdyn::analysis::spectral::DEFAULT_POINTS,
    }
}

/// A cancelled token stops the run and the sweep under it (on every worker thread of the
/// sweep) with `Interrupted`, and only those: a run beside them under no token, or under a
/// token reset, runs to its end and gives what an undisturbed run gives.
#[test]
fn a_cancel_token_stops_its_own_call_and_no_other() {
    let sc = Scenario::from_file(&shipped("hole_loaded.toml")).unwrap();
    let quiet = RunOptions {
        history: false,
        ..Default::default()
    };
    let undisturbed = vdyn::run(&sc, &quiet).unwrap().summary;
    let token = vdyn::CancelToken::new();
    token.cancel();
    let cancelled = RunOptions {
        history: false,
        cancel: Some(token.clone()),
    };
    match vdyn::run(&sc, &cancelled) {
        Err(vdyn::Error::Interrupted { signal }) => assert_eq!(signal, libc::SIGINT),
        other => panic!("a cancelled run gave {other:?}"),
    }
    // Two worker threads, neither of them the caller's: each must see the caller's token.
    let plan = stiffness_sweep(4);
    let options = SweepOptions {
        jobs: 2,
        keep_cases: false,
        cancel: Some(token.clone()),
    };
    assert!(matches!(
        vdyn::sweep(&plan, &options),
        Err(vdyn::Error::Interrupted { .. })
    ));
    // Cancelled while it runs, from the progress callback (another thread than the caller's),
    // with an uncancelled run going on beside it.
    let running = vdyn::CancelToken::new();
    let options = SweepOptions {
        jobs: 2,
        keep_cases: false,
        cancel: Some(running.clone()),
    };
    let plan = stiffness_sweep(40);
    let (swept, beside) = std::thread::scope(|s| {
        let beside = s.spawn(|| vdyn::run(&sc, &quiet));
        let swept = vdyn::sweep_with_progress(&plan, &options, &|| running.cancel());
        (swept, beside.join().unwrap())
    });
    assert!(matches!(swept, Err(vdyn::Error::Interrupted { .. })));
    assert_eq!(beside.unwrap().summary, undisturbed);
    // The caller's thread is under no token afterwards, and a reset token runs to the end.
    assert_eq!(vdyn::run(&sc, &quiet).unwrap().summary, undisturbed);
    token.reset();
    assert_eq!(vdyn::run(&sc, &cancelled).unwrap().summary, undisturbed);
}

/// A token the caller runs under ([`vdyn::CancelToken::run`]) stops the calls inside it, also
/// those with a token of their own (tokens nest), and does not leak into the other jobs of a
/// rayon pool whose worker waits for a sweep under it.
#[test]
fn a_cancel_token_holds_for_the_calls_it_wraps_and_only_for_them() {
    let sc = Scenario::from_file(&shipped("hole_loaded.toml")).unwrap();
    let quiet = RunOptions {
        history: false,
        ..Default::default()
    };
    let outer = vdyn::CancelToken::new();
    outer.cancel();
    let inner = RunOptions {
        history: false,
        cancel: Some(vdyn::CancelToken::new()),
    };
    for options in [&quiet, &inner] {
        assert!(matches!(
            outer.run(|| vdyn::run(&sc, options)),
            Err(vdyn::Error::Interrupted { .. })
        ));
    }
    let plan = stiffness_sweep(4);
    let sweep_options = SweepOptions {
        jobs: 2,
        keep_cases: false,
        cancel: None,
    };
    assert!(matches!(
        outer.run(|| vdyn::sweep(&plan, &sweep_options)),
        Err(vdyn::Error::Interrupted { .. })
    ));
    let undisturbed = vdyn::run(&sc, &quiet).unwrap().summary;
    // One worker: while the sweep's caller waits for the sweep's own pool, it runs the other
    // half of the join, which is no part of the sweep and must not stop with it.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let token = vdyn::CancelToken::new();
    let options = SweepOptions {
        jobs: 2,
        keep_cases: false,
        cancel: Some(token.clone()),
    };
    let plan = stiffness_sweep(40);
    let (_, beside) = pool.install(|| {
        rayon::join(
            || vdyn::sweep(&plan, &options),
            || {
                token.cancel();
                vdyn::run(&sc, &quiet)
            },
        )
    });
    assert_eq!(beside.unwrap().summary, undisturbed);
}
