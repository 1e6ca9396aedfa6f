//! One module per subcommand: orchestration, file I/O and terminal output.

mod check;
mod comfort;
mod frf;
mod merge;
mod modes;
mod plot;
mod psd;
mod road;
mod run;
mod spectral;
mod sweep;

use crate::cli::Command;
use std::process::ExitCode;
use vdyn::Scenario;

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
            | Command::Plot(_)
    ) {
        // Their work polls for SIGINT and SIGTERM (the integrators, a sweep's cases, the
        // spectral method's frequencies, the reading of a history and the drawing of each
        // figure's series, and each before it puts its outputs in place), stops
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
        Command::Psd(args) => psd::run(&args),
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

/// The `--set KEY=VALUE` arguments of a command as keys and numbers, in the order given: the
/// key rules and messages of `vdyn sweep --set`, with one value each.
pub fn set_values(items: &[String]) -> anyhow::Result<Vec<(String, f64)>> {
    let usage = |m: String| anyhow::Error::from(UsageError(m));
    let mut out: Vec<(String, f64)> = Vec::new();
    for item in items {
        let Some((key, value)) = item.split_once('=') else {
            return Err(usage(format!(
                "--set {item}: expected KEY=VALUE, e.g. run.speed_kmh=60"
            )));
        };
        let key = key.trim();
        if out.iter().any(|(k, _)| k == key) {
            return Err(usage(format!("--set {key}: given twice")));
        }
        let value = value.trim();
        if value.contains("..") || value.contains(',') {
            return Err(usage(format!(
                "--set {item}: takes one value here; ranges and lists are for \
                 `vdyn sweep --set`"
            )));
        }
        let v = vdyn::sweep::parse_values(value, 1.0)
            .map_err(|e| usage(format!("--set {item}: {e}")))?;
        out.push((key.to_string(), v[0]));
    }
    Ok(out)
}

/// The scenario at `path` with the `--set` keys `sets` set, validated as a file with those
/// values written in: together, so that values valid only together (`road.n_min` and
/// `road.n_max`) and a file that the values mend are accepted. When the whole fails, a key
/// that fails alone on a file valid as written is named as the `--set` at fault; else the
/// message names every `--set`.
pub fn load_scenario(path: &std::path::Path, sets: &[(String, f64)]) -> anyhow::Result<Scenario> {
    if sets.is_empty() {
        return Ok(Scenario::from_file(path)?);
    }
    let text = vdyn::error::read_text(path)?;
    let dir = path.parent().unwrap_or(std::path::Path::new("."));
    let source = vdyn::scenario::ScenarioSource::new(text, path, dir)?;
    let keys: Vec<(&str, f64)> = sets.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    let whole = match source.with_numbers(&keys) {
        Ok(scenario) => return Ok(scenario),
        Err(e) => e,
    };
    if source.scenario().is_ok() {
        for (key, v) in sets {
            if let Err(e) = source.with_numbers(&[(key.as_str(), *v)]) {
                return Err(anyhow::Error::from(e).context(format!("--set {key}={v}")));
            }
        }
    }
    let all: Vec<String> = sets.iter().map(|(k, v)| format!("--set {k}={v}")).collect();
    Err(anyhow::Error::from(whole).context(all.join(" ")))
}

/// Wheel names in the paper's order, for terminal text.
pub const WHEELS: [&str; 4] = vdyn::metrics::warning::WHEELS;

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
