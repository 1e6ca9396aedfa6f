//! `vdyn sweep`: orchestration, progress bar and files; the work is in `vdyn::sweep`.

use super::UsageError;
use crate::cli::{axis_flag, SweepArgs};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use vdyn::output::{OutputLock, OutputSet};
use vdyn::scenario::ScenarioSource;
use vdyn::sweep::{
    self, Axis, AxisKind, CaseReader, CaseResult, CaseStatus, InputFile, Previous, Shard, Sweep,
    SweepHeader, SweepMethod, SweepWriter,
};
use vdyn::{Simulation, DOF_NAMES};

/// The base scenario of `vdyn sweep` when none is given: the paper's stiffness and damping
/// study case (loaded truck, nonlinear curves, 1 m x 0.15 m hole under the right wheels at
/// 40 km/h).
const DEFAULT_SCENARIO: &str = include_str!("../../scenarios/hole_loaded.toml");

/// The progress bar's speed: whole cases per second (`45 cases/s`), one decimal below 10, or
/// seconds per case when a case takes longer than a second (`2.5 s/case`).
fn case_rate(per_sec: f64) -> String {
    if !per_sec.is_finite() || per_sec <= 0.0 {
        "- cases/s".into()
    } else if per_sec >= 10.0 {
        format!("{per_sec:.0} cases/s")
    } else if per_sec >= 1.0 {
        format!("{per_sec:.1} cases/s")
    } else {
        format!("{:.1} s/case", 1.0 / per_sec)
    }
}

fn usage<E: std::fmt::Display>(e: E) -> anyhow::Error {
    UsageError(e.to_string()).into()
}

