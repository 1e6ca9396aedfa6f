//! Helpers shared by the integration tests.
#![allow(dead_code)] // each test crate uses its own subset

use std::path::{Path, PathBuf};
use vdyn::integrate::Observer;
use vdyn::model::CornerRecord;
use vdyn::{Result, Scenario, Simulation, State};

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

/// Calls a closure for every step.
pub struct Each<F: FnMut(u64, f64, &State, &State, &CornerRecord)>(pub F);

impl<F: FnMut(u64, f64, &State, &State, &CornerRecord)> Observer for Each<F> {
    fn observe(&mut self, n: u64, t: f64, y: &State, dy: &State, rec: &CornerRecord) -> Result<()> {
        (self.0)(n, t, y, dy, rec);
        Ok(())
    }
}

/// Collect the whole trajectory (every step).
pub fn trajectory(sim: &Simulation) -> Vec<(f64, State)> {
    let mut out = Vec::new();
    sim.run_with(&mut Each(|_, t, y: &State, _: &State, _: &CornerRecord| {
        out.push((t, *y))
    }))
    .expect("run succeeds");
    out
}

/// Read a whole file.
pub fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}
