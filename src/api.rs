//! In-memory entry points: a run or a sweep whose results come back as values, for a program
//! (or the Python module) that uses vdyn without going through files.
//!
//! ```no_run
//! let sc = vdyn::Scenario::from_file(std::path::Path::new("scenarios/hole_loaded.toml"))?;
//! let out = vdyn::run(&sc, &vdyn::RunOptions::default())?;
//! let xp = out.history.as_ref().and_then(|h| h.column("xp")).expect("a bounce column");
//! println!("{} samples, bounce amplitude {} m", xp.len(), out.summary.dofs.0[0].amplitude);
//! # Ok::<(), vdyn::Error>(())
//! ```
//!
//! The values are those `vdyn run` and `vdyn sweep` write: the same computation, and the files
//! hold the shortest text that reads back to each `f64`.
//!
//! Each call stops at SIGINT/SIGTERM (with [`crate::interrupt::install`]) or when a token it
//! runs under is cancelled, with [`crate::Error::Interrupted`]: [`RunOptions::cancel`] and
//! [`SweepOptions::cancel`] for runs and sweeps, [`CancelToken::run`] around any call.

use crate::error::Result;
use crate::integrate::{GridObserver, Sample};
use crate::interrupt::CancelToken;
use crate::metrics::Summary;
use crate::metrics::Warning;
use crate::output::{finished, AtomicFile, HistoryFormat, HistoryWriter, Layout, OutputSet};
use crate::scenario::Scenario;
use crate::sim::Simulation;
use crate::sweep::{CaseResult, Outcome, Sweep};
use std::path::Path;

/// What [`run`] keeps besides the summary, and how it can be stopped.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Keep the time history (the columns of `history.csv`) in memory; without it the run
    /// computes the summary only, as a sweep case does.
    pub history: bool,
    /// Stop the run when this token is cancelled ([`CancelToken::cancel`], from another
    /// thread): it ends with [`crate::Error::Interrupted`]. Other calls of the process run on.
    /// A token the caller already runs under ([`CancelToken::run`]) holds as well.
    pub cancel: Option<CancelToken>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            history: true,
            cancel: None,
        }
    }
}

/// A history in memory: the columns of `history.csv`, by name, one value per output step.
#[derive(Debug, Clone, PartialEq)]
pub struct HistoryColumns {
    layout: Layout,
    names: Vec<String>,
    /// `columns[j][k]`: column j at output step k.
    columns: Vec<Vec<f64>>,
}

impl HistoryColumns {
    /// The column names, in `history.csv` order (`t` first).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Every column, in [`HistoryColumns::names`] order.
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.columns
    }

    /// The column `name`, if the history has it.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let j = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[j])
    }

    /// The number of rows (output steps).
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }
}

/// Collects a run's samples into [`HistoryColumns`].
struct Collector {
    layout: Layout,
    row: Vec<f64>,
    columns: Vec<Vec<f64>>,
}

impl GridObserver for Collector {
    fn sample(&mut self, sample: &Sample) -> Result<()> {
        self.layout.fill(sample, &mut self.row);
        for (c, v) in self.columns.iter_mut().zip(&self.row) {
            c.push(*v);
        }
        Ok(())
    }
}

/// What a run gives: its summary (what `summary.json` holds), its history if kept, and its
/// warnings (also in the summary).
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The summary, as `summary.json` serialises it.
    pub summary: Summary,
    /// The history, with [`RunOptions::history`].
    pub history: Option<HistoryColumns>,
    /// The run's warnings (the summary's `warnings`).
    pub warnings: Vec<Warning>,
    /// The generated road (ISO 8608) as `road.csv` holds it; `None` for other roads.
    pub road_csv: Option<String>,
}

/// Prepare and run `scenario` as `vdyn run` does, keeping the results in memory. Bad input is
/// an error naming the key, as for the command; so is a run that diverges. A signal, or
/// cancelling [`RunOptions::cancel`], stops it with [`crate::Error::Interrupted`].
pub fn run(scenario: &Scenario, options: &RunOptions) -> Result<RunOutput> {
    crate::interrupt::within(options.cancel.as_ref(), || run_here(scenario, options))
}

