//! The figures of a sweep's study: `sweep_metrics` (each seat's comfort, the largest dynamic
//! load coefficient, the largest suspension travel, or the `--metric` columns) beside the DOF
//! amplitudes, axes that reach zero, key axes with their units; and the trade-off chart, whose
//! Pareto-optimal cases are numbered without overlapping labels and listed in `tradeoff.csv`.

mod common;

use common::{shipped, vdyn};
use std::collections::HashMap;
use std::path::Path;
use tempfile::TempDir;

/// The texts of an SVG, trimmed, in document order.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let body = &t[t.find('>').unwrap() + 1..];
            body[..body.find("</text>").unwrap()].trim().to_string()
        })
        .collect()
}

/// The rows of a CSV file as maps from column name to cell.
fn rows(path: &Path) -> Vec<HashMap<String, String>> {
    let text = common::read(path);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, c)| (h.to_string(), c.to_string()))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, column: &str) -> f64 {
    row[column]
        .parse()
        .unwrap_or_else(|_| panic!("{column}: `{}`", row[column]))
}

/// Run `vdyn sweep ARGS` in `dir`, quietly.
fn sweep(dir: &Path, scenario: &str, args: &[&str]) {
    vdyn()
        .current_dir(dir)
        .arg("sweep")
        .arg(shipped(scenario))
        .arg("-q")
        .args(args)
        .assert()
        .success();
}

/// The height of a PNG, px.
fn png_height(path: &Path) -> u32 {
    let file = std::fs::File::open(path).unwrap();
    png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap()
        .info()
        .height
}

/// A sweep of a scenario with a seat: by default `sweep_metrics` has a panel for the seat's
/// comfort, the largest dynamic load coefficient of the four wheels and the largest travel from
/// static (compression or extension) of the four corners, whose points are those of sweep.csv
/// reduced by hand here; every panel's y axis reaches zero.
#[test]
fn the_default_metrics_are_the_seat_the_wheels_and_the_travel() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "iso8608_class_c_loaded.toml",
        &["--stiffness", "0.8,1.0,1.2", "--plot", "-o", "sw"],
    );
    let dir = t.join("sw");
    // Title, then three panels of 340 px.
    assert_eq!(png_height(&dir.join("sweep_metrics.png")), 50 + 3 * 340);
    let svg = common::read(&dir.join("sweep_metrics.svg"));
    let tx = texts(&svg);
    for label in [
        "comfort.driver.av (m/s^2)",
        "largest dynamic load coefficient (-)",
        "largest suspension travel from static (m)",
        "stiffness factor (-)",
    ] {
        assert!(tx.iter().any(|t| t == label), "no `{label}` in {tx:?}");
    }
    // One line per panel: no legend box repeats the axis title's quantity.
    assert!(!tx.iter().any(|t| t == "comfort.driver.av"), "{tx:?}");
    // Each panel's y axis reaches zero: a `0` tick on each (the x axis runs 0.8 to 1.2).
    assert_eq!(tx.iter().filter(|t| *t == "0").count(), 3, "{tx:?}");
    let amp = texts(&common::read(&dir.join("sweep_amplitudes.svg")));
    assert_eq!(amp.iter().filter(|t| *t == "0").count(), 7, "{amp:?}");

    // The points, from sweep.csv by the definitions.
    let cases = rows(&dir.join("sweep.csv"));
    assert_eq!(cases.len(), 3);
    let wheels = 1..=4;
    let expected: Vec<[(f64, f64); 3]> = cases
        .iter()
        .map(|c| {
            let s = num(c, "stiffness");
            let dlc = wheels
                .clone()
                .map(|i| num(c, &format!("wheels.{i}.dynamic_load_coefficient")))
                .fold(f64::NEG_INFINITY, f64::max);
            let travel = wheels
                .clone()
                .flat_map(|i| {
                    [
                        num(c, &format!("travel.{i}.max_compression_m")),
                        num(c, &format!("travel.{i}.max_extension_m")),
                    ]
                })
                .fold(f64::NEG_INFINITY, f64::max);
            [(s, num(c, "comfort.driver.av")), (s, dlc), (s, travel)]
        })
        .collect();
    let results = vdyn::figures::SweepResults::read(&dir.join("sweep.json")).unwrap();
    let table = vdyn::figures::SweepTable::read_any(&dir).unwrap();
    let fig = vdyn::figures::sweep::metrics_figure(&results, &table, &[])
        .unwrap()
        .expect("a figure");
    assert_eq!(fig.panels.len(), 3);
    for (k, p) in fig.panels.iter().enumerate() {
        assert!(p.include_zero, "{}", p.y_label);
        assert_eq!(p.series.len(), 1);
        let want: Vec<(f64, f64)> = expected.iter().map(|e| e[k]).collect();
        assert_eq!(p.series[0].points, want, "{}", p.y_label);
    }
}

