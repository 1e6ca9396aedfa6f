//! One module per subcommand: orchestration, file I/O and terminal output.

mod check;
mod comfort;
mod frf;
mod merge;
mod modes;
mod plot;
mod road;
mod run;
mod spectral;
mod sweep;

use crate::cli::Command;
use std::process::ExitCode;

/// Bad command-line input found by a command (exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// Run a subcommand.
pub fn dispatch(command: Command) -> anyhow::Result<ExitCode> {
    match command {
        Command::Run(args) => run::run(&args),
        Command::Check(args) => check::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Merge(args) => merge::run(&args),
        Command::Modes(args) => modes::run(&args),
        Command::Frf(args) => frf::run(&args),
        Command::Comfort(args) => comfort::run(&args),
        Command::Plot(cmd) => plot::run(&cmd),
        Command::Road(args) => road::run(&args),
        Command::Spectral(args) => spectral::run(&args),
    }
}

/// 2 when the error is bad input anywhere in its chain, else 1.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    let input = e.chain().any(|c| {
        c.downcast_ref::<vdyn::Error>()
            .is_some_and(|v| v.is_input())
            || c.downcast_ref::<UsageError>().is_some()
    });
    if input {
        2
    } else {
        1
    }
}

/// Wheel names in the paper's order, for terminal text.
pub const WHEELS: [&str; 4] = ["front left", "rear left", "front right", "rear right"];

/// One sentence per stop that is engaged with the vehicle at rest (a subset of the warnings of
/// [`vdyn::analysis::warnings::before_run`], for the commands that do not run the model).
pub fn stops_engaged_at_rest(sim: &vdyn::Simulation) -> Vec<String> {
    vdyn::analysis::warnings::stops_engaged_at_rest(sim)
}
