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
    if matches!(
        command,
        Command::Run(_)
            | Command::Sweep(_)
            | Command::Merge(_)
            | Command::Spectral(_)
            | Command::Road(_)
    ) {
        // Their work polls for SIGINT and SIGTERM (the integrators, a sweep's cases, the
        // spectral method's frequencies, and each before it puts its outputs in place), stops
        // at the next check and unwinds normally, so that nothing half-written survives (the
        // release build aborts on panic: no Drop would run then). The other commands are short
        // or write one file atomically, and keep the default action.
        if let Err(e) = vdyn::interrupt::install() {
            eprintln!("warning: cannot catch SIGINT/SIGTERM: {e}");
        }
    }
    let result = match command {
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
    };
    settle(result, vdyn::interrupt::received())
}

/// The outcome of a command given the signal received during it, if any. A command that
/// finished (`Ok`) has put all its outputs in place: a signal that came after its last check
/// (during the last commit, a figure, the closing lines) stopped nothing, so the command
/// succeeded and keeps its exit code; a note says the signal came too late to stop it. A
/// failure while a signal was pending (a write stopped by it, say) ends as interrupted: exit
/// 128 + the signal, the failure kept in the message.
fn settle(result: anyhow::Result<ExitCode>, signal: Option<i32>) -> anyhow::Result<ExitCode> {
    match (result, signal) {
        (Ok(code), Some(signal)) => {
            eprintln!(
                "note: signal {signal} arrived after the work was complete; its outputs are in \
                 place"
            );
            Ok(code)
        }
        (Err(e), Some(signal)) if !e.chain().any(is_interruption) => {
            Err(e.context(vdyn::Error::Interrupted { signal }))
        }
        (result, _) => result,
    }
}

/// Whether `e` is the interruption itself.
fn is_interruption(e: &(dyn std::error::Error + 'static)) -> bool {
    e.downcast_ref::<vdyn::Error>()
        .is_some_and(|v| v.signal().is_some())
}

/// 128 + the signal when a signal stopped the work (130 SIGINT, 143 SIGTERM); else 2 when the
/// error is bad input anywhere in its chain, else 1.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    // `downcast_ref` on the error itself also finds a context added with `context` (as
    // `settle` adds the interruption), which the chain's items do not show as its type.
    let outer = e
        .downcast_ref::<vdyn::Error>()
        .and_then(vdyn::Error::signal);
    if let Some(signal) = outer.or_else(|| {
        e.chain().find_map(|c| {
            c.downcast_ref::<vdyn::Error>()
                .and_then(vdyn::Error::signal)
        })
    }) {
        return u8::try_from(128 + signal).unwrap_or(1);
    }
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
pub fn stops_engaged_at_rest(sim: &vdyn::Simulation) -> Vec<vdyn::analysis::warnings::Warning> {
    vdyn::analysis::warnings::stops_engaged_at_rest(sim)
}

/// One line per kind of warning among a sweep's cases, on stderr: how many cases have it, and
/// the first of them with its axis values and warning, e.g. `warning: feature_not_reached in 2
/// of 3 cases; first case 0 (run.speed_kmh = 0): the wheels never reach ...`.
pub fn print_warning_kinds(axes: &[vdyn::sweep::Axis], tally: &vdyn::sweep::WarningTally) {
    for k in tally.kinds() {
        let values: Vec<String> = axes
            .iter()
            .zip(&k.first.values)
            .map(|(a, v)| format!("{} = {v}", a.param.name()))
            .collect();
        eprintln!(
            "warning: {} in {} of {} case{}; first case {} ({}): {}",
            k.kind,
            k.cases,
            tally.cases,
            if tally.cases == 1 { "" } else { "s" },
            k.first.case,
            values.join(", "),
            k.first.warning.message
        );
    }
}

/// The error of `--deny-warnings` when `tally` holds any (exit 1): one line with how many
/// warnings of which kinds, and in how many of the `what`s (cases, scenarios) counted.
pub fn denied(tally: &vdyn::sweep::WarningTally, what: &str) -> Option<anyhow::Error> {
    let total = tally.total();
    if total == 0 {
        return None;
    }
    let kinds: Vec<String> = tally
        .kinds()
        .iter()
        .map(|k| format!("{} {}", k.warnings, k.kind))
        .collect();
    Some(anyhow::anyhow!(
        "--deny-warnings: {total} warning{} ({}) in {} of {} {what}{}",
        if total == 1 { "" } else { "s" },
        kinds.join(", "),
        tally.cases_warned,
        tally.cases,
        if tally.cases == 1 { "" } else { "s" },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A signal that arrives once the work is complete (its outputs committed) leaves the
    /// command's success and exit code; one during a failure makes it an interruption; the
    /// interruption itself stays 130 / 143.
    #[test]
    fn a_signal_after_the_commit_does_not_undo_success() {
        let term = Some(15);
        let ok = settle(Ok(ExitCode::SUCCESS), term).unwrap();
        assert_eq!(ok, ExitCode::SUCCESS);
        assert_eq!(
            settle(Ok(ExitCode::from(1)), term).unwrap(),
            ExitCode::from(1)
        );
        let failed = settle(Err(anyhow::anyhow!("write failed")), term).unwrap_err();
        assert_eq!(exit_code(&failed), 143);
        let stopped: anyhow::Error = vdyn::Error::Interrupted { signal: 2 }.into();
        assert_eq!(exit_code(&settle(Err(stopped), Some(2)).unwrap_err()), 130);
        assert_eq!(
            exit_code(&settle(Err(anyhow::anyhow!("x")), None).unwrap_err()),
            1
        );
    }
}
