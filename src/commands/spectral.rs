//! `vdyn spectral`: r.m.s. responses to an ISO 8608 random road by the spectral method; the
//! work is in `vdyn::analysis::spectral`.

use super::UsageError;
use crate::cli::SpectralArgs;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use vdyn::analysis::spectral::{self, Spectral, WEIGHTED_SUFFIX};
use vdyn::comfort::Axis;
use vdyn::figures::plot::{draw, Figure, Panel, Series};
use vdyn::model::Contact;
use vdyn::output::{finished, OutputSet};
use vdyn::scenario::{Enveloping, SuspensionModel};
use vdyn::Simulation;

/// Most grid points `--points` accepts.
const MAX_POINTS: usize = 1_000_000;

pub fn run(args: &SpectralArgs) -> Result<ExitCode> {
    if !(2..=MAX_POINTS).contains(&args.points) {
        return Err(UsageError(format!(
            "--points {}: expected 2 .. {MAX_POINTS}",
            args.points
        ))
        .into());
    }
    let sim = Simulation::prepare(super::load_scenario(
        &args.scenario,
        &super::set_values(&args.set.set)?,
    )?)?;
    let started = Instant::now();
    let s = spectral::spectral(&sim.scenario, &sim.model, &sim.equilibrium, args.points)?;
    let elapsed = started.elapsed();
    let scenario = &sim.scenario;
    let dir = args.output.join(&scenario.name);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    // Held until the end (figures included): another vdyn writing there is refused.
    let _lock = vdyn::output::OutputLock::exclusive(&dir)?;
    let json = dir.join("spectral.json");
    let csv = dir.join("spectral_psd.csv");
    // Both replace the previous pair together.
    let mut set = OutputSet::new();
    set.add(finished(
        &json,
        spectral::to_json(&scenario.name, &s)?.as_bytes(),
    )?);
    set.add(finished(&csv, spectral::to_csv(&s).as_bytes())?);
    if !args.plot {
        // The figures of an earlier `--plot` would stand beside results they do not show.
        for f in vdyn::figures::owned_figures(&dir, &|stem| stem == "spectral_psd") {
            set.remove(f);
        }
    }
    // A signal during the work leaves the previous outputs (the staged files are removed).
    vdyn::interrupt::check()?;
    set.commit()?;
    let road = scenario
        .road_generator
        .as_ref()
        .map(ToString::to_string)
        .unwrap_or_default();
    println!(
        "{}: spectral method, road {road}, {} km/h, {:.4} .. {:.4} Hz, {} points, {:.3} ms",
        scenario.name,
        scenario.run.speed_kmh,
        s.f_hz.first().copied().unwrap_or(0.0),
        s.f_hz.last().copied().unwrap_or(0.0),
        s.n.len(),
        elapsed.as_secs_f64() * 1e3
    );
    for note in notes(&sim) {
        println!("note: {note}");
    }
    print_table(&s);
    let mut written: Vec<PathBuf> = vec![json, csv];
    if args.plot {
        written.extend(psd_figure(&scenario.name, &s, &dir)?);
    }
    let shown: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    println!("-> {}", shown.join(", "));
    Ok(ExitCode::SUCCESS)
}

/// What the linear method leaves out of this scenario.
fn notes(sim: &Simulation) -> Vec<String> {
    let scenario = &sim.scenario;
    let mut out = Vec::new();
    if scenario.suspension.model == SuspensionModel::Nonlinear {
        out.push(
            "the suspension curves count with their slopes at the static equilibrium".to_string(),
        );
    }
    if sim.model.vehicle().tire_contact == Contact::Unilateral {
        out.push(
            "the tyres may leave the road in a run (contact = \"unilateral\"); the spectral \
             method takes them to stay on it"
                .to_string(),
        );
    }
    if scenario.enveloping != Enveloping::None {
        out.push(
            "tyre enveloping filters the road in a run; the spectral method takes point contact"
                .to_string(),
        );
    }
    for w in super::stops_engaged_at_rest(sim) {
        out.push(format!(
            "{w}; the linearisation includes the stop as it is at rest"
        ));
    }
    out
}