fn run_here(scenario: &Scenario, options: &RunOptions) -> Result<RunOutput> {
    let sim = Simulation::prepare(scenario.clone())?;
    let (summary, history) = if options.history {
        let layout = history_layout(&sim.scenario);
        let grid = sim.output_grid();
        let rows = usize::try_from(grid.count).unwrap_or(usize::MAX);
        let mut c = Collector {
            row: vec![0.0; layout.len()],
            columns: (0..layout.len())
                .map(|_| Vec::with_capacity(rows))
                .collect(),
            layout,
        };
        let (summary, _) = sim.run_observed(Some((grid, &mut c)))?;
        let names = c.layout.names().to_vec();
        (
            summary,
            Some(HistoryColumns {
                layout: c.layout,
                names,
                columns: c.columns,
            }),
        )
    } else {
        (sim.run_summary()?.0, None)
    };
    Ok(RunOutput {
        warnings: summary.warnings.clone(),
        road_csv: crate::roadgen::road_csv(
            sim.scenario.road_generator.as_ref(),
            &sim.scenario.road,
        ),
        summary,
        history,
    })
}

/// Run the prepared `sim` as `vdyn run` does, its history written into `dir` as the run goes
/// (a long history is never held in memory) and every file of the run staged into `set` as
/// [`RunOutput::stage`] stages them; the output returned holds no history. The caller adds
/// what else it owns to `set` and commits it: until then no earlier output in `dir` is touched.
pub fn run_into(sim: &Simulation, dir: &Path, set: &mut OutputSet) -> Result<RunOutput> {
    let (summary, history) = sim.run_to_history(dir)?;
    let out = RunOutput {
        warnings: summary.warnings.clone(),
        road_csv: crate::roadgen::road_csv(
            sim.scenario.road_generator.as_ref(),
            &sim.scenario.road,
        ),
        summary,
        history: None,
    };
    out.stage_results(dir, set)?;
    history.stage(set)?;
    Ok(out)
}

/// The history columns of a run of `scenario`: the fixed ones, then each seat point's.
fn history_layout(scenario: &Scenario) -> Layout {
    Layout::new(
        scenario
            .comfort_points
            .iter()
            .map(|p| (p.name.as_str(), [p.x, p.y, p.z])),
    )
}

impl RunOutput {
    /// The run's files as `vdyn run` writes them into `dir` (`summary.json`, `summary.csv`,
    /// the history in `format` when it was kept, `road.csv` for a generated road), staged into
    /// `set`: they replace the previous run's together when `set` is committed. Without a kept
    /// history, an earlier run's history is removed, as are both history formats' files other
    /// than the one written.
    pub fn stage(&self, dir: &Path, format: HistoryFormat, set: &mut OutputSet) -> Result<()> {
        self.stage_results(dir, set)?;
        for f in [HistoryFormat::Csv, HistoryFormat::Npy] {
            if f != format || self.history.is_none() {
                set.remove(dir.join(f.file_name()));
            }
        }
        if let Some(h) = &self.history {
            let path = dir.join(format.file_name());
            let file = AtomicFile::create(&path)?;
            let layout = h.layout.clone();
            let rows = h.rows() as u64;
            let mut w = HistoryWriter::new(file, format, layout, rows, path)?;
            let mut row = vec![0.0; h.columns.len()];
            for k in 0..h.rows() {
                if k.is_multiple_of(1 << 14) {
                    crate::interrupt::check()?;
                }
                for (r, c) in row.iter_mut().zip(&h.columns) {
                    *r = c[k];
                }
                w.push_row(&row)?;
            }
            set.add(w.finish()?.finish()?);
        }
        Ok(())
    }

    /// `summary.json`, `summary.csv` and, for a generated road, `road.csv`, staged into `set`.
    fn stage_results(&self, dir: &Path, set: &mut OutputSet) -> Result<()> {
        let json_path = dir.join("summary.json");
        let json =
            serde_json::to_string_pretty(&self.summary).map_err(|error| crate::Error::Json {
                path: json_path.clone(),
                error,
            })? + "\n";
        set.add(finished(&json_path, json.as_bytes())?);
        set.add(finished(
            &dir.join("summary.csv"),
            self.summary.to_csv().as_bytes(),
        )?);
        // A generated road (ISO 8608) is part of the run's inputs: written beside its results.
        if let Some(csv) = &self.road_csv {
            set.add(finished(&dir.join("road.csv"), csv.as_bytes())?);
        }
        Ok(())
    }

    /// Write the run's files into `dir` (created if need be), replacing an earlier run's there
    /// together ([`RunOutput::stage`]).
    pub fn write_dir(&self, dir: &Path, format: HistoryFormat) -> Result<()> {
        std::fs::create_dir_all(dir).map_err(|error| crate::Error::Write {
            path: dir.to_path_buf(),
            error,
        })?;
        let _lock = crate::output::OutputLock::exclusive(dir)?;
        let mut set = OutputSet::new();
        self.stage(dir, format, &mut set)?;
        set.commit()
    }
}

