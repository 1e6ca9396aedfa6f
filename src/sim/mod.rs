//! A scenario made ready to run: model assembled, static equilibrium found, step checked
//! against RK4's stability region. Everything that can be wrong with the input is found here,
//! before any output is created.

pub mod assemble;
pub mod plausibility;
pub mod warnings;

use crate::analysis::{self, one_sided_eigenvalues, Linearisation};
use crate::error::{Error, Result};
use crate::integrate::dopri5::{self, Dopri5};
use crate::integrate::{integrate, rk4, Both, GridFeed, GridObserver, Method, Observer};
use crate::integrate::{OutputGrid, Rk4, Stats};
use crate::metrics::{ComfortAccumulator, Summary, SummaryBuilder};
use crate::model::{rest_state, Model, Reference, State, DOF};
use crate::output::{AtomicFile, HistoryWriter, Layout, PendingHistory};
use crate::scenario::{Initial, Scenario};

/// A validated, ready-to-run scenario.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The scenario.
    pub scenario: Scenario,
    /// The assembled model (factors applied).
    pub model: Model,
    /// Static equilibrium displacements (road at t = 0), DOF order.
    pub equilibrium: [f64; DOF],
    /// The state the run starts from.
    pub initial_state: State,
    /// RK4's stability at this model's equilibrium (checked by [`Simulation::prepare`] for
    /// `integrator = "rk4"`; `None` for the adaptive method, which controls its own steps).
    pub stability: Option<Stability>,
}

/// How large a fixed RK4 step the model allows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stability {
    /// Largest eigenvalue modulus of the model linearised at equilibrium, 1/s.
    pub lambda_max: f64,
    /// Largest step for which RK4 is stable for every mode of the model linearised at
    /// equilibrium (`|R(step lambda)| <= 1`), s.
    pub step_limit: f64,
}

impl Stability {
    /// RK4's stability for `model` at rest at `equilibrium`; an error when `step` is past it.
    pub fn check(
        model: &Model,
        equilibrium: &[f64; DOF],
        step: f64,
        file: &std::path::Path,
    ) -> Result<Stability> {
        let eigenvalues =
            one_sided_eigenvalues(model, &rest_state(equilibrium)).map_err(|message| {
                Error::Linearisation {
                    file: file.to_path_buf(),
                    message,
                }
            })?;
        let lambda_max = eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
        let step_limit = rk4::largest_stable_step(&eigenvalues);
        if !rk4::is_stable(step, &eigenvalues) {
            return Err(Error::Unstable {
                file: file.to_path_buf(),
                step,
                limit: step_limit,
                lambda_max,
            });
        }
        Ok(Stability {
            lambda_max,
            step_limit,
        })
    }
}

/// What the kinks of the scenario's road are, and how to have fewer, for the message of a road
/// with more kinks than the adaptive method's steps: a cobblestone road's groove edges, an
/// ISO 8608 road's or a profile file's samples.
fn kinks_named(scenario: &Scenario) -> (&'static str, &'static str) {
    match (&scenario.road.feature, &scenario.road_generator) {
        (crate::model::Feature::Cobblestone { .. }, _) => ("kinks (groove edges)", "wider stones"),
        (crate::model::Feature::Profile { .. }, Some(_)) => (
            "kinks (samples of the generated road, summed over the four wheels)",
            "a larger road.spacing (and n_max), a shorter road.length",
        ),
        (crate::model::Feature::Profile { .. }, None) => (
            "kinks (samples of the profile, summed over the four wheels)",
            "a profile with fewer samples",
        ),
        _ => ("kinks", "a simpler road"),
    }
}

impl Simulation {
    /// Assemble and check. Errors are input errors ([`Error::is_input`]).
    pub fn prepare(scenario: Scenario) -> Result<Simulation> {
        let mut sim = Simulation::prepare_at_rest(scenario)?;
        sim.check_integrator()?;
        Ok(sim)
    }

