//! A directory of outputs always holds one complete, consistent set: a failed run leaves the
//! previous set as it was, a new run removes the files of the old one it does not rewrite, a
//! sweep that cannot write stops, and the command line is checked before any case runs.

mod common;

use common::vdyn;
use std::path::{Path, PathBuf};

/// Every file under `dir` (relative path, contents), sorted.
fn tree(dir: &Path) -> Vec<(String, Vec<u8>)> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<(String, Vec<u8>)>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().display().to_string();
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

fn names(dir: &Path) -> Vec<String> {
    tree(dir).into_iter().map(|(n, _)| n).collect()
}

/// The unloaded truck over a speed bump at `speed` km/h, named `name`.
fn scenario(name: &str, speed: f64) -> String {
    format!(
        "name = \"{name}\"\n[vehicle]\npreset = \"light-truck-unloaded\"\n[suspension]\n\
         model = \"nonlinear\"\n[road]\nkind = \"speed_bump\"\nlength = 0.5\nheight = 0.1\n\
         start = 1.0\n[run]\nspeed_kmh = {speed}\nduration = 0.5\n"
    )
}

fn ok(dir: &Path, args: &[&str]) {
    vdyn().current_dir(dir).args(args).assert().success();
}

/// Run and expect exit `code`; stderr.
fn fails(dir: &Path, args: &[&str], code: i32) -> String {
    let out = vdyn().current_dir(dir).args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "vdyn {args:?}:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// A second run whose outputs cannot all be put in place (here `summary.csv` is a directory)
/// fails and leaves the first run's files exactly as they were: not a new `summary.json` beside
/// the old history.
#[test]
fn a_run_that_cannot_commit_leaves_the_previous_outputs_as_they_were() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), scenario("a", 20.0)).unwrap();
    ok(d, &["run", "a.toml", "-q", "-o", "out"]);
    let run = d.join("out/a");
    std::fs::remove_file(run.join("summary.csv")).unwrap();
    std::fs::create_dir(run.join("summary.csv")).unwrap();
    let before = tree(&run);
    std::fs::write(d.join("a.toml"), scenario("a", 30.0)).unwrap();
    let err = fails(d, &["run", "a.toml", "-q", "-o", "out"], 1);
    assert!(err.contains("summary.csv"), "{err}");
    assert_eq!(tree(&run), before);
    assert!(run.join("summary.csv").is_dir());
}

/// A rerun without `--plot` removes the earlier figures (they describe the old outputs); a
/// rerun in the other history format leaves one history; a `.partial` file a killed run left
/// is removed; foreign files stay.
#[test]
fn a_rerun_removes_the_files_of_the_previous_run_it_does_not_rewrite() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), scenario("a", 20.0)).unwrap();
    ok(d, &["run", "a.toml", "-q", "--plot", "-o", "out"]);
    let run = d.join("out/a");
    assert!(run.join("bounce.png").is_file() && run.join("wheels.svg").is_file());
    std::fs::write(run.join("history.npy.partial"), "left by a killed run").unwrap();
    std::fs::write(run.join("notes.txt"), "mine").unwrap();
    std::fs::write(
        run.join("seat_old.png"),
        "figure of a seat point gone since",
    )
    .unwrap();
    ok(d, &["run", "a.toml", "-q", "-o", "out"]);
    assert_eq!(
        names(&run),
        ["history.csv", "notes.txt", "summary.csv", "summary.json"]
    );
    ok(
        d,
        &[
            "run",
            "a.toml",
            "-q",
            "--history-format",
            "npy",
            "-o",
            "out",
        ],
    );
    assert_eq!(
        names(&run),
        ["history.npy", "notes.txt", "summary.csv", "summary.json"]
    );
}

fn sweep<'a>(values: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "sweep",
        "a.toml",
        "--set",
        values,
        "--keep-histories",
        "-q",
        "-o",
        out,
    ];
    a.extend_from_slice(extra);
    a
}

/// A 7-case sweep then a 2-case one into the same directory: the histories of cases 2..6 go.
/// A shard run there then removes the whole sweep's files (they would mix two sweeps) but not
/// its sibling shard's, and a whole sweep removes the shard files.
#[test]
fn a_sweep_removes_the_files_of_an_earlier_sweep_it_does_not_rewrite() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), scenario("a", 20.0)).unwrap();
    ok(d, &sweep("run.speed_kmh=20..50:5", "s", &[]));
    assert!(d.join("s/cases/6/history.csv").is_file());
    ok(d, &sweep("run.speed_kmh=20,25", "s", &[]));
    assert_eq!(
        names(&d.join("s")),
        [
            "cases/0/history.csv",
            "cases/1/history.csv",
            "sweep.csv",
            "sweep.json"
        ]
    );
    ok(
        d,
        &sweep("run.speed_kmh=20..35:5", "s", &["--shard", "0/2"]),
    );
    ok(
        d,
        &sweep("run.speed_kmh=20..35:5", "s", &["--shard", "1/2"]),
    );
    let listed = names(&d.join("s"));
    assert!(
        listed.contains(&"shard-0-of-2.json".to_string())
            && listed.contains(&"shard-1-of-2.json".to_string()),
        "{listed:?}"
    );
    assert!(
        !listed.iter().any(|n| n.starts_with("sweep.")),
        "{listed:?}"
    );
    ok(
        d,
        &[
            "sweep",
            "a.toml",
            "--set",
            "run.speed_kmh=20,25",
            "-q",
            "-o",
            "s",
        ],
    );
    assert_eq!(names(&d.join("s")), ["sweep.csv", "sweep.json"]);
}

