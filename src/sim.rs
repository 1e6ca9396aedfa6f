//! A scenario made ready to run: model assembled, static equilibrium found, step checked
//! against the RK4 stability limit. Everything that can be wrong with the input is found here,
//! before any output is created.

use crate::analysis::{self, RK4_STABILITY_BOUND};
use crate::error::{Error, Result};
use crate::integrate::{integrate, Observer};
use crate::model::{Model, State, DOF};
use crate::output::{AtomicFile, HistoryWriter, PendingHistory, Summary, SummaryBuilder};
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
    /// Largest stable RK4 step estimated from `lambda_max`, s.
    pub step_limit: f64,
}

impl Simulation {
    /// Assemble and check. Errors are input errors ([`Error::is_input`]).
    pub fn prepare(scenario: Scenario) -> Result<Simulation> {
        let model = scenario.model();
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
        let lambda_max = analysis::spectral_radius(&model, &analysis::rest_state(&equilibrium));
        let step_limit = RK4_STABILITY_BOUND / lambda_max;
        if scenario.run.step > step_limit {
            return Err(Error::Unstable {
                file: scenario.source.clone(),
                step: scenario.run.step,
                limit: step_limit,
                lambda_max,
            });
        }
        Ok(Simulation {
            initial_state: analysis::rest_state(&initial_q),
            scenario,
            model,
            equilibrium,
            lambda_max,
            step_limit,
        })
    }

    /// Run, feeding every step to `observer`; return the final state.
    pub fn run_with<O: Observer + ?Sized>(&self, observer: &mut O) -> Result<State> {
        integrate(
            &self.model,
            self.initial_state,
            self.scenario.run.step,
            self.scenario.run.steps(),
            observer,
        )
    }

    /// Run with `extra` observing beside the summary; return the summary and the final state.
    pub fn run_observed<O: Observer + ?Sized>(&self, extra: &mut O) -> Result<(Summary, State)> {
        let mut both = Pair {
            summary: SummaryBuilder::new(),
            extra,
        };
        let last = self.run_with(&mut both)?;
        Ok((
            both.summary
                .finish(&self.scenario.name, self.scenario.run.step),
            last,
        ))
    }

    /// Run, streaming the history into `dir` in the scenario's `history_format`. The history
    /// is returned uncommitted: [`PendingHistory::commit`] puts it in place, dropping it removes
    /// it, so a failed run leaves no history behind.
    pub fn run_to_history(&self, dir: &std::path::Path) -> Result<(Summary, PendingHistory)> {
        let run = &self.scenario.run;
        let path = dir.join(run.history_format.file_name());
        let file = AtomicFile::create(&path)?;
        let mut history = HistoryWriter::new(
            file,
            run.history_format,
            run.output_stride(),
            run.steps(),
            path,
        )?;
        let (summary, _) = self.run_observed(&mut history)?;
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

/// An observer that does nothing.
pub struct NoObserver;

impl Observer for NoObserver {
    #[inline(always)]
    fn observe(
        &mut self,
        _: u64,
        _: f64,
        _: &State,
        _: &State,
        _: &crate::model::CornerRecord,
    ) -> Result<()> {
        Ok(())
    }
}

struct Pair<'a, O: Observer + ?Sized> {
    summary: SummaryBuilder,
    extra: &'a mut O,
}

impl<O: Observer + ?Sized> Observer for Pair<'_, O> {
    #[inline(always)]
    fn observe(
        &mut self,
        n: u64,
        t: f64,
        y: &State,
        dy: &State,
        rec: &crate::model::CornerRecord,
    ) -> Result<()> {
        self.summary.observe(n, t, y, dy, rec)?;
        self.extra.observe(n, t, y, dy, rec)
    }
}