    /// Assemble the model, find its static equilibrium and check it (a state a vehicle could
    /// rest in, a stable linearisation): what the analyses of the model at rest (the spectral
    /// method) need. The integrator's own checks ([`Simulation::prepare`]: RK4's step against
    /// its stability limit, the adaptive method's limits) are left out, and `stability` is
    /// `None`. Errors are input errors.
    pub fn prepare_at_rest(scenario: Scenario) -> Result<Simulation> {
        let model = assemble::model_of(&scenario)?;
        let mut equilibrium =
            analysis::static_equilibrium(&model).map_err(|message| Error::NoEquilibrium {
                file: scenario.source.clone(),
                message,
            })?;
        if model.exact_kinematics() {
            // The sin/cos kinematics are 2 pi periodic in pitch and roll, and Newton's method
            // can land whole turns away (a roll of 1017.864 rad for -0.0118 rad): the same
            // pose, by its angles nearest zero.
            for angle in &mut equilibrium[5..] {
                *angle -= std::f64::consts::TAU * (*angle / std::f64::consts::TAU).round();
            }
        }
        // A state no vehicle could rest in (a tyre on its rim, a wheel in the air, a body
        // tipped over) is bad input, most likely a unit.
        plausibility::check_rest(&model, &equilibrium, &scenario.source)?;
        let initial_q = match &scenario.run.initial {
            Initial::Static => equilibrium,
            Initial::Zero => [0.0; DOF],
            Initial::Displacements(q) => *q,
        };
        // An unstable equilibrium is no state to start from or to measure against, for either
        // method.
        let linearisation = |message| Error::Linearisation {
            file: scenario.source.clone(),
            message,
        };
        let lin = Linearisation::at(&model, &equilibrium).map_err(linearisation)?;
        if let Some(message) = analysis::stability::instability(&lin) {
            return Err(linearisation(message));
        }
        Ok(Simulation {
            initial_state: rest_state(&initial_q),
            scenario,
            model,
            equilibrium,
            stability: None,
        })
    }

    /// The checks of the integrator that will run: for RK4 its step against the stability
    /// limit of the model at rest (which sets `stability`), for the adaptive method the road's
    /// breakpoints and step sizes against its limits.
    fn check_integrator(&mut self) -> Result<()> {
        let (scenario, model, equilibrium) = (&self.scenario, &self.model, &self.equilibrium);
        if scenario.run.integrator == Method::Dopri5 {
            // Each road breakpoint ends a step: past the method's step limit the run cannot
            // finish, and the list alone could exhaust the memory.
            let count = model.input_breakpoint_bound(scenario.run.duration);
            if count > dopri5::MAX_STEPS as f64 {
                return Err(Error::Invalid {
                    file: scenario.source.clone(),
                    key: "road".into(),
                    message: format!(
                        "has about {count:e} {} within the run, more than the {} steps the \
                         adaptive method may take: give {}, a shorter run or integrator = \
                         \"rk4\"",
                        kinks_named(scenario).0,
                        dopri5::MAX_STEPS,
                        kinks_named(scenario).1,
                    ),
                });
            }
        }
        // Checked here, where the method is the one that runs (a file's, or `--integrator`'s).
        if let Some((key, message)) = adaptive_size_problem(
            scenario.run.duration,
            scenario.run.adaptive.max_step,
            scenario.run.integrator,
        ) {
            return Err(Error::Invalid {
                file: scenario.source.clone(),
                key: key.into(),
                message,
            });
        }
        self.stability = match scenario.run.integrator {
            Method::Rk4 => Some(Stability::check(
                model,
                equilibrium,
                scenario.run.step,
                &scenario.source,
            )?),
            Method::Dopri5 => None,
        };
        Ok(())
    }

    /// The spectral method ([`analysis::spectral::spectral`]) for this scenario at its static
    /// equilibrium, on `points` log-spaced spatial frequencies: what `vdyn spectral` and each
    /// case of `vdyn sweep --method spectral` compute, from a simulation made by
    /// [`Simulation::prepare_at_rest`].
    pub fn spectral(&self, points: usize) -> Result<analysis::spectral::Spectral> {
        analysis::spectral::spectral(&self.scenario, &self.model, &self.equilibrium, points)
    }

