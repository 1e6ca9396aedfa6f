//! `vdyn comfort`: ISO 2631-1 evaluation of one column of a CSV file; the work is in
//! `vdyn::comfort_file`.

use crate::cli::ComfortArgs;
use anyhow::{Context, Result};
use std::process::ExitCode;
use vdyn::comfort::{axis_of_column, check_rate, CsvSignal, Resampling, MIN_RATE_HZ};
use vdyn::output::write_atomic;

pub fn run(args: &ComfortArgs) -> Result<ExitCode> {
    if let Some(rate) = args.rate {
        check_rate(rate).context("--rate")?;
    }
    if let Some(json) = &args.json {
        if same_file(json, &args.file) {
            return Err(vdyn::Error::Invalid {
                file: args.file.clone(),
                key: "--json".into(),
                message: format!(
                    "names the input file itself ({}): the evaluation would overwrite it",
                    json.display()
                ),
            }
            .into());
        }
    }
    // The weighting follows the axis: given, or said by the column's name, never assumed.
    let axis = match args.axis {
        Some(axis) => axis,
        None => match axis_of_column(&args.column) {
            Some(axis) => {
                eprintln!(
                    "note: axis {} ({}) from the column name `{}`; --axis sets another",
                    axis.name(),
                    axis.weighting().name(),
                    args.column
                );
                axis
            }
            None => {
                return Err(super::UsageError(format!(
                    "--column {}: its name does not end in _x, _y, _z, _roll or _pitch, which \
                     would say the axis; give --axis z (Wk), x or y (Wd), roll or pitch (We)",
                    args.column
                ))
                .into())
            }
        },
    };
    let signal = CsvSignal {
        path: args.file.clone(),
        column: args.column.clone(),
        time_column: args.time_column.clone(),
        axis,
        rate_hz: args.rate,
    };
    let out = vdyn::comfort_file(&signal)?;
    let m = out.metrics;
    let unit = axis.unit();
    let weighting = axis.weighting().name();
    println!(
        "{}: `{}`, axis {} ({weighting}), {:.6} s at {} Hz",
        args.file.display(),
        args.column,
        axis.name(),
        m.duration_s,
        out.rate_hz
    );
    match out.resampling {
        Resampling::None => {}
        Resampling::Requested => println!(
            "  resampled from {} Hz to {} Hz (linear interpolation)",
            out.signal_rate_hz, out.rate_hz
        ),
        Resampling::RaisedToMinimum => println!(
            "  note: the file's rate of {} Hz is below {MIN_RATE_HZ} Hz; resampled to \
             {MIN_RATE_HZ} Hz (linear interpolation)",
            out.signal_rate_hz
        ),
    }
    let vdv_unit = unit.replace("s^2", "s^1.75");
    let rows = [
        ("aw", "weighted r.m.s.", m.aw, unit),
        ("vdv", "vibration dose value", m.vdv, vdv_unit.as_str()),
        ("mtvv", "max. 1 s running r.m.s.", m.mtvv, unit),
        ("crest", "crest factor peak/aw", m.crest, "-"),
        ("peak", "max. |a_w|", m.peak, unit),
    ];
    for (key, what, value, unit) in rows {
        println!("  {key:<6} {what:<26} {value:>12.5} {unit}");
    }
    let k_unit = if unit == "m/s^2" { "" } else { " m/rad" };
    println!(
        "  av     k aw = {:.4} m/s^2 (k = {}{k_unit}): {} (ISO 2631-1 Annex C)",
        out.point.av,
        axis.comfort_factor(),
        out.point.label
    );
    for note in &out.notes {
        println!("note: {note}");
    }
    if let Some(path) = &args.json {
        write_atomic(path, out.json.as_bytes())?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Whether `a` and `b` name one file: the same canonical path (`a` need not exist yet; its
/// directory is canonicalised then).
pub(super) fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    let canonical = |p: &std::path::Path| {
        p.canonicalize().ok().or_else(|| {
            let dir = match p.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => std::path::Path::new("."),
            };
            Some(dir.canonicalize().ok()?.join(p.file_name()?))
        })
    };
    matches!((canonical(a), canonical(b)), (Some(x), Some(y)) if x == y)
}
