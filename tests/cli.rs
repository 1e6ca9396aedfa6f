//! End-to-end tests of the `vdyn` binary on the shipped scenarios and on bad input.

use crate::common;

use common::{read, rejects, root, shipped, shipped_names, vdyn};
use predicates::prelude::*;
use tempfile::TempDir;

/// Every shipped scenario runs and writes a complete, self-consistent set of outputs.
#[test]
fn shipped_scenarios_run_and_write_consistent_outputs() {
    let out = TempDir::new().unwrap();
    let mut cmd = vdyn();
    cmd.arg("run").arg("-o").arg(out.path());
    let names = shipped_names();
    assert!(names.len() >= 8, "{names:?}");
    for name in &names {
        cmd.arg(shipped(&format!("{name}.toml")));
    }
    cmd.assert()
        .success()
        .stdout(predicate::str::contains("amplitude"));
    for name in &names {
        let dir = out.path().join(name);
        let history = read(&dir.join("history.csv"));
        let mut lines = history.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        // The fixed columns, then the seat points' accelerations, if any.
        assert_eq!(
            header[..vdyn::output::NCOLS],
            vdyn::output::HISTORY_COLUMNS[..]
        );
        assert!(header[vdyn::output::NCOLS..]
            .iter()
            .all(|c| c.starts_with("a_")));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect())
            .collect();
        let summary: serde_json::Value =
            serde_json::from_str(&read(&dir.join("summary.json"))).unwrap();
        let duration = summary["duration"].as_f64().unwrap();
        // One row per millisecond, both ends included.
        assert_eq!(rows.len() as f64, (duration / 1e-3).round() + 1.0, "{name}");
        assert!(rows.iter().all(|r| r.len() == header.len()));
        assert!((rows.last().unwrap()[0] - duration).abs() < 1e-12);
        // Sample times are the correctly rounded k / 1000 s, so they print as written.
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(r[0], k as f64 / 1000.0, "{name}: row {k}");
        }
        assert!(history.lines().nth(10).unwrap().starts_with("0.009,"));
        // The summary covers every step, the history every tenth: its extremes bracket the
        // history's and its initial value is the first row's.
        for (k, dof) in vdyn::DOF_NAMES.iter().enumerate() {
            let col = 5 + k;
            let st = &summary["dofs"][dof];
            let min = rows.iter().map(|r| r[col]).fold(f64::INFINITY, f64::min);
            let max = rows
                .iter()
                .map(|r| r[col])
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(st["min"].as_f64().unwrap() <= min, "{name} {dof}");
            assert!(st["max"].as_f64().unwrap() >= max, "{name} {dof}");
            assert_eq!(st["initial"].as_f64().unwrap(), rows[0][col]);
        }
        let csv = read(&dir.join("summary.csv"));
        assert!(csv.starts_with("dof,initial,min,max,peak_to_peak,amplitude,rms,t_min,t_max,"));
        let points = summary
            .get("comfort")
            .and_then(|c| c.as_object())
            .map_or(0, |c| c.len());
        assert_eq!(csv.lines().count(), 8 + 5 * points);
        assert!(!dir.join("history.csv.partial").exists());
    }
}

/// The README's first command, as written, from the repository root.
#[test]
fn readme_command_runs_hole_loaded_from_the_repository_root() {
    let out = TempDir::new().unwrap();
    vdyn()
        .current_dir(root())
        .args(["run", "scenarios/hole_loaded.toml", "-o"])
        .arg(out.path())
        .assert()
        .success()
        .stdout(predicate::str::contains("hole_loaded"));
    assert!(out.path().join("hole_loaded/history.csv").exists());
}

/// A preset scenario needs no curve files: it runs from any directory.
#[test]
fn preset_scenario_runs_from_another_directory() {
    let tmp = TempDir::new().unwrap();
    std::fs::copy(shipped("hole_loaded.toml"), tmp.path().join("h.toml")).unwrap();
    vdyn()
        .current_dir(tmp.path())
        .args(["run", "h.toml", "-q", "-o", "o"])
        .assert()
        .success()
        .stdout("");
    assert!(tmp.path().join("o/hole_loaded/summary.json").exists());
}