/// How [`sweep`] runs its cases, and how it can be stopped.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// Worker threads (at least 1; more than the cases are not started).
    pub jobs: usize,
    /// Keep every case's [`CaseResult`] in [`SweepOutput::cases`]; without it only the table
    /// is kept (a few hundred bytes a case instead of a few kilobytes).
    pub keep_cases: bool,
    /// Stop the sweep when this token is cancelled (from another thread): it ends with
    /// [`crate::Error::Interrupted`], the cases under way stopping at their next check.
    pub cancel: Option<CancelToken>,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
            keep_cases: true,
            cancel: None,
        }
    }
}

/// What a sweep gives: every case's result in case order, the `sweep.csv` table of them, and
/// what ran.
#[derive(Debug, Clone)]
pub struct SweepOutput {
    /// The cases' results, in case order (with [`SweepOptions::keep_cases`]; else empty).
    pub cases: Vec<CaseResult>,
    /// The `sweep.csv` text of those cases (header first), as `vdyn sweep` writes it.
    pub csv: String,
    /// Cases run, failed and missing.
    pub outcome: Outcome,
}

/// Run `plan`'s cases in parallel (results independent of `jobs`), keeping the results in
/// memory. The key axes' values are checked first, as `vdyn sweep` checks them before it
/// starts, and for a spectral sweep ([`Sweep::method`]) its road and grid
/// ([`Sweep::check`]); a case's own failure is a failed row, not an error. A signal or cancelling
/// [`SweepOptions::cancel`] stops it with [`crate::Error::Interrupted`].
pub fn sweep(plan: &Sweep, options: &SweepOptions) -> Result<SweepOutput> {
    sweep_with_progress(plan, options, &|| {})
}

/// [`sweep`], calling `progress` (from the worker threads) as each case ends.
pub fn sweep_with_progress(
    plan: &Sweep,
    options: &SweepOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<SweepOutput> {
    crate::interrupt::within(options.cancel.as_ref(), || {
        sweep_here(plan, options, progress)
    })
}

fn sweep_here(
    plan: &Sweep,
    options: &SweepOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<SweepOutput> {
    plan.check()?;
    let columns = plan.corner_columns();
    let mut table = crate::sweep::CsvTable::new(plan.method, &plan.axes, &columns);
    let mut cases = Vec::new();
    let outcome = plan.run(options.jobs.max(1), progress, None, &mut |r| {
        table.push(r);
        if options.keep_cases {
            cases.push(r.clone());
        }
        Ok(())
    })?;
    // Stopped by a signal or the token: not a table of the whole sweep.
    if let Some(signal) = outcome.signal {
        return Err(crate::Error::Interrupted { signal });
    }
    Ok(SweepOutput {
        cases,
        csv: table.finish(),
        outcome,
    })
}

// The analyses in memory: what `vdyn check`, `vdyn modes`, `vdyn frf`, `vdyn spectral`,
// `vdyn road` and `vdyn comfort` compute, as values. Each returns its report (the JSON the
// command writes, or for `check` the values it prints) and the exact text of the files the
// command writes; the commands print and write them, the Python module converts them.

use crate::analysis::frf::{FrfInput, NOUT};
use crate::analysis::modes::ModesReport;
use crate::analysis::spectral::Spectral;
use crate::comfort::{Axis, AxisMetrics, BasicMethodNote, CsvSignal, PointMetrics, Resampling};
use crate::model::{DOF, DOF_NAMES};
use crate::roadgen::{psd::Psd, RoadReport, Tracks};
use nalgebra::Complex;
use serde::Serialize;

/// `value` as the pretty JSON text a command writes (a final newline); `file` names it in the
/// error, which values of plain numbers and strings never give.
fn json_text<T: Serialize>(value: &T, file: &str) -> Result<String> {
    serde_json::to_string_pretty(value)
        .map(|s| s + "\n")
        .map_err(|error| crate::Error::Json {
            path: file.into(),
            error,
        })
}

/// One wheel of the vehicle at rest, as `vdyn check` shows it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelAtRest {
    /// `front left`, `rear left`, `front right` or `rear right`.
    pub wheel: &'static str,
    /// Tyre load at rest (compression +), N.
    pub load_n: f64,
    /// Suspension deflection at rest (compression +), m.
    pub deflection_m: f64,
    /// Travel left to the bump stop, m; `None` without one.
    pub to_bump_m: Option<f64>,
    /// Travel left to the rebound stop, m; `None` without one.
    pub to_rebound_m: Option<f64>,
    /// Tangent rate of the spring as simulated (factors applied) at the static deflection, N/m.
    pub spring_rate_n_per_m: f64,
}

/// RK4's stability limit for the model linearised at rest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilityReport {
    /// Largest eigenvalue modulus of the linearised model, 1/s.
    pub lambda_max_per_s: f64,
    /// Largest stable RK4 step, s.
    pub step_limit_s: f64,
    /// `run.step` as a percentage of the limit.
    pub step_percent_of_limit: f64,
}

