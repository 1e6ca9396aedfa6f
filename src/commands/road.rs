//! `vdyn road`: the road a scenario drives, its r.m.s., ISO 8608 class and IRI; the work is in
//! `vdyn::road`.

use crate::cli::RoadArgs;
use anyhow::{Context, Result};
use std::process::ExitCode;
use vdyn::output::{finished, OutputSet};
use vdyn::roadgen::{self, RoadReport, TrackReport};
use vdyn::Scenario;

fn line(name: &str, t: &TrackReport, report: &RoadReport) -> String {
    let band = report.fit_band;
    let class = match (t.gd_n0_m3, &t.class, band) {
        _ if report.not_random.is_some() => format!(
            "not a random road ({}): no ISO 8608 class",
            report.not_random.as_deref().unwrap_or_default()
        ),
        (Some(g), Some(c), Some((lo, hi))) => {
            format!("Gd(n0) {g:.3e} m^3 (ISO 8608 class {c}, fitted over {lo}-{hi} cycles/m)")
        }
        (_, _, Some((lo, hi))) => {
            format!("Gd(n0) not estimated (no PSD bin in {lo}-{hi} cycles/m)")
        }
        (_, _, None) => format!(
            "Gd(n0) not estimated (the road's n_min-n_max band overlaps 0.011-2.83 cycles/m by \
             less than a factor {}: too narrow to classify)",
            roadgen::psd::MIN_FIT_BAND_RATIO
        ),
    };
    let iri = match t.iri_m_per_km {
        Some(v) => format!("IRI {v:.3} m/km"),
        None => "IRI not computed (shorter than 11 m)".to_string(),
    };
    format!("  {name:<5} r.m.s. {:.6} m, {class}, {iri}", t.rms_m)
}

pub fn run(args: &RoadArgs) -> Result<ExitCode> {
    let scenario = Scenario::from_file(&args.scenario)?;
    let out = vdyn::road(&scenario)?;
    let report = &out.report;
    let dir = args.output.join(&scenario.name);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    // Held until the end (figures included): another vdyn writing there is refused.
    let _lock = vdyn::output::OutputLock::exclusive(&dir)?;
    // Both replace the previous pair together.
    let mut set = OutputSet::new();
    set.add(finished(&dir.join("road.csv"), out.csv.as_bytes())?);
    set.add(finished(&dir.join("road.json"), out.json.as_bytes())?);
    if !args.plot {
        // The figures of an earlier `--plot` would stand beside a road they do not show.
        let owned = |stem: &str| matches!(stem, "road_profile" | "road_psd");
        for f in vdyn::figures::owned_figures(&dir, &owned) {
            set.remove(f);
        }
    }
    // A signal during the work leaves the previous outputs (the staged files are removed).
    vdyn::interrupt::check()?;
    set.commit()?;
    println!("{}: road {}", scenario.name, out.label);
    println!(
        "  {} samples every {} m over {} m -> {}",
        out.tracks.distance.len(),
        report.spacing_m,
        report.length_m,
        dir.display()
    );
    println!("{}", line("left", &report.left, report));
    println!("{}", line("right", &report.right, report));
    if args.plot {
        vdyn::figures::road::road_figures(&scenario.name, &out.tracks, &out.psds, &dir)?;
    }
    Ok(ExitCode::SUCCESS)
}
