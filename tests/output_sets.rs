//! A directory of outputs always holds one complete, consistent set: a failed run leaves the
//! previous set as it was, a new run removes the files of the old one it does not rewrite, a
//! sweep that cannot write stops, and the command line is checked before any case runs.

use crate::common;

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

/// `spectral` and `road` without `--plot` remove the figures an earlier `--plot` drew there
/// (they left them beside results they do not show); other files stay.
#[test]
fn spectral_and_road_without_plot_remove_an_earlier_plots_figures() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    let iso = "name = \"r\"\n[vehicle]\npreset = \"light-truck-loaded\"\n[road]\n\
               kind = \"iso8608\"\nclass = \"C\"\nlength = 60.0\nn_max = 2.0\n[run]\n\
               speed_kmh = 50.0\nduration = 2.0\n";
    std::fs::write(d.join("r.toml"), iso).unwrap();
    let dir = d.join("out/r");
    ok(d, &["spectral", "r.toml", "--plot", "-o", "out"]);
    ok(d, &["road", "r.toml", "--plot", "-o", "out"]);
    for f in [
        "spectral_psd.png",
        "spectral_psd.svg",
        "road_profile.png",
        "road_psd.svg",
    ] {
        assert!(dir.join(f).is_file(), "{f}: {:?}", names(&dir));
    }
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    ok(d, &["spectral", "r.toml", "-o", "out"]);
    ok(d, &["road", "r.toml", "-o", "out"]);
    assert_eq!(
        names(&dir),
        [
            "notes.txt",
            "road.csv",
            "road.json",
            "spectral.json",
            "spectral_psd.csv"
        ]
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

/// The scenario `name` at 20 km/h over the bump for `duration` s, sampled every 10 ms (a long
/// run with a small history).
fn timed(name: &str, duration: f64) -> String {
    scenario(name, 20.0).replace(
        "duration = 0.5\n",
        &format!("duration = {duration}\noutput_step = 0.01\n"),
    )
}

/// `vdyn ARGS` started in `dir`, not waited for.
fn spawn(dir: &Path, args: &[&str]) -> std::process::Child {
    std::process::Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .current_dir(dir)
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("vdyn starts")
}

/// Wait for `child` (a hang is killed after 10 minutes); its exit code and stderr.
fn finish(mut child: std::process::Child) -> (Option<i32>, String) {
    let started = std::time::Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            let mut err = String::new();
            use std::io::Read;
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return (status.code(), err);
        }
        if started.elapsed() > std::time::Duration::from_secs(600) {
            let _ = child.kill();
            panic!("vdyn did not end");
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// Poll until `path` exists (the writer it belongs to is under way).
fn wait_for(path: &Path) {
    let started = std::time::Instant::now();
    while !path.exists() {
        assert!(
            started.elapsed() < std::time::Duration::from_secs(600),
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
}

/// Files whose names say they are half-written, left aside or locks.
fn leftovers(dir: &Path) -> Vec<String> {
    let mut all = names(dir);
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        all.push(e.file_name().to_string_lossy().into_owned());
    }
    all.into_iter()
        .filter(|n| n.ends_with(".partial") || n.ends_with(".previous") || n.contains(".lock"))
        .collect()
}

/// Two runs of same-named scenarios into one directory at once: the second is refused (exit
/// 1, naming the directory) while the first writes, and the directory ends with the first
/// run's complete set (its summary and its whole history), no lock file left.
#[test]
fn a_second_run_into_a_directory_being_written_is_refused() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("long.toml"), timed("same", 100.0)).unwrap();
    std::fs::write(d.join("short.toml"), timed("same", 1.0)).unwrap();
    let long = spawn(d, &["run", "long.toml", "-q", "-o", "out"]);
    wait_for(&d.join("out/same/history.csv.partial"));
    let (code, err) = finish(spawn(d, &["run", "short.toml", "-q", "-o", "out"]));
    assert_eq!(code, Some(1), "the second run was not refused:\n{err}");
    assert!(err.contains("out/same: another vdyn is writing"), "{err}");
    let (code, err) = finish(long);
    assert_eq!(code, Some(0), "{err}");
    let out = d.join("out/same");
    assert_eq!(names(&out), ["history.csv", "summary.csv", "summary.json"]);
    assert!(leftovers(&out).is_empty(), "{:?}", leftovers(&out));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["duration"], 100.0);
    // A header, then t = 0, 0.01, ..., 100: 10001 rows.
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert_eq!(history.lines().count(), 1 + 10001);
    let last = history.lines().last().unwrap();
    assert_eq!(
        last.split(',').next().unwrap().parse::<f64>(),
        Ok(100.0),
        "{last}"
    );
}

