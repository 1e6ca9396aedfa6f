//! Ride comfort at seat points during a run: the point kinematics in the history, the summary's
//! ISO 2631-1 values against the standalone evaluator, sweep columns, and bad point input.

mod common;

use common::{read, rejects, vdyn};
use std::path::Path;
use tempfile::TempDir;

/// A short run on a class D road with a seat point, every step written; the metrics over the
/// whole run, as `vdyn comfort` takes them over the whole history.
fn seat_scenario(dir: &Path) -> std::path::PathBuf {
    let toml = "[vehicle]\npreset = \"light-truck-loaded\"\n\
        [metrics]\nwindow = \"run\"\n\
        [road]\nkind = \"iso8608\"\nclass = \"D\"\nlength = 40.0\nstart = 0.5\n\
        [run]\nspeed_kmh = 50.0\nduration = 3.0\nstep = 1e-4\noutput_step = 1e-4\n\
        [comfort]\npoints = [{ name = \"driver\", x = 2.0, y = 0.45, z = 0.8 }]\n";
    let path = dir.join("seat.toml");
    std::fs::write(&path, toml).unwrap();
    path
}

fn column(csv: &csv::StringRecord, names: &[String], name: &str) -> f64 {
    let j = names
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("{name}"));
    csv[j].parse().unwrap()
}

/// The seat's accelerations follow the small-angle kinematics of the platform at every row, and
/// the summary's weighted values equal those of `vdyn comfort` run on the written history.
#[test]
fn seat_point_accelerations_and_comfort_values_are_consistent() {
    let tmp = TempDir::new().unwrap();
    let scenario = seat_scenario(tmp.path());
    let out = tmp.path().join("out");
    let a = vdyn()
        .args(["run", "-o"])
        .arg(&out)
        .arg(&scenario)
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&a.get_output().stdout).into_owned();
    assert!(stdout.contains("seat driver: av"), "{stdout}");
    let dir = out.join("seat");
    let mut r = csv::Reader::from_path(dir.join("history.csv")).unwrap();
    let names: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let (x, y, z) = (2.0, 0.45, 0.8);
    let mut rows = 0;
    for rec in r.records() {
        let rec = rec.unwrap();
        let (xp, t1, t2) = (
            column(&rec, &names, "a_xp"),
            column(&rec, &names, "a_theta1"),
            column(&rec, &names, "a_theta2"),
        );
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        assert!(close(
            column(&rec, &names, "a_driver_z"),
            xp - x * t1 + y * t2
        ));
        assert!(close(column(&rec, &names, "a_driver_x"), z * t1));
        assert!(close(column(&rec, &names, "a_driver_y"), -z * t2));
        rows += 1;
    }
    assert_eq!(rows, 30_001);
    let summary: serde_json::Value =
        serde_json::from_str(&read(&dir.join("summary.json"))).unwrap();
    let driver = &summary["comfort"]["driver"];
    for (axis, col) in [
        ("z", "a_driver_z"),
        ("x", "a_driver_x"),
        ("y", "a_driver_y"),
    ] {
        let json = tmp.path().join(format!("{axis}.json"));
        vdyn()
            .args(["comfort", "--column", col, "--axis", axis, "--json"])
            .arg(&json)
            .arg(dir.join("history.csv"))
            .assert()
            .success();
        let alone: serde_json::Value = serde_json::from_str(&read(&json)).unwrap();
        for key in ["aw", "vdv", "mtvv", "peak"] {
            let (a, b) = (
                driver[axis][key].as_f64().unwrap(),
                alone[key].as_f64().unwrap(),
            );
            assert!(
                (a - b).abs() <= 1e-9 * b.abs(),
                "{axis} {key}: run {a}, vdyn comfort {b}"
            );
        }
    }
    // av = sqrt(sum k^2 aw^2) with k = 1, 1, 1, 0.63, 0.4 (ISO 2631-1 8.2).
    let aw = |a: &str| driver[a]["aw"].as_f64().unwrap();
    let av = (aw("x").powi(2)
        + aw("y").powi(2)
        + aw("z").powi(2)
        + (0.63 * aw("roll")).powi(2)
        + (0.4 * aw("pitch")).powi(2))
    .sqrt();
    assert!((driver["av"].as_f64().unwrap() - av).abs() < 1e-12 * av);
    assert!(driver["label"].is_string());
    let csv = read(&dir.join("summary.csv"));
    assert!(csv.lines().any(|l| l.starts_with("a_driver_z,")), "{csv}");
}

/// A sweep of a scenario with a seat point carries the comfort columns.
#[test]
fn sweep_carries_comfort_columns() {
    let tmp = TempDir::new().unwrap();
    let scenario = seat_scenario(tmp.path());
    let out = tmp.path().join("sweep");
    vdyn()
        .arg("sweep")
        .arg(&scenario)
        .args(["--damping", "0.8,1.2", "-q", "-o"])
        .arg(&out)
        .assert()
        .success();
    let mut r = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
    let names: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let recs: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    let av: Vec<f64> = recs
        .iter()
        .map(|rec| column(rec, &names, "comfort.driver.av"))
        .collect();
    assert_eq!(av.len(), 2);
    assert!(av.iter().all(|v| *v > 0.0) && av[0] != av[1], "{av:?}");
    assert!(names.contains(&"comfort.driver.z.aw".to_string()));
}

#[test]
fn bad_seat_points_are_exit_2_naming_the_key() {
    let base =
        "[vehicle]\npreset = \"light-truck-loaded\"\n[run]\nspeed_kmh = 10.0\nduration = 0.1\n";
    rejects(
        &format!("{base}[comfort]\npoints = [{{ name = \"driver\", x = 1.0, y = 0.4, z = 0.8 }}, {{ name = \"driver\", x = 0.0, y = 0.0, z = 0.5 }}]\n"),
        &[],
        &["comfort.points[1].name", "driver"],
    );
    rejects(
        &format!(
            "{base}[comfort]\npoints = [{{ name = \"front seat\", x = 1.0, y = 0.4, z = 0.8 }}]\n"
        ),
        &[],
        &["comfort.points[0].name", "plain identifier"],
    );
    rejects(
        &format!("{base}[comfort]\npoints = [{{ name = \"p\", x = 1.0, y = 0.4 }}]\n"),
        &[],
        &["comfort.points[0].z", "missing"],
    );
}
