//! SIGINT and SIGTERM: a run stops leaving its directory as it was; a sweep commits the cases
//! it finished, says which are missing, and `--resume` completes it into exactly the files of an
//! uninterrupted run.
#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Longer than any of these commands takes; a hang fails the test instead of blocking it.
const TIMEOUT: Duration = Duration::from_secs(300);

fn spawn(dir: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("vdyn starts")
}

/// Wait for `child`; its exit code (None when a signal killed it) and stderr.
fn finish(mut child: Child) -> (Option<i32>, String) {
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            let mut err = String::new();
            use std::io::Read;
            child
                .stderr
                .take()
                .expect("stderr piped")
                .read_to_string(&mut err)
                .expect("stderr");
            return (status.code(), err);
        }
        if started.elapsed() > TIMEOUT {
            let _ = child.kill();
            panic!("vdyn did not end within {TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn run_ok(dir: &Path, args: &[&str]) {
    let (code, err) = finish(spawn(dir, args));
    assert_eq!(code, Some(0), "vdyn {args:?}:\n{err}");
}

/// Poll until `ready` holds; panics after [`TIMEOUT`].
fn wait_until(what: &str, ready: impl Fn() -> bool) {
    let started = Instant::now();
    while !ready() {
        assert!(started.elapsed() < TIMEOUT, "waited too long for {what}");
        std::thread::sleep(Duration::from_millis(1));
    }
}

fn send(child: &Child, signal: i32) {
    let pid = i32::try_from(child.id()).expect("pid fits");
    // SAFETY: kill only sends a signal to the child process, which is still ours to wait for.
    assert_eq!(unsafe { libc::kill(pid, signal) }, 0, "kill");
}

/// Every file under `dir` (relative path, contents), sorted.
fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<(PathBuf, Vec<u8>)>) {
        for e in std::fs::read_dir(dir).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().to_path_buf();
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

fn names(files: &[(PathBuf, Vec<u8>)]) -> Vec<String> {
    files.iter().map(|(p, _)| p.display().to_string()).collect()
}

/// The unloaded truck over the shipped bump for `duration` seconds.
fn scenario(duration: f64) -> String {
    format!(
        "name = \"signal\"\n[vehicle]\npreset = \"light-truck-unloaded\"\n[suspension]\n\
         model = \"nonlinear\"\n[road]\nkind = \"speed_bump\"\nlength = 0.5\nheight = 0.1\nstart = 1.0\n\
         [run]\nspeed_kmh = 20.0\nduration = {duration}\n"
    )
}

/// A run interrupted while it writes its history leaves the previous run's outputs exactly as
/// they were and nothing half-written, and exits 128 + the signal.
#[test]
fn an_interrupted_run_leaves_the_previous_outputs_and_no_partial_file() {
    for (signal, code) in [(libc::SIGINT, 130), (libc::SIGTERM, 143)] {
        let tmp = tempfile::TempDir::new().unwrap();
        let d = tmp.path();
        std::fs::write(d.join("short.toml"), scenario(1.0)).unwrap();
        std::fs::write(d.join("long.toml"), scenario(2000.0)).unwrap();
        run_ok(d, &["run", "short.toml", "-q", "-o", "out"]);
        let before = tree(&d.join("out"));
        assert_eq!(
            names(&before),
            [
                "signal/history.csv",
                "signal/summary.csv",
                "signal/summary.json"
            ]
        );
        let child = spawn(d, &["run", "long.toml", "-q", "-o", "out"]);
        let partial = d.join("out/signal/history.csv.partial");
        // Some rows written: the run is well under way.
        wait_until("the history to grow", || {
            std::fs::metadata(&partial).is_ok_and(|m| m.len() > 1 << 20)
        });
        send(&child, signal);
        let (got, err) = finish(child);
        assert_eq!(got, Some(code), "{err}");
        assert!(err.contains("interrupted"), "{err}");
        assert_eq!(tree(&d.join("out")), before, "signal {signal}");
    }
}

/// The sweep of these tests: 401 short cases of a speed sweep, histories kept (a finished case
/// shows as its directory), on one thread so that cases finish one at a time.
fn sweep_args<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "sweep",
        "base.toml",
        "--set",
        "run.speed_kmh=20..60:0.1",
        "--keep-histories",
        "-j",
        "1",
        "-q",
        "-o",
        out,
    ];
    a.extend_from_slice(extra);
    a
}

