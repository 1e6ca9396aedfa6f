//! Scenario files: TOML text through `Scenario::from_toml_cached` (parse, preset overlay, curve
//! and profile files, validation), then `Simulation::prepare` (model, tyre envelopes, static
//! equilibrium, RK4 stability) and a short `run_summary` (integration, summary, comfort).
//!
//! Relative paths resolve against the repository's `scenarios/`, as for a shipped scenario:
//! `../curves/front_spring.csv` and the profiles `../fuzz/data/profile*.csv` can be named.
//!
//! So that one input costs at most about 10 ms, the target
//! - skips inputs naming any other path (a string with `/` or `\`), which could make it read
//!   anything on the machine (`/dev/zero`);
//! - skips an ISO 8608 road of more than `MAX_ROAD_SAMPLES` samples (validation generates it;
//!   the library allows 2e7);
//! - shortens the validated run: at most `MAX_RK4_STEPS` RK4 steps, at most `MAX_DOPRI5_TIME`
//!   simulated for dopri5, whose steps are also capped at `MAX_DOPRI5_STEPS` by an observer that
//!   stops the run, at most `MAX_DISTANCE` of road, at most `MAX_SAMPLES` output samples;
//! - skips tyre envelopes and road breakpoint lists larger than its own limits (the library
//!   allows envelopes of 2e7 grid points: a few seconds each).
//!
//! Checked: no panic; the text and the same TOML given as a table validate alike (the same
//! scenario, or both an error); a run that completes has finite statistics, each DOF's minimum
//! <= initial value <= maximum, and the times of the extremes inside the run.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use vdyn::integrate::{Interval, Method, Observer, Sample};
use vdyn::scenario::{defaults, Enveloping, FileCache};
use vdyn::{Scenario, Simulation};

/// Most RK4 steps of a run.
const MAX_RK4_STEPS: u64 = 1000;
/// Longest simulated time of an adaptive run, s.
const MAX_DOPRI5_TIME: f64 = 0.1;
/// Most accepted steps of an adaptive run.
const MAX_DOPRI5_STEPS: u64 = 1000;
/// Longest road distance a run covers, m (tyre envelopes and breakpoints grow with it).
const MAX_DISTANCE: f64 = 10.0;
/// Most output samples (summary and comfort grids) of a run.
const MAX_SAMPLES: f64 = 2000.0;
/// Most samples of a generated ISO 8608 road.
const MAX_ROAD_SAMPLES: f64 = 20_000.0;
/// Most envelope grid points, and grid points times window width, of one tyre envelope.
const MAX_ENVELOPE_POINTS: f64 = 20_000.0;
const MAX_ENVELOPE_WORK: f64 = 2e7;
/// Most road breakpoints (kinks) a run may list.
const MAX_BREAKPOINTS: f64 = 100_000.0;

/// The files an input may name (relative to `scenarios/`).
const ALLOWED_PATHS: [&str; 8] = [
    "../curves/front_spring.csv",
    "../curves/rear_spring.csv",
    "../curves/front_damper.csv",
    "../curves/rear_damper.csv",
    "../curves/bump_stop.csv",
    "../curves/rebound_stop.csv",
    "../fuzz/data/profile.csv",
    "../fuzz/data/profile_lr.csv",
];

fn dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios"))
}

/// Every file is read once per process.
fn files() -> &'static FileCache {
    static FILES: OnceLock<FileCache> = OnceLock::new();
    FILES.get_or_init(FileCache::new)
}

/// True when every string value is a plain word or an allowed path.
fn paths_allowed(value: &toml::Value) -> bool {
    match value {
        toml::Value::String(s) => {
            !(s.contains('/') || s.contains('\\')) || ALLOWED_PATHS.contains(&s.as_str())
        }
        toml::Value::Array(a) => a.iter().all(paths_allowed),
        toml::Value::Table(t) => t
            .iter()
            .all(|(k, v)| k == "name" || k == "description" || paths_allowed(v)),
        _ => true,
    }
}