    /// What the wheel figures of a run are measured against: the vehicle at rest in static
    /// equilibrium.
    pub fn reference(&self) -> Reference {
        Reference::at_rest(&self.model, &self.equilibrium)
    }

    /// The model linearised at its static equilibrium, road at `t = 0`
    /// ([`Linearisation::at`]); its errors are [`Error::Linearisation`] naming the scenario file
    /// (input errors).
    pub fn linearisation(&self) -> Result<Linearisation> {
        Linearisation::at(&self.model, &self.equilibrium).map_err(|message| Error::Linearisation {
            file: self.scenario.source.clone(),
            message,
        })
    }

    /// The history's output grid: every `output_step` over the run.
    pub fn output_grid(&self) -> OutputGrid {
        OutputGrid::new(self.scenario.run.output_step, self.scenario.run.duration)
    }

    /// Run, feeding the initial sample and every accepted step to `observer` (with `dopri5`,
    /// also the steps whole and the samples at the extremes inside them described in
    /// [`dopri5`]); return the final state.
    pub fn run_with<O: Observer + ?Sized>(&self, observer: &mut O) -> Result<State> {
        Ok(self.integrate(observer, &mut [])?.0)
    }

    /// Run with `observer` on the steps and `feeds` on their grids; return the final state and
    /// the method's counts.
    fn integrate<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
        feeds: &mut [GridFeed<'_>],
    ) -> Result<(State, Stats)> {
        let run = &self.scenario.run;
        let y0 = self.initial_state;
        match run.integrator {
            Method::Rk4 => {
                let mut rk4 = Rk4 {
                    step: run.step,
                    steps: run.steps(),
                };
                let (last, stats) = integrate(&self.model, &mut rk4, y0, observer, feeds)?;
                Ok((last, stats.into()))
            }
            Method::Dopri5 => {
                let mut breakpoints = self.model.input_breakpoints(run.duration);
                breakpoints.dedup();
                let mut dopri5 = Dopri5 {
                    t_end: run.duration,
                    settings: dopri5::Settings {
                        max_step: run.adaptive.max_step.min(self.model.input_step_cap()),
                        ..run.adaptive
                    },
                    breakpoints: &breakpoints,
                    switches: crate::model::ModelSwitches::new(&self.model),
                };
                let (last, stats) = integrate(&self.model, &mut dopri5, y0, observer, feeds)?;
                Ok((last, stats.into()))
            }
        }
    }

    /// The uniform grid the seat points' comfort is evaluated on: every step (RK4), or every
    /// millisecond when the step is longer or adaptive (the weightings need 1 kHz).
    pub fn comfort_grid(&self) -> OutputGrid {
        let run = &self.scenario.run;
        let dt = match run.integrator {
            Method::Rk4 => run.step.min(crate::metrics::comfort::MAX_GRID_STEP),
            Method::Dopri5 => crate::metrics::comfort::MAX_GRID_STEP,
        };
        OutputGrid::new(dt, run.duration)
    }

    /// Run with the summary (and the comfort of the seat points, if any) and `history` on its
    /// grid; return the summary and the final state.
    pub(crate) fn run_observed(
        &self,
        history: Option<(OutputGrid, &mut dyn GridObserver)>,
    ) -> Result<(Summary, State)> {
        let window = self.scenario.metrics_window;
        let mut summary = SummaryBuilder::with_reference(self.reference()).with_window(window);
        let points = &self.scenario.comfort_points;
        let mut comfort = None;
        let grid = self.comfort_grid();
        if !points.is_empty() {
            comfort = Some(ComfortAccumulator::new(points, 1.0 / grid.dt)?.with_window(window));
        }
        let mut feeds = Vec::with_capacity(2);
        if let Some(acc) = comfort.as_mut() {
            feeds.push(GridFeed::new(grid, acc));
        }
        if let Some((g, h)) = history {
            feeds.push(GridFeed::new(g, h));
        }
        let mut extremes = warnings::Extremes::default();
        let (last, stats) = self.integrate(
            &mut Both {
                first: &mut summary,
                second: &mut extremes,
            },
            &mut feeds,
        )?;
        drop(feeds);
        let run = &self.scenario.run;
        let step = match run.integrator {
            Method::Rk4 => run.step,
            Method::Dopri5 => run.duration / stats.steps.max(1) as f64,
        };
        let mut s = summary.finish(&self.scenario.name, step);
        s.steps = stats.steps;
        s.integrator = stats;
        s.comfort = comfort.map(|c| c.finish());
        s.warnings = warnings::before_run(self);
        s.warnings.extend(warnings::after_run(self, &extremes));
        Ok((s, last))
    }

