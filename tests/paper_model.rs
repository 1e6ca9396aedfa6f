//! The paper's model stays reproducible exactly: the shipped paper scenarios (bilateral tyres,
//! fixed-step RK4) and the default sweeps produce the same values, to the last digit, as when
//! they were validated (see tests/golden/README.md). New columns and fields may appear beside
//! them.

use crate::common;

use common::{read, root, shipped, vdyn};
use sha2::{Digest, Sha256};
use std::collections::HashMap;
use std::path::Path;
use tempfile::TempDir;

const PAPER: [&str; 5] = [
    "cobblestone_loaded_linear",
    "cobblestone_loaded_nonlinear",
    "hole_loaded",
    "speed_bump_loaded",
    "speed_bump_unloaded",
];

fn golden(rel: &str) -> String {
    read(&root().join("tests/golden").join(rel))
}

/// The cells of every column of a CSV file, as written.
fn columns(path: &Path) -> HashMap<String, Vec<String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let names: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let mut cols: Vec<Vec<String>> = vec![Vec::new(); names.len()];
    for rec in r.records() {
        for (j, cell) in rec.unwrap().iter().enumerate() {
            cols[j].push(cell.to_string());
        }
    }
    names.into_iter().zip(cols).collect()
}

/// Every column named in the digest file `digests` is in `csv` with exactly the same text.
fn assert_columns_kept(digests: &str, csv: &Path) {
    let cols = columns(csv);
    let mut checked = 0;
    for line in digests.lines() {
        let (name, want) = line.split_once(' ').unwrap();
        let cells = cols
            .get(name)
            .unwrap_or_else(|| panic!("{}: column `{name}` is gone", csv.display()));
        let got = format!("{:x}", Sha256::digest(cells.join("\n").as_bytes()));
        assert_eq!(got, want, "{}: column `{name}` changed", csv.display());
        checked += 1;
    }
    assert!(checked > 0, "no golden columns for {}", csv.display());
}

/// Every value of `golden` is in `new` at the same place, identical; `new` may have more keys.
fn assert_json_contains(golden: &serde_json::Value, new: &serde_json::Value, at: &str) {
    use serde_json::Value;
    match (golden, new) {
        (Value::Object(g), Value::Object(n)) => {
            for (k, v) in g {
                let there = n.get(k).unwrap_or_else(|| panic!("{at}.{k} is gone"));
                assert_json_contains(v, there, &format!("{at}.{k}"));
            }
        }
        (Value::Array(g), Value::Array(n)) => {
            assert_eq!(g.len(), n.len(), "{at}: length changed");
            for (i, (a, b)) in g.iter().zip(n).enumerate() {
                assert_json_contains(a, b, &format!("{at}[{i}]"));
            }
        }
        // `wheels` was a list in wheel order and is now a map keyed by the wheel number
        // ("1" .. "4"), so that a flattened summary names its columns `wheels.1.<name>`: the
        // one documented change of layout. Every value must still be there, under its number.
        (Value::Array(g), Value::Object(n)) if at.ends_with(".wheels") => {
            assert_eq!(g.len(), n.len(), "{at}: number of wheels changed");
            for (i, a) in g.iter().enumerate() {
                let key = (i + 1).to_string();
                let b = n.get(&key).unwrap_or_else(|| panic!("{at}.{key} is gone"));
                assert_json_contains(a, b, &format!("{at}.{key}"));
            }
        }
        (a, b) => assert_eq!(a, b, "{at} changed"),
    }
}

/// Every column of the golden `summary.csv` is in the new one with the same cells.
fn assert_csv_contains(golden: &Path, new: &Path) {
    let (g, n) = (columns(golden), columns(new));
    for (name, cells) in &g {
        assert_eq!(
            n.get(name),
            Some(cells),
            "summary.csv column `{name}` changed"
        );
    }
}

#[test]
fn paper_scenarios_reproduce_their_validated_values_exactly() {
    let out = TempDir::new().unwrap();
    let mut cmd = vdyn();
    cmd.arg("run").arg("-q").arg("-o").arg(out.path());
    for name in PAPER {
        cmd.arg(shipped(&format!("{name}.toml")));
    }
    cmd.assert().success();
    for name in PAPER {
        let dir = out.path().join(name);
        assert_columns_kept(
            &golden(&format!("{name}/history.sha256")),
            &dir.join("history.csv"),
        );
        let parse = |text: &str| serde_json::from_str::<serde_json::Value>(text).unwrap();
        assert_json_contains(
            &parse(&golden(&format!("{name}/summary.json"))),
            &parse(&read(&dir.join("summary.json"))),
            name,
        );
        assert_csv_contains(
            &root().join(format!("tests/golden/{name}/summary.csv")),
            &dir.join("summary.csv"),
        );
    }
}

#[test]
fn default_sweeps_reproduce_their_validated_values_exactly() {
    let out = TempDir::new().unwrap();
    for (flag, name) in [
        ("--stiffness", "sweep_stiffness"),
        ("--damping", "sweep_damping"),
    ] {
        let dir = out.path().join(name);
        vdyn()
            .args(["sweep", flag, "0.7..1.3", "-q", "-o"])
            .arg(&dir)
            .assert()
            .success();
        assert_columns_kept(
            &golden(&format!("{name}/sweep.sha256")),
            &dir.join("sweep.csv"),
        );
    }
}
