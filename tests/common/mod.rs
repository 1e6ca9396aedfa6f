//! Helpers shared by the integration tests.
#![allow(dead_code)] // each test crate uses its own subset

use std::path::{Path, PathBuf};
use vdyn::integrate::{Interval, Observer, Sample};
use vdyn::{Result, Scenario, Simulation, State};

/// The `vdyn` binary of this build, as a command to run.
pub fn vdyn() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("vdyn").expect("binary built")
}

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A shipped scenario file.
pub fn shipped(name: &str) -> PathBuf {
    root().join("scenarios").join(name)
}

/// Parse scenario text as if it were a file in `scenarios/`.
pub fn scenario(toml: &str) -> Scenario {
    let dir = root().join("scenarios");
    Scenario::from_toml(toml, &dir.join("test.toml"), &dir).expect("valid test scenario")
}

/// Prepare scenario text.
pub fn sim(toml: &str) -> Simulation {
    Simulation::prepare(scenario(toml)).expect("scenario prepares")
}

/// Calls a closure for the initial sample and at the end of every step.
pub struct Each<F: FnMut(&Sample)>(pub F);

impl<F: FnMut(&Sample)> Observer for Each<F> {
    fn observe(&mut self, sample: &Sample, _: Option<&Interval>) -> Result<()> {
        (self.0)(sample);
        Ok(())
    }
}

/// Collect the whole trajectory (every step).
pub fn trajectory(sim: &Simulation) -> Vec<(f64, State)> {
    let mut out = Vec::new();
    sim.run_with(&mut Each(|s: &Sample| out.push((s.t, *s.y))))
        .expect("run succeeds");
    out
}

/// Read a whole file.
pub fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}
