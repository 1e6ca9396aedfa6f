//! Command-line interface: subcommands and flags only, no logic.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Ride (vertical) dynamics of road vehicles: the 7-DOF full-vehicle model with nonlinear
/// suspension curves, over road obstacles.
#[derive(Debug, Parser)]
#[command(name = "vdyn", version, about, long_about = None)]
#[command(
    after_help = "Exit codes: 0 success, 1 failure (I/O, divergence), 2 bad input.\n\
    Example: vdyn run scenarios/hole_loaded.toml"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate scenarios; write history.csv, summary.json and summary.csv per scenario.
    #[command(
        after_help = "Example:\n  vdyn run scenarios/hole_loaded.toml -o out\n  \
        writes out/hole_loaded/{history.csv,summary.json,summary.csv}"
    )]
    Run(RunArgs),
    /// Validate a scenario without running it; print the resolved vehicle, equivalent linear
    /// rates, static equilibrium and the RK4 stability limit.
    #[command(after_help = "Example:\n  vdyn check scenarios/hole_loaded.toml")]
    Check(CheckArgs),
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario TOML files.
    #[arg(required = true, value_name = "SCENARIO")]
    pub scenarios: Vec<PathBuf>,
    /// Output directory; each scenario writes to DIR/<name>/.
    #[arg(short, long, value_name = "DIR", default_value = "out")]
    pub output: PathBuf,
    /// Print nothing but errors.
    #[arg(short, long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scenario TOML file.
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
}