#[test]
fn check_prints_equilibrium_rates_and_stability() {
    vdyn()
        .arg("check")
        .arg(shipped("hole_loaded.toml"))
        .assert()
        .success()
        .stdout(predicate::str::contains("static equilibrium"))
        .stdout(predicate::str::contains("equivalent rate 88350 N/m"))
        .stdout(predicate::str::contains("RK4 step limit"));
}

/// The measurement scenarios in benches/ stay valid as the format evolves.
#[test]
fn benchmark_scenarios_are_valid() {
    for name in ["hole_loaded_300s.toml", "one_hour.toml"] {
        vdyn()
            .arg("check")
            .arg(root().join("benches").join(name))
            .assert()
            .success();
    }
}

#[test]
fn every_subcommand_has_help_with_an_example() {
    for sub in ["run", "check", "sweep", "merge", "modes", "frf", "plot"] {
        vdyn()
            .args([sub, "--help"])
            .assert()
            .success()
            .stdout(predicate::str::contains("Example"));
    }
}

const BASE: &str = "[vehicle]\npreset = \"light-truck-loaded\"\n";
const RUN: &str = "[run]\nspeed_kmh = 40.0\nduration = 0.5\n";

/// Run `vdyn run` on scenario text (plus extra files) in a fresh directory; expect exit code 2,
/// every `needles` in stderr, and no output directory.

#[test]
fn toml_syntax_error_names_line_and_column() {
    rejects(
        &format!("{BASE}[run]\nspeed_kmh = = 4\n"),
        &[],
        &["case.toml", "line 4", "column 13"],
    );
}

#[test]
fn unknown_keys_are_errors_with_their_path() {
    rejects(
        &format!("{BASE}front.sprung = 3\n{RUN}"),
        &[],
        &[
            "case.toml",
            "vehicle.front.sprung",
            "unknown field",
            "unsprung_mass",
        ],
    );
    rejects(
        &format!("{BASE}{RUN}speed = 3\n"),
        &[],
        &["run.speed", "unknown field"],
    );
    rejects(
        &format!("{BASE}[road]\nkind = \"hole\"\nlength = 1.0\nheight = 0.1\n{RUN}"),
        &[],
        &["road.height", "not a key of road kind `hole`"],
    );
}

#[test]
fn missing_keys_are_named() {
    rejects(
        "[vehicle]\ntrack = 1.7\n[run]\nspeed_kmh = 1\nduration = 1\n",
        &[],
        &["vehicle.sprung_mass", "missing"],
    );
    rejects(
        &format!("{BASE}[run]\nspeed_kmh = 1\n"),
        &[],
        &["run.duration", "missing"],
    );
    rejects(
        &format!("{BASE}[road]\nkind = \"hole\"\nlength = 1.0\n{RUN}"),
        &[],
        &["road.depth", "missing"],
    );
}

#[test]
fn wrong_types_and_values_are_named() {
    rejects(
        &format!("{BASE}[run]\nspeed_kmh = \"fast\"\nduration = 1\n"),
        &[],
        &["run.speed_kmh", "invalid type"],
    );
    rejects(
        &format!("{BASE}front.spring = true\n{RUN}"),
        &[],
        &["vehicle.front.spring", "a linear rate"],
    );
    rejects(
        &format!("{BASE}[road]\nkind = \"ramp\"\n{RUN}"),
        &[],
        &["road.kind", "speed_bump"],
    );
    rejects(
        &format!("[vehicle]\npreset = \"bus\"\n{RUN}"),
        &[],
        &["vehicle.preset", "light-truck-loaded"],
    );
}