/// What `vdyn check` shows of a scenario besides its resolved inputs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    /// Scenario name.
    pub scenario: String,
    /// DOF names, the order of `equilibrium`.
    pub dofs: [&'static str; DOF],
    /// Static equilibrium, m and rad.
    pub equilibrium: [f64; DOF],
    /// Each wheel at rest, in the paper's order.
    pub wheels: Vec<WheelAtRest>,
    /// RK4 steps of the run; `None` for the adaptive method.
    pub rk4_steps: Option<u64>,
    /// Road breakpoints the adaptive method steps onto; `None` for RK4.
    pub road_breakpoints: Option<usize>,
    /// RK4's stability at rest; `None` for the adaptive method, which controls its own steps.
    pub stability: Option<StabilityReport>,
    /// The warnings before a run.
    pub warnings: Vec<Warning>,
}

/// What [`check`] gives: the report, and the scenario as prepared (presets resolved, factors
/// applied), which `vdyn check` prints.
#[derive(Debug, Clone)]
pub struct CheckOutput {
    /// The values `vdyn check` computes.
    pub report: CheckReport,
    /// [`CheckOutput::report`] as JSON text.
    pub json: String,
    /// The prepared scenario.
    pub scenario: Scenario,
}

/// Validate and prepare `scenario` without running it, as `vdyn check` does: its static
/// equilibrium, each wheel at rest, the RK4 stability limit and the warnings before a run.
pub fn check(scenario: &Scenario) -> Result<CheckOutput> {
    let sim = Simulation::prepare(scenario.clone())?;
    let s = &sim.scenario;
    let reference = sim.reference();
    let wheels = (0..4)
        .map(|i| {
            let deflection = reference.static_deflection[i];
            WheelAtRest {
                wheel: crate::metrics::warning::WHEELS[i],
                load_n: reference.static_load[i],
                deflection_m: deflection,
                to_bump_m: reference.bump_at[i].map(|at| deflection - at),
                to_rebound_m: reference.rebound_at[i].map(|at| at - deflection),
                spring_rate_n_per_m: sim.model.suspensions()[i].spring.mean_tangent(deflection),
            }
        })
        .collect();
    let adaptive = s.run.integrator == crate::integrate::Method::Dopri5;
    let report = CheckReport {
        scenario: s.name.clone(),
        dofs: DOF_NAMES,
        equilibrium: sim.equilibrium,
        wheels,
        rk4_steps: (!adaptive).then(|| s.run.steps()),
        road_breakpoints: adaptive.then(|| sim.model.input_breakpoints(s.run.duration).len()),
        stability: sim.stability.as_ref().map(|st| StabilityReport {
            lambda_max_per_s: st.lambda_max,
            step_limit_s: st.step_limit,
            step_percent_of_limit: 100.0 * s.run.step / st.step_limit,
        }),
        warnings: crate::sim::warnings::before_run(&sim),
    };
    Ok(CheckOutput {
        json: json_text(&report, "check.json")?,
        report,
        scenario: sim.scenario,
    })
}

/// What [`modes`] gives.
#[derive(Debug, Clone)]
pub struct ModesOutput {
    /// The modes, as `vdyn modes --json` writes them.
    pub report: ModesReport,
    /// The text of that JSON file.
    pub json: String,
    /// The suspension model linearised (`linear` or `nonlinear`).
    pub suspension: String,
    /// Stops engaged at rest, which the linearisation includes as they are.
    pub stops_at_rest: Vec<Warning>,
}