pub fn run(args: &SweepArgs) -> Result<ExitCode> {
    let (text, file, dir) = match &args.scenario {
        Some(p) => (
            vdyn::error::read_text(p)?,
            p.clone(),
            p.parent().unwrap_or(Path::new(".")).to_path_buf(),
        ),
        None => (
            DEFAULT_SCENARIO.to_string(),
            PathBuf::from("<built-in hole_loaded>"),
            PathBuf::from("."),
        ),
    };
    let mut source = ScenarioSource::new(text, &file, &dir)?;
    if let Some(format) = args.history_format {
        // As a key of the scenario, so that every case, keys set or not, has it.
        source.set(
            "run.history_format",
            toml::Value::String(format.name().into()),
        )?;
    }
    if let Some(method) = args.integrator {
        source.set("run.integrator", toml::Value::String(method.name().into()))?;
    }
    let base = source.scenario()?;
    let spectral = args.method == SweepMethod::Spectral;
    if spectral {
        // What only a run has: refused rather than ignored.
        for (given, flag) in [
            (args.keep_histories, "--keep-histories"),
            (args.integrator.is_some(), "--integrator"),
        ] {
            if given {
                return Err(usage(format!(
                    "{flag}: a spectral sweep (--method spectral) runs no time-domain case"
                )));
            }
        }
    } else if args.points.is_some() {
        return Err(usage(
            "--points: the grid of the spectral method, for --method spectral",
        ));
    }
    let points = args
        .points
        .unwrap_or(vdyn::analysis::spectral::DEFAULT_POINTS);
    if spectral {
        // The grid and the road before anything else: a sweep of a road the method cannot
        // take fails at once, not case by case.
        // The base case must be valid (its road an ISO 8608 one): a broken base makes every
        // case fail.
        vdyn::SpectralOptions { points }.check()?;
        Simulation::prepare_at_rest(base.clone())?.spectral(points)?;
    } else {
        Simulation::prepare(base.clone())?;
    }
    if !(args.step > 0.0 && args.step.is_finite()) {
        return Err(usage(format!("--step must be > 0, got {}", args.step)));
    }
    let mut axes = key_axes(&args.set, args.step)?;
    for (kind, range) in &args.axes.0 {
        let values = sweep::parse_range(range, args.step)
            .map_err(|e| usage(format!("{}: {e}", axis_flag(*kind))))?;
        axes.push(Axis::factor(*kind, values));
    }
    if axes.is_empty() {
        return Err(usage(no_axis_message()));
    }
    if args.plot && axes.len() > 2 {
        return Err(usage(format!(
            "--plot: a sweep figure needs 1 or 2 axes, this sweep has {}",
            axes.len()
        )));
    }
    // The product is counted first: a sweep of too many cases is refused at once, not after
    // validating a million values of each key axis.
    let total = sweep::case_count(&axes).map_err(usage)?;
    // Every value of every key, before any case runs (and before any output is written). A
    // million values take a while: SIGINT and SIGTERM stop it, with nothing written.
    for axis in &axes {
        if let Some(key) = axis.param.key() {
            for (i, v) in axis.values.iter().enumerate() {
                if i % 1024 == 0 {
                    vdyn::interrupt::check()?;
                }
                source
                    .with_numbers(&[(key, *v)])
                    .with_context(|| format!("--set {key}={v}"))?;
            }
        }
    }
    let shard = match &args.shard {
        Some(s) => Shard::parse(s).map_err(usage)?,
        None => Shard::ALL,
    };
    // Any `--shard K/N` writes its shard file, `0/1` (a one-task array job) included; only a
    // sweep without the flag writes `sweep.csv` and `sweep.json`.
    let sharded = args.shard.is_some();
    shard
        .check_fits(total)
        .map_err(|e| usage(format!("--shard: {e}")))?;
    let jobs = match args.jobs {
        Some(0) => return Err(usage("--jobs must be at least 1")),
        Some(n) if n > sweep::MAX_JOBS => {
            return Err(usage(format!(
                "--jobs {n}: at most {} threads",
                sweep::MAX_JOBS
            )))
        }
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let n_run = shard.indices(total).count();
    // One thread per case at most: more would only start and stop.
    let jobs = jobs.min(n_run.max(1));
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("creating {}", args.output.display()))?;
    // Held until the end: no other vdyn writes these files (or reads them to resume) meanwhile.
    let _locks = lock_outputs(&args.output, shard, sharded)?;
    let source = std::sync::Arc::new(source);
    let sw = Sweep {
        base,
        source: Some(source.clone()),
        axes,
        shard,
        histories: args.keep_histories.then(|| args.output.join("cases")),
        method: args.method,
        points,
    };
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(n_run as u64).with_style(
            ProgressStyle::with_template(
                "{bar:40} {pos}/{len} cases  {rate}  ETA {eta}  [{elapsed_precise}]",
            )
            .map(|style| {
                style.with_key(
                    "rate",
                    |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                        let _ = w.write_str(&case_rate(state.per_sec()));
                    },
                )
            })
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        )
    };
    let header = SweepHeader {
        vdyn_version: sweep::VERSION.into(),
        method: sw.method,
        points: spectral.then_some(points),
        scenario: sw.base.name.clone(),
        scenario_toml: source.recorded_text(),
        axes: sw.axes.clone(),
        total_cases: total,
        shard,
        corner_columns: sw.corner_columns(),
        files: source
            .files()
            .texts()
            .iter()
            .map(|(path, text)| InputFile::new(path, text))
            .collect(),
    };
    let written = SweepWriter::paths(&header, sharded, &args.output);
    let mut previous = if args.resume {
        previous_run(&header, &sw, &written)?
    } else {
        None
    };
    let mut writer = SweepWriter::create(&header, sharded, &args.output)?;
    // Only small sweeps are printed as a table; results are not otherwise kept in memory.
    let keep = !args.quiet && n_run <= 50 && !sharded;
    let mut shown = Vec::new();
    let mut failures = Vec::new();
    let mut warnings = sweep::WarningTally::default();
    // Cases without a history of this run: failed ones (and, below, missing ones).
    let mut unkept = Vec::new();
    let started = Instant::now();
    let outcome = sw
        .run(jobs, &|| bar.inc(1), previous.as_mut(), &mut |r| {
            if keep {
                shown.push(r.clone());
            }
            warnings.add_case(r);
            if r.status == CaseStatus::Failed {
                unkept.push(r.case);
                if failures.len() < 20 {
                    failures.push(format!("case {} failed: {}", r.case, r.message));
                }
            }
            writer.push(r)
        })
        .map_err(|e| match e {
            vdyn::Error::ThreadPool { .. } => anyhow::Error::from(e).context("--jobs"),
            other => other.into(),
        })?;
    drop(previous);
    let mut set = OutputSet::new();
    for f in writer.finish(&outcome.missing)? {
        // An interrupted sweep commits only its JSON file, which says what is missing: a
        // `sweep.csv` of part of the cases would read as a finished table.
        if outcome.missing.is_empty() || f.target().extension().is_some_and(|e| e == "json") {
            set.add(f);
        } else {
            set.remove(f.target().to_path_buf());
        }
    }
    stale_sweep_files(&mut set, &args.output, shard, sharded)?;
    set.commit()?;
    unkept.extend_from_slice(&outcome.missing);
    unkept.sort_unstable();
    remove_stale_histories(&args.output, &sw, total, args.keep_histories, &unkept);
    bar.finish_and_clear();
    let (done, failed) = (outcome.done, outcome.failed);
    if let Some(signal) = outcome.signal {
        eprintln!(
            "interrupted: {done} of {n_run} cases written to {} (no {} until the sweep is \
             complete); the same command with --resume runs the other {}",
            written
                .last()
                .map_or(String::new(), |p| p.display().to_string()),
            sweep::CSV_NAME,
            outcome.missing.len()
        );
        return Err(vdyn::Error::Interrupted { signal }.into());
    }
    let seconds = started.elapsed().as_secs_f64();
    if !args.quiet {
        if keep {
            print_table(&sw.axes, &shown, spectral);
        }
        println!(
            "{done} of {total} cases ({failed} failed) in {seconds:.2} s on {jobs} thread(s) -> {}",
            written
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if args.plot && !sharded {
        super::plot::sweep_dir(&args.output, &args.output, &args.metrics)?;
    }
    if !args.quiet {
        super::print_warning_kinds(&sw.axes, &warnings);
    }
    for f in &failures {
        eprintln!("{f}");
    }
    if failed > failures.len() {
        eprintln!(
            "... and {} more failed cases (see the status column)",
            failed - failures.len()
        );
    }
    if let Some(e) = super::denied(&warnings, "case").filter(|_| args.deny_warnings) {
        return Err(e);
    }
    Ok(if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// Lock the outputs of this sweep in `dir` ([`vdyn::output::OutputLock`]): the whole directory
/// for a whole sweep; for a shard (`sharded`), the directory shared with its sibling shards,
/// its own shard file set exclusively, and its split N shared, refused while shards of another
/// split M write there (they would remove each other's files and write the same histories).
fn lock_outputs(dir: &Path, shard: Shard, sharded: bool) -> Result<Vec<OutputLock>> {
    if !sharded {
        return Ok(vec![OutputLock::exclusive(dir)?]);
    }
    let (k, n) = (shard.index, shard.count);
    let split_lock = |m: usize| format!(".vdyn-split-{m}.lock");
    let locks = vec![
        OutputLock::shared(dir)?,
        OutputLock::exclusive_named(
            dir,
            &format!(".vdyn-shard-{k}-of-{n}.lock"),
            &format!("shard {k}/{n} of this sweep"),
        )?,
        OutputLock::shared_named(dir, &split_lock(n), "the shards of another split")?,
    ];
    let entries = std::fs::read_dir(dir).map_err(|error| vdyn::Error::Read {
        path: dir.to_path_buf(),
        error,
    })?;
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(m) = name
            .to_str()
            .and_then(|n| n.strip_prefix(".vdyn-split-")?.strip_suffix(".lock"))
            .and_then(|m| m.parse::<usize>().ok())
        else {
            continue;
        };
        if m != n
            && split_lock(m) == name.to_string_lossy()
            && OutputLock::held(dir, &split_lock(m))
        {
            return Err(vdyn::Error::Locked {
                dir: dir.to_path_buf(),
                lock: dir.join(split_lock(m)),
                what: format!("the shards of a split in {m} (this is shard {k}/{n})"),
            }
            .into());
        }
    }
    Ok(locks)
}

/// The results of an earlier run of this sweep in its output directory, for `--resume`: its
/// sweep or shard file, which must be this sweep's (same scenario, files, axes, shard). None
/// when there is no such file (every case runs). Its cases are checked before any case runs
/// ([`Previous::checked`]).
fn previous_run(header: &SweepHeader, sw: &Sweep, written: &[PathBuf]) -> Result<Option<Previous>> {
    let json = written
        .last()
        .expect("a sweep writes its JSON file last in SweepWriter::paths");
    vdyn::output::recover(json);
    if !json.exists() {
        eprintln!(
            "note: --resume: no {} yet, so every case runs",
            json.display()
        );
        return Ok(None);
    }
    let reader = CaseReader::open(json)?;
    let differ = header.differences(reader.header());
    if !differ.is_empty() {
        return Err(usage(format!(
            "--resume: {} is another sweep ({} differ from this command's); resume with the \
             arguments it was run with, or write to another directory",
            json.display(),
            differ.join(", ")
        )));
    }
    drop(reader);
    Ok(Some(Previous::checked(json, sw)?))
}

/// The sweep-owned files in `dir` that this run does not write, removed when its files are
/// committed: a whole sweep's or a shard's file of another kind or split (they would mix two
/// sweeps), and the figures of an earlier `--plot` (drawn anew from this run's files if asked).
/// Shard files of the same split are this sweep's siblings and stay. `sharded`: this run is
/// `--shard K/N` (it writes its shard file, even for `0/1`).
fn stale_sweep_files(set: &mut OutputSet, dir: &Path, shard: Shard, sharded: bool) -> Result<()> {
    let entries = std::fs::read_dir(dir).map_err(|error| vdyn::Error::Read {
        path: dir.to_path_buf(),
        error,
    })?;
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(name) = name.to_str() else { continue };
        let stale = match sweep::shard_of_file_name(name) {
            Some(other) => !sharded || other.count != shard.count,
            None => sharded && (name == sweep::CSV_NAME || name == sweep::JSON_NAME),
        };
        if stale {
            set.remove(dir.join(name));
        }
    }
    for f in vdyn::figures::owned_figures(dir, &super::plot::is_sweep_figure) {
        set.remove(f);
    }
    // The trade-off's table goes with its figure.
    let table = dir
        .join(vdyn::figures::tradeoff::TRADEOFF_STEM)
        .with_extension("csv");
    if table.is_file() {
        set.remove(table);
    }
    Ok(())
}

/// Remove the `cases/<N>` histories that an earlier sweep left in `dir` and this one did not
/// write: every case of this run's shard when histories are not kept; with them, the cases
/// beyond this sweep's (a whole sweep: every case not its own), and the cases of this run's
/// shard that failed or are missing. Only vdyn's history files (and their leftovers) are
/// removed, then the directory if that left it empty: nothing else a user put there.
fn remove_stale_histories(dir: &Path, sw: &Sweep, total: usize, keep: bool, unkept: &[usize]) {
    let cases = dir.join("cases");
    let Ok(entries) = std::fs::read_dir(&cases) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(i) = name
            .to_str()
            .filter(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|n| n.parse::<usize>().ok())
        else {
            continue;
        };
        let ours = i < total && sw.shard.contains(i);
        let stale = if keep {
            i >= total
                || (sw.shard.count == 1 && !ours)
                || (ours && unkept.binary_search(&i).is_ok())
        } else {
            ours || sw.shard.count == 1
        };
        if stale && e.path().is_dir() {
            for format in vdyn::output::HistoryFormat::ALL {
                let file = e.path().join(format.file_name());
                for suffix in ["", ".partial", ".previous"] {
                    let mut name = file.as_os_str().to_os_string();
                    name.push(suffix);
                    let _ = std::fs::remove_file(PathBuf::from(name));
                }
            }
            let _ = std::fs::remove_dir(e.path());
        }
    }
    // Only removed when empty, and only by a whole sweep: a sibling shard running beside this
    // one may be about to create a case in it.
    if sw.shard.count == 1 {
        let _ = std::fs::remove_dir(&cases);
    }
}