    /// Run, streaming the history into `dir` in the scenario's `history_format`. The history
    /// is returned uncommitted: [`PendingHistory::commit`] puts it in place, dropping it removes
    /// it, so a failed run leaves no history behind.
    pub fn run_to_history(&self, dir: &std::path::Path) -> Result<(Summary, PendingHistory)> {
        let run = &self.scenario.run;
        let path = dir.join(run.history_format.file_name());
        let file = AtomicFile::create(&path)?;
        let grid = self.output_grid();
        let layout = Layout::new(
            self.scenario
                .comfort_points
                .iter()
                .map(|p| (p.name.as_str(), [p.x, p.y, p.z])),
        );
        let mut history = HistoryWriter::new(file, run.history_format, layout, grid.count, path)?;
        let (summary, _) = self.run_observed(Some((grid, &mut history)))?;
        Ok((
            summary,
            PendingHistory::new(history.finish()?, run.history_format),
        ))
    }

    /// Run for the summary only.
    pub fn run_summary(&self) -> Result<(Summary, State)> {
        self.run_observed(None)
    }
}

/// The smallest `run.max_step` (s): below it the steps of the adaptive method would be
/// rounding error beside the time they advance (a run of 1e4 s has ulp 2e-12 s).
pub const MIN_MAX_STEP: f64 = 1e-12;