/// Natural frequencies, damping ratios and mode shapes of `scenario`'s model linearised at
/// its static equilibrium, as `vdyn modes` computes them.
pub fn modes(scenario: &Scenario) -> Result<ModesOutput> {
    let sim = Simulation::prepare(scenario.clone())?;
    let lin = sim.linearisation()?;
    let report = ModesReport::new(&sim.scenario.name, &lin);
    Ok(ModesOutput {
        json: json_text(&report, "modes.json")?,
        report,
        suspension: sim.scenario.suspension.model.to_string(),
        stops_at_rest: crate::sim::warnings::stops_engaged_at_rest(&sim),
    })
}

/// Highest `--points` of `vdyn frf` and `vdyn spectral`.
pub const MAX_ANALYSIS_POINTS: usize = 1_000_000;

/// The options of [`frf`], those of `vdyn frf`.
#[derive(Debug, Clone, PartialEq)]
pub struct FrfOptions {
    /// Lowest frequency, Hz (> 0; default 0.1).
    pub fmin: f64,
    /// Highest frequency, Hz (above `fmin`, at most
    /// [`crate::analysis::frf::MAX_FREQUENCY_HZ`]; default 50).
    pub fmax: f64,
    /// Number of log-spaced frequencies (2 .. 1 000 000; default 400).
    pub points: usize,
    /// `road` (both tracks in phase, the rear delayed by wheelbase / speed) or `wheel1` ..
    /// `wheel4` (default `road`).
    pub input: String,
    /// With `road`: no wheelbase delay (all four wheels in phase).
    pub no_delay: bool,
}

impl Default for FrfOptions {
    fn default() -> Self {
        FrfOptions {
            fmin: 0.1,
            fmax: 50.0,
            points: 400,
            input: "road".into(),
            no_delay: false,
        }
    }
}

/// What [`frf`] gives.
#[derive(Debug, Clone)]
pub struct FrfOutput {
    /// Scenario name.
    pub scenario: String,
    /// The input the response is to.
    pub input: FrfInput,
    /// The input in words (`both tracks, rear delayed 0.2733 s`, `wheel 3 alone`).
    pub described: String,
    /// The frequencies, Hz (log-spaced).
    pub f_hz: Vec<f64>,
    /// The complex responses at each frequency, in
    /// [`crate::analysis::frf::output_names`] order.
    pub response: Vec<[Complex<f64>; NOUT]>,
    /// `frf.csv` as `vdyn frf` writes it.
    pub csv: String,
    /// Where `accel_point` is taken, in words: `comfort point driver` (the first of `[comfort]
    /// points`), `the comfort point` (`[comfort] point`) or `the centre of mass`.
    pub point: String,
    /// Stops engaged at rest, which the linearisation includes as they are.
    pub stops_at_rest: Vec<Warning>,
}

/// `--input` of `vdyn frf` as an input with rear delay `delay`.
fn frf_input(text: &str, delay: f64) -> Result<FrfInput> {
    match text {
        "road" => Ok(FrfInput::Road { delay }),
        w => match w
            .strip_prefix("wheel")
            .and_then(|n| n.parse::<usize>().ok())
        {
            Some(n @ 1..=4) => Ok(FrfInput::Wheel(n - 1)),
            _ => Err(crate::Error::Option {
                message: format!("--input `{text}`: expected `road` or wheel1 .. wheel4"),
            }),
        },
    }
}

