//! `vdyn frf`: frequency response of the linearised model to road input.

use super::UsageError;
use crate::cli::FrfArgs;
use anyhow::{Context, Result};
use std::process::ExitCode;
use vdyn::analysis::frf::{self, FrfInput};
use vdyn::output::write_atomic;
use vdyn::Simulation;

fn parse_input(text: &str, delay: f64) -> Result<FrfInput> {
    match text {
        "road" => Ok(FrfInput::Road { delay }),
        w => match w
            .strip_prefix("wheel")
            .and_then(|n| n.parse::<usize>().ok())
        {
            Some(n @ 1..=4) => Ok(FrfInput::Wheel(n - 1)),
            _ => Err(UsageError(format!(
                "--input `{text}`: expected `road` or wheel1 .. wheel4"
            ))
            .into()),
        },
    }
}

pub fn run(args: &FrfArgs) -> Result<ExitCode> {
    let sim = Simulation::prepare(super::load_scenario(
        &args.scenario,
        &super::set_values(&args.set.set)?,
    )?)?;
    let bad = |m: String| -> anyhow::Error { UsageError(m).into() };
    if !(args.fmin > 0.0 && args.fmax > args.fmin && args.fmax <= frf::MAX_FREQUENCY_HZ) {
        return Err(bad(format!(
            "--fmin {} / --fmax {}: expected 0 < fmin < fmax <= {:e} Hz (far above every mode \
             of a ride model and the ISO 2631-1 band; past about 1e100 Hz the solve overflows)",
            args.fmin,
            args.fmax,
            frf::MAX_FREQUENCY_HZ
        )));
    }
    if args.points < 2 || args.points > 1_000_000 {
        return Err(bad(format!(
            "--points {}: expected 2 .. 1000000",
            args.points
        )));
    }
    let road_delay = frf::road_delay(&sim.model);
    let delay = if args.no_delay {
        0.0
    } else {
        road_delay.unwrap_or(0.0)
    };
    if !args.no_delay && road_delay.is_none() && args.input == "road" {
        return Err(bad(
            "the scenario's speed is 0, so the wheelbase delay is undefined: \
             give a speed or --no-delay"
                .into(),
        ));
    }
    let input = parse_input(&args.input, delay)?;
    let freqs = frf::log_frequencies(args.fmin, args.fmax, args.points);
    let lin = sim.linearisation()?;
    let resp = frf::response(&sim.model, &lin, input, sim.scenario.comfort_point, &freqs);
    // A value that is not finite is written nowhere: the bound above keeps the solve in range,
    // and this is the rule for every output.
    if let Some((f, _)) = freqs
        .iter()
        .zip(&resp)
        .find(|(_, r)| r.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())))
    {
        anyhow::bail!(
            "{}: the frequency response at {f:e} Hz is not finite (the linearised model is \
             singular there); nothing written",
            args.scenario.display()
        );
    }
    let csv = frf::to_csv(&freqs, &resp);
    for w in super::stops_engaged_at_rest(&sim) {
        println!("note: {w}; the linearisation includes the stop as it is at rest");
    }
    let dir = args.output.join(&sim.scenario.name);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join("frf.csv");
    write_atomic(&path, csv.as_bytes())?;
    let described = match input {
        FrfInput::Road { delay } => format!("both tracks, rear delayed {delay:.4} s"),
        FrfInput::Wheel(n) => format!("wheel {} alone", n + 1),
        FrfInput::Track { right, delay } => format!(
            "{} track alone, rear delayed {delay:.4} s",
            if right { "right" } else { "left" }
        ),
    };
    if args.plot {
        // The title names the input as --input does, with what it means.
        let named = format!("{} ({described})", args.input);
        vdyn::figures::bode_figure(&sim.scenario.name, &named, &freqs, &resp, &dir)?;
    }
    println!(
        "{}: frequency response ({}) {} .. {} Hz, {} points -> {}",
        sim.scenario.name,
        described,
        args.fmin,
        args.fmax,
        args.points,
        path.display()
    );
    Ok(ExitCode::SUCCESS)
}
