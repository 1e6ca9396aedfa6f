//! `vdyn sweep --method spectral`: each row is `vdyn spectral` of its case (to the last digit),
//! shards merge into the whole sweep, a partial sweep resumes into it, a time-domain sweep file
//! is never taken for a spectral one, and a road the method cannot take is refused up front.

use crate::common;

use common::{read, shipped, vdyn};
use std::collections::HashMap;
use std::path::Path;
use tempfile::TempDir;

const SCENARIO: &str = "iso8608_class_c_loaded.toml";

/// The 3 x 3 damping map of the tests: 9 cases.
const MAP: [&str; 4] = ["--front-damping", "0.5,1,2", "--rear-damping", "0.7,1,1.4"];

fn sweep(dir: &Path, args: &[&str]) -> assert_cmd::assert::Assert {
    vdyn()
        .current_dir(dir)
        .arg("sweep")
        .arg(shipped(SCENARIO))
        .args(["--method", "spectral", "-q"])
        .args(args)
        .assert()
}

/// The rows of a sweep.csv, each as its cells by column name.
fn rows(csv: &str) -> Vec<HashMap<String, String>> {
    let mut r = csv::Reader::from_reader(csv.as_bytes());
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            header
                .iter()
                .cloned()
                .zip(rec.iter().map(String::from))
                .collect()
        })
        .collect()
}

/// The numbers of a `spectral.json` below its top level, by their keys joined with dots (the
/// flattening docs/outputs.md gives for a spectral sweep's columns).
fn flattened(json: &str) -> Vec<(String, f64)> {
    fn walk(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, f64)>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, v) in m {
                    let name = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&name, v, out);
                }
            }
            serde_json::Value::Number(x) if prefix.contains('.') => {
                out.push((prefix.to_string(), x.as_f64().unwrap()))
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk("", &serde_json::from_str(json).unwrap(), &mut out);
    out
}

/// `row` has exactly the numbers of `spectral_json` (the same doubles) and nothing else but
/// the case, its axis values, its status and its message.
fn assert_row_is(row: &HashMap<String, String>, spectral_json: &str, axes: &[&str], what: &str) {
    let numbers = flattened(spectral_json);
    assert!(numbers.len() > 30, "{what}: {} numbers", numbers.len());
    for (name, want) in &numbers {
        let cell = row
            .get(name)
            .unwrap_or_else(|| panic!("{what}: sweep.csv has no column {name}"));
        let got: f64 = cell.parse().unwrap();
        assert_eq!(got, *want, "{what}: {name}");
    }
    let mut fixed = vec!["case", "status", "message"];
    fixed.extend_from_slice(axes);
    assert_eq!(row.len(), numbers.len() + fixed.len(), "{what}: {row:?}");
    for f in fixed {
        assert!(row.contains_key(f), "{what}: no column {f}");
    }
    assert_eq!(row["status"], "ok", "{what}");
}

