//! End-to-end tests of the `vdyn` binary on the shipped scenarios and on bad input.

mod common;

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
        .stdout(predicate::str::contains("equivalent rate 88350.0 N/m"))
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
