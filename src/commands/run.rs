//! `vdyn run`: simulate scenarios and write their outputs.

use super::UsageError;
use crate::cli::RunArgs;
use anyhow::{Context, Result};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use vdyn::output::{finished, OutputSet};
use vdyn::{Simulation, Summary, DOF_NAMES};

/// Load and prepare every scenario first, so that bad input anywhere stops the command before
/// any output exists.
pub fn run(args: &RunArgs) -> Result<ExitCode> {
    let mut sims = Vec::new();
    let mut names = HashSet::new();
    let sets = super::set_values(&args.set.set)?;
    for path in &args.scenarios {
        let mut scenario = super::load_scenario(path, &sets)?;
        if let Some(format) = args.history_format {
            scenario.run.history_format = format;
        }
        if let Some(method) = args.integrator {
            scenario = scenario.with_integrator(method)?;
        }
        if !names.insert(scenario.name.clone()) {
            return Err(UsageError(format!(
                "{}: scenario name `{}` is used by another scenario of this command; \
                 their outputs would overwrite each other",
                path.display(),
                scenario.name
            ))
            .into());
        }
        sims.push(Simulation::prepare(scenario)?);
    }
    // Over the scenarios, for --deny-warnings.
    let mut warnings = vdyn::sweep::WarningTally::default();
    for (i, sim) in sims.iter().enumerate() {
        let dir = args.output.join(&sim.scenario.name);
        let started = Instant::now();
        let summary = run_one(sim, &dir, args.plot)
            .with_context(|| format!("scenario `{}`", sim.scenario.name))?;
        warnings.add(i, &[], &summary.warnings);
        if !args.quiet {
            for w in &summary.warnings {
                eprintln!("warning: {}: {w}", sim.scenario.name);
            }
            print_table(&summary, &dir, started.elapsed().as_secs_f64());
        }
    }
    match super::denied(&warnings, "scenario").filter(|_| args.deny_warnings) {
        Some(e) => Err(e),
        None => Ok(ExitCode::SUCCESS),
    }
}

/// Run one simulation into `dir` (and draw its figures with `plot`). Its outputs replace the
/// previous run's there together ([`vdyn::output::OutputSet`]): on failure the directory is as
/// it was. The directory's lock is held throughout: another vdyn writing there is refused.
fn run_one(sim: &Simulation, dir: &Path, plot: bool) -> Result<Summary> {
    let created = !dir.exists();
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let lock = vdyn::output::OutputLock::exclusive(dir)?;
    let result = write_outputs(sim, dir).and_then(|summary| {
        if plot {
            let history = dir.join(sim.scenario.run.history_format.file_name());
            vdyn::figures::run_figures(&sim.scenario.name, &history, dir, &sim.equilibrium)
                .with_context(|| {
                    format!(
                        "the run's outputs are in place in {}; its figures are not all drawn",
                        dir.display()
                    )
                })?;
        }
        Ok(summary)
    });
    drop(lock);
    if result.is_err() && created {
        // Only removes the directory if nothing else is in it.
        let _ = std::fs::remove_dir(dir);
    }
    result
}

/// The files a run writes into its directory, besides its history (and the figures of
/// `--plot`, [`vdyn::figures::run_figure_files`]): a run removes those it does not write.
/// (`road.csv` is not one: `vdyn road` writes it there too.)
const RUN_FILES: [&str; 2] = ["summary.json", "summary.csv"];