/// Every row of a 3 x 3 map of the front and rear damping factors is what the spectral method
/// of the library gives for the base scenario with those factors applied, and `vdyn spectral`
/// of the base is the row of factors 1, 1; time-domain columns are absent.
#[test]
fn every_row_of_a_damping_map_is_the_spectral_method_of_its_case() {
    let tmp = TempDir::new().unwrap();
    sweep(tmp.path(), &[&MAP[..], &["-o", "map"]].concat()).success();
    let csv = read(&tmp.path().join("map/sweep.csv"));
    let rows = rows(&csv);
    assert_eq!(rows.len(), 9);
    let header = csv.lines().next().unwrap();
    for absent in [
        "warnings",
        "xp_amplitude",
        "wheels.1.min_load_n",
        "comfort.driver.av_health",
    ] {
        assert!(
            !header.split(',').any(|h| h == absent),
            "{absent} in {header}"
        );
    }
    let base = vdyn::Scenario::from_file(&shipped(SCENARIO)).unwrap();
    let (front, rear) = ([0.5, 1.0, 2.0], [0.7, 1.0, 1.4]);
    for (i, row) in rows.iter().enumerate() {
        let (f, r) = (front[i / 3], rear[i % 3]);
        assert_eq!(row["case"], i.to_string());
        assert_eq!(row["front_damping"].parse::<f64>().unwrap(), f);
        assert_eq!(row["rear_damping"].parse::<f64>().unwrap(), r);
        let mut sc = base.clone();
        sc.suspension.factors.front_damping *= f;
        sc.suspension.factors.rear_damping *= r;
        let out = vdyn::spectral(&sc, &vdyn::SpectralOptions::default()).unwrap();
        assert_row_is(
            row,
            &out.json,
            &["front_damping", "rear_damping"],
            &format!("case {i}"),
        );
    }
    // The factors differ between the rows: they are not one case nine times.
    assert_ne!(rows[0]["comfort.driver.av"], rows[8]["comfort.driver.av"]);
    // Factors 1, 1 are the base scenario itself, by the command.
    vdyn()
        .current_dir(tmp.path())
        .arg("spectral")
        .arg(shipped(SCENARIO))
        .args(["-o", "single"])
        .assert()
        .success();
    let single = read(
        &tmp.path()
            .join("single/iso8608_class_c_loaded/spectral.json"),
    );
    assert_row_is(
        &rows[4],
        &single,
        &["front_damping", "rear_damping"],
        "case 4",
    );
}

/// A sweep of keys equals `vdyn spectral --set` of each case, file against file, with the
/// grid of `--points` in both.
#[test]
fn a_key_sweep_equals_vdyn_spectral_with_the_keys_set() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    sweep(
        d,
        &[
            "--set",
            "suspension.damping_factor=0.8,1.25",
            "--set",
            "run.speed_kmh=40,90",
            "--points",
            "300",
            "-o",
            "keys",
        ],
    )
    .success();
    let rows = rows(&read(&d.join("keys/sweep.csv")));
    assert_eq!(rows.len(), 4);
    for (i, row) in rows.iter().enumerate() {
        let (damping, speed) = (["0.8", "1.25"][i / 2], ["40", "90"][i % 2]);
        let out = format!("single{i}");
        vdyn()
            .current_dir(d)
            .arg("spectral")
            .arg(shipped(SCENARIO))
            .args(["--points", "300", "-o", &out])
            .args(["--set", &format!("suspension.damping_factor={damping}")])
            .args(["--set", &format!("run.speed_kmh={speed}")])
            .assert()
            .success();
        let json = read(&d.join(&out).join("iso8608_class_c_loaded/spectral.json"));
        let points: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(points["points"], 300);
        assert_row_is(
            row,
            &json,
            &["suspension.damping_factor", "run.speed_kmh"],
            &format!("case {i}"),
        );
    }
}

/// Three shards merged are the unsharded sweep, byte for byte; a shard of a time-domain sweep
/// does not merge with them.
#[test]
fn shards_of_a_spectral_sweep_merge_into_the_whole_sweep() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    sweep(d, &[&MAP[..], &["-o", "whole"]].concat()).success();
    for k in 0..3 {
        sweep(
            d,
            &[&MAP[..], &["--shard", &format!("{k}/3"), "-o", "shards"]].concat(),
        )
        .success();
    }
    vdyn()
        .current_dir(d)
        .args(["merge", "shards", "-o", "merged"])
        .assert()
        .success();
    for f in ["sweep.csv", "sweep.json"] {
        assert_eq!(
            read(&d.join("whole").join(f)),
            read(&d.join("merged").join(f)),
            "{f}"
        );
    }
    let json = read(&d.join("merged/sweep.json"));
    assert!(json.starts_with("{\"vdyn_version\":"), "{json}");
    assert!(json.contains("\"method\":\"spectral\",\"points\":2000,"));
}