/// The table of a small sweep: each case's axis values and the amplitude of every DOF (a
/// spectral sweep: the r.m.s., `rms.<dof>`).
fn print_table(axes: &[Axis], cases: &[CaseResult], spectral: bool) {
    let mut head = String::from("  case");
    let widths: Vec<usize> = axes.iter().map(|a| a.param.name().len().max(15)).collect();
    for (a, w) in axes.iter().zip(&widths) {
        head += &format!(" {:>w$}", a.param.name());
    }
    let what = if spectral { "rms" } else { "amp" };
    // With the unit of each DOF.
    for d in DOF_NAMES {
        let unit = if d.starts_with("theta") { "rad" } else { "m" };
        head += &format!(" {:>16}", format!("{d}_{what} ({unit})"));
    }
    println!("{head}");
    for r in cases {
        let mut line = format!("  {:>4}", r.case);
        for (v, w) in r.values.iter().zip(&widths) {
            line += &format!(" {v:>w$}");
        }
        let values: Option<Vec<f64>> = match (&r.dofs, &r.spectral) {
            (Some(d), _) => Some(d.iter().map(|st| st.amplitude).collect()),
            (None, Some(s)) => DOF_NAMES
                .iter()
                .map(|d| {
                    let name = format!("rms.{d}");
                    match s.0.iter().find(|(n, _)| *n == name) {
                        Some((_, vdyn::metrics::Value::Number(x))) => Some(*x),
                        _ => None,
                    }
                })
                .collect(),
            (None, None) => None,
        };
        match values {
            Some(v) => {
                for x in v {
                    line += &format!(" {:>16}", super::run::fixed6(x));
                }
            }
            None => line += "  failed",
        }
        println!("{line}");
    }
}