fn sweep_json(dir: &Path, name: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Interrupt a sweep (or shard) after a few cases, check what it committed, resume it and
/// compare every file with an uninterrupted run's.
fn interrupt_and_resume(extra: &[&str], signal: i32, code: i32, json: &str) {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("base.toml"), scenario(0.5)).unwrap();
    run_ok(d, &sweep_args("whole", extra));
    let whole = tree(&d.join("whole"));

    let child = spawn(d, &sweep_args("cut", extra));
    let cases = d.join("cut/cases");
    // A case's directory appears when it starts: four of them, three cases finished.
    wait_until("three finished cases", || {
        std::fs::read_dir(&cases).is_ok_and(|r| r.count() >= 4)
    });
    send(&child, signal);
    let (got, err) = finish(child);
    assert_eq!(got, Some(code), "{err}");
    assert!(err.contains("--resume"), "{err}");
    let cut = tree(&d.join("cut"));
    assert!(
        !names(&cut).iter().any(|n| n.ends_with(".partial")),
        "{:?}",
        names(&cut)
    );
    // Only the JSON, which says what is missing: no table of part of the cases.
    assert!(!d.join("cut/sweep.csv").exists());
    let v = sweep_json(&d.join("cut"), json);
    assert_eq!(v["complete"], false);
    let done = v["cases"].as_array().unwrap().len();
    let missing = v["missing"].as_array().unwrap().len();
    let planned = sweep_json(&d.join("whole"), json)["cases"]
        .as_array()
        .unwrap()
        .len();
    assert!(done >= 3 && missing > 0, "{done} done, {missing} missing");
    assert_eq!(done + missing, planned);
    // The committed cases are the uninterrupted run's, byte for byte.
    let first_lines = |files: &[(PathBuf, Vec<u8>)]| -> Vec<String> {
        let (_, bytes) = files
            .iter()
            .find(|(p, _)| p == Path::new(json))
            .expect("sweep file");
        String::from_utf8_lossy(bytes)
            .lines()
            .take(done + 1)
            .map(|l| l.trim_end_matches(',').to_string())
            .collect()
    };
    assert_eq!(first_lines(&cut), first_lines(&whole));

    let resume = sweep_args("cut", extra);
    let mut resume = resume.clone();
    resume.push("--resume");
    run_ok(d, &resume);
    let resumed = tree(&d.join("cut"));
    assert_eq!(names(&resumed), names(&whole));
    for ((name, a), (_, b)) in resumed.iter().zip(&whole) {
        assert!(
            a == b,
            "{} differs from the uninterrupted run's",
            name.display()
        );
    }
}

#[test]
fn an_interrupted_sweep_keeps_its_finished_cases_and_resumes_to_the_same_files() {
    interrupt_and_resume(&[], libc::SIGINT, 130, "sweep.json");
}

#[test]
fn an_interrupted_shard_keeps_its_finished_cases_and_resumes_to_the_same_files() {
    interrupt_and_resume(&["--shard", "1/2"], libc::SIGTERM, 143, "shard-1-of-2.json");
}

/// `--resume` refuses the file of another sweep (exit 2, before any case runs), and `merge`
/// and `plot sweep` refuse an interrupted one, saying how to finish it.
#[test]
fn resume_merge_and_plot_refuse_what_they_cannot_complete() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("base.toml"), scenario(0.5)).unwrap();
    run_ok(
        d,
        &[
            "sweep",
            "base.toml",
            "--set",
            "run.speed_kmh=20,30",
            "-q",
            "-o",
            "s",
        ],
    );
    let before = tree(&d.join("s"));
    let (code, err) = finish(spawn(
        d,
        &[
            "sweep",
            "base.toml",
            "--set",
            "run.speed_kmh=20,40",
            "-q",
            "-o",
            "s",
            "--resume",
        ],
    ));
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("the axes"), "{err}");
    assert_eq!(tree(&d.join("s")), before);

    // An incomplete shard, as an interrupted run leaves it.
    let text = std::fs::read_to_string(d.join("s/sweep.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["shard"] = serde_json::json!({"index": 0, "count": 2});
    v["cases"].as_array_mut().unwrap().clear();
    v["complete"] = false.into();
    v["missing"] = serde_json::json!([0]);
    std::fs::create_dir(d.join("shards")).unwrap();
    std::fs::write(d.join("shards/shard-0-of-2.json"), v.to_string()).unwrap();
    v["shard"] = serde_json::json!({"index": 1, "count": 2});
    v["missing"] = serde_json::json!([1]);
    std::fs::write(d.join("shards/shard-1-of-2.json"), v.to_string()).unwrap();
    let (code, err) = finish(spawn(d, &["merge", "shards", "-o", "merged"]));
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("incomplete") && err.contains("--resume"),
        "{err}"
    );
    assert!(!d.join("merged/sweep.json").exists());

    v["shard"] = serde_json::json!({"index": 0, "count": 1});
    v["missing"] = serde_json::json!([0, 1]);
    std::fs::create_dir(d.join("cut")).unwrap();
    std::fs::write(d.join("cut/sweep.json"), v.to_string()).unwrap();
    let (code, err) = finish(spawn(d, &["plot", "sweep", "cut", "-o", "fig"]));
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("interrupted") && err.contains("--resume"),
        "{err}"
    );
}

/// Every file under `dir` whose name ends `.partial` or `.previous`.
fn leftovers(dir: &Path) -> Vec<String> {
    names(&tree(dir))
        .into_iter()
        .filter(|n| n.ends_with(".partial") || n.ends_with(".previous"))
        .collect()
}