/// A sweep file with some of its cases (as an interrupted sweep leaves it) is completed by
/// `--resume` into exactly the files of the whole sweep, the cases it holds taken from it.
#[test]
fn a_partial_spectral_sweep_resumes_into_the_whole_sweep() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    sweep(d, &[&MAP[..], &["-o", "whole"]].concat()).success();
    let whole = read(&d.join("whole/sweep.json"));
    let lines: Vec<&str> = whole.lines().collect();
    assert_eq!(lines.len(), 1 + 9 + 1, "a head, 9 cases and the end");
    // Cases 0, 1, 4 and 8 kept: the others missing.
    let kept = [0, 1, 4, 8];
    let mut partial = vec![lines[0].to_string()];
    let cases: Vec<String> = kept
        .iter()
        .map(|&i| lines[1 + i].trim_end_matches(',').to_string())
        .collect();
    partial.push(cases.join(",\n"));
    partial.push("],\"complete\":false,\"missing\":[2,3,5,6,7]}".into());
    std::fs::create_dir_all(d.join("cut")).unwrap();
    // A kept case's value marked, to see it taken from the file rather than run again.
    let marked = partial
        .join("\n")
        .replacen("\"rms.x1\":", "\"rms.x1\":7.5,\"unused\":", 1);
    std::fs::write(d.join("cut/sweep.json"), format!("{marked}\n")).unwrap();
    let resumed = |d: &Path| {
        sweep(d, &[&MAP[..], &["-o", "cut", "--resume"]].concat()).success();
        read(&d.join("cut/sweep.csv"))
    };
    let csv = resumed(d);
    assert_eq!(rows(&csv)[0]["rms.x1"], "7.5", "case 0 was run again");
    // The genuine partial file resumes into the whole sweep.
    std::fs::write(d.join("cut/sweep.json"), partial.join("\n") + "\n").unwrap();
    assert_eq!(resumed(d), read(&d.join("whole/sweep.csv")));
    assert_eq!(read(&d.join("cut/sweep.json")), whole);
}

/// A time-domain sweep's file is another sweep to a spectral one with the same axes: not
/// resumed (exit 2, naming the method, the file left as it was), not merged with its shards.
#[test]
fn a_time_domain_sweep_file_is_not_resumed_or_merged_as_a_spectral_one() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    // A short road: the time-domain run takes a moment.
    let text = read(&shipped(SCENARIO)).replace("length = 200.0", "length = 5.0");
    std::fs::write(d.join("short.toml"), text).unwrap();
    let time = |args: &[&str]| {
        vdyn()
            .current_dir(d)
            .args(["sweep", "short.toml", "--front-damping", "0.5,2", "-q"])
            .args(args)
            .assert()
    };
    let spectral = |args: &[&str]| {
        vdyn()
            .current_dir(d)
            .args(["sweep", "short.toml", "--front-damping", "0.5,2", "-q"])
            .args(["--method", "spectral"])
            .args(args)
            .assert()
    };
    time(&["-o", "t"]).success();
    let before = read(&d.join("t/sweep.json"));
    assert!(
        !before.contains("\"method\""),
        "the time domain is not named"
    );
    let out = spectral(&["-o", "t", "--resume"]).code(2);
    let err = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(
        err.contains("is another sweep") && err.contains("the method"),
        "{err}"
    );
    assert_eq!(read(&d.join("t/sweep.json")), before);
    // And the other way round.
    spectral(&["-o", "s"]).success();
    let out = time(&["-o", "s", "--resume"]).code(2);
    let err = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(err.contains("the method"), "{err}");
    // Shard 0/2 of one and 1/2 of the other are not one sweep.
    time(&["--shard", "0/2", "-o", "mixed"]).success();
    spectral(&["--shard", "1/2", "-o", "mixed"]).success();
    let out = vdyn()
        .current_dir(d)
        .args(["merge", "mixed", "-o", "merged"])
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(err.contains("belongs to another sweep"), "{err}");
    assert!(!d.join("merged/sweep.csv").exists());
}