/// The frequency response of `scenario`'s model linearised at its static equilibrium to road
/// input, as `vdyn frf` computes it. Options out of range are [`crate::Error::Option`] errors
/// naming the command's option.
pub fn frf(scenario: &Scenario, options: &FrfOptions) -> Result<FrfOutput> {
    use crate::analysis::frf;
    let sim = Simulation::prepare(scenario.clone())?;
    let bad = |message: String| crate::Error::Option { message };
    let o = options;
    if !(o.fmin > 0.0 && o.fmax > o.fmin && o.fmax <= frf::MAX_FREQUENCY_HZ) {
        return Err(bad(format!(
            "--fmin {} / --fmax {}: expected 0 < fmin < fmax <= {:e} Hz (far above every mode \
             of a ride model and the ISO 2631-1 band; past about 1e100 Hz the solve overflows)",
            o.fmin,
            o.fmax,
            frf::MAX_FREQUENCY_HZ
        )));
    }
    if o.points < 2 || o.points > MAX_ANALYSIS_POINTS {
        return Err(bad(format!(
            "--points {}: expected 2 .. {MAX_ANALYSIS_POINTS}",
            o.points
        )));
    }
    let road_delay = frf::road_delay(&sim.model);
    if !o.no_delay && road_delay.is_none() && o.input == "road" {
        return Err(bad(
            "the scenario's speed is 0, so the wheelbase delay is undefined: give a speed or \
             --no-delay"
                .into(),
        ));
    }
    let delay = if o.no_delay {
        0.0
    } else {
        road_delay.unwrap_or(0.0)
    };
    let input = frf_input(&o.input, delay)?;
    let f_hz = frf::log_frequencies(o.fmin, o.fmax, o.points);
    let lin = sim.linearisation()?;
    let response = frf::response(&sim.model, &lin, input, sim.scenario.comfort_point, &f_hz);
    // A value that is not finite is written nowhere: the bound above keeps the solve in range,
    // and this is the rule for every output.
    if let Some((f, _)) = f_hz
        .iter()
        .zip(&response)
        .find(|(_, r)| r.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())))
    {
        return Err(crate::Error::NotFinite {
            file: sim.scenario.source.clone(),
            message: format!(
                "the frequency response at {f:e} Hz is not finite (the linearised model is \
                 singular there); nothing written"
            ),
        });
    }
    let described = match input {
        FrfInput::Road { delay } => format!("both tracks, rear delayed {delay:.4} s"),
        FrfInput::Wheel(n) => format!("wheel {} alone", n + 1),
        FrfInput::Track { right, delay } => format!(
            "{} track alone, rear delayed {delay:.4} s",
            if right { "right" } else { "left" }
        ),
    };
    // The shorthand `[comfort] point` names its point `point`.
    let point = match sim.scenario.comfort_points.first() {
        Some(p) if p.name == "point" => "the comfort point".to_string(),
        Some(p) => format!("comfort point {}", p.name),
        None => "the centre of mass".into(),
    };
    Ok(FrfOutput {
        scenario: sim.scenario.name.clone(),
        csv: frf::to_csv(&f_hz, &response),
        point,
        input,
        described,
        f_hz,
        response,
        stops_at_rest: crate::sim::warnings::stops_engaged_at_rest(&sim),
    })
}

/// The options of [`spectral`], those of `vdyn spectral`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SpectralOptions {
    /// Log-spaced spatial frequencies over the road's band (2 .. 1 000 000; default
    /// [`crate::analysis::spectral::DEFAULT_POINTS`]).
    pub points: usize,
}

impl Default for SpectralOptions {
    fn default() -> Self {
        SpectralOptions {
            points: crate::analysis::spectral::DEFAULT_POINTS,
        }
    }
}

impl SpectralOptions {
    /// The options' own check, which needs no scenario ([`crate::Error::Option`]).
    pub fn check(&self) -> Result<()> {
        if !(2..=MAX_ANALYSIS_POINTS).contains(&self.points) {
            return Err(crate::Error::Option {
                message: format!(
                    "--points {}: expected 2 .. {MAX_ANALYSIS_POINTS}",
                    self.points
                ),
            });
        }
        Ok(())
    }
}

/// What [`spectral`] gives.
#[derive(Debug, Clone)]
pub struct SpectralOutput {
    /// The responses: PSDs, r.m.s. values, weighted comfort values, dynamic load coefficients.
    pub spectral: Spectral,
    /// `spectral.json` as `vdyn spectral` writes it.
    pub json: String,
    /// `spectral_psd.csv` as `vdyn spectral` writes it.
    pub csv: String,
    /// What the linear method leaves out of this scenario, one sentence each.
    pub notes: Vec<String>,
    /// The road generator in words (`ISO 8608 class C, ...`).
    pub road: String,
    /// The time the method took (the scenario's preparation excluded).
    pub elapsed: std::time::Duration,
}

/// What the linear method leaves out of the scenario of `sim`, solved as `s`.
fn spectral_notes(sim: &Simulation, s: &Spectral) -> Vec<String> {
    use crate::scenario::{Enveloping, SpectralLinearisation, SuspensionModel};
    let scenario = &sim.scenario;
    let statistical = s.linearisation == SpectralLinearisation::Statistical;
    let mut out = Vec::new();
    if scenario.suspension.model == SuspensionModel::Nonlinear {
        out.push(if statistical {
            format!(
                "the suspension curves and stops count with their gains for the Gaussian motion \
                 they see (statistical linearisation, {} iterations)",
                s.iterations
            )
        } else {
            "the suspension curves count with their slopes at the static equilibrium".to_string()
        });
    }
    if sim.model.vehicle().tire_contact == crate::model::Contact::Unilateral {
        out.push(if statistical {
            "the tyres may leave the road (contact = \"unilateral\"): their rates count with \
             the probability of contact, and each wheel's lift-off probability is in \
             spectral.json"
                .to_string()
        } else {
            "the tyres may leave the road in a run (contact = \"unilateral\"); the spectral \
             method takes them to stay on it"
                .to_string()
        });
    }
    if scenario.enveloping != Enveloping::None {
        out.push(
            "tyre enveloping filters the road in a run; the spectral method takes point contact"
                .to_string(),
        );
    }
    for w in crate::sim::warnings::stops_engaged_at_rest(sim) {
        out.push(format!(
            "{w}; the linearisation includes the stop as it is at rest"
        ));
    }
    out
}