/// The key and message of an adaptive run that cannot finish within the method's step limit
/// ([`crate::integrate::dopri5::MAX_STEPS`]) even at its largest step: `duration / max_step`
/// steps at least. Found before the run instead of after it (a 1 s run at `max_step = 1e-8`
/// failed after 20 s at t = 0.0999 s naming neither key). `None` with `rk4`, which does not use
/// `max_step`.
fn adaptive_size_problem(
    duration: f64,
    max_step: f64,
    integrator: crate::integrate::Method,
) -> Option<(&'static str, String)> {
    if integrator != crate::integrate::Method::Dopri5 {
        return None;
    }
    if max_step < MIN_MAX_STEP {
        return Some((
            "run.max_step",
            format!("is {max_step:e} s, expected at least {MIN_MAX_STEP:e} s"),
        ));
    }
    let limit = crate::integrate::dopri5::MAX_STEPS as f64;
    let least = (duration / max_step).ceil();
    if least > limit {
        return Some((
            "run.max_step",
            format!(
                "is {max_step:e} s: run.duration = {duration} s needs at least {least:e} adaptive \
                 steps of at most that, more than the {limit:e} the method may take; give a \
                 larger run.max_step or a shorter run.duration"
            ),
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// An adaptive run on stones so narrow that their edges outnumber its steps is an input
    /// error found by `prepare`, instead of a list of billions of breakpoints (found by
    /// fuzzing: 1e-7 m stones took 2 GB and 30 s to fail, 1e-9 m ones exhausted the memory).
    #[test]
    fn adaptive_run_on_countless_kinks_is_refused_up_front() {
        let toml = |integrator: &str| {
            format!(
                "[vehicle]\npreset = \"light-truck-loaded\"\n[road]\nkind = \"cobblestone\"\n\
                 stone_width = 1e-9\ngap = 1e-9\n[run]\nspeed_kmh = 30.0\nduration = 1.0\n\
                 integrator = \"{integrator}\"\n"
            )
        };
        let scenario = |integrator| {
            Scenario::from_toml(&toml(integrator), Path::new("fine.toml"), Path::new(".")).unwrap()
        };
        let e = Simulation::prepare(scenario("dopri5")).unwrap_err();
        assert!(e.is_input(), "{e}");
        assert!(e.to_string().contains("kinks"), "{e}");
        // RK4 lists no breakpoints: the scenario is prepared as before.
        assert!(Simulation::prepare(scenario("rk4")).is_ok());
    }

    /// The message of an ISO 8608 road with more samples than the adaptive method's steps
    /// speaks of its samples and spacing, not of a cobblestone road's grooves and stones.
    #[test]
    fn adaptive_run_on_countless_samples_is_worded_by_road_kind() {
        let toml = "[vehicle]\npreset = \"light-truck-loaded\"\n[road]\nkind = \"iso8608\"\n\
                    class = \"C\"\nn_max = 10.0\nlength = 30000.0\n[run]\nspeed_kmh = 100.0\n\
                    duration = 1100.0\nintegrator = \"dopri5\"\n";
        let scenario = Scenario::from_toml(toml, Path::new("iso.toml"), Path::new(".")).unwrap();
        let e = Simulation::prepare(scenario).unwrap_err();
        let text = e.to_string();
        assert!(e.is_input(), "{text}");
        assert!(text.contains("road.spacing"), "{text}");
        assert!(
            !text.contains("groove") && !text.contains("stones"),
            "{text}"
        );
    }

    /// A stiff stop that is open at rest but engages during the run is checked for RK4's
    /// stability as engaged. The limit is checked against the wheel-hop estimate of the stop
    /// alone: an undamped oscillator of the wheel's mass on the stop's, spring's and tyre's
    /// rates in parallel, for which RK4 is stable up to `2 sqrt(2) / omega`.
    #[test]
    fn a_stiff_stop_is_checked_as_engaged() {
        let toml = |rate: &str, step: &str| {
            format!(
                "[vehicle]\npreset = \"light-truck-loaded\"\n\
                 front.bump_stop = {{ at = -0.20, force = {rate} }}\n\
                 [road]\nkind = \"speed_bump\"\nlength = 0.5\nheight = 0.05\n[run]\nspeed_kmh = 30.0\nduration = 0.01\n\
                 step = {step}\n"
            )
        };
        let warnings = |rate: &str, step: &str| {
            let s = Scenario::from_toml(&toml(rate, step), Path::new("s.toml"), Path::new("."))
                .unwrap();
            let sim = Simulation::prepare(s).unwrap();
            let mut w = crate::sim::warnings::before_run(&sim);
            w.retain(|w| w.element.as_deref().is_some_and(|e| e.contains("stop")));
            w
        };
        // 2e-4 s is past the engaged limit (about 1.55e-4 s) on both front wheels.
        let w = warnings("1e10", "2e-4");
        assert_eq!(w.len(), 2, "{w:?}");
        assert_eq!((w[0].wheel, w[1].wheel), (Some(1), Some(3)));
        let omega = ((1e10_f64 + 1e6 + 88350.0) / 30.0).sqrt();
        let limit = w[0].limit.unwrap();
        assert!(
            (limit * omega / (2.0 * 2f64.sqrt()) - 1.0).abs() < 0.02,
            "{limit}"
        );
        assert_eq!(w[0].element.as_deref(), Some("front bump stop"));
        assert_eq!(w[0].value, Some(2e-4));
        assert!(w
            .iter()
            .all(|w| w.kind == crate::metrics::WarningKind::UnstableWhenEngaged));
        // Within the limit the stop's mode (omega above, undamped) has 2 pi / (omega h) steps
        // per period: 3.44 at 1e-4 s, too few (coarse_when_engaged); 10 at 3.44e-5 s.
        let w = warnings("1e10", "1e-4");
        assert_eq!(w.len(), 2, "{w:?}");
        let per_period = 2.0 * std::f64::consts::PI / (omega * 1e-4);
        assert!(
            (w[0].value.unwrap() / per_period - 1.0).abs() < 0.02,
            "{w:?} vs {per_period}"
        );
        assert_eq!(
            (w[0].kind, w[0].limit),
            (crate::metrics::WarningKind::CoarseWhenEngaged, Some(10.0))
        );
        assert!(warnings("1e10", "2.5e-5").is_empty());
        // With the preset's elastomer stops (3.2e6 N/m at their stiffest) nothing is said.
        assert!(warnings("1e6", "2e-4").is_empty());
    }

    /// An implausibly large initial displacement is bad input naming `run.initial` (it was
    /// reported as a divergence at t = 0, a run failure); a plausible one still runs.
    #[test]
    fn implausible_initial_displacements_are_bad_input() {
        let toml = |initial: &str| {
            format!(
                "[vehicle]\npreset = \"light-truck-loaded\"\n[run]\nspeed_kmh = 30.0\n\
                 duration = 0.01\n\
                 initial = {initial}\n"
            )
        };
        let e = Scenario::from_toml(
            &toml("[1e6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]"),
            Path::new("i.toml"),
            Path::new("."),
        )
        .unwrap_err();
        let text = e.to_string();
        assert!(e.is_input(), "{text}");
        assert!(
            text.contains("run.initial") && text.contains("x1"),
            "{text}"
        );
        let tilted = "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0]";
        let e = Scenario::from_toml(&toml(tilted), Path::new("i.toml"), Path::new("."));
        assert!(e.unwrap_err().to_string().contains("theta2"));
        let fine = "[0.01, 0.0, 0.0, 0.0, -0.02, 0.001, 0.0]";
        let s = Scenario::from_toml(&toml(fine), Path::new("i.toml"), Path::new(".")).unwrap();
        assert!(Simulation::prepare(s).unwrap().run_summary().is_ok());
    }

    /// A sample count past the bound is written in exponent form, not as 300 digits.
    #[test]
    fn huge_sample_counts_are_written_short() {
        let toml = "[vehicle]\npreset = \"light-truck-loaded\"\n[road]\nkind = \"iso8608\"\n\
                    class = \"C\"\nlength = 1e300\n[run]\nspeed_kmh = 30.0\n";
        let e = Scenario::from_toml(toml, Path::new("l.toml"), Path::new(".")).unwrap_err();
        let text = e.to_string();
        assert!(e.is_input(), "{text}");
        assert!(text.contains("samples") && text.contains("1e302"), "{text}");
        assert!(text.len() < 300, "{text}");
    }

    /// An adaptive run over a 1 km enveloped random road costs a few times RK4's look-ups per
    /// evaluation, not a walk from the envelope's start per look-up (the 200 m class C scenario
    /// took 162 s with dopri5 against 0.6 s with RK4, 94 % of it walking the envelope). The
    /// cost is the count of segments the look-ups examine, per evaluation of the model. The
    /// envelope (a 1 mm grid over the road) is computed once for both runs.
    #[test]
    fn adaptive_lookups_on_an_enveloped_road_cost_what_rk4_s_do() {
        let toml = "[vehicle]\npreset = \"light-truck-loaded\"\n[tire]\n\
                    enveloping = \"rolling-circle\"\n[road]\nkind = \"iso8608\"\n\
                    class = \"C\"\nn_max = 1.0\nlength = 1000.0\n[run]\nspeed_kmh = 100.0\n\
                    duration = 36.5\nstep = 1e-3\noutput_step = 1e-2\n";
        let scenario = Scenario::from_toml(toml, Path::new("iso.toml"), Path::new(".")).unwrap();
        let rk4 = Simulation::prepare(scenario).unwrap();
        let mut dopri5 = rk4.clone();
        dopri5.scenario.run.integrator = Method::Dopri5;
        dopri5.stability = None;
        let cost = |sim: &Simulation| {
            let before = crate::curve::VISITS.with(|v| v.get());
            let (summary, _) = sim.run_summary().unwrap();
            let visits = crate::curve::VISITS.with(|v| v.get()) - before;
            let i = &summary.integrator;
            visits as f64 / (i.evaluations + i.output_evaluations) as f64
        };
        let (rk4, dopri5) = (cost(&rk4), cost(&dopri5));
        assert!(
            dopri5 <= 4.0 * rk4,
            "per evaluation: dopri5 {dopri5}, rk4 {rk4}"
        );
    }
}
