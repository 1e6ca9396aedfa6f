//! `vdyn spectral`: r.m.s. responses to an ISO 8608 random road by the spectral method; the
//! work is in `vdyn::spectral`.

use crate::cli::SpectralArgs;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use vdyn::analysis::spectral::{Spectral, WEIGHTED_SUFFIX};
use vdyn::comfort::Axis;
use vdyn::figures::plot::{draw, Figure, Panel, Series};
use vdyn::output::{finished, OutputSet};

pub fn run(args: &SpectralArgs) -> Result<ExitCode> {
    let options = vdyn::SpectralOptions {
        points: args.points,
    };
    // The option before the scenario, which takes longer to read.
    options.check()?;
    let scenario = super::load_scenario(&args.scenario, &super::set_values(&args.set.set)?)?;
    let out = vdyn::spectral(&scenario, &options)?;
    let s = &out.spectral;
    let dir = args.output.join(&scenario.name);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    // Held until the end (figures included): another vdyn writing there is refused.
    let _lock = vdyn::output::OutputLock::exclusive(&dir)?;
    let json = dir.join("spectral.json");
    let csv = dir.join("spectral_psd.csv");
    // Both replace the previous pair together.
    let mut set = OutputSet::new();
    set.add(finished(&json, out.json.as_bytes())?);
    set.add(finished(&csv, out.csv.as_bytes())?);
    if !args.plot {
        // The figures of an earlier `--plot` would stand beside results they do not show.
        for f in vdyn::figures::owned_figures(&dir, &|stem| stem == "spectral_psd") {
            set.remove(f);
        }
    }
    // A signal during the work leaves the previous outputs (the staged files are removed).
    vdyn::interrupt::check()?;
    set.commit()?;
    println!(
        "{}: spectral method, road {}, {} km/h, {:.4} .. {:.4} Hz, {} points, {:.3} ms",
        scenario.name,
        out.road,
        scenario.run.speed_kmh,
        s.f_hz.first().copied().unwrap_or(0.0),
        s.f_hz.last().copied().unwrap_or(0.0),
        s.n.len(),
        out.elapsed.as_secs_f64() * 1e3
    );
    for note in &out.notes {
        println!("note: {note}");
    }
    for warning in &s.warnings {
        println!("warning: {warning}");
    }
    print_table(s);
    let mut written: Vec<PathBuf> = vec![json, csv];
    if args.plot {
        written.extend(psd_figure(&scenario.name, s, &dir)?);
    }
    let shown: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    println!("-> {}", shown.join(", "));
    Ok(ExitCode::SUCCESS)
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