/// The r.m.s. responses of `scenario` to its ISO 8608 random road by the spectral method, as
/// `vdyn spectral` computes them. A signal, or cancelling the token it runs under
/// ([`CancelToken::run`]), stops it with [`crate::Error::Interrupted`].
pub fn spectral(scenario: &Scenario, options: &SpectralOptions) -> Result<SpectralOutput> {
    use crate::analysis::spectral;
    options.check()?;
    // The model at rest is all the method needs: the integrator's checks (RK4's step) are
    // not its business.
    let sim = Simulation::prepare_at_rest(scenario.clone())?;
    let started = std::time::Instant::now();
    let s = sim.spectral(options.points)?;
    let elapsed = started.elapsed();
    let json = spectral::to_json(&sim.scenario.name, &s).map_err(|error| crate::Error::Json {
        path: "spectral.json".into(),
        error,
    })?;
    Ok(SpectralOutput {
        json,
        csv: spectral::to_csv(&s),
        notes: spectral_notes(&sim, &s),
        road: sim
            .scenario
            .road_generator
            .as_ref()
            .map(ToString::to_string)
            .unwrap_or_default(),
        spectral: s,
        elapsed,
    })
}

/// What [`road`] gives.
#[derive(Debug, Clone)]
pub struct RoadOutput {
    /// The road's r.m.s., ISO 8608 class and IRI per track, as `road.json` holds them.
    pub report: RoadReport,
    /// `road.json` as `vdyn road` writes it.
    pub json: String,
    /// `road.csv` as `vdyn road` writes it.
    pub csv: String,
    /// The road in words (the scenario's road label).
    pub label: String,
    /// The sampled tracks (the columns of `road.csv`).
    pub tracks: Tracks,
    /// The Welch PSDs of the left and right tracks.
    pub psds: [Psd; 2],
}

/// The road `scenario` drives, sampled, with its r.m.s., ISO 8608 class and IRI, as `vdyn road`
/// computes it. A road with no spectrum (flat, a single obstacle, a pattern) is not classified.
pub fn road(scenario: &Scenario) -> Result<RoadOutput> {
    use crate::roadgen;
    let tracks = roadgen::driven_tracks(
        &scenario.road,
        scenario.run.speed() * scenario.run.duration,
        &scenario.source,
    )?;
    let (mut report, psds) = roadgen::analyse(
        &scenario.name,
        &tracks,
        roadgen::fit_band_of(scenario.road_generator.as_ref()),
    );
    // A road with no spectrum is not classified (a flat track would read class A, a hole
    // class D).
    if let Some(reason) = roadgen::not_random(
        scenario.road_generator.as_ref(),
        &scenario.road,
        report.length_m,
    ) {
        report.fit_band = None;
        for t in [&mut report.left, &mut report.right] {
            t.gd_n0_m3 = None;
            t.class = None;
        }
        report.not_random = Some(reason);
    }
    Ok(RoadOutput {
        json: json_text(&report, "road.json")?,
        csv: roadgen::tracks_csv(&tracks),
        label: scenario.road_label().to_string(),
        report,
        tracks,
        psds,
    })
}

/// What [`comfort`] and [`comfort_file`] give: the ISO 2631-1 evaluation of one signal.
#[derive(Debug, Clone)]
pub struct ComfortOutput {
    /// The axis, which picked the weighting.
    pub axis: Axis,
    /// Weighted r.m.s., VDV, MTVV, crest factor, peak and duration, as `vdyn comfort --json`
    /// writes them.
    pub metrics: AxisMetrics,
    /// The text of that JSON file.
    pub json: String,
    /// `k aw` of this axis alone and its reading on the comfort scale (ISO 2631-1 Annex C).
    pub point: PointMetrics,
    /// The indicators of ISO 2631-1 6.3 the signal trips.
    pub notes: Vec<BasicMethodNote>,
    /// The signal's own sample rate, Hz.
    pub signal_rate_hz: f64,
    /// The rate the weighting filter ran at, Hz.
    pub rate_hz: f64,
    /// How the signal reached that rate.
    pub resampling: Resampling,
}