fn write_outputs(sim: &Simulation, dir: &Path) -> Result<Summary> {
    let (summary, history) = sim.run_to_history(dir)?;
    let json = serde_json::to_string_pretty(&summary)? + "\n";
    let mut set = OutputSet::new();
    set.add(finished(&dir.join("summary.json"), json.as_bytes())?);
    set.add(finished(
        &dir.join("summary.csv"),
        summary.to_csv().as_bytes(),
    )?);
    // A generated road (ISO 8608) is part of the run's inputs: written beside its results.
    if let Some(csv) =
        vdyn::roadgen::road_csv(sim.scenario.road_generator.as_ref(), &sim.scenario.road)
    {
        set.add(finished(&dir.join("road.csv"), csv.as_bytes())?);
    }
    history.stage(&mut set)?;
    for name in RUN_FILES {
        set.remove(dir.join(name));
    }
    // Figures of an earlier `--plot` describe the previous outputs: they go with them (this
    // run's are drawn once its outputs are in place).
    for f in vdyn::figures::run_figure_files(dir) {
        set.remove(f);
    }
    // The last moment to stop: once committed, the run is complete.
    vdyn::interrupt::check()?;
    set.commit()?;
    Ok(summary)
}

fn print_table(summary: &Summary, dir: &Path, seconds: f64) {
    let it = &summary.integrator;
    if it.method == "dopri5" {
        println!(
            "{}: dopri5, {} steps ({} rejected, {} events), {} evaluations (+{} for outputs) in \
             {:.2} s -> {}",
            summary.scenario,
            it.steps,
            it.rejected,
            it.events,
            it.evaluations,
            it.output_evaluations,
            seconds,
            PathBuf::from(dir).display()
        );
    } else {
        println!(
            "{}: {} steps of {} s in {:.2} s -> {}",
            summary.scenario,
            summary.steps,
            summary.step,
            seconds,
            PathBuf::from(dir).display()
        );
    }
    for line in dof_table(summary) {
        println!("  {line}");
    }
    println!("  {}", peak_line(summary));
    for line in contact_lines(summary) {
        println!("  {line}");
    }
    for line in comfort_lines(summary) {
        println!("  {line}");
    }
}

/// The per-DOF table: a header, then one row per DOF with its unit (m for the wheels and the
/// bounce, rad for pitch and roll) and the `summary.json` statistics of the same names.
fn dof_table(summary: &Summary) -> Vec<String> {
    let mut lines = vec![format!(
        "{:<7} {:<4} {:>12} {:>12} {:>12} {:>12}",
        "dof", "unit", "initial", "min", "max", "amplitude"
    )];
    for (name, st) in DOF_NAMES.iter().zip(&summary.dofs.0) {
        let unit = if name.starts_with("theta") {
            "rad"
        } else {
            "m"
        };
        lines.push(format!(
            "{:<7} {:<4} {:>12} {:>12} {:>12} {:>12}",
            name,
            unit,
            fixed6(st.initial),
            fixed6(st.min),
            fixed6(st.max),
            fixed6(st.amplitude)
        ));
    }
    lines
}

/// `x` with six decimals, or `0` when it rounds to zero (never `-0.000000`).
pub(super) fn fixed6(x: f64) -> String {
    let s = format!("{x:.6}");
    if s.trim_start_matches('-')
        .bytes()
        .all(|b| b == b'0' || b == b'.')
    {
        "0".into()
    } else {
        s
    }
}

/// The peak platform acceleration and the extrapolation count, named by their `summary.json`
/// keys.
fn peak_line(summary: &Summary) -> String {
    let p = &summary.peak_platform_acceleration;
    let mut line = format!(
        "peak_platform_acceleration {:.3} m/s^2 (largest |a_xp|) at t = {:.3} s",
        p.value, p.t
    );
    if summary.extrapolated_samples > 0 {
        line += &format!(
            "; extrapolated_samples {} (spring and damper evaluations beyond their tables)",
            summary.extrapolated_samples
        );
    }
    line
}