/// `vdyn spectral` stopped by a signal while it writes its outputs exits 128 + the signal and
/// leaves no `.partial` file (it had no handling: a Ctrl-C left `spectral.json.partial` and a
/// quarter-gigabyte `spectral_psd.csv.partial`). The signal is sent once the first output
/// exists as a `.partial`; the second is then being formatted or written.
#[test]
fn an_interrupted_spectral_run_leaves_no_partial_file() {
    for (signal, code) in [(libc::SIGINT, 130), (libc::SIGTERM, 143)] {
        let tmp = tempfile::TempDir::new().unwrap();
        let d = tmp.path();
        let scenario = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios/iso8608_class_c_loaded.toml");
        let scenario = scenario.to_str().unwrap();
        let child = spawn(
            d,
            &["spectral", scenario, "--points", "100000", "-o", "out"],
        );
        let json = d.join("out/iso8608_class_c_loaded/spectral.json.partial");
        wait_until("spectral.json.partial", || json.exists());
        send(&child, signal);
        let (got, err) = finish(child);
        assert_eq!(got, Some(code), "{err}");
        assert!(err.contains("interrupted"), "{err}");
        assert_eq!(leftovers(&d.join("out")), Vec::<String>::new());
    }
}

/// `vdyn road` likewise (a Ctrl-C left `road.csv.partial`): a sine road of 10 km, 1e6 samples,
/// signalled once `road.csv.partial` exists.
#[test]
fn an_interrupted_road_command_leaves_no_partial_file() {
    for (signal, code) in [(libc::SIGINT, 130), (libc::SIGTERM, 143)] {
        let tmp = tempfile::TempDir::new().unwrap();
        let d = tmp.path();
        std::fs::write(
            d.join("long.toml"),
            "[vehicle]\npreset = \"light-truck-loaded\"\n[road]\nkind = \"sine\"\n\
             amplitude = 0.01\nwavelength = 5.0\n[run]\nspeed_kmh = 100.0\nduration = 360.0\n",
        )
        .unwrap();
        let child = spawn(d, &["road", "long.toml", "-o", "out"]);
        let csv = d.join("out/long/road.csv.partial");
        wait_until("road.csv.partial", || csv.exists());
        send(&child, signal);
        let (got, err) = finish(child);
        assert_eq!(got, Some(code), "{err}");
        assert_eq!(leftovers(&d.join("out")), Vec::<String>::new());
    }
}

/// SIGTERM while a sweep validates the values of a long `--set` axis (a million speeds, the
/// most cases allowed) stops it there: exit 143 and nothing written, instead of validating on
/// and then starting the sweep.
#[test]
fn a_signal_while_the_set_values_are_validated_stops_the_sweep_before_anything_is_written() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("base.toml"), scenario(0.5)).unwrap();
    let child = spawn(
        d,
        &[
            "sweep",
            "base.toml",
            "--set",
            "run.speed_kmh=1..1000000:1",
            "-q",
            "-o",
            "out",
        ],
    );
    // Time to install the handlers (a delay, not a measurement: earlier or later, the signal
    // arrives before the validation of a million values ends).
    std::thread::sleep(Duration::from_millis(500));
    send(&child, libc::SIGTERM);
    let (code, err) = finish(child);
    assert_eq!(code, Some(143), "{err}");
    assert!(err.contains("interrupted by SIGTERM"), "{err}");
    assert!(!d.join("out").exists(), "output written:\n{err}");
}

/// A signal while `run --plot` draws its figures (the run's outputs are committed first) stops
/// the drawing: exit 143 instead of drawing on for seconds and exiting 0, the run's outputs in
/// place and nothing half-written. `vdyn plot` stops likewise while it reads a long history
/// (it took the default action: killed, with no clean-up).
#[test]
fn a_signal_while_the_figures_are_drawn_stops_the_drawing() {
    let tmp = tempfile::TempDir::new().unwrap();
    let d = tmp.path();
    // 300 s of output every millisecond: a history of about 230 MB, read for the figures.
    std::fs::write(d.join("long.toml"), scenario(300.0)).unwrap();
    let child = spawn(d, &["run", "long.toml", "-q", "-o", "out", "--plot"]);
    let summary = d.join("out/signal/summary.json");
    wait_until("the run's outputs", || summary.exists());
    send(&child, libc::SIGTERM);
    let (code, err) = finish(child);
    assert_eq!(code, Some(143), "{err}");
    assert!(err.contains("figures are not all drawn"), "{err}");
    let out = names(&tree(&d.join("out")));
    for f in ["history.csv", "summary.json", "summary.csv"] {
        assert!(out.contains(&format!("signal/{f}")), "{out:?}");
    }
    assert_eq!(leftovers(&d.join("out")), Vec::<String>::new());

    let child = spawn(
        d,
        &["plot", "compare", "out/signal", "out/signal", "-o", "figs"],
    );
    // Time to install the handlers (a delay, not a measurement: reading the history alone
    // takes longer).
    std::thread::sleep(Duration::from_millis(300));
    send(&child, libc::SIGINT);
    let (code, err) = finish(child);
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("interrupted by SIGINT"), "{err}");
    let figs = d.join("figs");
    assert!(!figs.exists() || tree(&figs).is_empty(), "{err}");
}
