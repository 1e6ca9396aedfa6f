//! A scenario made ready to run: model assembled, static equilibrium found, step checked
//! against RK4's stability region. Everything that can be wrong with the input is found here,
//! before any output is created.

use crate::analysis::{self, one_sided_eigenvalues, rest_state};
use crate::error::{Error, Result};
use crate::integrate::{self, rk4, Both, Grid, NoObserver, Observer, OutputGrid};
use crate::metrics::{ComfortAccumulator, Reference, Summary, SummaryBuilder};
use crate::model::{Model, State, DOF};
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
    /// Largest eigenvalue modulus of the model linearised at equilibrium, 1/s.
    pub lambda_max: f64,
    /// Largest step for which RK4 is stable for every mode of the model linearised at
    /// equilibrium (`|R(step lambda)| <= 1`), s.
    pub step_limit: f64,
}

impl Simulation {
    /// Assemble and check. Errors are input errors ([`Error::is_input`]).
    pub fn prepare(scenario: Scenario) -> Result<Simulation> {
        let model = scenario.model()?;
        let equilibrium =
            analysis::static_equilibrium(&model).map_err(|message| Error::NoEquilibrium {
                file: scenario.source.clone(),
                message,
            })?;
        let initial_q = match &scenario.run.initial {
            Initial::Static => equilibrium,
            Initial::Zero => [0.0; DOF],
            Initial::Displacements(q) => *q,
        };
        let eigenvalues = one_sided_eigenvalues(&model, &rest_state(&equilibrium));
        let lambda_max = eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
        let step_limit = rk4::largest_stable_step(&eigenvalues);
        if !rk4::is_stable(scenario.run.step, &eigenvalues) {
            return Err(Error::Unstable {
                file: scenario.source.clone(),
                step: scenario.run.step,
                limit: step_limit,
                lambda_max,
            });
        }
        Ok(Simulation {
            initial_state: rest_state(&initial_q),
            scenario,
            model,
            equilibrium,
            lambda_max,
            step_limit,
        })
    }

    /// What the wheel figures of a run are measured against: the vehicle at rest in static
    /// equilibrium.
    pub fn reference(&self) -> Reference {
        Reference::at_rest(&self.model, &self.equilibrium)
    }

    /// The history's output grid: every `output_step` over the run.
    pub fn output_grid(&self) -> OutputGrid {
        OutputGrid::new(self.scenario.run.output_step, self.scenario.run.duration)
    }

    /// Run, feeding the initial sample and every accepted step to `observer`; return the final
    /// state.
    pub fn run_with<O: Observer + ?Sized>(&self, observer: &mut O) -> Result<State> {
        integrate::integrate(
            &self.model,
            self.initial_state,
            self.scenario.run.step,
            self.scenario.run.steps(),
            observer,
        )
    }

    /// The uniform grid the seat points' comfort is evaluated on: every step, or every
    /// millisecond when the step is longer (the weightings need 1 kHz).
    pub fn comfort_grid(&self) -> OutputGrid {
        let dt = self
            .scenario
            .run
            .step
            .min(crate::metrics::comfort::MAX_GRID_STEP);
        OutputGrid::new(dt, self.scenario.run.duration)
    }

    /// Run with `extra` observing beside the summary (and the comfort of the seat points, if
    /// any); return the summary and the final state.
    pub fn run_observed<O: Observer + ?Sized>(&self, extra: &mut O) -> Result<(Summary, State)> {
        let mut summary = SummaryBuilder::with_reference(self.reference());
        let points = &self.scenario.comfort_points;
        let last;
        let mut comfort = None;
        if points.is_empty() {
            last = self.run_with(&mut Both {
                first: &mut summary,
                second: extra,
            })?;
        } else {
            let grid = self.comfort_grid();
            let mut acc = ComfortAccumulator::new(points, 1.0 / grid.dt)?;
            last = self.run_with(&mut Both {
                first: &mut summary,
                second: &mut Both {
                    first: &mut Grid::new(&self.model, grid, &mut acc),
                    second: extra,
                },
            })?;
            comfort = Some(acc.finish());
        }
        let mut s = summary.finish(&self.scenario.name, self.scenario.run.step);
        s.comfort = comfort;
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
        let (summary, _) = self.run_observed(&mut Grid::new(&self.model, grid, &mut history))?;
        Ok((
            summary,
            PendingHistory::new(history.finish()?, run.history_format),
        ))
    }

    /// Run for the summary only.
    pub fn run_summary(&self) -> Result<(Summary, State)> {
        self.run_observed(&mut NoObserver)
    }
}