impl ComfortOutput {
    fn new(
        axis: Axis,
        metrics: AxisMetrics,
        signal_rate_hz: f64,
        rate_hz: f64,
        resampling: Resampling,
    ) -> Result<ComfortOutput> {
        let mut axes = crate::comfort::PointAxes::default();
        axes.set(axis, metrics);
        Ok(ComfortOutput {
            axis,
            json: json_text(&metrics, "comfort.json")?,
            point: PointMetrics::from_axes(&axes),
            notes: metrics.basic_method_notes(),
            metrics,
            signal_rate_hz,
            rate_hz,
            resampling,
        })
    }
}

/// The ISO 2631-1 evaluation of `signal`, accelerations (m/s^2; rad/s^2 for roll and pitch)
/// sampled uniformly at `rate_hz` on `axis`, as `vdyn comfort` evaluates a column of a file: a
/// rate below [`crate::comfort::MIN_RATE_HZ`] is raised to it by linear interpolation. Bad
/// samples (not finite, too large), too short a signal (under
/// [`crate::comfort::MIN_DURATION_S`]) or a rate out of range are input errors.
pub fn comfort(signal: &[f64], rate_hz: f64, axis: Axis) -> Result<ComfortOutput> {
    use crate::comfort::{
        check_rate, AxisEvaluator, Resampler, MAX_ACCELERATION, MAX_RATE_HZ, MAX_UPSAMPLING,
        MIN_DURATION_S, MIN_RATE_HZ,
    };
    let rate_error = |message: String| crate::Error::SampleRate { rate_hz, message };
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(rate_error("is not a positive finite rate".into()));
    }
    if rate_hz > MAX_RATE_HZ {
        return Err(rate_error(format!(
            "is past the {MAX_RATE_HZ:e} Hz a signal is evaluated at (the 1 s MTVV window \
             would hold more samples than that)"
        )));
    }
    let bad = |message: String| crate::Error::Signal {
        path: "signal".into(),
        line: None,
        message,
    };
    let (rate, resampling) = match check_rate(rate_hz) {
        Ok(()) => (rate_hz, Resampling::None),
        Err(_) => (MIN_RATE_HZ, Resampling::RaisedToMinimum),
    };
    if rate / rate_hz > MAX_UPSAMPLING {
        return Err(rate_error(format!(
            "is more than {MAX_UPSAMPLING:e} times below the filter's {rate} Hz: a signal this \
             sparse holds nothing of the ISO 2631-1 band"
        )));
    }
    if let Some((k, x)) = signal
        .iter()
        .enumerate()
        .find(|(_, x)| !(x.is_finite() && x.abs() <= MAX_ACCELERATION))
    {
        return Err(bad(format!(
            "sample {k} = {x:e} is not a finite acceleration of at most {MAX_ACCELERATION:e} \
             (m/s^2 or rad/s^2)"
        )));
    }
    let covered = signal.len().saturating_sub(1) as f64 / rate_hz;
    if covered < MIN_DURATION_S {
        return Err(bad(format!(
            "covers {covered} s ({} samples at {rate_hz} Hz); at least {MIN_DURATION_S} s of \
             data are needed",
            signal.len()
        )));
    }
    let mut eval = AxisEvaluator::for_axis(axis, rate)?;
    match resampling {
        Resampling::None => {
            for x in signal {
                eval.push(*x);
            }
        }
        _ => {
            let mut r = Resampler::new(0.0, rate);
            for (k, x) in signal.iter().enumerate() {
                r.push(k as f64 / rate_hz, *x, |v| {
                    eval.push(v);
                });
            }
        }
    }
    ComfortOutput::new(axis, eval.finish(), rate_hz, rate, resampling)
}

/// The ISO 2631-1 evaluation of a column of a CSV file, as `vdyn comfort` makes it
/// ([`CsvSignal::evaluate`]).
pub fn comfort_file(signal: &CsvSignal) -> Result<ComfortOutput> {
    let ev = signal.evaluate()?;
    ComfortOutput::new(
        signal.axis,
        ev.metrics,
        ev.file_rate_hz,
        ev.rate_hz,
        ev.resampling,
    )
}