/// A base scenario without an ISO 8608 road is bad input before any case runs (exit 2, naming
/// the file and its road, nothing written); so are the options a spectral sweep has no use
/// for, and a grid out of range. A case that does not prepare fails alone.
#[test]
fn what_a_spectral_sweep_cannot_take_is_refused_up_front() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    let refuse = |args: &[&str], needles: &[&str]| {
        let out = vdyn()
            .current_dir(d)
            .arg("sweep")
            .args(args)
            .args(["-o", "out"])
            .assert()
            .code(2);
        let err = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        for n in needles {
            assert!(err.contains(n), "lacks `{n}`:\n{err}");
        }
        assert!(!err.contains("panicked"), "{err}");
        assert!(!d.join("out").exists(), "{args:?} wrote outputs");
    };
    let spectral = ["--method", "spectral", "--damping", "0.5,1"];
    let hole = shipped("hole_loaded.toml");
    let hole = hole.to_str().unwrap();
    refuse(
        &[&[hole][..], &spectral].concat(),
        &["hole_loaded.toml", "ISO 8608", "road.kind = \"iso8608\""],
    );
    let iso = shipped(SCENARIO);
    let iso = iso.to_str().unwrap();
    let with = |extra: &[&'static str]| [&[iso][..], &spectral, extra].concat();
    refuse(&with(&["--keep-histories"]), &["--keep-histories"]);
    refuse(&with(&["--integrator", "dopri5"]), &["--integrator"]);
    refuse(&with(&["--points", "1"]), &["--points 1"]);
    refuse(
        &[iso, "--method", "frequency", "--damping", "1"],
        &["frequency", "time", "spectral"],
    );
    // --points belongs to the spectral method.
    refuse(
        &[iso, "--damping", "1", "--points", "10"],
        &["--method spectral"],
    );
    // A case with no physical rest state fails, as in a time-domain sweep; the others are
    // written.
    vdyn()
        .current_dir(d)
        .args(["sweep", iso, "--method", "spectral", "-q", "-o", "masses"])
        .args(["--set", "vehicle.sprung_mass=1e6,9000", "--points", "50"])
        .assert()
        .code(1);
    let rows = rows(&read(&d.join("masses/sweep.csv")));
    assert_eq!(rows[0]["status"], "failed");
    assert!(
        rows[0]["message"].contains("static equilibrium is not physical"),
        "{:?}",
        rows[0]
    );
    assert_eq!(rows[0]["rms.xp"], "");
    assert_eq!(rows[1]["status"], "ok");
    assert!(rows[1]["rms.xp"].parse::<f64>().unwrap() > 0.0);
}

/// `--plot` of a spectral sweep draws the r.m.s. of each DOF against the first axis (and over
/// both), and the comfort, dynamic load coefficient and travel panels of its columns.
#[test]
fn a_spectral_sweep_draws_its_rms_and_its_metrics() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    sweep(
        d,
        &[&MAP[..], &["--points", "100", "--plot", "-o", "fig"]].concat(),
    )
    .success();
    for stem in ["sweep_amplitudes", "sweep_heatmap", "sweep_metrics"] {
        let svg = read(&d.join("fig").join(format!("{stem}.svg")));
        assert!(
            d.join("fig").join(format!("{stem}.png")).is_file(),
            "{stem}"
        );
        if stem != "sweep_metrics" {
            assert!(svg.contains("xp r.m.s. (m)"), "{stem}");
        }
    }
    let metrics = read(&d.join("fig/sweep_metrics.svg"));
    for label in [
        "comfort.driver.av",
        "largest dynamic load coefficient",
        "largest suspension travel r.m.s.",
    ] {
        assert!(metrics.contains(label), "{label}");
    }
}