#[test]
fn out_of_range_values_are_errors() {
    let cases = [
        (
            format!("{BASE}sprung_mass = 0.0\n{RUN}"),
            "vehicle.sprung_mass",
        ),
        (
            format!("{BASE}front.unsprung_mass = -30.0\n{RUN}"),
            "vehicle.front.unsprung_mass",
        ),
        (
            format!("{BASE}roll_inertia = 0.0\n{RUN}"),
            "vehicle.roll_inertia",
        ),
        (
            format!("{BASE}pitch_inertia = -1.0\n{RUN}"),
            "vehicle.pitch_inertia",
        ),
        (
            format!("{BASE}rear.tire_stiffness = 0.0\n{RUN}"),
            "vehicle.rear.tire_stiffness",
        ),
        (
            format!("{BASE}[run]\nspeed_kmh = -10.0\nduration = 1.0\n"),
            "run.speed_kmh",
        ),
        (
            format!("{BASE}[run]\nspeed_kmh = 10.0\nduration = 0.0\n"),
            "run.duration",
        ),
        (
            format!("{BASE}[run]\nspeed_kmh = 10.0\nduration = 1.0\nstep = 0.0\n"),
            "run.step",
        ),
        (
            format!("{BASE}[run]\nspeed_kmh = 10.0\nduration = 1.0\nstep = -1e-4\n"),
            "run.step",
        ),
        (
            format!("{BASE}[run]\nspeed_kmh = 10.0\nduration = 1.00005\n"),
            "run.duration",
        ),
        (
            format!("{BASE}[run]\nspeed_kmh = 10.0\nduration = 1.0\noutput_step = 0.0\n"),
            "run.output_step",
        ),
        (
            format!("{BASE}[run]\nspeed_kmh = 10.0\nduration = 1.0\nintegrator = \"dopri5\"\nrtol = 0.0\n"),
            "run.rtol",
        ),
        (
            format!("{BASE}[run]\nspeed_kmh = 10.0\nduration = 1.0\nintegrator = \"rk45\"\n"),
            "integrator",
        ),
        (
            format!("{BASE}[suspension]\nstiffness_factor = 0.0\n{RUN}"),
            "suspension.stiffness_factor",
        ),
        (
            format!("{BASE}[road]\nkind = \"hole\"\nlength = 1.0\ndepth = -0.1\n{RUN}"),
            "road.depth",
        ),
        (
            format!("{BASE}[run]\nspeed_kmh = 1\nduration = 1\ninitial = [0.0, 1.0]\n"),
            "run.initial",
        ),
    ];
    for (toml, key) in cases {
        rejects(&toml, &[], &["case.toml", key]);
    }
}

#[test]
fn step_past_the_stability_limit_names_the_limit() {
    rejects(
        &format!("{BASE}[run]\nspeed_kmh = 40\nduration = 1\nstep = 0.01\noutput_step = 0.01\n"),
        &[],
        &["run.step", "stability limit", "use a step of at most 0.006"],
    );
}