/// A case whose history cannot be written stops the sweep (exit 1, naming the file), instead of
/// becoming a failed case in a committed `sweep.csv`; the earlier sweep's files stay.
#[test]
fn a_sweep_that_cannot_write_a_history_stops_and_commits_nothing() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), scenario("a", 20.0)).unwrap();
    ok(
        d,
        &[
            "sweep",
            "a.toml",
            "--set",
            "run.speed_kmh=20,25",
            "-q",
            "-o",
            "s",
        ],
    );
    let before = std::fs::read(d.join("s/sweep.csv")).unwrap();
    std::fs::create_dir_all(d.join("s/cases")).unwrap();
    // Case 3's directory cannot be made: a file has its name.
    std::fs::write(d.join("s/cases/3"), "in the way").unwrap();
    let err = fails(d, &sweep("run.speed_kmh=20..60:5", "s", &["-j", "1"]), 1);
    assert!(err.contains("cases/3"), "{err}");
    assert_eq!(std::fs::read(d.join("s/sweep.csv")).unwrap(), before);
    let listed = names(&d.join("s"));
    assert!(
        !listed.iter().any(|n| n.ends_with(".partial")),
        "{listed:?}"
    );
}

/// `--plot` with three axes is refused before any case runs: nothing is written.
#[test]
fn a_sweep_figure_that_cannot_be_drawn_is_refused_before_any_case_runs() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), scenario("a", 20.0)).unwrap();
    let err = fails(
        d,
        &[
            "sweep",
            "a.toml",
            "--set",
            "run.speed_kmh=20,25",
            "--stiffness",
            "0.9,1.1",
            "--damping",
            "0.9,1.1",
            "--plot",
            "-q",
            "-o",
            "s",
        ],
        2,
    );
    assert!(err.contains("1 or 2 axes"), "{err}");
    assert!(!d.join("s").exists());
}

/// `sweep.json` records each curve file the scenario read, with its SHA-256 and its text, so
/// that the sweep can be reproduced after the file changes.
#[test]
fn a_sweep_records_the_curve_files_it_read() {
    use sha2::Digest;
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    let spring = "deflection_m,force_n\n-0.2,-5000\n0.0,0.0\n0.2,5000\n0.3,9000\n";
    std::fs::write(d.join("spring.csv"), spring).unwrap();
    let toml = scenario("a", 20.0).replace(
        "[suspension]",
        "front.spring = \"spring.csv\"\n[suspension]",
    );
    std::fs::write(d.join("a.toml"), toml).unwrap();
    ok(
        d,
        &[
            "sweep",
            "a.toml",
            "--set",
            "run.speed_kmh=20,25",
            "-q",
            "-o",
            "s",
        ],
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("s/sweep.json")).unwrap()).unwrap();
    let files = v["files"].as_array().unwrap();
    assert_eq!(files.len(), 1, "{files:?}");
    let f = &files[0];
    assert!(
        PathBuf::from(f["path"].as_str().unwrap()).ends_with("spring.csv"),
        "{f}"
    );
    assert_eq!(f["text"], spring);
    let digest: String = sha2::Sha256::digest(spring.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(f["sha256"], digest.as_str());
    assert_eq!(v["complete"], true);
}

/// A figure is a PNG and an SVG that replace the previous pair together: when the SVG cannot be
/// put in place (a directory has its name), the earlier PNG stays and no new one appears, and
/// nothing half-written is left.
#[test]
fn a_figure_pair_that_cannot_be_written_leaves_the_previous_pair() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), scenario("a", 20.0)).unwrap();
    ok(d, &["run", "a.toml", "-q", "-o", "out"]);
    ok(d, &["plot", "compare", "out/a", "out/a", "-o", "fig"]);
    let png = std::fs::read(d.join("fig/compare_wheels.png")).unwrap();
    std::fs::remove_file(d.join("fig/compare_wheels.svg")).unwrap();
    std::fs::create_dir(d.join("fig/compare_wheels.svg")).unwrap();
    std::fs::write(d.join("a.toml"), scenario("a", 30.0)).unwrap();
    ok(d, &["run", "a.toml", "-q", "-o", "out"]);
    let err = fails(d, &["plot", "compare", "out/a", "out/a", "-o", "fig"], 1);
    assert!(err.contains("compare_wheels.svg"), "{err}");
    assert_eq!(
        std::fs::read(d.join("fig/compare_wheels.png")).unwrap(),
        png
    );
    let listed = names(&d.join("fig"));
    assert!(
        !listed
            .iter()
            .any(|n| n.ends_with(".partial") || n.ends_with(".previous")),
        "{listed:?}"
    );
}
