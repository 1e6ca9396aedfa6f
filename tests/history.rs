//! The two history formats: `history.npy` holds exactly the values of `history.csv`, in a file
//! that follows the NumPy format specification (read here by a reader written from the
//! specification, independent of vdyn's own).

use crate::common;

use common::{read, shipped, vdyn};
use predicates::prelude::*;
use std::path::Path;
use tempfile::TempDir;

/// hole_loaded for 1 s with a row every step: 10 001 rows, several of the writer's blocks.
fn every_step_scenario(dir: &Path, extra: &str) -> std::path::PathBuf {
    let text = read(&shipped("hole_loaded.toml"))
        .replace("name = \"hole_loaded\"", "name = \"every_step\"")
        .replace("duration = 3.0", "duration = 1.0")
        .replace(
            "output_step = 1.0e-3",
            &format!("output_step = 1.0e-4\n{extra}"),
        );
    let path = dir.join("every_step.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// A `.npy` file read by the rules of the format (version 1.0): magic, version, little-endian
/// u16 header length, a Python dict literal padded with spaces and ended by a newline so that
/// the data starts at a multiple of 64, then the rows.
fn read_npy(bytes: &[u8]) -> (Vec<String>, usize, Vec<f64>) {
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    assert_eq!(&bytes[6..8], &[1, 0], "format version 1.0");
    let hlen = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + hlen) % 64, 0, "data aligned to 64 bytes");
    let header = std::str::from_utf8(&bytes[10..10 + hlen]).unwrap();
    assert!(header.ends_with('\n'));
    let dict = header.trim_end();
    assert!(dict.starts_with('{') && dict.ends_with('}'));
    assert!(dict.contains("'fortran_order': False"));
    let descr = &dict[dict.find("'descr': [").unwrap() + 10..];
    let descr = &descr[..descr.find(']').unwrap()];
    let names: Vec<String> = descr
        .split("), (")
        .map(|f| {
            let f = f.trim_matches(|c| c == '(' || c == ')');
            let (name, ty) = f.split_once(", ").unwrap();
            assert_eq!(ty, "'<f8'");
            name.trim_matches('\'').to_string()
        })
        .collect();
    let shape = &dict[dict.find("'shape': (").unwrap() + 10..];
    let rows: usize = shape[..shape.find(",)").unwrap()].parse().unwrap();
    let data = &bytes[10 + hlen..];
    assert_eq!(data.len(), rows * names.len() * 8);
    let values = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    (names, rows, values)
}

#[test]
fn npy_history_holds_exactly_the_csv_values() {
    let tmp = TempDir::new().unwrap();
    let scenario = every_step_scenario(tmp.path(), "");
    for (format, out) in [("csv", "a"), ("npy", "b")] {
        vdyn()
            .args(["run", "-q", "--history-format", format, "-o"])
            .arg(tmp.path().join(out))
            .arg(&scenario)
            .assert()
            .success();
    }
    let csv = read(&tmp.path().join("a/every_step/history.csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let csv_rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(csv_rows.len(), 10_001);

    let npy_dir = tmp.path().join("b/every_step");
    assert!(!npy_dir.join("history.csv").exists());
    let (names, rows, values) = read_npy(&std::fs::read(npy_dir.join("history.npy")).unwrap());
    assert_eq!(names, header);
    assert_eq!(rows, csv_rows.len());
    for (k, (csv_row, npy_row)) in csv_rows.iter().zip(values.chunks(names.len())).enumerate() {
        for (j, (a, b)) in csv_row.iter().zip(npy_row).enumerate() {
            // Shortest round-trip text parses back to the very same double.
            assert_eq!(a.to_bits(), b.to_bits(), "row {k}, column {}", names[j]);
        }
    }
    // Same summaries either way: the history format does not touch the simulation.
    assert_eq!(
        read(&tmp.path().join("a/every_step/summary.json")),
        read(&npy_dir.join("summary.json"))
    );
}

#[test]
fn scenario_key_selects_npy_and_replaces_an_earlier_csv() {
    let tmp = TempDir::new().unwrap();
    let csv_case = every_step_scenario(tmp.path(), "");
    let out = tmp.path().join("out");
    let run = |out: &Path, scenario: &Path| {
        vdyn()
            .args(["run", "-q", "-o"])
            .arg(out)
            .arg(scenario)
            .assert()
            .success();
    };
    run(&out, &csv_case);
    let dir = out.join("every_step");
    assert!(dir.join("history.csv").exists());
    let npy_case = every_step_scenario(tmp.path(), "history_format = \"npy\"");
    run(&out, &npy_case);
    assert!(dir.join("history.npy").exists());
    assert!(
        !dir.join("history.csv").exists(),
        "a stale history.csv would shadow the new run"
    );
    assert!(!dir.join("history.npy.partial").exists());
    // The figures read either format: compare the npy run with a csv one.
    let csv_out = tmp.path().join("csv");
    run(&csv_out, &csv_case);
    vdyn()
        .args(["plot", "compare", "-o"])
        .arg(tmp.path().join("figs"))
        .arg(&dir)
        .arg(csv_out.join("every_step"))
        .assert()
        .success();
    assert!(tmp.path().join("figs").read_dir().unwrap().count() > 0);
}

#[test]
fn unknown_history_formats_are_exit_2() {
    let tmp = TempDir::new().unwrap();
    let bad = every_step_scenario(tmp.path(), "history_format = \"xlsx\"");
    vdyn()
        .args(["run", "-o"])
        .arg(tmp.path().join("out"))
        .arg(&bad)
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("run.history_format")
                .and(predicate::str::contains("xlsx"))
                .and(predicate::str::contains("csv")),
        );
    let good = every_step_scenario(tmp.path(), "");
    vdyn()
        .args(["run", "--history-format", "parquet", "-o"])
        .arg(tmp.path().join("out"))
        .arg(&good)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("parquet").and(predicate::str::contains("npy")));
    assert!(!tmp.path().join("out").exists());
}
