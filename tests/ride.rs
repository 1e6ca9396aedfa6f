//! Ride comfort at seat points during a run: the point kinematics in the history, the summary's
//! ISO 2631-1 values against the standalone evaluator, sweep columns, and bad point input.

use crate::common;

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
        [comfort]\npoints = [{ name = \"driver\", behind_front_axle = 0.613, \
        left_of_centre = 0.45, above_cg = 0.8 }]\n";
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
    // 0.613 m behind the front axle of the loaded truck, whose centre of mass is 2.613 m behind
    // it (paper Section 3): 2.0 m ahead of the centre of mass.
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
    let seat = "behind_front_axle = 1.0, left_of_centre = 0.4, above_cg = 0.8";
    rejects(
        &format!("{base}[comfort]\npoints = [{{ name = \"driver\", {seat} }}, {{ name = \"driver\", {seat} }}]\n"),
        &[],
        &["comfort.points[1].name", "driver"],
    );
    rejects(
        &format!("{base}[comfort]\npoints = [{{ name = \"front seat\", {seat} }}]\n"),
        &[],
        &["comfort.points[0].name", "plain identifier"],
    );
    rejects(
        &format!(
            "{base}[comfort]\npoints = [{{ name = \"p\", behind_front_axle = 1.0, left_of_centre = 0.4 }}]\n"
        ),
        &[],
        &["comfort.points[0].above_cg", "missing", "above the centre of mass"],
    );
    rejects(
        &format!("{base}[comfort]\npoints = [{{ name = \"p\", above_cg = 0.8, left_of_centre = 0.4 }}]\n"),
        &[],
        &["comfort.points[0].behind_front_axle", "missing", "behind the front axle"],
    );
}

/// A point written with the former keys, measured from the centre of mass, is refused, naming
/// the keys that replace them, so that an old file is never read with another meaning.
#[test]
fn seat_points_with_the_former_xyz_keys_are_refused_naming_the_new_keys() {
    let base =
        "[vehicle]\npreset = \"light-truck-loaded\"\n[run]\nspeed_kmh = 10.0\nduration = 0.1\n";
    for (key, point) in [
        ("x", "x = 2.0, y = 0.45, z = 0.8"),
        ("y", "behind_front_axle = 0.613, y = 0.45, above_cg = 0.8"),
        (
            "z",
            "behind_front_axle = 0.613, left_of_centre = 0.45, z = 0.8",
        ),
    ] {
        let key = format!("comfort.points[0].{key}");
        rejects(
            &format!("{base}[comfort]\npoints = [{{ name = \"driver\", {point} }}]\n"),
            &[],
            &[
                key.as_str(),
                "behind_front_axle",
                "left_of_centre",
                "above_cg",
                "cg_to_front - x",
            ],
        );
    }
}

/// The rigid-body vertical acceleration of the point x ahead of the centre of mass and y left of
/// it, paper Eq. (2) differentiated twice (small angle): xp'' - x theta1'' + y theta2''.
fn rigid_body_z(xp: f64, theta1: f64, theta2: f64, x: f64, y: f64) -> f64 {
    xp - x * theta1 + y * theta2
}

/// One seat, written with the same numbers for the unloaded and the loaded truck, is the same
/// physical place: in both histories its vertical acceleration is the rigid-body acceleration at
/// x = cg_to_front - behind_front_axle of that vehicle (paper Section 3: a1 = 1.218 m unloaded,
/// 2.613 m loaded), and its fore-aft and lateral ones those of a point 0.8 m above the centre of
/// mass.
#[test]
fn one_seat_is_the_same_place_in_the_loaded_and_the_unloaded_truck() {
    let (behind, left, above) = (0.613, 0.45, 0.8);
    let tmp = TempDir::new().unwrap();
    for (preset, a1) in [
        ("light-truck-unloaded", 1.218),
        ("light-truck-loaded", 2.613),
    ] {
        let toml = format!(
            "[vehicle]\npreset = \"{preset}\"\n\
             [road]\nkind = \"speed_bump\"\nstart = 0.3\nlength = 0.5\nheight = 0.05\nside = \"left\"\n\
             [run]\nspeed_kmh = 30.0\nduration = 0.8\nstep = 1e-4\noutput_step = 1e-3\n\
             [comfort]\npoints = [{{ name = \"driver\", behind_front_axle = {behind}, \
             left_of_centre = {left}, above_cg = {above} }}]\n"
        );
        let path = tmp.path().join(format!("{preset}.toml"));
        std::fs::write(&path, toml).unwrap();
        let out = tmp.path().join("out");
        vdyn()
            .args(["run", "-q", "-o"])
            .arg(&out)
            .arg(&path)
            .assert()
            .success();
        let mut r = csv::Reader::from_path(out.join(preset).join("history.csv")).unwrap();
        let names: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
        let x = a1 - behind;
        let (mut rows, mut pitching) = (0, 0.0_f64);
        for rec in r.records() {
            let rec = rec.unwrap();
            let (xp, t1, t2) = (
                column(&rec, &names, "a_xp"),
                column(&rec, &names, "a_theta1"),
                column(&rec, &names, "a_theta2"),
            );
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
            let az = column(&rec, &names, "a_driver_z");
            let want = rigid_body_z(xp, t1, t2, x, left);
            assert!(
                close(az, want),
                "{preset}: a_driver_z {az}, rigid body {want}"
            );
            assert!(close(column(&rec, &names, "a_driver_x"), above * t1));
            assert!(close(column(&rec, &names, "a_driver_y"), -above * t2));
            pitching = pitching.max(t1.abs());
            rows += 1;
        }
        assert_eq!(rows, 801, "{preset}");
        // The bump pitches the body, so the lever x is seen: at the former reading of the same
        // numbers (x = behind_front_axle ahead of the centre of mass) a_driver_z would differ.
        assert!(
            pitching > 1.0,
            "{preset}: pitch acceleration up to {pitching} rad/s^2"
        );
    }
}
