//! `vdyn frf`: frequency response of the linearised model to road input; the work is in
//! `vdyn::frf`.

use crate::cli::FrfArgs;
use anyhow::{Context, Result};
use std::process::ExitCode;
use vdyn::output::write_atomic;
use vdyn::FrfOptions;

pub fn run(args: &FrfArgs) -> Result<ExitCode> {
    let scenario = super::load_scenario(&args.scenario, &super::set_values(&args.set.set)?)?;
    let options = FrfOptions {
        fmin: args.fmin,
        fmax: args.fmax,
        points: args.points,
        input: args.input.clone(),
        no_delay: args.no_delay,
    };
    let out = vdyn::frf(&scenario, &options)?;
    for w in &out.stops_at_rest {
        println!("note: {w}; the linearisation includes the stop as it is at rest");
    }
    let dir = args.output.join(&out.scenario);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join("frf.csv");
    write_atomic(&path, out.csv.as_bytes())?;
    if args.plot {
        // The title names the input as --input does, with what it means.
        let named = format!("{} ({})", args.input, out.described);
        vdyn::figures::frf_figures(
            &out.scenario,
            &named,
            &out.point,
            &out.f_hz,
            &out.response,
            &dir,
        )?;
    }
    println!(
        "{}: frequency response ({}) {} .. {} Hz, {} points -> {}",
        out.scenario,
        out.described,
        args.fmin,
        args.fmax,
        args.points,
        path.display()
    );
    Ok(ExitCode::SUCCESS)
}