fn print_table(s: &Spectral) {
    println!("  {:<24} {:>14}  unit", "r.m.s.", "value");
    for (q, r) in s.quantities.iter().zip(&s.rms) {
        println!("  {:<24} {:>14.6e}  {}", q.name, r, q.unit);
    }
    println!("  wheel  static load (N)  dynamic load coefficient");
    for i in 0..4 {
        println!(
            "  {:<5}  {:>15.1}  {:>24.5}",
            i + 1,
            s.static_load[i],
            s.dynamic_load_coefficient[i]
        );
    }
    if s.comfort.is_empty() {
        return;
    }
    let axes: Vec<String> = Axis::ALL
        .iter()
        .map(|a| format!("{} ({})", a.name(), a.weighting().name()))
        .collect();
    println!(
        "  ISO 2631-1 weighted r.m.s. aw (m/s^2; roll, pitch rad/s^2) and av (m/s^2):\n  \
         {:<16} {:>12} {:>12} {:>12} {:>12} {:>12} {:>10}  comfort",
        "point", axes[0], axes[1], axes[2], axes[3], axes[4], "av"
    );
    for c in &s.comfort {
        println!(
            "  {:<16} {:>12.5} {:>12.5} {:>12.5} {:>12.5} {:>12.5} {:>10.5}  {}",
            c.name, c.aw[0], c.aw[1], c.aw[2], c.aw[3], c.aw[4], c.metrics.av, c.metrics.label
        );
    }
}

/// The PSDs of `s` as `spectral_psd.png` and `.svg` in `dir`: chassis DOFs, wheels, suspension
/// travel, tyre loads, and the comfort points' vertical accelerations unweighted and weighted.
fn psd_figure(title: &str, s: &Spectral, dir: &Path) -> Result<Vec<PathBuf>> {
    let series = |k: usize, weighted: bool| {
        Series::line(
            if weighted {
                format!("{}{WEIGHTED_SUFFIX}", s.quantities[k].name)
            } else {
                s.quantities[k].name.clone()
            },
            s.n.iter()
                .zip(if weighted {
                    &s.weighted_psd[k]
                } else {
                    &s.psd[k]
                })
                .map(|(n, p)| (*n, *p))
                .collect(),
        )
    };
    let by_name = |names: &[&str]| -> Vec<usize> {
        names
            .iter()
            .filter_map(|n| s.quantities.iter().position(|q| q.name == *n))
            .collect()
    };
    let panel = |y_label: &str, lines: Vec<Series>| {
        // A response that is zero by symmetry (roll on identical tracks) is rounding noise: leave
        // it out rather than let it set the logarithmic axis.
        let peak = |l: &Series| l.points.iter().map(|p| p.1).fold(0.0, f64::max);
        let top = lines.iter().map(peak).fold(0.0, f64::max);
        Panel {
            y_label: y_label.to_string(),
            series: lines
                .into_iter()
                .filter(|l| peak(l) > 1e-12 * top)
                .collect(),
            log_y: true,
            include_zero: false,
        }
    };
    let plain = |names: &[&str]| {
        by_name(names)
            .into_iter()
            .map(|k| series(k, false))
            .collect()
    };
    let vertical: Vec<usize> = s
        .quantities
        .iter()
        .enumerate()
        .filter(|(_, q)| q.axis.is_some_and(|(_, a)| a == Axis::Z))
        .map(|(k, _)| k)
        .collect();
    let mut panels = vec![
        panel(
            "chassis PSD (m^3, rad^2 m)",
            plain(&["xp", "theta1", "theta2"]),
        ),
        panel("wheel PSD (m^3)", plain(&["x1", "x2", "x3", "x4"])),
        panel(
            "suspension travel PSD (m^3)",
            plain(&["susp_defl1", "susp_defl2", "susp_defl3", "susp_defl4"]),
        ),
        panel(
            "tyre load PSD (N^2 m)",
            plain(&["tire_load1", "tire_load2", "tire_load3", "tire_load4"]),
        ),
    ];
    if !vertical.is_empty() {
        let lines = vertical
            .iter()
            .flat_map(|&k| [series(k, false), series(k, true)])
            .collect();
        panels.push(panel("vertical acc. PSD ((m/s^2)^2 m)", lines));
    }
    let fig = Figure {
        title: format!("{title}: response PSDs by the spectral method"),
        x_label: "road spatial frequency n (cycles/m)".into(),
        log_x: true,
        panels,
    };
    Ok(draw(&fig, &dir.join("spectral_psd"))?)
}