fn with_front_spring(csv: &str) -> (String, Vec<(&'static str, String)>) {
    (
        format!("{BASE}front.spring = \"s.csv\"\n{RUN}"),
        vec![("s.csv", csv.to_string())],
    )
}

#[test]
fn malformed_curves_are_errors_naming_file_key_and_row() {
    let cases: [(&str, &[&str]); 6] = [
        (
            "deflection_m,force_n\n-0.1,-1000\n0.0,abc\n0.1,1000\n",
            &["s.csv, line 3", "`force_n` = `abc` is not a number"],
        ),
        ("deflection_m,force_n\n0.1,1000\n", &["s.csv", "at least 2"]),
        (
            "deflection_m,force_n\n-0.1,-1000\n0.1,1000\n0.1,1200\n",
            &["s.csv, line 4", "strictly increasing"],
        ),
        (
            "deflection_m,force_n\n-0.1,-1000\n0.0,NaN\n0.1,1000\n",
            &["s.csv, line 3", "not finite"],
        ),
        (
            "deflection_m,force_n\n-0.1,-inf\n0.1,1000\n",
            &["s.csv, line 2", "not finite"],
        ),
        (
            "velocity_m_s,force_n\n-0.1,-1000\n0.1,1000\n",
            &["s.csv, line 1", "expected `deflection_m,force_n`"],
        ),
    ];
    for (csv, needles) in cases {
        let (toml, files) = with_front_spring(csv);
        let files: Vec<(&str, &str)> = files.iter().map(|(n, t)| (*n, t.as_str())).collect();
        let mut all = vec!["case.toml", "vehicle.front.spring"];
        all.extend_from_slice(needles);
        rejects(&toml, &files, &all);
    }
    rejects(
        &format!("{BASE}rear.damper = \"none.csv\"\n{RUN}"),
        &[],
        &["vehicle.rear.damper", "none.csv", "cannot read"],
    );
}

#[test]
fn malformed_profiles_are_errors_naming_file_and_row() {
    let road = |file: &str| format!("{BASE}[road]\nkind = \"profile\"\nfile = \"{file}\"\n{RUN}");
    rejects(
        &road("p.csv"),
        &[("p.csv", "distance_m,left_m\n0,0\n1,x\n")],
        &["road.file", "p.csv, line 3", "not a number"],
    );
    rejects(
        &road("p.csv"),
        &[("p.csv", "distance_m,left_m\n0,0\n0,0.1\n")],
        &["p.csv, line 3", "strictly increasing"],
    );
    rejects(
        &road("p.csv"),
        &[("p.csv", "distance,left\n0,0\n1,0\n")],
        &["p.csv, line 1", "distance_m,left_m"],
    );
    rejects(
        &road("missing.csv"),
        &[],
        &["road.file", "missing.csv", "cannot read"],
    );
}

/// A run that diverges (a spring that turns absurdly stiff in compression past 0.25 m, which the
/// stability check at the static state cannot see, driven there by a speed bump) fails with exit code 1 at a named time and
/// leaves no history behind.
#[test]
fn divergence_exits_1_and_leaves_no_history() {
    let tmp = TempDir::new().unwrap();
    std::fs::write(
        tmp.path().join("stiff.csv"),
        "deflection_m,force_n\n-0.26,-1e12\n-0.25,-22087.5\n0.3,26505\n",
    )
    .unwrap();
    std::fs::write(
        tmp.path().join("case.toml"),
        format!(
            "{BASE}front.spring = \"stiff.csv\"\n[road]\nkind = \"speed_bump\"\nlength = 1.0\n\
             height = 0.2\n[run]\nspeed_kmh = 20.0\nduration = 1.0\n"
        ),
    )
    .unwrap();
    for format in ["csv", "npy"] {
        vdyn()
            .current_dir(tmp.path())
            .args(["run", "case.toml", "-o", "out", "--history-format", format])
            .assert()
            .code(1)
            .stderr(predicate::str::contains("diverged at t ="));
        let dir = tmp.path().join("out/case");
        let history = format!("history.{format}");
        assert!(!dir.join(&history).exists(), "{history}");
        assert!(!dir.join(history + ".partial").exists());
        assert!(!dir.join("summary.json").exists());
    }
}

#[test]
fn bad_command_line_is_exit_2() {
    vdyn().args(["run"]).assert().code(2);
    vdyn().args(["frobnicate"]).assert().code(2);
    vdyn()
        .args(["run", "does-not-exist.toml"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("does-not-exist.toml"));
}

// `--set KEY=VALUE` on the single-scenario commands.

/// `vdyn ARGS` in `dir`: (exit code, stdout, stderr).
fn vdyn_in(dir: &std::path::Path, args: &[&str]) -> (i32, String, String) {
    let out = vdyn().current_dir(dir).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Two directories holding the shipped scenario `name`: `set/` as shipped with `edit` applied
/// to its text, `written/` with `edit` and `written` applied (the values `--set` gives, written
/// in). Both files keep the scenario's name.
fn set_and_written(
    name: &str,
    edit: impl Fn(String) -> String,
    written: impl Fn(String) -> String,
) -> TempDir {
    let tmp = TempDir::new().unwrap();
    let text = edit(read(&shipped(&format!("{name}.toml"))));
    for (sub, t) in [("set", text.clone()), ("written", written(text))] {
        std::fs::create_dir(tmp.path().join(sub)).unwrap();
        std::fs::write(tmp.path().join(sub).join(format!("{name}.toml")), t).unwrap();
    }
    tmp
}

/// `vdyn run --set` gives the run of the file with the values written in: the same
/// summary.json and history, byte for byte.
#[test]
fn set_on_run_equals_the_values_written_in_the_file() {
    let tmp = set_and_written(
        "hole_loaded",
        |t| t.replace("duration = 3.0", "duration = 0.5"),
        |t| {
            t.replace("speed_kmh = 40.0", "speed_kmh = 25.0")
                .replace("[vehicle]\n", "[vehicle]\nsprung_mass = 9000.0\n")
        },
    );
    let (code, _, err) = vdyn_in(
        &tmp.path().join("set"),
        &[
            "run",
            "-q",
            "hole_loaded.toml",
            "--set",
            "run.speed_kmh=25",
            "--set",
            "vehicle.sprung_mass=9000",
            "-o",
            "out",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = vdyn_in(
        &tmp.path().join("written"),
        &["run", "-q", "hole_loaded.toml", "-o", "out"],
    );
    assert_eq!(code, 0, "{err}");
    for file in ["summary.json", "history.csv"] {
        let a = read(&tmp.path().join("set/out/hole_loaded").join(file));
        let b = read(&tmp.path().join("written/out/hole_loaded").join(file));
        assert!(a == b, "{file} differs");
    }
    // Had `--set` been ignored, the files would differ (40 km/h and 9700 kg against 25 and 9000).
}

/// `check`, `modes`, `frf` and `spectral` with `--set` print and write what the file with the
/// values written in gives.
#[test]
fn set_on_check_modes_frf_and_spectral_equals_the_values_written_in_the_file() {
    let tire = |t: String| t.replace("[vehicle]\n", "[vehicle]\nfront.tire_stiffness = 8.0e5\n");
    let tmp = set_and_written("hole_loaded", |t| t, tire);
    let set = ["--set", "vehicle.front.tire_stiffness=8e5"];
    let both = |args: &[&str]| {
        let with: Vec<&str> = args.iter().copied().chain(set).collect();
        let (c1, a, e1) = vdyn_in(&tmp.path().join("set"), &with);
        let (c2, b, e2) = vdyn_in(&tmp.path().join("written"), args);
        assert_eq!((c1, c2), (0, 0), "{args:?}: {e1} {e2}");
        (a, b)
    };
    let (a, b) = both(&["check", "hole_loaded.toml"]);
    assert!(
        a.contains("set: vehicle.front.tire_stiffness = 800000 (--set)"),
        "{a}"
    );
    assert!(a.contains("tire_stiffness 800000 N/m"), "{a}");
    let body = |s: &str| -> Vec<String> {
        s.lines()
            .filter(|l| !l.starts_with("set: "))
            .map(String::from)
            .collect()
    };
    assert_eq!(body(&a), body(&b));
    let (a, b) = both(&["modes", "hole_loaded.toml", "--json", "modes.json"]);
    assert_eq!(a, b);
    assert_eq!(
        read(&tmp.path().join("set/modes.json")),
        read(&tmp.path().join("written/modes.json"))
    );
    both(&["frf", "hole_loaded.toml", "--points", "50", "-o", "out"]);
    assert!(
        read(&tmp.path().join("set/out/hole_loaded/frf.csv"))
            == read(&tmp.path().join("written/out/hole_loaded/frf.csv"))
    );

    let speed = |t: String| t.replace("speed_kmh = 60.0", "speed_kmh = 30.0");
    let tmp = set_and_written("iso8608_class_c_loaded", |t| t, speed);
    let args = [
        "spectral",
        "iso8608_class_c_loaded.toml",
        "--points",
        "200",
        "-o",
        "out",
    ];
    let (c1, _, e1) = vdyn_in(
        &tmp.path().join("set"),
        &[&args[..], &["--set", "run.speed_kmh=30"]].concat(),
    );
    let (c2, _, e2) = vdyn_in(&tmp.path().join("written"), &args);
    assert_eq!((c1, c2), (0, 0), "{e1} {e2}");
    let json = |sub: &str| {
        read(
            &tmp.path()
                .join(sub)
                .join("out/iso8608_class_c_loaded/spectral.json"),
        )
    };
    assert!(json("set") == json("written"));
    // The shipped speed gives other values: the key was set.
    let shipped_args = [&args[..4], &["-o", "shipped"]].concat();
    let (c3, _, e3) = vdyn_in(&tmp.path().join("set"), &shipped_args);
    assert_eq!(c3, 0, "{e3}");
    assert!(
        json("set")
            != read(
                &tmp.path()
                    .join("set/shipped/iso8608_class_c_loaded/spectral.json")
            )
    );
}

/// A key that names a curve file (the preset's springs, dampers and stop tables) is refused by
/// every command with what to use instead: a factor, or a number written in the scenario.
#[test]
fn set_on_a_curve_file_key_says_what_to_use_instead() {
    let tmp = TempDir::new().unwrap();
    let file = shipped("hole_loaded_realistic.toml");
    let file = file.to_str().unwrap();
    for command in [
        &["run", file, "-o", "out"][..],
        &["check", file],
        &["modes", file],
        &["frf", file, "-o", "out"],
        &["sweep", file, "-o", "out"],
    ] {
        let args = [command, &["--set", "vehicle.front.spring=88350"]].concat();
        let (code, _, err) = vdyn_in(tmp.path(), &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        for part in [
            "--set vehicle.front.spring=88350",
            "`vehicle.front.spring`: is not a number",
            "a curve file",
            "--front-stiffness",
            "suspension.stiffness_factor",
            "for a linear rate write a number (N/m)",
        ] {
            assert!(err.contains(part), "{args:?}: no `{part}` in {err}");
        }
        let args = [command, &["--set", "vehicle.rear.damper=1e4"]].concat();
        let (code, _, err) = vdyn_in(tmp.path(), &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("--rear-damping"), "{err}");
    }
    let iso = shipped("iso8608_class_c_loaded.toml");
    let (code, _, err) = vdyn_in(
        tmp.path(),
        &[
            "spectral",
            iso.to_str().unwrap(),
            "-o",
            "out",
            "--set",
            "vehicle.front.bump_stop.force=1e6",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no factor scales a stop"), "{err}");
    assert!(!tmp.path().join("out").exists());
}

/// The key rules and messages of `vdyn sweep --set`, one value each.
#[test]
fn set_takes_one_value_with_the_sweep_key_rules() {
    let tmp = TempDir::new().unwrap();
    let file = shipped("hole_loaded.toml");
    let file = file.to_str().unwrap();
    for (sets, parts) in [
        (
            &["run.speed_kmh=10..20:5"][..],
            &["one value", "vdyn sweep --set"][..],
        ),
        (&["run.speed_kmh=10,20"], &["one value"]),
        (&["run.speed_kmh"], &["expected KEY=VALUE"]),
        (&["run.speed_kmh=1", "run.speed_kmh=2"], &["given twice"]),
        (&["run.speed_kmh=fast"], &["`fast` is not a number"]),
        (
            &["vehicle.sprung=1"],
            &["--set vehicle.sprung=1", "unknown field `sprung`"],
        ),
        (
            &["run.speed_kmh=-5"],
            &["--set run.speed_kmh=-5", "`run.speed_kmh`"],
        ),
        (&["road.kind=1"], &["`road.kind`: is not a number"]),
        // Invalid with the file's 1e-4 s step, and the other key does not mend it: named.
        (
            &["run.duration=2.00005", "run.step=1e-4"],
            &["--set run.duration=2.00005:", "whole multiple of run.step"],
        ),
    ] {
        let mut args = vec!["run", file, "-o", "out"];
        for s in sets {
            args.extend(["--set", s]);
        }
        let (code, _, err) = vdyn_in(tmp.path(), &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        for part in parts {
            assert!(err.contains(part), "{args:?}: no `{part}` in {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(!tmp.path().join("out").exists());
    // Values valid only together are taken together: 2.00025 s is no multiple of the file's
    // 1e-4 s step (each key was checked alone first, and this was refused), but is 8001 steps
    // of 2.5e-4 s.
    let (code, _, err) = vdyn_in(
        tmp.path(),
        &[
            "check",
            file,
            "--set",
            "run.duration=2.00025",
            "--set",
            "run.step=2.5e-4",
        ],
    );
    assert_eq!(code, 0, "{err}");
    // A run that covers the road has no number to set: the message says what sets it.
    let iso = shipped("iso8608_class_c_loaded.toml");
    let (code, _, err) = vdyn_in(
        tmp.path(),
        &["check", iso.to_str().unwrap(), "--set", "run.duration=5"],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("run.settle") && err.contains("\"road\""),
        "{err}"
    );
}
