//! `vdyn modes`: natural frequencies, damping ratios and mode shapes at static equilibrium.

use crate::cli::ModesArgs;
use anyhow::Result;
use std::process::ExitCode;
use vdyn::output::write_atomic;
use vdyn::{Simulation, DOF_NAMES};

pub fn run(args: &ModesArgs) -> Result<ExitCode> {
    let sim = Simulation::prepare(super::load_scenario(
        &args.scenario,
        &super::set_values(&args.set.set)?,
    )?)?;
    let lin = sim.linearisation()?;
    let report = vdyn::analysis::modes::ModesReport::new(&sim.scenario.name, &lin);
    let modes = &report.modes;
    println!(
        "{}: modes of the model linearised at static equilibrium ({} suspension)",
        sim.scenario.name, sim.scenario.suspension.model
    );
    // The name column fits the longest name (a wheel mix names two motions).
    let width = modes
        .iter()
        .map(|m| m.name.len())
        .max()
        .unwrap_or(0)
        .max(28);
    let mut head = format!(
        "  {:<width$} {:>9} {:>9} {:>8}",
        "mode", "fn (Hz)", "fd (Hz)", "zeta"
    );
    for d in DOF_NAMES {
        head += &format!(" {d:>7}");
    }
    for w in super::stops_engaged_at_rest(&sim) {
        println!("note: {w}; the linearisation includes the stop as it is at rest");
    }
    println!("{head}");
    for m in modes {
        let star = if m.damping_source == "state matrix" {
            " "
        } else {
            "*"
        };
        let mut line = format!(
            "  {:<width$} {:>9.4} {:>9.4} {:>7.4}{star}",
            m.name, m.natural_frequency_hz, m.damped_frequency_hz, m.damping_ratio
        );
        for s in m.shape {
            // A component that rounds to zero prints as 0.000, not -0.000.
            let s = if format!("{s:.3}").trim_start_matches('-') == "0.000" {
                0.0
            } else {
                s
            };
            line += &format!(" {s:>7.3}");
        }
        println!("{line}");
    }
    let eig = lin.eigenvalues();
    if modes.iter().any(|m| m.damping_source != "state matrix") {
        println!("  (*: damping from the modal projection; the mode is overdamped or unmatched)");
    }
    println!("  state-matrix eigenvalues (1/s):");
    for pair in eig.chunks(4) {
        let cells: Vec<String> = pair
            .iter()
            .map(|l| format!("{:>10.3} {:+10.3}i", l.re, l.im))
            .collect();
        println!("    {}", cells.join("   "));
    }
    if let Some(path) = &args.json {
        write_atomic(
            path,
            (serde_json::to_string_pretty(&report)? + "\n").as_bytes(),
        )?;
        println!("-> {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}