/// One line per seat point: the total value, its reading on the comfort scale and the
/// weighted r.m.s. per translation; then at most one line of 6.3 notes for the run, each
/// indicator that trips once with the seat axes it trips at, e.g. `note: the basic r.m.s.
/// method may underestimate the shocks (ISO 2631-1 6.3): MTVV/aw > 1.5 at driver x (1.82),
/// driver y (1.74); see mtvv and vdv in summary.json`.
fn comfort_lines(summary: &Summary) -> Vec<String> {
    let Some(c) = &summary.comfort else {
        return Vec::new();
    };
    let mut lines = Vec::new();
    for p in &c.0 {
        let aw = |a: vdyn::comfort::Axis| p.axes.get(a).map_or(0.0, |m| m.aw);
        lines.push(format!(
            "seat {}: av {:.3} m/s^2 ({}), aw z {:.3} x {:.3} y {:.3} m/s^2, av_health {:.3} m/s^2",
            p.name,
            p.combined.av,
            p.combined.label.as_str(),
            aw(vdyn::comfort::Axis::Z),
            aw(vdyn::comfort::Axis::X),
            aw(vdyn::comfort::Axis::Y),
            p.combined.av_health
        ));
    }
    // Indicator, limit and where it trips, in the order the indicators first trip.
    let mut tripped: Vec<(vdyn::comfort::BasicMethodIndicator, f64, Vec<String>)> = Vec::new();
    for p in &c.0 {
        for (axis, note) in &p.notes {
            let at = format!("{} {} ({:.2})", p.name, axis.name(), note.value);
            match tripped.iter_mut().find(|t| t.0 == note.indicator) {
                Some(t) => t.2.push(at),
                None => tripped.push((note.indicator, note.limit, vec![at])),
            }
        }
    }
    if !tripped.is_empty() {
        let parts: Vec<String> = tripped
            .iter()
            .map(|(indicator, limit, at)| {
                format!("{} > {limit} at {}", indicator.label(), at.join(", "))
            })
            .collect();
        lines.push(format!(
            "note: the basic r.m.s. method may underestimate the shocks (ISO 2631-1 6.3): {}; \
             see mtvv and vdv in summary.json",
            parts.join("; ")
        ));
    }
    lines
}

/// One line per wheel that left the road (or whose bilateral tyre pulled) and per stop hit.
fn contact_lines(summary: &Summary) -> Vec<String> {
    let mut lines = Vec::new();
    for (i, w) in summary.wheels.0.iter().enumerate() {
        let name = format!("wheel {} ({})", i + 1, super::WHEELS[i]);
        let l = &w.load;
        match w.contact {
            vdyn::model::Contact::Unilateral if l.lift_offs > 0 => lines.push(format!(
                "{name} left the road {} time{}, {:.3} s in the air in all (first at t = {:.3} s)",
                l.lift_offs,
                if l.lift_offs == 1 { "" } else { "s" },
                l.airborne_s,
                l.first_lift_off_t.unwrap_or(f64::NAN)
            )),
            vdyn::model::Contact::Bilateral if l.tension_s > 0.0 => lines.push(format!(
                "{name}: the tyre pulled the wheel down for {:.3} s, up to {:.0} N; a real wheel \
                 would have left the road (tire.contact = \"unilateral\")",
                l.tension_s, l.max_tension_n
            )),
            _ => {}
        }
        let t = &summary.travel.0[i];
        for (stop, secs) in [("bump", t.bump_stop_s), ("rebound", t.rebound_stop_s)] {
            if secs > 0.0 {
                lines.push(format!(
                    "{name} was on its {stop} stop for {secs:.3} s (stop force up to {:.0} N)",
                    t.max_stop_force_n
                ));
            }
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::fixed6;

    #[test]
    fn values_that_round_to_zero_print_as_0() {
        assert_eq!(fixed6(-1e-9), "0");
        assert_eq!(fixed6(-0.0), "0");
        assert_eq!(fixed6(7.3e-19), "0");
        assert_eq!(fixed6(-0.0000004), "0");
        assert_eq!(fixed6(-0.0000006), "-0.000001");
        assert_eq!(fixed6(-0.015995), "-0.015995");
        assert_eq!(fixed6(0.1), "0.100000");
    }
}
