//! Inputs that run but cannot mean anything are refused (exit 2); inputs whose results may not
//! mean what they seem are warned about, on stderr and in `summary.json` `warnings`.

mod common;

use common::vdyn;
use std::path::Path;
use tempfile::TempDir;

/// Sprung mass of the test vehicle, kg; its centre of mass is mid-wheelbase and mid-track, so
/// each spring carries a quarter of its weight at rest.
const MP: f64 = 4000.0;

/// A vehicle with the same `spring` and `damper` (TOML values) on both axles, then `rest`.
fn scenario(spring: &str, damper: &str, rest: &str) -> String {
    let axle = format!(
        "unsprung_mass = 40.0\ntire_stiffness = 5.0e5\nspring = {spring}\ndamper = {damper}\n"
    );
    format!(
        "[vehicle]\nsprung_mass = {MP}\ncg_to_front = 1.5\ncg_to_rear = 1.5\ntrack = 1.6\n\
         roll_inertia = 1500.0\npitch_inertia = 4000.0\n[vehicle.front]\n{axle}\
         [vehicle.rear]\n{axle}{rest}"
    )
}

/// A temporary directory holding `s.toml` and the given files.
fn dir_with(toml: &str, files: &[(&str, &str)]) -> TempDir {
    let dir = TempDir::new().unwrap();
    std::fs::write(dir.path().join("s.toml"), toml).unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    dir
}

/// Run `vdyn ARGS` in `dir`; (exit code, stdout, stderr).
fn vdyn_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = vdyn().current_dir(dir).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const FLAT_RUN: &str = "[road]\nkind = \"flat\"\n[run]\nspeed_kmh = 0.0\nduration = 0.1\n";

// 1. Curves whose force decreases.

/// A spring tabulated with force positive in compression (the opposite of the project's
/// tension +) decreases everywhere: -25000 N/m. It is refused, naming the file, its rows and
/// the sign convention.
#[test]
fn a_decreasing_spring_table_is_refused_with_its_rows_and_the_sign_convention() {
    let spring = "deflection_m,force_n\n-0.1,2500\n0.0,0\n0.1,-2500\n";
    let toml = scenario("\"spring.csv\"", "1000.0", FLAT_RUN);
    let dir = dir_with(&toml, &[("spring.csv", spring)]);
    for cmd in ["check", "run"] {
        let (code, _, err) = vdyn_in(
            dir.path(),
            &[cmd, "s.toml", "-o", "out"][..if cmd == "check" { 2 } else { 4 }],
        );
        assert_eq!(code, 2, "{cmd}: {err}");
        for part in [
            "spring.csv",
            "vehicle.front.spring",
            "data rows 1 and 2",
            "data rows 2 and 3",
            "non-decreasing in its deflection",
            "extension +",
            "tension +",
        ] {
            assert!(err.contains(part), "{cmd}: no `{part}` in: {err}");
        }
    }
    assert!(!dir.path().join("out").exists());
}

#[test]
fn a_decreasing_damper_table_is_refused_with_its_rows_and_the_sign_convention() {
    // Rises, then falls between its 3rd and 4th rows.
    let damper = "velocity_m_s,force_n\n-1,-2000\n0,0\n0.5,3000\n1,1000\n";
    let toml = scenario("1.0e5", "\"damper.csv\"", FLAT_RUN);
    let dir = dir_with(&toml, &[("damper.csv", damper)]);
    let (code, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert_eq!(code, 2, "{err}");
    for part in [
        "damper.csv",
        "vehicle.front.damper",
        "data rows 3 and 4",
        "velocity_m_s 0.5 -> 1",
        "non-decreasing in its velocity",
        "extension rate",
    ] {
        assert!(err.contains(part), "no `{part}` in: {err}");
    }
    assert!(!err.contains("data rows 1 and 2"), "{err}");
}

/// A flat stretch is allowed (free play); only a decrease is refused.
#[test]
fn a_stop_table_that_decreases_names_its_rows_and_its_own_convention() {
    let stop = "penetration_m,force_n\n0,0\n0.01,1000\n0.02,500\n";
    let toml = scenario("1.0e5", "1000.0", FLAT_RUN).replace(
        "[vehicle.rear]",
        "bump_stop = { at = -0.2, force = \"stop.csv\" }\n[vehicle.rear]",
    );
    let dir = dir_with(&toml, &[("stop.csv", stop)]);
    let (code, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert_eq!(code, 2, "{err}");
    for part in ["stop.csv", "data rows 2 and 3", "penetration into the stop"] {
        assert!(err.contains(part), "no `{part}` in: {err}");
    }
}

// 2. Unstable equilibria.

/// A spring table that rises (1818 N/m) but lies mostly at positive deflections with negative
/// forces has a negative least-squares slope through the origin:
/// sum(x F) / sum(x^2) = (0.05 * 10000 - 0.5 * 9000) / (0.05^2 + 0.5^2) = -15842 N/m. With
/// `model = "linear"` every spring pushes the body away from its equilibrium: unstable.
#[test]
fn an_unstable_static_equilibrium_is_refused_by_check_run_and_sweep() {
    let spring = "deflection_m,force_n\n-0.05,-10000\n0.5,-9000\n";
    let rest = "[suspension]\nmodel = \"linear\"\n[road]\nkind = \"flat\"\n\
                [run]\nspeed_kmh = 0.0\nduration = 0.1\nintegrator = \"dopri5\"\n";
    let dir = dir_with(
        &scenario("\"spring.csv\"", "1000.0", rest),
        &[("spring.csv", spring)],
    );
    for args in [
        &["check", "s.toml"][..],
        &["run", "s.toml", "-o", "out"],
        &[
            "sweep",
            "s.toml",
            "--stiffness",
            "0.9,1.1",
            "-q",
            "-o",
            "sw",
        ],
    ] {
        let (code, _, err) = vdyn_in(dir.path(), args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("s.toml"), "{err}");
        assert!(err.contains("static equilibrium is unstable"), "{err}");
        // The real part named is positive.
        let re: f64 = err
            .split("eigenvalue ")
            .nth(1)
            .and_then(|t| t.split_whitespace().next())
            .and_then(|t| t.parse().ok())
            .unwrap_or_else(|| panic!("no eigenvalue in: {err}"));
        assert!(re > 0.0, "{err}");
        assert!(err.contains("tangent stiffness is negative"), "{err}");
    }
    assert!(!dir.path().join("out").exists());
    // With RK4 the same scenario is refused as unstable too (not as a step too large).
    let rk4 = rest.replace("integrator = \"dopri5\"\n", "");
    let dir = dir_with(
        &scenario("\"spring.csv\"", "1000.0", &rk4),
        &[("spring.csv", spring)],
    );
    let (code, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("static equilibrium is unstable"), "{err}");
}
