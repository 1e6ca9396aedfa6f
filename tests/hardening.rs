//! Absurd inputs end in an error (exit code 2 for bad input naming the culprit, 1 for a run that
//! fails), never in a panic, a hang or a half-written file.

use crate::common;

use common::{rejects, vdyn};
use std::path::Path;
use std::time::Duration;

/// Longer than any of these commands takes; a hang fails the test instead of blocking it.
const TIMEOUT: Duration = Duration::from_secs(60);

/// A scenario of the unloaded truck on `road` (a TOML `[road]` table body), with `run` (a
/// `[run]` table body) and `vehicle` lines.
fn scenario(vehicle: &str, road: &str, run: &str) -> String {
    format!(
        "name = \"hardening\"\n[vehicle]\npreset = \"light-truck-unloaded\"\n{vehicle}\n\
         [suspension]\nmodel = \"nonlinear\"\n[road]\n{road}\n[run]\n{run}\n"
    )
}

/// Every file under `dir`, recursively.
fn files_under(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(files_under(&p));
            } else {
                out.push(p);
            }
        }
    }
    out
}

/// Run `vdyn ARGS` in `dir`; assert exit code `code`, every needle in stderr and no panic.
/// Returns stderr.
fn fails_in(dir: &Path, args: &[&str], code: i32, needles: &[&str]) -> String {
    let out = vdyn()
        .current_dir(dir)
        .args(args)
        .timeout(TIMEOUT)
        .output()
        .expect("vdyn starts");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(
        out.status.code(),
        Some(code),
        "vdyn {args:?}: status {:?}\n{stderr}",
        out.status
    );
    for n in needles {
        assert!(
            stderr.contains(n),
            "vdyn {args:?}: stderr lacks `{n}`:\n{stderr}"
        );
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// No `.partial` file (an output left half-written) under `dir`.
fn assert_no_partial(dir: &Path) {
    let partial: Vec<_> = files_under(dir)
        .into_iter()
        .filter(|p| p.to_string_lossy().ends_with(".partial"))
        .collect();
    assert!(partial.is_empty(), "half-written files: {partial:?}");
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

const SLOW: &str = "speed_kmh = 3.6\nduration = 3.0\nstep = 1.0e-4\noutput_step = 1.0e-3";
const SLOW_ADAPTIVE: &str =
    "integrator = \"dopri5\"\nspeed_kmh = 3.6\nduration = 3.0\noutput_step = 1.0e-3";

#[test]
fn an_overflowing_sine_road_is_a_divergence_with_no_half_written_output() {
    for road in [
        "kind = \"sine\"\nstart = 0.1\namplitude = -1e308\nwavelength = 1.0",
        "kind = \"sine\"\nstart = 0.1\namplitude = -1e5\nwavelength = 1e-303",
    ] {
        for run in [SLOW, SLOW_ADAPTIVE] {
            let tmp = tempfile::TempDir::new().unwrap();
            write(tmp.path(), "case.toml", &scenario("", road, run));
            // The input is well-formed: `check` accepts it, the run fails (exit 1).
            vdyn()
                .current_dir(tmp.path())
                .args(["check", "case.toml"])
                .timeout(TIMEOUT)
                .assert()
                .success();
            fails_in(tmp.path(), &["run", "case.toml", "-o", "out"], 1, &["t = "]);
            assert_no_partial(tmp.path());
            assert!(
                !tmp.path().join("out").join("history.csv").exists(),
                "a failed run left a history"
            );
        }
    }
}

#[test]
fn a_sweep_over_an_overflowing_road_reports_failed_cases() {
    let tmp = tempfile::TempDir::new().unwrap();
    let road = "kind = \"sine\"\nstart = 0.1\namplitude = -1e308\nwavelength = 1.0";
    write(tmp.path(), "case.toml", &scenario("", road, SLOW));
    let stderr = fails_in(
        tmp.path(),
        &["sweep", "case.toml", "--stiffness", "1,2", "-o", "sw", "-q"],
        1,
        &["case 0 failed", "case 1 failed", "diverged"],
    );
    assert!(!stderr.contains("abort"), "{stderr}");
    assert_no_partial(tmp.path());
}

#[test]
fn a_track_past_double_precision_is_bad_input_for_every_command() {
    let toml = scenario(
        "track = 1e160",
        "kind = \"flat\"",
        "speed_kmh = 20.0\nduration = 1.0\nstep = 1.0e-4\noutput_step = 1.0e-3",
    );
    rejects(&toml, &[], &["case.toml", "linearised", "theta2"]);
    let tmp = tempfile::TempDir::new().unwrap();
    write(tmp.path(), "case.toml", &toml);
    let adaptive = toml.replace("step = 1.0e-4\n", "integrator = \"dopri5\"\n");
    write(tmp.path(), "adaptive.toml", &adaptive);
    for args in [
        &["check", "case.toml"][..],
        &["modes", "case.toml"],
        &["frf", "case.toml", "-o", "frf"],
        &["sweep", "case.toml", "--stiffness", "1,2", "-o", "sw"],
        &["modes", "adaptive.toml"],
        &["frf", "adaptive.toml", "-o", "frf"],
    ] {
        fails_in(
            tmp.path(),
            args,
            2,
            &["linearised", "double precision", "theta2"],
        );
    }
    assert!(files_under(tmp.path())
        .iter()
        .all(|p| p.extension().is_some_and(|e| e == "toml")));
}

/// A short, quick scenario (0.1 s of a flat road).
fn quick(name: &str) -> String {
    format!(
        "name = \"{name}\"\n[vehicle]\npreset = \"light-truck-unloaded\"\n[road]\nkind = \"flat\"\n\
         [run]\nspeed_kmh = 20.0\nduration = 0.1\nstep = 1.0e-3\noutput_step = 1.0e-2\n"
    )
}

#[test]
fn more_shards_than_cases_are_refused_by_sweep_and_merge() {
    let tmp = tempfile::TempDir::new().unwrap();
    write(tmp.path(), "q.toml", &quick("q"));
    for shard in ["0/18446744073709551615", "0/3"] {
        fails_in(
            tmp.path(),
            &[
                "sweep",
                "q.toml",
                "--stiffness",
                "1,2",
                "--shard",
                shard,
                "-o",
                "sw",
            ],
            2,
            &["--shard", "2 case(s)"],
        );
    }
    assert!(!tmp.path().join("sw").exists());
    vdyn()
        .current_dir(tmp.path())
        .args([
            "sweep",
            "q.toml",
            "--stiffness",
            "1,2",
            "--shard",
            "0/2",
            "-o",
            "sh",
            "-q",
        ])
        .timeout(TIMEOUT)
        .assert()
        .success();
    let shard = tmp.path().join("sh").join("shard-0-of-2.json");
    let text = std::fs::read_to_string(&shard).unwrap();
    let claims = [
        (
            r#""shard":{"index":0,"count":1099511627776}"#,
            "shard.count",
        ),
        (r#""shard":{"index":0,"count":0}"#, "shard"),
    ];
    for (claim, key) in claims {
        let forged = text.replacen(r#""shard":{"index":0,"count":2}"#, claim, 1);
        assert_ne!(forged, text, "the shard header is written as expected");
        write(tmp.path(), "forged.json", &forged);
        fails_in(
            tmp.path(),
            &["merge", "forged.json", "-o", "merged"],
            2,
            &[key],
        );
        assert!(!tmp.path().join("merged").exists());
    }
    let forged = text.replacen(r#""total_cases":2"#, r#""total_cases":1099511627776"#, 1);
    assert_ne!(forged, text);
    write(tmp.path(), "forged.json", &forged);
    fails_in(
        tmp.path(),
        &["merge", "forged.json", "-o", "merged"],
        2,
        &["total_cases"],
    );
}

#[test]
fn a_sweep_case_without_values_is_refused_by_plot_sweep() {
    let tmp = tempfile::TempDir::new().unwrap();
    write(tmp.path(), "q.toml", &quick("q"));
    vdyn()
        .current_dir(tmp.path())
        .args(["sweep", "q.toml", "--stiffness", "1,2", "-o", "sw", "-q"])
        .timeout(TIMEOUT)
        .assert()
        .success();
    let json = tmp.path().join("sw").join("sweep.json");
    let text = std::fs::read_to_string(&json).unwrap();
    let forged = text.replacen(r#""values":[1.0]"#, r#""values":[]"#, 1);
    assert_ne!(forged, text);
    std::fs::write(&json, forged).unwrap();
    fails_in(
        tmp.path(),
        &["plot", "sweep", "sw"],
        2,
        &["cases[0].values"],
    );
}

#[test]
fn jobs_are_bounded_and_clamped_to_the_cases() {
    let tmp = tempfile::TempDir::new().unwrap();
    write(tmp.path(), "q.toml", &quick("q"));
    for jobs in ["100000", "18446744073709551615"] {
        fails_in(
            tmp.path(),
            &[
                "sweep",
                "q.toml",
                "--stiffness",
                "1,2",
                "--jobs",
                jobs,
                "-o",
                "sw",
            ],
            2,
            &["--jobs", "1024"],
        );
    }
    assert!(!tmp.path().join("sw").exists());
    let out = vdyn()
        .current_dir(tmp.path())
        .args([
            "sweep",
            "q.toml",
            "--stiffness",
            "1,2",
            "--jobs",
            "1000",
            "-o",
            "sw",
        ])
        .timeout(TIMEOUT)
        .output()
        .unwrap();
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("on 2 thread(s)"), "{stdout}");
}

#[test]
fn extreme_factor_ranges_give_sweep_files_that_merge_and_plot_read() {
    let tmp = tempfile::TempDir::new().unwrap();
    write(tmp.path(), "q.toml", &quick("q"));
    for range in ["1e297..1e297", "1e-13..1e-13"] {
        let _ = std::fs::remove_dir_all(tmp.path().join("sw"));
        let _ = std::fs::remove_dir_all(tmp.path().join("merged"));
        let out = vdyn()
            .current_dir(tmp.path())
            .args(["sweep", "q.toml", "--stiffness", range, "-o", "sw", "-q"])
            .timeout(TIMEOUT)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        // The case may fail to run (exit 1); the range itself is valid input.
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{range}: {stderr}"
        );
        for args in [
            &["merge", "sw/sweep.json", "-o", "merged"][..],
            &["plot", "sweep", "sw"],
        ] {
            let out = vdyn()
                .current_dir(tmp.path())
                .args(args)
                .timeout(TIMEOUT)
                .output()
                .unwrap();
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(
                matches!(out.status.code(), Some(0 | 1)),
                "{range}: vdyn {args:?}: {stderr}"
            );
            assert!(!stderr.contains("finite"), "{stderr}");
        }
    }
}

#[test]
fn runs_of_too_many_steps_or_rows_are_refused_with_the_count() {
    let run = |r: &str| scenario("", "kind = \"flat\"", r);
    rejects(
        &run("speed_kmh = 20.0\nduration = 1e17\nstep = 1.0e-4\noutput_step = 1.0e-3"),
        &[],
        &["run.step", "1e21", "1e10"],
    );
    rejects(
        &run("speed_kmh = 20.0\nduration = 1.0\nstep = 1.0e-12\noutput_step = 1.0e-3"),
        &[],
        &["run.step", "1e12"],
    );
    rejects(
        &run("integrator = \"dopri5\"\nspeed_kmh = 20.0\nduration = 1e17\noutput_step = 1.0e-3"),
        &[],
        &["run.output_step", "1e20", "1e9"],
    );
    let tmp = tempfile::TempDir::new().unwrap();
    write(
        tmp.path(),
        "case.toml",
        &run("speed_kmh = 20.0\nduration = 1e17\nstep = 1.0e-4\noutput_step = 1.0e-3"),
    );
    let stderr = fails_in(tmp.path(), &["check", "case.toml"], 2, &["run.step"]);
    assert!(!stderr.contains("18446744073709551615"), "{stderr}");
    // Switched to RK4 on the command line, an adaptive scenario is checked as RK4.
    write(
        tmp.path(),
        "adaptive.toml",
        &run("integrator = \"dopri5\"\nspeed_kmh = 20.0\nduration = 1e7\noutput_step = 1e2"),
    );
    fails_in(
        tmp.path(),
        &["run", "adaptive.toml", "--integrator", "rk4", "-o", "out"],
        2,
        &["run.step", "1e10"],
    );
    assert!(!tmp.path().join("out").exists());
}

#[test]
fn names_that_cannot_name_a_directory_are_refused_before_any_run() {
    let tmp = tempfile::TempDir::new().unwrap();
    write(tmp.path(), "a.toml", &quick("a"));
    let long = "x".repeat(256);
    for (name, needle) in [
        (long.as_str(), "256 bytes"),
        ("a\\u0000b", "NUL"),
        ("a/b", "output directory"),
        ("a\\\\b", "output directory"),
        ("..", "output directory"),
        (".", "output directory"),
    ] {
        let bad = quick("a").replacen("name = \"a\"", &format!("name = \"{name}\""), 1);
        write(tmp.path(), "bad.toml", &bad);
        fails_in(
            tmp.path(),
            &["run", "a.toml", "bad.toml", "-o", "out"],
            2,
            &["bad.toml", "`name`", needle],
        );
        // Nothing of the valid first scenario was written either.
        assert!(!tmp.path().join("out").exists(), "{name}");
    }
    // 255 bytes are a valid name.
    write(tmp.path(), "long.toml", &quick(&"y".repeat(255)));
    vdyn()
        .current_dir(tmp.path())
        .args(["run", "long.toml", "-o", "out"])
        .timeout(TIMEOUT)
        .assert()
        .success();
    assert!(tmp.path().join("out").join("y".repeat(255)).is_dir());
}

/// Run `vdyn ARGS` in `dir` and assert that it succeeds within [`TIMEOUT`] with no panic.
fn succeeds_in(dir: &Path, args: &[&str]) {
    let out = vdyn()
        .current_dir(dir)
        .args(args)
        .timeout(TIMEOUT)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "vdyn {args:?}: {:?}\n{stderr}",
        out.status
    );
}

#[test]
fn figures_of_values_near_the_float_limits_are_drawn_in_bounded_time() {
    let tmp = tempfile::TempDir::new().unwrap();
    let dir = tmp.path();
    write(
        dir,
        "huge.csv",
        "deflection_m,force_n\n-1e308,-1e308\n0,0\n1e308,1e308\n",
    );
    write(
        dir,
        "curves.toml",
        &quick("curves").replace("[vehicle]\n", "[vehicle]\nfront.spring = \"huge.csv\"\n"),
    );
    succeeds_in(dir, &["plot", "curves", "curves.toml", "-o", "pc"]);
    assert!(dir.join("pc").join("curves").join("springs.png").is_file());

    write(dir, "q.toml", &quick("q"));
    succeeds_in(dir, &["run", "q.toml", "-o", "runs"]);
    // A copy of the run whose history has rows at +-1e308 in every column but t.
    let copy = dir.join("huge");
    std::fs::create_dir(&copy).unwrap();
    for f in std::fs::read_dir(dir.join("runs").join("q")).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, copy.join(f.file_name().unwrap())).unwrap();
    }
    let history = copy.join("history.csv");
    let text = std::fs::read_to_string(&history).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    for (row, v) in [(2, "1e308"), (3, "-1e308")] {
        let t = lines[row].split(',').next().unwrap().to_string();
        let n = lines[row].split(',').count();
        lines[row] = std::iter::once(t)
            .chain(std::iter::repeat_n(v.to_string(), n - 1))
            .collect::<Vec<_>>()
            .join(",");
    }
    std::fs::write(&history, lines.join("\n") + "\n").unwrap();
    succeeds_in(dir, &["plot", "compare", "runs/q", "huge", "-o", "cmp"]);

    succeeds_in(
        dir,
        &[
            "frf", "q.toml", "--plot", "--fmin", "1e-300", "--fmax", "1e4", "-o", "frf",
        ],
    );
    assert!(files_under(&dir.join("frf"))
        .iter()
        .any(|p| p.extension().is_some_and(|e| e == "png")));
}

/// An output that cannot be put in place (an existing `summary.csv` that is a directory) fails
/// the run with exit 1 naming it, and no `.partial` file stays behind.
#[test]
fn a_failed_commit_leaves_no_half_written_file() {
    let tmp = tempfile::TempDir::new().unwrap();
    std::fs::copy(
        common::shipped("hole_loaded.toml"),
        tmp.path().join("hole_loaded.toml"),
    )
    .unwrap();
    std::fs::create_dir_all(tmp.path().join("out/hole_loaded/summary.csv")).unwrap();
    fails_in(
        tmp.path(),
        &["run", "-q", "hole_loaded.toml", "-o", "out"],
        1,
        &["summary.csv"],
    );
    assert_no_partial(tmp.path());
}

/// A START..END range whose END is off the grid of its step would silently drop END: it is
/// bad input naming the range, before any case runs.
#[test]
fn a_range_whose_end_is_off_the_grid_is_refused() {
    let tmp = tempfile::TempDir::new().unwrap();
    fails_in(
        tmp.path(),
        &[
            "sweep",
            "--stiffness",
            "0.7..1.3",
            "--step",
            "0.25",
            "-q",
            "-o",
            "out",
        ],
        2,
        &["0.7..1.3", "1.2", "1.45"],
    );
    assert!(!tmp.path().join("out").exists());
}