/// Shards of one sweep write into one directory at once (as an array job does), but while one
/// of them writes, a whole sweep there, the same shard again and a shard of another split are
/// refused (exit 1); the shards then merge, and no lock file is left. (Shard 0/2 runs cases 0
/// and 2, the sibling case 1.)
#[test]
fn sibling_shards_share_a_directory_and_other_writers_are_refused() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("long.toml"), timed("long", 60.0)).unwrap();
    let args = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut a = vec![
            "sweep",
            "long.toml",
            "--set",
            "run.speed_kmh=20,30,40",
            "-j",
            "1",
            "-q",
            "-o",
            "s",
        ];
        a.extend_from_slice(extra);
        a
    };
    let first = spawn(d, &args(&["--shard", "0/2"]));
    wait_for(&d.join("s/shard-0-of-2.json.partial"));
    for (extra, needle) in [
        (&[][..], "s: another vdyn is writing its outputs there"),
        (&["--shard", "0/2"][..], "another vdyn is writing shard 0/2"),
        (&["--shard", "1/3"][..], "split in 2"),
    ] {
        let (code, err) = finish(spawn(d, &args(extra)));
        assert_eq!(code, Some(1), "{extra:?} was not refused:\n{err}");
        assert!(err.contains(needle), "{extra:?}: lacks `{needle}`:\n{err}");
    }
    let (code, err) = finish(spawn(d, &args(&["--shard", "1/2"])));
    assert_eq!(code, Some(0), "the sibling shard:\n{err}");
    let (code, err) = finish(first);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(
        names(&d.join("s")),
        ["shard-0-of-2.json", "shard-1-of-2.json"]
    );
    assert!(leftovers(&d.join("s")).is_empty());
    ok(d, &["merge", "s", "-o", "merged", "-q"]);
    assert!(leftovers(&d.join("merged")).is_empty());
}

/// `road`, `spectral`, `merge` and `run` are refused (exit 1, nothing written) while another
/// process holds the lock of their output directory.
#[test]
fn every_writing_command_is_refused_while_its_directory_is_locked() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), scenario("a", 20.0)).unwrap();
    ok(
        d,
        &["sweep", "a.toml", "--stiffness", "1,2", "-q", "-o", "s"],
    );
    let iso = common::shipped("iso8608_class_c_unloaded.toml");
    let iso = iso.to_str().unwrap();
    let name = "iso8608_class_c_unloaded";
    for (args, dir) in [
        (vec!["road", iso, "-o", "o1"], format!("o1/{name}")),
        (
            vec!["spectral", iso, "--points", "20", "-o", "o"],
            format!("o/{name}"),
        ),
        (vec!["run", "a.toml", "-q", "-o", "o"], "o/a".to_string()),
        (vec!["merge", "s/sweep.json", "-o", "m"], "m".to_string()),
    ] {
        std::fs::create_dir_all(d.join(&dir)).unwrap();
        let lock = vdyn::output::OutputLock::exclusive(&d.join(&dir)).unwrap();
        let err = fails(d, &args, 1);
        assert!(
            err.contains(&format!("{dir}: another vdyn is writing")),
            "{args:?}:\n{err}"
        );
        assert_eq!(names(&d.join(&dir)), [".vdyn.lock"], "{args:?}");
        drop(lock);
        ok(d, &args);
        assert!(leftovers(&d.join(&dir)).is_empty(), "{args:?}");
    }
}