fn number(t: &toml::Table, key: &str) -> Option<f64> {
    match t.get(key)? {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// False for an ISO 8608 road of more than MAX_ROAD_SAMPLES samples (validated or not).
fn road_small(table: &toml::Table) -> bool {
    let Some(toml::Value::Table(road)) = table.get("road") else {
        return true;
    };
    if road.get("kind").and_then(|k| k.as_str()) != Some("iso8608") {
        return true;
    }
    let length = number(road, "length").unwrap_or(defaults::ISO8608_LENGTH);
    let n_max = number(road, "n_max").unwrap_or(defaults::ISO8608_N_MAX);
    let spacing =
        number(road, "spacing").unwrap_or(1.0 / (defaults::ISO8608_SAMPLES_PER_WAVELENGTH * n_max));
    // A NaN ratio (bad values, refused by validation) passes.
    !(length.abs() / spacing.abs() > MAX_ROAD_SAMPLES)
}

/// Shorten the run (see the module comment); false if it cannot be made short enough.
fn shorten(s: &mut Scenario) -> bool {
    let run = &mut s.run;
    let speed = run.speed();
    let mut duration = run.duration;
    if speed > 0.0 {
        duration = duration.min(MAX_DISTANCE / speed);
    }
    match run.integrator {
        Method::Rk4 => {
            let steps = run
                .steps()
                .min(MAX_RK4_STEPS)
                .min((duration / run.step) as u64);
            if steps == 0 {
                return false;
            }
            run.duration = steps as f64 * run.step;
        }
        Method::Dopri5 => run.duration = duration.min(MAX_DOPRI5_TIME),
    }
    if !(run.duration > 0.0) {
        return false;
    }
    run.output_step = run.output_step.max(run.duration / MAX_SAMPLES);
    true
}

/// False when the tyre envelopes of the shortened run (computed by `prepare`) are larger than
/// this target's limits.
fn envelopes_small(s: &Scenario) -> bool {
    if s.enveloping == Enveloping::None {
        return true;
    }
    let distance = s.run.speed() * s.run.duration;
    let reach = s.vehicle.wheelbase().abs() + 2.0 + distance;
    if !reach.is_finite() {
        return true; // Refused by the library.
    }
    for r in [s.vehicle.front.tire_radius, s.vehicle.rear.tire_radius] {
        let Some(r) = r else { continue };
        let dx = 1e-3_f64.min(r / 200.0);
        let points = reach / dx;
        if points > MAX_ENVELOPE_POINTS || points * (2.0 * r / dx + 1.0) > MAX_ENVELOPE_WORK {
            return false;
        }
        // The road's kinks under the circle are listed too.
        if s.road.track_breakpoint_bound(false, -reach - r, reach + r) > MAX_BREAKPOINTS {
            return false;
        }
    }
    true
}

/// Stops a run after MAX_DOPRI5_STEPS accepted steps.
struct StepBudget(u64);

impl Observer for StepBudget {
    fn observe(&mut self, sample: &Sample, _: Option<&Interval>) -> vdyn::Result<()> {
        self.0 += 1;
        if self.0 > MAX_DOPRI5_STEPS {
            return Err(vdyn::Error::TooManySteps {
                time: sample.t,
                limit: MAX_DOPRI5_STEPS,
            });
        }
        Ok(())
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let file = dir().join("fuzz.toml");
    let table: toml::Table = match text.parse() {
        Ok(t) => t,
        Err(_) => {
            // A syntax error: the scenario reader must say so (nothing is read from disk).
            assert!(Scenario::from_toml_cached(text, &file, dir(), files()).is_err());
            return;
        }
    };
    if !paths_allowed(&toml::Value::Table(table.clone())) || !road_small(&table) {
        return;
    }
    let from_text = Scenario::from_toml_cached(text, &file, dir(), files());
    let from_table = Scenario::from_table(&table, &file, dir(), Some(files()));
    match (&from_text, &from_table) {
        (Ok(a), Ok(b)) => assert!(a == b, "the text and the table validate differently"),
        (Err(_), Err(_)) => {}
        (a, b) => panic!(
            "the text gives {}, the table {}",
            a.as_ref()
                .map_or_else(|e| e.to_string(), |_| "a scenario".into()),
            b.as_ref()
                .map_or_else(|e| e.to_string(), |_| "a scenario".into()),
        ),
    }
    let Ok(mut scenario) = from_text else {
        return;
    };
    if !shorten(&mut scenario) || !envelopes_small(&scenario) {
        return;
    }
    let Ok(sim) = Simulation::prepare(scenario) else {
        return;
    };
    // The adaptive method lists the road's kinks over the run (prepare refuses more than it
    // could step through, still far more than this target wants).
    if sim.scenario.run.integrator == Method::Dopri5
        && sim.model.input_breakpoint_bound(sim.scenario.run.duration) > MAX_BREAKPOINTS
    {
        return;
    }
    if sim.scenario.run.integrator == Method::Dopri5 && sim.run_with(&mut StepBudget(0)).is_err() {
        return; // Too many steps for this target, or a failed run.
    }
    let Ok((summary, _state)) = sim.run_summary() else {
        return;
    };
    let duration = sim.scenario.run.duration;
    for (k, d) in summary.dofs.0.iter().enumerate() {
        let values = [d.initial, d.min, d.max, d.peak_to_peak, d.amplitude, d.rms];
        assert!(values.iter().all(|v| v.is_finite()), "DOF {k}: {d:?}");
        assert!(d.min <= d.initial && d.initial <= d.max, "DOF {k}: {d:?}");
        assert!(d.amplitude >= 0.0 && d.rms >= 0.0, "DOF {k}: {d:?}");
        for t in [d.t_min, d.t_max] {
            assert!(
                (0.0..=duration * (1.0 + 1e-9)).contains(&t),
                "DOF {k}: {d:?}"
            );
        }
    }
});