/// `--metric` with `*`: one line per wheel, named by the wheel, with the values of its column;
/// a second axis gives one line per value of it and wheel.
#[test]
fn a_metric_with_a_star_draws_one_line_per_wheel() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "hole_loaded.toml",
        &["--stiffness", "0.8,1.2", "--damping", "0.9,1.1", "-o", "sw"],
    );
    vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "sw", "-o", "fig"])
        .args(["--metric", "wheels.*.dynamic_load_coefficient"])
        .args(["--metric", "travel.3.rms_m"])
        .assert()
        .success();
    let tx = texts(&common::read(&t.join("fig/sweep_metrics.svg")));
    assert_eq!(png_height(&t.join("fig/sweep_metrics.png")), 50 + 2 * 340);
    for label in [
        "wheels.*.dynamic_load_coefficient (-)",
        "travel.3.rms_m (m)",
        "wheel 1 (front left), damping = 0.9",
        "wheel 2 (rear left), damping = 1.1",
        "wheel 3 (front right), damping = 0.9",
        "wheel 4 (rear right), damping = 1.1",
        "damping = 0.9",
    ] {
        assert!(tx.iter().any(|t| t == label), "no `{label}` in {tx:?}");
    }
    let dir = t.join("sw");
    let results = vdyn::figures::SweepResults::read(&dir.join("sweep.json")).unwrap();
    let table = vdyn::figures::SweepTable::read_any(&dir).unwrap();
    let fig = vdyn::figures::sweep::metrics_figure(
        &results,
        &table,
        &["wheels.*.dynamic_load_coefficient".to_string()],
    )
    .unwrap()
    .unwrap();
    let cases = rows(&dir.join("sweep.csv"));
    let series = &fig.panels[0].series;
    assert_eq!(series.len(), 8);
    for wheel in 1..=4 {
        for d in ["0.9", "1.1"] {
            let name = format!(", damping = {d}");
            let s = series
                .iter()
                .find(|s| s.name.starts_with(&format!("wheel {wheel} ")) && s.name.ends_with(&name))
                .unwrap();
            let want: Vec<(f64, f64)> = cases
                .iter()
                .filter(|c| c["damping"] == d)
                .map(|c| {
                    (
                        num(c, "stiffness"),
                        num(c, &format!("wheels.{wheel}.dynamic_load_coefficient")),
                    )
                })
                .collect();
            assert_eq!(s.points, want, "{}", s.name);
        }
    }
}

/// An unknown metric, or a column without numbers, is bad input: exit 2 naming sweep.csv and
/// the metric, listing the columns like it (with the `*`), and no figure is written.
#[test]
fn an_unknown_metric_is_exit_2_listing_what_exists() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "hole_loaded.toml",
        &["--stiffness", "0.8,1.2", "-o", "sw"],
    );
    let out = vdyn()
        .current_dir(t)
        .args([
            "plot",
            "sweep",
            "sw",
            "-o",
            "fig",
            "--metric",
            "wheels.*.dlc",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    for want in [
        "sweep.csv",
        "wheels.*.dlc",
        "wheels.*.dynamic_load_coefficient",
        "wheels.*.min_load_n",
    ] {
        assert!(err.contains(want), "no `{want}` in {err}");
    }
    assert!(!err.contains("wheels.1.min_load_n"), "{err}");
    assert!(!t.join("fig/sweep_amplitudes.svg").exists());
    assert!(!t.join("fig/sweep_metrics.svg").exists());

    let out = vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "sw", "-o", "fig", "--metric", "message"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("message") && err.contains("no number"),
        "{err}"
    );
}

/// A `--set` key's axis title carries the key's unit, as docs/scenarios.md gives it.
#[test]
fn key_axes_carry_their_units() {
    use vdyn::figures::sweep::key_unit;
    assert_eq!(key_unit("vehicle.sprung_mass"), Some("kg"));
    assert_eq!(key_unit("vehicle.front.tire_stiffness"), Some("N/m"));
    assert_eq!(key_unit("vehicle.rear.tire_damping"), Some("N s/m"));
    assert_eq!(key_unit("vehicle.rear.bump_stop.at"), Some("m"));
    assert_eq!(key_unit("road.depth"), Some("m"));
    assert_eq!(key_unit("road.n_min"), Some("cycles/m"));
    assert_eq!(key_unit("vehicle.roll_inertia"), Some("kg m^2"));
    // Named with its unit already.
    assert_eq!(key_unit("run.speed_kmh"), None);
    assert_eq!(key_unit("vehicle.middle.tire_stiffness"), None);

    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "hole_loaded.toml",
        &[
            "--set",
            "vehicle.sprung_mass=9000,9700",
            "--plot",
            "-o",
            "sw",
        ],
    );
    for f in ["sweep_amplitudes.svg", "sweep_metrics.svg"] {
        let tx = texts(&common::read(&t.join("sw").join(f)));
        assert!(
            tx.iter().any(|t| t == "vehicle.sprung_mass (kg)"),
            "{f}: {tx:?}"
        );
    }
}

/// A hand-made sweep.json without its sweep.csv draws the amplitudes only; asking it for a
/// metric is exit 2 naming the missing sweep.csv.
#[test]
fn a_metric_needs_the_sweep_table() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "hole_loaded.toml",
        &["--stiffness", "0.8,1.2", "-o", "sw"],
    );
    std::fs::remove_file(t.join("sw/sweep.csv")).unwrap();
    vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "sw"])
        .assert()
        .success();
    assert!(t.join("sw/sweep_amplitudes.svg").exists());
    assert!(!t.join("sw/sweep_metrics.svg").exists());
    let out = vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "sw", "--metric", "xp_max"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("sweep.csv"), "{err}");
}
