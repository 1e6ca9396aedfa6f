//! `vdyn run`: simulate scenarios and write their outputs.

use super::UsageError;
use crate::cli::RunArgs;
use anyhow::{Context, Result};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use vdyn::output::write_atomic;
use vdyn::{Scenario, Simulation, Summary, DOF_NAMES};

/// Load and prepare every scenario first, so that bad input anywhere stops the command before
/// any output exists.
pub fn run(args: &RunArgs) -> Result<ExitCode> {
    let mut sims = Vec::new();
    let mut names = HashSet::new();
    for path in &args.scenarios {
        let mut scenario = Scenario::from_file(path)?;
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
    for sim in &sims {
        let dir = args.output.join(&sim.scenario.name);
        let started = Instant::now();
        let summary =
            run_one(sim, &dir).with_context(|| format!("scenario `{}`", sim.scenario.name))?;
        if args.plot {
            let history = dir.join(sim.scenario.run.history_format.file_name());
            vdyn::figures::run_figures(&sim.scenario.name, &history, &dir)?;
        }
        for w in &summary.warnings {
            eprintln!("warning: {}: {w}", sim.scenario.name);
        }
        if !args.quiet {
            print_table(&summary, &dir, started.elapsed().as_secs_f64());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Run one simulation into `dir`; on failure remove what it wrote.
fn run_one(sim: &Simulation, dir: &Path) -> Result<Summary> {
    let created = !dir.exists();
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let result = write_outputs(sim, dir);
    if result.is_err() && created {
        // Only removes the directory if nothing else is in it.
        let _ = std::fs::remove_dir(dir);
    }
    result
}

fn write_outputs(sim: &Simulation, dir: &Path) -> Result<Summary> {
    let (summary, history) = sim.run_to_history(dir)?;
    let json_path = dir.join("summary.json");
    let csv_path = dir.join("summary.csv");
    let json = serde_json::to_string_pretty(&summary)? + "\n";
    // Write the summaries first and commit the history last: a directory whose history file
    // exists is complete.
    write_atomic(&json_path, json.as_bytes())?;
    write_atomic(&csv_path, summary.to_csv().as_bytes())?;
    // A generated road (ISO 8608) is part of the run's inputs: written beside its results.
    if let Some(csv) = vdyn::roadgen::road_csv(&sim.scenario) {
        write_atomic(&dir.join("road.csv"), csv.as_bytes())?;
    }
    history.commit()?;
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
    println!(
        "  {:<7} {:>12} {:>12} {:>12} {:>12}",
        "dof", "initial", "min", "max", "amplitude"
    );
    for (name, st) in DOF_NAMES.iter().zip(&summary.dofs.0) {
        println!(
            "  {:<7} {:>12.6} {:>12.6} {:>12.6} {:>12.6}",
            name, st.initial, st.min, st.max, st.amplitude
        );
    }
    println!(
        "  peak |bounce acceleration| {:.3} m/s^2 at t = {:.3} s{}",
        summary.peak_platform_acceleration.value,
        summary.peak_platform_acceleration.t,
        if summary.extrapolated_samples > 0 {
            format!(
                "; {} element evaluations outside their tables (extrapolated)",
                summary.extrapolated_samples
            )
        } else {
            String::new()
        }
    );
    for line in contact_lines(summary) {
        println!("  {line}");
    }
    for line in comfort_lines(summary) {
        println!("  {line}");
    }
}

/// One line per seat point: the total value, its reading on the comfort scale and the
/// weighted r.m.s. per translation; then the 6.3 notes.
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
        for (axis, note) in &p.notes {
            lines.push(format!("seat {} {}: note: {note}", p.name, axis.name()));
        }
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
