//! `vdyn psd`: Welch PSDs of columns of a history or a CSV file; the work is in
//! `vdyn::spectrum::psd_file`.

use crate::cli::PsdArgs;
use anyhow::Result;
use std::path::PathBuf;
use std::process::ExitCode;
use vdyn::output::{finished, OutputSet};
use vdyn::spectrum::{psd_file, PsdRequest};

pub fn run(args: &PsdArgs) -> Result<ExitCode> {
    let csv_path = args.output.clone().unwrap_or_else(|| {
        let dir = args.file.parent().unwrap_or(std::path::Path::new(""));
        dir.join("psd.csv")
    });
    let json_path = csv_path.with_extension("json");
    for (out, option) in [(&csv_path, "-o"), (&json_path, "-o (its .json)")] {
        if super::comfort::same_file(out, &args.file) {
            return Err(super::UsageError(format!(
                "{option} {}: names the input file itself ({}): the PSD would overwrite it",
                out.display(),
                args.file.display()
            ))
            .into());
        }
    }
    let request = PsdRequest {
        path: args.file.clone(),
        columns: args.columns.clone(),
        time_column: args.time_column.clone(),
        segment_s: args.segment,
        speed_kmh: args.speed_kmh,
    };
    // A column given twice is refused by psd_file, before the file is read.
    let out = psd_file(&request)?;
    // Both replace the previous pair together, or neither.
    let mut set = OutputSet::new();
    set.add(finished(&csv_path, out.to_csv().as_bytes())?);
    set.add(finished(&json_path, out.to_json().as_bytes())?);
    set.commit()?;
    println!(
        "{}: {} samples at {} Hz; {} segments of {} samples ({} s, Hann, 50 % overlap): df = {} Hz \
         -> {}",
        args.file.display(),
        out.samples,
        out.rate_hz,
        out.segments,
        out.segment,
        out.segment as f64 / out.rate_hz,
        out.df_hz,
        csv_path.display()
    );
    let df = out.df_hz;
    for (c, g) in out.columns.iter().zip(&out.psd) {
        let ms: f64 = g.iter().sum::<f64>() * df;
        println!("  {c:<16} r.m.s. (sum of PSD df) {:.6e}", ms.sqrt());
    }
    match &out.spatial {
        Some(s) => println!(
            "  spatial PSD of {} at {:.4} m/s: dn = {:.6} cycles/m",
            s.psd
                .iter()
                .map(|(j, _)| out.columns[*j].as_str())
                .collect::<Vec<_>>()
                .join(", "),
            s.speed_m_s,
            df / s.speed_m_s
        ),
        None if args.speed_kmh.is_none()
            && out
                .columns
                .iter()
                .any(|c| vdyn::spectrum::ROAD_COLUMNS.contains(&c.as_str())) =>
        {
            eprintln!(
                "note: no spatial PSD of the road columns: give --speed-kmh (the run's \
                 run.speed_kmh)"
            );
        }
        None => {}
    }
    if args.plot {
        let stem: PathBuf = csv_path.with_extension("");
        let title = args
            .file
            .parent()
            .and_then(|d| d.file_name())
            .map(|d| d.to_string_lossy().into_owned())
            .unwrap_or_else(|| args.file.display().to_string());
        vdyn::figures::psd::psd_figures(&title, &out, &stem)?;
    }
    Ok(ExitCode::SUCCESS)
}
