//! # vdyn: ride dynamics of road vehicles
//!
//! The 7-DOF full-vehicle model (chassis bounce, pitch and roll; four unsprung masses) with
//! nonlinear suspension springs and dampers from tabulated curves, tyres as spring-dampers,
//! gravity and static preload kept, integrated with fixed-step RK4.
//!
//! The pipeline: [`scenario`] (TOML in, validated domain types out) -> [`model`] (geometry, tyre,
//! suspension, road, equations of motion) -> [`integrate`] (steppers behind one time-based
//! observer contract, output grid) -> observers ([`metrics`] summaries, [`output`] histories) ->
//! files. [`sim`] runs a prepared scenario: it assembles the model of a validated scenario, finds
//! its static equilibrium, checks it and warns about it before and after a run. [`analysis`]
//! linearises the model once for equilibrium, modes and frequency response; it takes a model, a
//! state and scenario parts, and `sim` calls it, never the reverse. [`sweep`] runs many cases in
//! parallel. Every number written as text goes through [`numtext`].
//!
//! ```
//! use vdyn::{Scenario, Simulation};
//! use std::path::Path;
//!
//! let toml = r#"
//!     [vehicle]
//!     preset = "light-truck-loaded"
//!     [suspension]
//!     model = "linear"
//!     [road]
//!     kind = "hole"
//!     length = 1.0
//!     depth = 0.15
//!     side = "right"
//!     [run]
//!     speed_kmh = 40.0
//!     duration = 0.5
//! "#;
//! let scenario = Scenario::from_toml(toml, Path::new("hole.toml"), Path::new(".")).unwrap();
//! let sim = Simulation::prepare(scenario).unwrap();
//! let (summary, _final_state) = sim.run_summary().unwrap();
//! // With the equivalent linear rates the loaded truck settles 0.15412 m below its
//! // undeflected position (paper Section 3).
//! assert!((summary.dofs.0[4].initial / -0.15412 - 1.0).abs() < 2e-3);
//! assert!(summary.dofs.0[6].amplitude > 0.0); // a hole on one side excites roll
//! ```

pub mod analysis;
pub mod api;
pub mod comfort;
pub mod curve;
pub mod error;
#[cfg(feature = "figures")]
pub mod figures;
pub mod integrate;
pub mod interrupt;
pub mod metrics;
pub mod model;

mod named;

pub mod numtext;

pub mod output;
pub mod roadgen;
pub mod scenario;
pub mod sim;
pub mod spectrum;
pub mod sweep;
pub(crate) mod table;

pub use api::{
    check, comfort, comfort_file, frf, modes, road, spectral, CheckOutput, CheckReport,
    ComfortOutput, FrfOptions, FrfOutput, ModesOutput, RoadOutput, SpectralOptions, SpectralOutput,
};
pub use api::{
    run, sweep, sweep_with_progress, HistoryColumns, RunOptions, RunOutput, SweepOptions,
    SweepOutput,
};
pub use curve::{Curve, Element};
pub use error::{Error, Result};
pub use interrupt::CancelToken;
pub use metrics::{Summary, SummaryBuilder};
pub use model::{Model, State, DOF, DOF_NAMES};

pub use scenario::Scenario;
pub use sim::Simulation;
