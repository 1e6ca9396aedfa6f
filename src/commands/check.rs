//! `vdyn check`: validate a scenario and show what would be simulated.

use super::WHEELS;
use crate::cli::CheckArgs;
use anyhow::Result;
use std::process::ExitCode;
use vdyn::curve::Element;
use vdyn::output::columns::number_cell;
use vdyn::{Simulation, DOF_NAMES};

fn element(e: &Element, unit: &str) -> String {
    match e {
        Element::Linear(k) => format!("linear {k} {unit}"),
        Element::Table(c) => format!(
            "table of {} points over [{}, {}], equivalent rate {:.1} {unit}",
            c.x().len(),
            c.x()[0],
            c.x()[c.x().len() - 1],
            c.equivalent_rate()
        ),
    }
}

pub fn run(args: &CheckArgs) -> Result<ExitCode> {
    let sets = super::set_values(&args.set.set)?;
    let scenario = super::load_scenario(&args.scenario, &sets)?;
    let sim = Simulation::prepare(scenario)?;
    if args.quiet {
        return Ok(ExitCode::SUCCESS);
    }
    let s = &sim.scenario;
    let v = &s.vehicle;
    println!("{}: ok", args.scenario.display());
    for (key, v) in &sets {
        println!("set: {key} = {v} (--set)");
    }
    println!("name: {}", s.name);
    if let Some(d) = &s.description {
        println!("description: {d}");
    }
    println!(
        "vehicle{}:",
        s.preset
            .as_ref()
            .map(|p| format!(" (preset {p})"))
            .unwrap_or_default()
    );
    println!("  sprung_mass    {} kg", v.sprung_mass);
    println!("  cg_to_front    {} m", v.cg_to_front);
    println!("  cg_to_rear     {} m", v.cg_to_rear);
    println!("  track          {} m", v.track);
    println!("  roll_inertia   {} kg m^2", v.roll_inertia);
    println!("  pitch_inertia  {} kg m^2", v.pitch_inertia);
    if let Some(sc) = &s.scaled_inertias {
        let scaled: Vec<String> = [("roll_inertia", sc.roll), ("pitch_inertia", sc.pitch)]
            .into_iter()
            .filter_map(|(key, preset)| preset.map(|i| format!("{key} {i}")))
            .collect();
        println!(
            "  (scaled with sprung_mass, which overrides the preset's: the preset's {} kg m^2 \
             times {} / {} = {}, radii of gyration kept; write an inertia to set it)",
            scaled.join(" and "),
            v.sprung_mass,
            sc.preset_mass,
            sc.ratio
        );
    }
    println!("  gravity        {} m/s^2", v.gravity);
    for (name, axle) in [("front", &v.front), ("rear", &v.rear)] {
        println!("  {name}:");
        println!("    unsprung_mass  {} kg", axle.unsprung_mass);
        println!("    tire_stiffness {} N/m", axle.tire_stiffness);
        println!("    tire_damping   {} N s/m", axle.tire_damping);
        println!("    spring         {}", element(&axle.spring, "N/m"));
        println!("    damper         {}", element(&axle.damper, "N s/m"));
        for (key, stop) in [
            ("bump_stop", &axle.bump_stop),
            ("rebound_stop", &axle.rebound_stop),
        ] {
            match stop {
                Some(st) => println!(
                    "    {key:<14} at {} m, force {}",
                    st.at,
                    element(&st.force, "N/m")
                ),
                None => println!("    {key:<14} none"),
            }
        }
        if let Some(r) = axle.tire_radius {
            println!("    tire_radius    {r} m");
        }
    }
    println!(
        "tire: {} contact, enveloping {}",
        v.tire_contact, s.enveloping
    );
    let f = s.suspension.factors;
    println!(
        "suspension: {}, {} kinematics, stiffness factors front {} rear {}, damping factors front {} rear {}, stiffness scaling {}{}",
        s.suspension.model, s.suspension.kinematics, f.front_stiffness, f.rear_stiffness,
        f.front_damping, f.rear_damping, s.suspension.stiffness_scaling,
        match s.suspension.model {
            vdyn::scenario::SuspensionModel::Linear =>
                format!(", linear fit {}", s.suspension.linear_fit),
            vdyn::scenario::SuspensionModel::Nonlinear => String::new(),
        }
    );
    if !s.comfort_points.is_empty() {
        println!("comfort points (m; from the centre of mass: x forward, y left, z up):");
        for p in &s.comfort_points {
            println!(
                "  {}: x = {}, y = {}, z = {} (behind_front_axle = {}, left_of_centre = {}, \
                 above_cg = {})",
                p.name, p.x, p.y, p.z, p.behind_front_axle, p.y, p.z
            );
        }
    }
    println!("road: {}", s.road_label());
    println!(
        "  start {} m, side {}, right_offset {} m",
        s.road.start, s.road.side, s.road.right_offset
    );
    match s.run.integrator {
        vdyn::integrate::Method::Rk4 => println!(
            "run: {} km/h for {} s, rk4 step {} s ({} steps), output every {} s to {}",
            s.run.speed_kmh,
            s.run.duration,
            s.run.step,
            s.run.steps(),
            s.run.output_step,
            s.run.history_format.file_name()
        ),
        vdyn::integrate::Method::Dopri5 => println!(
            "run: {} km/h for {} s, dopri5 (rtol {:e}, atol {:e}, max_step {} s, {} road \
             breakpoints), output every {} s to {}",
            s.run.speed_kmh,
            s.run.duration,
            s.run.adaptive.rtol,
            s.run.adaptive.atol,
            s.run.adaptive.max_step,
            sim.model.input_breakpoints(s.run.duration).len(),
            s.run.output_step,
            s.run.history_format.file_name()
        ),
    }
    if let Some(settle) = s.run.settle {
        println!(
            "  duration \"road\": until the rear wheels have left the road, then {settle} s to \
             settle (rounded up to whole output and RK4 steps)"
        );
    }
    println!(
        "metrics window: {} s to {} s (r.m.s. values, comfort metrics, dynamic load \
         coefficients)",
        number_cell(s.metrics_window.from),
        number_cell(s.metrics_window.to)
    );
    println!("static equilibrium (m, rad):");
    for (name, q) in DOF_NAMES.iter().zip(&sim.equilibrium) {
        println!("  {name:<7} {q:>12.6}");
    }
    let reference = sim.reference();
    println!("at rest (static equilibrium), per wheel:");
    println!(
        "  {:<12} {:>14} {:>16} {:>16} {:>18} {:>18}",
        "wheel", "load (N)", "deflection (m)", "to bump (m)", "to rebound (m)", "spring rate (N/m)"
    );
    for (i, wheel) in WHEELS.iter().enumerate() {
        let gap = |v: Option<f64>| v.map_or("no stop".to_string(), |g| format!("{g:.4}"));
        let to_bump = reference.bump_at[i].map(|at| reference.static_deflection[i] - at);
        let to_rebound = reference.rebound_at[i].map(|at| at - reference.static_deflection[i]);
        // The tangent rate of the spring as simulated (factors applied) at its static
        // deflection.
        let rate = sim.model.suspensions()[i]
            .spring
            .mean_tangent(reference.static_deflection[i]);
        println!(
            "  {:<12} {:>14.1} {:>16.4} {:>16} {:>18} {:>18.1}",
            wheel,
            reference.static_load[i],
            reference.static_deflection[i],
            gap(to_bump),
            gap(to_rebound),
            rate
        );
    }
    for w in vdyn::analysis::warnings::before_run(&sim) {
        eprintln!("warning: {w}");
    }
    match &sim.stability {
        Some(st) => println!(
            "stability: largest |lambda| = {:.1} 1/s, RK4 step limit {:.3e} s (step is {:.1}% of it)",
            st.lambda_max,
            st.step_limit,
            100.0 * s.run.step / st.step_limit
        ),
        None => println!("stability: the adaptive method controls its own steps"),
    }
    Ok(ExitCode::SUCCESS)
}