/// The key axes of the `--set KEY=RANGE` arguments, in the order given.
fn key_axes(items: &[String], step: f64) -> Result<Vec<Axis>> {
    let mut axes: Vec<Axis> = Vec::new();
    for item in items {
        let Some((key, range)) = item.split_once('=') else {
            return Err(usage(format!(
                "--set {item}: expected KEY=RANGE, e.g. run.speed_kmh=10..80:5"
            )));
        };
        let key = key.trim();
        if axes.iter().any(|a| a.param.key() == Some(key)) {
            return Err(usage(format!("--set {key}: given twice")));
        }
        let values = sweep::parse_values(range.trim(), step)
            .map_err(|e| usage(format!("--set {item}: {e}")))?;
        axes.push(Axis::key(key, values));
    }
    Ok(axes)
}

/// The message of a sweep without axes: which flags give one.
fn no_axis_message() -> String {
    let mut flags = vec!["--set KEY=RANGE".to_string()];
    flags.extend(AxisKind::ALL.into_iter().map(axis_flag));
    match flags.split_last() {
        Some((last, [])) => format!("no sweep axis given: use {last}"),
        Some((last, rest)) => format!("no sweep axis given: use {} or {last}", rest.join(", ")),
        None => "no sweep axis given".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::case_rate;

    #[test]
    fn the_progress_rate_is_cases_per_second_in_few_digits() {
        assert_eq!(case_rate(44.7343), "45 cases/s");
        assert_eq!(case_rate(3.26), "3.3 cases/s");
        assert_eq!(case_rate(0.4), "2.5 s/case");
        assert_eq!(case_rate(0.0), "- cases/s");
    }
}
