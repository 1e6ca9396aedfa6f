//! `vdyn check`: validate a scenario and show what would be simulated.

use crate::cli::CheckArgs;
use anyhow::Result;
use std::process::ExitCode;
use vdyn::curve::Element;
use vdyn::numtext::num;

fn element(e: &Element, unit: &str) -> String {
    match e {
        Element::Linear(k) => format!("linear {} {unit}", num(*k)),
        Element::Table(c) => format!(
            "table of {} points over [{}, {}], equivalent rate {} {unit}",
            c.x().len(),
            num(c.x()[0]),
            num(c.x()[c.x().len() - 1]),
            num(c.equivalent_rate())
        ),
    }
}

pub fn run(args: &CheckArgs) -> Result<ExitCode> {
    let sets = super::set_values(&args.set.set)?;
    let out = vdyn::check(&super::load_scenario(&args.scenario, &sets)?)?;
    if args.quiet {
        return Ok(ExitCode::SUCCESS);
    }
    let report = &out.report;
    let s = &out.scenario;
    let v = &s.vehicle;
    println!("{}: ok", args.scenario.display());
    for (key, v) in &sets {
        println!("set: {key} = {} (--set)", num(*v));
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
    println!("  sprung_mass    {} kg", num(v.sprung_mass));
    println!("  cg_to_front    {} m", num(v.cg_to_front));
    println!("  cg_to_rear     {} m", num(v.cg_to_rear));
    println!("  track          {} m", num(v.track));
    println!("  roll_inertia   {} kg m^2", num(v.roll_inertia));
    println!("  pitch_inertia  {} kg m^2", num(v.pitch_inertia));
    if let Some(sc) = &s.scaled_inertias {
        let scaled: Vec<String> = [("roll_inertia", sc.roll), ("pitch_inertia", sc.pitch)]
            .into_iter()
            .filter_map(|(key, preset)| preset.map(|i| format!("{key} {}", num(i))))
            .collect();
        println!(
            "  (scaled with sprung_mass, which overrides the preset's: the preset's {} kg m^2 \
             times {} / {} = {}, radii of gyration kept; write an inertia to set it)",
            scaled.join(" and "),
            num(v.sprung_mass),
            num(sc.preset_mass),
            num(sc.ratio)
        );
    }
    println!("  gravity        {} m/s^2", num(v.gravity));
    for (name, axle) in [("front", &v.front), ("rear", &v.rear)] {
        println!("  {name}:");
        println!("    unsprung_mass  {} kg", num(axle.unsprung_mass));
        println!("    tire_stiffness {} N/m", num(axle.tire_stiffness));
        println!("    tire_damping   {} N s/m", num(axle.tire_damping));
        println!("    spring         {}", element(&axle.spring, "N/m"));
        println!("    damper         {}", element(&axle.damper, "N s/m"));
        for (key, stop) in [
            ("bump_stop", &axle.bump_stop),
            ("rebound_stop", &axle.rebound_stop),
        ] {
            match stop {
                Some(st) => println!(
                    "    {key:<14} at {} m, force {}",
                    num(st.at),
                    element(&st.force, "N/m")
                ),
                None => println!("    {key:<14} none"),
            }
        }
        if let Some(r) = axle.tire_radius {
            println!("    tire_radius    {} m", num(r));
        }
    }
    println!(
        "tire: {} contact, enveloping {}",
        v.tire_contact, s.enveloping
    );
    let f = s.suspension.factors;
    println!(
        "suspension: {}, {} kinematics, stiffness factors front {} rear {}, damping factors front {} rear {}, stiffness scaling {}{}",
        s.suspension.model, s.suspension.kinematics, num(f.front_stiffness), num(f.rear_stiffness),
        num(f.front_damping), num(f.rear_damping), s.suspension.stiffness_scaling,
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
                p.name,
                num(p.x),
                num(p.y),
                num(p.z),
                num(p.behind_front_axle),
                num(p.y),
                num(p.z)
            );
        }
    }
    println!("road: {}", s.road_label());
    println!(
        "  start {} m, side {}, right_offset {} m",
        num(s.road.start),
        s.road.side,
        num(s.road.right_offset)
    );
    match s.run.integrator {
        vdyn::integrate::Method::Rk4 => println!(
            "run: {} km/h for {} s, rk4 step {} s ({} steps), output every {} s to {}",
            num(s.run.speed_kmh),
            num(s.run.duration),
            num(s.run.step),
            report.rk4_steps.unwrap_or_default(),
            num(s.run.output_step),
            s.run.history_format.file_name()
        ),
        vdyn::integrate::Method::Dopri5 => println!(
            "run: {} km/h for {} s, dopri5 (rtol {:e}, atol {:e}, max_step {} s, {} road \
             breakpoints), output every {} s to {}",
            num(s.run.speed_kmh),
            num(s.run.duration),
            s.run.adaptive.rtol,
            s.run.adaptive.atol,
            num(s.run.adaptive.max_step),
            report.road_breakpoints.unwrap_or_default(),
            num(s.run.output_step),
            s.run.history_format.file_name()
        ),
    }
    if let Some(settle) = s.run.settle {
        println!(
            "  duration \"road\": until the rear wheels have left the road, then {} s to \
             settle (rounded up to whole output and RK4 steps)",
            num(settle)
        );
    }
    println!(
        "metrics window: {} s to {} s (r.m.s. values, comfort metrics, dynamic load \
         coefficients)",
        num(s.metrics_window.from),
        num(s.metrics_window.to)
    );
    println!("static equilibrium (m, rad):");
    for (name, q) in report.dofs.iter().zip(&report.equilibrium) {
        println!("  {name:<7} {q:>12.6}");
    }
    println!("at rest (static equilibrium), per wheel:");
    println!(
        "  {:<12} {:>14} {:>16} {:>16} {:>18} {:>18}",
        "wheel", "load (N)", "deflection (m)", "to bump (m)", "to rebound (m)", "spring rate (N/m)"
    );
    let gap = |v: Option<f64>| v.map_or("no stop".to_string(), |g| format!("{g:.4}"));
    for w in &report.wheels {
        println!(
            "  {:<12} {:>14} {:>16.4} {:>16} {:>18} {:>18}",
            w.wheel,
            num(w.load_n),
            w.deflection_m,
            gap(w.to_bump_m),
            gap(w.to_rebound_m),
            num(w.spring_rate_n_per_m)
        );
    }
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    match &report.stability {
        Some(st) => println!(
            "stability: largest |lambda| = {:.1} 1/s, RK4 step limit {:.3e} s (step is {:.1}% of it)",
            st.lambda_max_per_s, st.step_limit_s, st.step_percent_of_limit
        ),
        None => println!("stability: the adaptive method controls its own steps"),
    }
    Ok(ExitCode::SUCCESS)
}
