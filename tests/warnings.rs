//! Inputs that run but cannot mean anything are refused (exit 2); inputs whose results may not
//! mean what they seem are warned about, on stderr and in `summary.json` `warnings`.

use crate::common;

use common::{root, shipped, vdyn};
use std::path::Path;
use tempfile::TempDir;

/// Standard gravity, m/s^2 (the default `vehicle.gravity`).
const G: f64 = 9.81;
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

/// The one warning of `warnings` that contains `marker` (asserted to be exactly one) holds every
/// one of `parts`.
fn the_one_warning(warnings: &[String], marker: &str, parts: &[&str]) {
    let found: Vec<&String> = warnings.iter().filter(|w| w.contains(marker)).collect();
    assert_eq!(found.len(), 1, "`{marker}` in {warnings:?}");
    for part in parts {
        assert!(found[0].contains(part), "no `{part}` in {found:?}");
    }
}

/// `vdyn ARGS` in `dir` exits 2 with every one of `parts` in its message; the message.
fn refused(dir: &Path, args: &[&str], parts: &[&str]) -> String {
    let (code, _, err) = vdyn_in(dir, args);
    assert_eq!(code, 2, "{args:?}: {err}");
    for part in parts {
        assert!(err.contains(part), "{args:?}: no `{part}` in: {err}");
    }
    err
}

/// `vdyn run s.toml -o out` in `dir`: its stderr (the warnings, which `-q` would silence) and
/// the `warnings` of its `summary.json`.
fn run_warnings(dir: &Path) -> (String, Vec<String>) {
    let (code, _, err) = vdyn_in(dir, &["run", "s.toml", "-o", "out"]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/s/summary.json")).unwrap())
            .unwrap();
    let warnings = json["warnings"]
        .as_array()
        .unwrap_or_else(|| panic!("summary.json has no `warnings` array: {json}"))
        .iter()
        .map(|w| w["message"].as_str().unwrap().to_string())
        .collect();
    (err, warnings)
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
    for args in [&["check", "s.toml"][..], &["run", "s.toml", "-o", "out"]] {
        refused(
            dir.path(),
            args,
            &[
                "spring.csv",
                "vehicle.front.spring",
                "data rows 1 and 2",
                "data rows 2 and 3",
                "non-decreasing in its deflection",
                "extension +",
                "tension +",
            ],
        );
    }
    assert!(!dir.path().join("out").exists());
}

#[test]
fn a_decreasing_damper_table_is_refused_with_its_rows_and_the_sign_convention() {
    // Rises, then falls between its 3rd and 4th rows.
    let damper = "velocity_m_s,force_n\n-1,-2000\n0,0\n0.5,3000\n1,1000\n";
    let toml = scenario("1.0e5", "\"damper.csv\"", FLAT_RUN);
    let dir = dir_with(&toml, &[("damper.csv", damper)]);
    let err = refused(
        dir.path(),
        &["check", "s.toml"],
        &[
            "damper.csv",
            "vehicle.front.damper",
            "data rows 3 and 4",
            "velocity_m_s 0.5 -> 1",
            "non-decreasing in its velocity",
            "extension rate",
        ],
    );
    assert!(!err.contains("data rows 1 and 2"), "{err}");
}

/// A spring that rises by 1e300 N over 1e-300 m has a slope that overflows double precision:
/// refused by check, run and sweep with its file, lines and values, nothing written; so is a
/// road profile with such a segment. A decreasing table's values are printed in their shortest
/// form, not as 300 digits.
/// A table valid as written whose factor makes it overflow (its last segment rises 1e306 N in
/// 1 cm, a slope of 1e308 N/m: times 10 past double precision) is refused naming the factor
/// key, in the scenario and in a sweep's case; `Curve::scaled` rebuilt the segments unchecked
/// and the run met infinite forces.
#[test]
fn a_factor_that_makes_a_table_overflow_is_refused_naming_the_factor() {
    let table = "deflection_m,force_n\n-0.3,-30000\n0,0\n0.3,30000\n0.31,1e306\n";
    let rest = format!("[suspension]\nstiffness_factor = 10.0\n{FLAT_RUN}");
    let dir = dir_with(
        &scenario("\"spring.csv\"", "1000.0", &rest),
        &[("spring.csv", table)],
    );
    for args in [&["check", "s.toml"][..], &["run", "s.toml", "-o", "out"]] {
        refused(
            dir.path(),
            args,
            &[
                "suspension.stiffness_factor",
                "front spring by 10",
                "slope overflows",
            ],
        );
    }
    assert!(!dir.path().join("out").exists());
    // Valid at factor 1; a sweep case at 10 fails naming the factor, the case at 1 runs.
    let dir = dir_with(
        &scenario("\"spring.csv\"", "1000.0", FLAT_RUN),
        &[("spring.csv", table)],
    );
    let (code, _, err) = vdyn_in(
        dir.path(),
        &["sweep", "s.toml", "--stiffness", "1,10", "-q", "-o", "out"],
    );
    assert_eq!(code, 1, "{err}");
    let csv = std::fs::read_to_string(dir.path().join("out/sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert!(rows[0].contains(",ok,"), "{csv}");
    assert!(
        rows[1].contains(",failed,") && rows[1].contains("suspension.stiffness_factor"),
        "{csv}"
    );
}

#[test]
fn a_table_too_steep_for_double_precision_is_refused_with_its_lines() {
    let steep = "deflection_m,force_n\n-0.3,-30000\n0,0\n1e-300,1e300\n0.3,1e300\n";
    let toml = scenario("\"spring.csv\"", "1000.0", FLAT_RUN);
    let dir = dir_with(&toml, &[("spring.csv", steep)]);
    for args in [
        &["check", "s.toml"][..],
        &["run", "s.toml", "-o", "out"],
        &["sweep", "s.toml", "--stiffness", "1..1", "-o", "out"],
    ] {
        refused(
            dir.path(),
            args,
            &[
                "spring.csv, line 4:",
                "between lines 3 and 4",
                "`force_n` 0 -> 1e300 over `deflection_m` 0 -> 1e-300",
                "cannot be evaluated in double precision: its slope overflows",
            ],
        );
    }
    assert!(!dir.path().join("out").exists());
    let rest = "[road]\nkind = \"profile\"\nfile = \"p.csv\"\n";
    let profile = "distance_m,left_m\n0,0\n# a comment line\n1e-300,1e300\n";
    let dir = dir_with(&scenario("1.0e5", "1000.0", rest), &[("p.csv", profile)]);
    refused(
        dir.path(),
        &["check", "s.toml"],
        &[
            "p.csv, line 4:",
            "between lines 2 and 4",
            "its slope overflows",
        ],
    );
    let falling = "deflection_m,force_n\n-0.3,-30000\n-1e-300,-1e300\n0.3,30000\n";
    let dir = dir_with(&toml, &[("spring.csv", falling)]);
    refused(
        dir.path(),
        &["check", "s.toml"],
        &["deflection_m -0.3 -> -1e-300 m, force_n -30000 -> -1e300 N"],
    );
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
    refused(
        dir.path(),
        &["check", "s.toml"],
        &["stop.csv", "data rows 2 and 3", "penetration into the stop"],
    );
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

// 3. Warnings.

/// With 4000 N s/m dampers the body modes are damped by 0.15 to 0.23 (1000 N s/m would leave
/// the bounce at 0.038, an implausible warning), and 0.1 s at 1 ms gives 101 history rows.
#[test]
fn a_run_without_anything_to_warn_about_lists_no_warnings() {
    let dir = dir_with(&scenario("1.0e5", "4000.0", FLAT_RUN), &[]);
    let (err, warnings) = run_warnings(dir.path());
    assert!(warnings.is_empty(), "{warnings:?}");
    assert!(!err.contains("warning"), "{err}");
}

/// At 36 km/h = 10 m/s for 1 s the front wheels travel 10 m and the rear ones, 3 m behind,
/// 7 m: a hole at 100 m is never reached, one at 8 m only by the front wheels.
#[test]
fn a_feature_the_wheels_never_reach_is_warned_about() {
    let road = |start: f64| {
        format!(
            "[road]\nkind = \"hole\"\nlength = 1.0\ndepth = 0.05\nstart = {start}\n\
             [run]\nspeed_kmh = 36.0\nduration = 1.0\n"
        )
    };
    let dir = dir_with(&scenario("1.0e5", "1000.0", &road(100.0)), &[]);
    let (err, warnings) = run_warnings(dir.path());
    the_one_warning(
        &warnings,
        "the wheels never reach the road feature",
        &[
            "starts at road distance 100.000 m",
            "front wheels reach road distance 10.000 m",
        ],
    );
    assert!(
        err.contains("warning: ") && err.contains("never reach"),
        "{err}"
    );

    let dir = dir_with(&scenario("1.0e5", "1000.0", &road(8.0)), &[]);
    let (code, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: the rear wheels never reach the road feature")
            && err.contains("the rear wheels 7.000 m"),
        "{err}"
    );
    let dir = dir_with(&scenario("1.0e5", "1000.0", &road(6.0)), &[]);
    let (_, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert!(!err.contains("never reach"), "{err}");
}

/// A 5 m profile starting at road distance 2 m ends at 7 m; at 10 m/s for 1 s the front
/// wheels reach 10 m, passing its end at t = 0.7 s.
#[test]
fn driving_past_the_end_of_a_profile_is_warned_about() {
    let profile = "distance_m,left_m\n0,0\n2.5,0.01\n5,0\n";
    let rest = "[road]\nkind = \"profile\"\nfile = \"p.csv\"\nstart = 2.0\n\
                [run]\nspeed_kmh = 36.0\nduration = 1.0\n";
    let dir = dir_with(&scenario("1.0e5", "1000.0", rest), &[("p.csv", profile)]);
    let (_, warnings) = run_warnings(dir.path());
    the_one_warning(
        &warnings,
        "drive past the end",
        &[
            "sampled road profile",
            "both tracks",
            "road distance 7.000 m",
            "t = 0.700 s",
            "held",
        ],
    );
    // Up to 0.5 s the wheels stay on it (front at 5 m).
    let short = rest.replace("duration = 1.0", "duration = 0.5");
    let dir = dir_with(&scenario("1.0e5", "1000.0", &short), &[("p.csv", profile)]);
    let (_, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert!(!err.contains("past the end"), "{err}");
}

/// A linear spring tabulated over [-0.05, 0.05] m at 1e5 N/m carries a quarter of the body's
/// weight at d = -MP G / 4 / 1e5 = -0.0981 m: outside its table.
#[test]
fn resting_outside_a_table_is_warned_about_per_corner() {
    let spring = "deflection_m,force_n\n-0.05,-5000\n0.05,5000\n";
    let dir = dir_with(
        &scenario("\"spring.csv\"", "1000.0", FLAT_RUN),
        &[("spring.csv", spring)],
    );
    let d = -MP * G / 4.0 / 1.0e5;
    let (_, warnings) = run_warnings(dir.path());
    for (i, (wheel, axle)) in [
        ("front left", "front"),
        ("rear left", "rear"),
        ("front right", "front"),
        ("rear right", "rear"),
    ]
    .iter()
    .enumerate()
    {
        let want = format!(
            "wheel {} ({wheel}) rests outside its {axle} spring table: deflection {d:.4} m",
            i + 1
        );
        assert!(
            warnings.iter().any(|w| w.contains(&want)),
            "no `{want}` in {warnings:?}"
        );
    }
}

/// Over a 0.2 m bump a spring tabulated over [-0.15, 0.05] m (span 0.2 m) is evaluated beyond
/// its ends; a warning names each axle whose deflection passed an end by more than 10 % of the
/// span (0.02 m), with the farthest deflection, which the summary's extremes also record.
#[test]
fn a_curve_evaluated_far_beyond_its_table_is_warned_about_with_the_farthest_value() {
    let spring = "deflection_m,force_n\n-0.15,-15000\n0.05,5000\n";
    let rest = "[road]\nkind = \"speed_bump\"\nlength = 1.5\nheight = 0.2\n\
                [run]\nspeed_kmh = 20.0\nduration = 2.0\n";
    let dir = dir_with(
        &scenario("\"spring.csv\"", "1000.0", rest),
        &[("spring.csv", spring)],
    );
    let (_, warnings) = run_warnings(dir.path());
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/s/summary.json")).unwrap(),
    )
    .unwrap();
    let (lo, hi, margin) = (-0.15, 0.05, 0.1 * 0.2);
    let mut expected = 0;
    for (axle, wheels) in [("front", ["1", "3"]), ("rear", ["2", "4"])] {
        let min = wheels
            .iter()
            .map(|w| json["wheels"][w]["susp_defl_min"].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        let max = wheels
            .iter()
            .map(|w| json["wheels"][w]["susp_defl_max"].as_f64().unwrap())
            .fold(f64::NEG_INFINITY, f64::max);
        let (below, above) = (lo - min, max - hi);
        let farthest = if below >= above { min } else { max };
        let far = below.max(above) > margin;
        let found: Vec<&String> = warnings
            .iter()
            .filter(|w| w.starts_with(&format!("the {axle} spring was evaluated")))
            .collect();
        if far {
            expected += 1;
            assert_eq!(found.len(), 1, "{axle}: {warnings:?}");
            assert!(
                found[0].contains(&format!("a deflection of {farthest:.3} m")),
                "{axle}: {farthest} in {found:?}"
            );
        } else {
            assert!(found.is_empty(), "{axle}: {found:?}");
        }
    }
    assert!(
        expected > 0,
        "the bump should push a spring off its table: {warnings:?}"
    );
    // The dampers are linear rates: nothing to extrapolate.
    assert!(
        !warnings.iter().any(|w| w.contains("damper was evaluated")),
        "{warnings:?}"
    );
}

/// A 0.1 m hole at 100 km/h (27.78 m/s) with a 1 ms step is passed in
/// 0.1 / (100 / 3.6) / 0.001 = 3.6 steps.
#[test]
fn a_feature_passed_in_fewer_than_ten_steps_is_warned_about() {
    let rest = "[road]\nkind = \"hole\"\nlength = 0.1\ndepth = 0.01\n\
                [run]\nspeed_kmh = 100.0\nduration = 0.5\nstep = 0.001\n";
    let dir = dir_with(&scenario("1.0e5", "1000.0", rest), &[]);
    let (_, warnings) = run_warnings(dir.path());
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("the hole (0.1 m) is passed in 3.6 RK4 steps")),
        "{warnings:?}"
    );
    // With a 0.1 ms step: 36 steps, no warning.
    let fine = rest.replace("step = 0.001", "step = 0.0001");
    let dir = dir_with(&scenario("1.0e5", "1000.0", &fine), &[]);
    let (_, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert!(!err.contains("RK4 steps"), "{err}");
}

/// A bump stop at -0.05 m is engaged at rest (the spring alone would rest at -0.0981 m): the
/// existing warning is listed in summary.json too.
#[test]
fn a_stop_engaged_at_rest_is_listed_in_the_summary() {
    let toml = scenario("1.0e5", "1000.0", FLAT_RUN).replace(
        "[vehicle.rear]",
        "bump_stop = { at = -0.05, force = 1.0e6 }\n[vehicle.rear]",
    );
    let dir = dir_with(&toml, &[]);
    let (err, warnings) = run_warnings(dir.path());
    let want = "the bump stop of wheel 1 (front left) is engaged at rest";
    assert!(warnings.iter().any(|w| w.contains(want)), "{warnings:?}");
    assert!(err.contains(&format!("warning: s: {want}")), "{err}");
}

// 4. `linear_fit`.

/// A spring of 25 kN/m with stops built into its table (500 kN/m below -0.6 m and above
/// 0.05 m) rests at d_s = -MP G / 4 / 25000 = -0.3924 m, inside its 25 kN/m stretch. Its table
/// fit is sum(x F) / sum(x^2) over the rows
/// (-0.8, -115000), (-0.6, -15000), (0.05, 1250), (0.1, 26250):
/// 103687.5 / 1.0125 = 102407 N/m; its tangent at ride height is 25 kN/m. The damper's
/// one-sided slopes at 0 are 1000 and 4000 N s/m (tangent 2500), its table fit
/// (1000 + 1000) / 1.25 = 1600 N s/m.
#[test]
fn linear_fit_ride_height_takes_the_tangents_at_the_static_state() {
    let spring = "deflection_m,force_n\n-0.8,-115000\n-0.6,-15000\n0.05,1250\n0.1,26250\n";
    let damper = "velocity_m_s,force_n\n-1,-1000\n0,0\n0.5,2000\n";
    let d_s = -MP * G / 4.0 / 25_000.0;
    let table_k = 103_687.5 / 1.0125;
    let dir = TempDir::new().unwrap();
    std::fs::write(dir.path().join("spring.csv"), spring).unwrap();
    std::fs::write(dir.path().join("damper.csv"), damper).unwrap();
    let sim = |fit: &str| {
        let toml = scenario(
            "\"spring.csv\"",
            "\"damper.csv\"",
            &format!("[suspension]\nmodel = \"linear\"\n{fit}{FLAT_RUN}"),
        );
        let s = vdyn::Scenario::from_toml(&toml, &dir.path().join("s.toml"), dir.path())
            .expect("valid scenario");
        vdyn::Simulation::prepare(s).expect("prepares")
    };
    let ride = sim("linear_fit = \"ride-height\"\n");
    let table = sim("");
    assert_eq!(
        table.scenario.suspension.linear_fit,
        vdyn::scenario::LinearFit::Table
    );
    for i in 0..4 {
        let s = &ride.model.suspensions()[i];
        let d = ride.reference().static_deflection[i];
        // The tangent line keeps the ride height of the curve.
        assert!((d - d_s).abs() < 1e-9, "wheel {i}: {d} vs {d_s}");
        for q in [d - 0.5, d, d + 0.5] {
            assert!((s.spring.mean_tangent(q) - 25_000.0).abs() < 1e-6);
        }
        assert!((s.damper.mean_tangent(0.3) - 2500.0).abs() < 1e-9);
        let t = &table.model.suspensions()[i];
        assert!((t.spring.mean_tangent(0.0) - table_k).abs() < 1e-6);
        assert!((t.damper.mean_tangent(0.0) - 1600.0).abs() < 1e-9);
        let d = table.reference().static_deflection[i];
        assert!((d + MP * G / 4.0 / table_k).abs() < 1e-9, "{d}");
    }
    // The modes follow the fit: the bounce frequency of the ride-height fit is that of
    // 25 kN/m springs, not of 102 kN/m ones.
    let bounce = |s: &vdyn::Simulation| {
        let lin = s.linearisation().unwrap();
        vdyn::analysis::modes::modes(&lin)
            .into_iter()
            .find(|m| m.name == "bounce")
            .unwrap()
            .natural_frequency_hz
    };
    // Four springs in series with their tyres (5e5 N/m) under the body, unsprung masses aside.
    let series = |k: f64| 1.0 / (1.0 / k + 1.0 / 5.0e5);
    let f = |k: f64| (4.0 * series(k) / MP).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(
        (bounce(&ride) / f(25_000.0) - 1.0).abs() < 0.02,
        "{}",
        bounce(&ride)
    );
    assert!(
        (bounce(&table) / f(table_k) - 1.0).abs() < 0.05,
        "{}",
        bounce(&table)
    );
}

#[test]
fn linear_fit_is_validated() {
    let toml = scenario(
        "1.0e5",
        "1000.0",
        &format!("[suspension]\nlinear_fit = \"tangent\"\n{FLAT_RUN}"),
    );
    let dir = dir_with(&toml, &[]);
    let (code, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("linear_fit") && err.contains("ride-height"),
        "{err}"
    );
}

// 5. `vdyn check` shows each spring's tangent rate at rest.

/// The loaded truck's rear wheels rest at the deflection `check` prints; the rate it prints is
/// the slope of the segment of curves/rear_spring.csv holding it.
#[test]
fn check_shows_the_spring_rate_at_ride_height_per_wheel() {
    let out = vdyn()
        .arg("check")
        .arg(shipped("hole_loaded.toml"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let table: Vec<(f64, f64)> = std::fs::read_to_string(root().join("curves/rear_spring.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let (x, y) = l.split_once(',').unwrap();
            (x.trim().parse().unwrap(), y.trim().parse().unwrap())
        })
        .collect();
    let header = text
        .lines()
        .find(|l| l.contains("deflection (m)"))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(header.contains("spring rate (N/m)"), "{header}");
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("rear left"))
        .unwrap();
    let cells: Vec<&str> = row.split_whitespace().collect();
    let d: f64 = cells[3].parse().unwrap();
    let rate: f64 = cells.last().unwrap().parse().unwrap();
    let seg = table.windows(2).find(|w| w[0].0 < d && d < w[1].0).unwrap();
    let slope = (seg[1].1 - seg[0].1) / (seg[1].0 - seg[0].0);
    assert!((rate - slope).abs() < 0.06, "{rate} vs {slope} at {d}");
}

// 6. Warnings in sweeps, and for CI.

/// The hole_loaded speed sweep of the issue, run in `dir` with `extra` arguments into `-o out`.
const SPEEDS: [&str; 4] = ["sweep", "--set", "run.speed_kmh=0,2,40", "-o"];

fn speed_sweep(dir: &Path, out: &str, extra: &[&str]) -> (i32, String, String) {
    let scenario = shipped("hole_loaded.toml");
    let scenario = scenario.to_str().unwrap();
    vdyn_in(
        dir,
        &[&[SPEEDS[0], scenario], &SPEEDS[1..], &[out], extra].concat(),
    )
}

/// The rows of `sweep.csv` in `dir` as column name -> cell maps.
fn csv_rows(dir: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut r = csv::Reader::from_path(dir.join("sweep.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(String::from))
                .collect()
        })
        .collect()
}

/// The `cases` of `sweep.json` in `dir`.
fn json_cases(dir: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(dir.join("sweep.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["cases"].as_array().unwrap().clone()
}

/// hole_loaded.toml puts the hole at `road.start` on a vehicle of wheelbase cg_to_front +
/// cg_to_rear (its preset's), for `run.duration`: (hole start m, wheelbase m, duration s).
fn hole_geometry() -> (f64, f64, f64) {
    let text = std::fs::read_to_string(shipped("hole_loaded.toml")).unwrap();
    let t: toml::Value = toml::from_str(&text).unwrap();
    let start = t["road"]["start"].as_float().unwrap();
    let duration = t["run"]["duration"].as_float().unwrap();
    let s = common::scenario(&text);
    (start, s.vehicle.wheelbase(), duration)
}

/// At 0 and 2 km/h for 3 s the front wheels travel 0 and 1.667 m, short of the hole at 2 m:
/// those cases carry `feature_not_reached` (value: the distance reached, limit: the hole's
/// start) in sweep.json and sweep.csv. At 40 km/h the rear wheels, a wheelbase behind, travel
/// 33.3 - 3.9 m, past the whole 1 m hole: no such warning (the paper's dampers are extrapolated
/// there instead). The terminal has one line per kind, with the first case and its speed.
#[test]
fn every_sweep_case_keeps_its_warnings_in_sweep_json_and_sweep_csv() {
    let (start, wheelbase, duration) = hole_geometry();
    let tmp = TempDir::new().unwrap();
    let (code, out, err) = speed_sweep(tmp.path(), "out", &[]);
    assert_eq!(code, 0, "{err}");
    let dir = tmp.path().join("out");
    let (rows, cases) = (csv_rows(&dir), json_cases(&dir));
    assert_eq!((rows.len(), cases.len()), (3, 3));
    for (i, speed_kmh) in [0.0, 2.0, 40.0].into_iter().enumerate() {
        let front = speed_kmh / 3.6 * duration;
        let short = front < start;
        assert_eq!(short, i < 2, "case {i}: front wheels reach {front} m");
        if !short {
            assert!(front - wheelbase > start + 1.0, "case {i}");
        }
        let warnings = cases[i]["warnings"].as_array().unwrap();
        let not_reached: Vec<_> = warnings
            .iter()
            .filter(|w| w["kind"] == "feature_not_reached")
            .collect();
        let row = &rows[i];
        assert_eq!(row["status"], "ok");
        assert_eq!(row["warnings"], warnings.len().to_string(), "case {i}");
        let kinds: Vec<&str> = row["warning_kinds"].split(';').collect();
        if short {
            assert_eq!(not_reached.len(), 1, "case {i}: {warnings:?}");
            let w = not_reached[0];
            assert_eq!(w["element"], "road");
            assert!((w["value"].as_f64().unwrap() - front).abs() < 1e-9, "{w}");
            assert!((w["limit"].as_f64().unwrap() - start).abs() < 1e-12, "{w}");
            assert!(
                w["message"].as_str().unwrap().contains("never reach"),
                "{w}"
            );
            assert!(kinds.contains(&"feature_not_reached"), "{row:?}");
        } else {
            assert!(not_reached.is_empty(), "case {i}: {warnings:?}");
            assert!(!kinds.contains(&"feature_not_reached"), "{row:?}");
            assert!(kinds.contains(&"extrapolation"), "{row:?}");
        }
        // Each kind once, as the kinds of the JSON objects.
        let mut distinct: Vec<&str> = warnings
            .iter()
            .map(|w| w["kind"].as_str().unwrap())
            .collect();
        distinct.dedup();
        assert_eq!(kinds.len(), distinct.len(), "{row:?}");
    }
    // One line per kind on stderr, none on stdout.
    assert!(!out.contains("warning"), "{out}");
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("warning: ")).collect();
    assert_eq!(lines.len(), 2, "{err}");
    assert!(
        lines[0].starts_with(
            "warning: feature_not_reached in 2 of 3 cases; first case 0 (run.speed_kmh = 0): \
             the wheels never reach the road feature"
        ),
        "{err}"
    );
    assert!(
        lines[1].starts_with(
            "warning: extrapolation in 1 of 3 cases; first case 2 (run.speed_kmh = 40): the \
             front damper"
        ),
        "{err}"
    );
}

/// Shards merged give the whole sweep's files, warnings included; so does a sweep resumed from
/// a file that lacks its last case. A file written before cases had warnings still merges,
/// with a count of 0 and no kinds.
#[test]
fn merged_shards_and_resumed_sweeps_keep_the_warnings() {
    let tmp = TempDir::new().unwrap();
    let p = tmp.path();
    assert_eq!(speed_sweep(p, "whole", &["-q"]).0, 0);
    for k in ["0/2", "1/2"] {
        assert_eq!(speed_sweep(p, "shards", &["-q", "--shard", k]).0, 0);
    }
    let (code, out, err) = vdyn_in(p, &["merge", "shards", "-o", "merged"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("merged 3 cases"), "{out}");
    assert!(
        err.contains("warning: feature_not_reached in 2 of 3 cases; first case 0"),
        "{err}"
    );
    let whole = |name: &str| std::fs::read_to_string(p.join("whole").join(name)).unwrap();
    for name in ["sweep.csv", "sweep.json"] {
        assert_eq!(
            std::fs::read_to_string(p.join("merged").join(name)).unwrap(),
            whole(name),
            "{name}"
        );
    }
    let rows = csv_rows(&p.join("merged"));
    assert_eq!(rows[1]["warning_kinds"], "feature_not_reached");

    // Interrupted before case 2: resumed, cases 0 and 1 come from the file with their warnings.
    let json = whole("sweep.json");
    let lines: Vec<&str> = json.lines().collect();
    assert_eq!(lines.len(), 5, "{json}");
    let interrupted = format!(
        "{}\n{}\n{}\n],\"complete\":false,\"missing\":[2]}}\n",
        lines[0],
        lines[1],
        lines[2].strip_suffix(',').unwrap()
    );
    std::fs::create_dir(p.join("resumed")).unwrap();
    std::fs::write(p.join("resumed/sweep.json"), interrupted).unwrap();
    let (code, _, err) = speed_sweep(p, "resumed", &["-q", "--resume"]);
    assert_eq!(code, 0, "{err}");
    for name in ["sweep.csv", "sweep.json"] {
        assert_eq!(
            std::fs::read_to_string(p.join("resumed").join(name)).unwrap(),
            whole(name),
            "{name}"
        );
    }

    // A file of an older vdyn, whose cases have no `warnings`.
    let old: String = json
        .lines()
        .map(
            |l| match (l.find(",\"warnings\":["), l.find("],\"dofs\"")) {
                (Some(a), Some(b)) => format!("{}{}\n", &l[..a], &l[b + 1..]),
                _ => format!("{l}\n"),
            },
        )
        .collect();
    assert!(!old.contains("\"warnings\""), "{old}");
    std::fs::create_dir(p.join("old")).unwrap();
    std::fs::write(p.join("old/sweep.json"), old).unwrap();
    let (code, _, err) = vdyn_in(p, &["merge", "old/sweep.json", "-o", "remerged"]);
    assert_eq!(code, 0, "{err}");
    let rows = csv_rows(&p.join("remerged"));
    assert_eq!(rows.len(), 3, "the three cases of the old file");
    for row in rows {
        assert_eq!(
            (row["warnings"].as_str(), row["warning_kinds"].as_str()),
            ("0", "")
        );
    }
    assert!(!err.contains("warning"), "{err}");
}

/// `--deny-warnings`: with warnings, the outputs are written as usual and the command exits 1
/// with one line of how many warnings of which kinds; without any, it exits 0.
#[test]
fn deny_warnings_exits_1_after_writing_the_outputs() {
    let tmp = TempDir::new().unwrap();
    let p = tmp.path();
    // A sweep: 2 feature_not_reached (cases 0, 1) and the extrapolations of case 2.
    let (code, _, err) = speed_sweep(p, "sw", &["-q", "--deny-warnings"]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(csv_rows(&p.join("sw")).len(), 3);
    assert_eq!(json_cases(&p.join("sw")).len(), 3);
    let extrapolations = json_cases(&p.join("sw"))[2]["warnings"]
        .as_array()
        .unwrap()
        .len();
    let line = format!(
        "error: --deny-warnings: {} warnings (2 feature_not_reached, {extrapolations} \
         extrapolation) in 3 of 3 cases",
        2 + extrapolations
    );
    assert_eq!(err.trim_end(), line, "{err}");
    // Merging its shards, likewise.
    for k in ["0/2", "1/2"] {
        assert_eq!(speed_sweep(p, "shards", &["-q", "--shard", k]).0, 0);
    }
    let (code, _, err) = vdyn_in(p, &["merge", "-q", "shards", "-o", "m", "--deny-warnings"]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(err.trim_end(), line, "{err}");
    assert_eq!(csv_rows(&p.join("m")).len(), 3);
    assert_eq!(vdyn_in(p, &["merge", "-q", "shards", "-o", "m"]).0, 0);
    // A run.
    let hole = shipped("hole_loaded.toml");
    let (code, _, err) = vdyn_in(
        p,
        &[
            "run",
            "-q",
            "--deny-warnings",
            hole.to_str().unwrap(),
            "-o",
            "r",
        ],
    );
    assert_eq!(code, 1, "{err}");
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(p.join("r/hole_loaded/summary.json")).unwrap(),
    )
    .unwrap();
    let n = summary["warnings"].as_array().unwrap().len();
    assert!(n > 0);
    assert_eq!(
        err.trim_end(),
        format!("error: --deny-warnings: {n} warnings ({n} extrapolation) in 1 of 1 scenario")
    );
    assert!(p.join("r/hole_loaded/history.csv").is_file());
    // Nothing to warn about: exit 0, for a run and a sweep.
    let clean = shipped("cobblestone_loaded_linear.toml");
    let clean = clean.to_str().unwrap();
    let (code, _, err) = vdyn_in(p, &["run", "--deny-warnings", clean, "-o", "c"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let (code, _, err) = vdyn_in(
        p,
        &[
            "sweep",
            clean,
            "--set",
            "run.speed_kmh=25,30",
            "-q",
            "--deny-warnings",
            "-o",
            "cs",
        ],
    );
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(csv_rows(&p.join("cs")).iter().all(|r| r["warnings"] == "0"));
}

/// `vdyn run` and `vdyn check` print each warning once, on stderr only; `-q` silences them on
/// the terminal (run, check, sweep), and they stay in the files.
#[test]
fn warnings_are_printed_once_on_stderr_and_q_silences_them() {
    let tmp = TempDir::new().unwrap();
    let p = tmp.path();
    let hole = shipped("hole_loaded.toml");
    let hole = hole.to_str().unwrap();
    let (code, out, err) = vdyn_in(p, &["run", hole, "-o", "r"]);
    assert_eq!(code, 0, "{err}");
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(p.join("r/hole_loaded/summary.json")).unwrap(),
    )
    .unwrap();
    let messages: Vec<&str> = summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["message"].as_str().unwrap())
        .collect();
    assert!(!messages.is_empty());
    for m in &messages {
        assert_eq!(err.matches(m).count(), 1, "{m}: {err}");
        assert!(!out.contains(m), "{out}");
    }
    assert_eq!(err.lines().count(), messages.len(), "{err}");
    let (code, out, err) = vdyn_in(p, &["run", "-q", hole, "-o", "r"]);
    assert_eq!((code, out.as_str(), err.as_str()), (0, "", ""));
    let again: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(p.join("r/hole_loaded/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(again["warnings"], summary["warnings"]);

    // check: the warnings known before the run (the 2 km/h case: the hole is not reached).
    let slow = std::fs::read_to_string(hole)
        .unwrap()
        .replace("speed_kmh = 40.0", "speed_kmh = 2.0");
    std::fs::write(p.join("slow.toml"), slow).unwrap();
    let (code, out, err) = vdyn_in(p, &["check", "slow.toml"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(err.matches("never reach").count(), 1, "{err}");
    assert!(err.starts_with("warning: the wheels never reach"), "{err}");
    assert!(!out.contains("never reach"), "{out}");
    let (code, out, err) = vdyn_in(p, &["check", "-q", "slow.toml"]);
    assert_eq!((code, out.as_str(), err.as_str()), (0, "", ""));

    // sweep -q: no warning lines; the files have them.
    let (code, out, err) = speed_sweep(p, "sw", &["-q"]);
    assert_eq!((code, out.as_str(), err.as_str()), (0, "", ""));
    assert_eq!(
        csv_rows(&p.join("sw"))[0]["warning_kinds"],
        "feature_not_reached"
    );
}

/// docs/outputs.md lists every warning kind (as a table row) and the sweep.csv columns and the
/// flag of this section.
#[test]
fn the_outputs_doc_lists_every_warning_kind_and_the_sweep_columns() {
    let doc = common::read(&root().join("docs/outputs.md"));
    for kind in vdyn::metrics::WarningKind::ALL {
        assert!(
            doc.contains(&format!("| `{}` |", kind.name())),
            "docs/outputs.md has no row for the warning kind `{kind}`"
        );
    }
    for name in [
        vdyn::sweep::WARNINGS_COLUMN,
        vdyn::sweep::WARNING_KINDS_COLUMN,
    ] {
        assert!(doc.contains(&format!("| `{name}` |")), "no column `{name}`");
    }
    assert!(doc.contains("--deny-warnings"));
}

// 6. Static equilibria no vehicle rests in are refused; what looks physically wrong is warned
//    about (kind `implausible`).

/// Unsprung mass of each wheel of the test vehicle, kg; tyre stiffness, N/m.
const MU: f64 = 40.0;
const KT: f64 = 5.0e5;
/// Each tyre's load at rest, N: a quarter of the body's weight and its wheel's.
const W: f64 = (MP / 4.0 + MU) * G;

/// The test vehicle with `from` replaced by `to` on the front axle only.
fn front_only(damper: &str, from: &str, to: &str, rest: &str) -> String {
    scenario("1.0e5", damper, rest).replacen(from, to, 1)
}

/// `vdyn run s.toml` in `dir`: the `warnings` objects of its summary.json of kind
/// `implausible`.
fn implausible_warnings(dir: &Path) -> Vec<serde_json::Value> {
    let (code, _, err) = vdyn_in(dir, &["run", "-q", "s.toml", "-o", "out"]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/s/summary.json")).unwrap())
            .unwrap();
    json["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|w| w["kind"] == "implausible")
        .cloned()
        .collect()
}

/// The one implausible warning whose `element` is `element`.
fn the_implausible(warnings: &[serde_json::Value], element: &str) -> serde_json::Value {
    let found: Vec<_> = warnings
        .iter()
        .filter(|w| w["element"] == element)
        .collect();
    assert_eq!(found.len(), 1, "`{element}` in {warnings:?}");
    found[0].clone()
}

/// The issue's example: the loaded truck's front tyres given in kN/m (200 for 2e5 N/m). Its
/// front axle carries, by statics of the two-axle body, m_p g a2 / (a1 + a2) / 2 per wheel
/// plus its own wheel's weight: 9700 g 1.287 / 3.9 / 2 + 30 g = 15995.2 N, which compresses a
/// 200 N/m tyre by 79.976 m, far beyond half its 0.38 m radius.
#[test]
fn a_tyre_stiffness_in_kn_per_m_is_refused_naming_the_key_and_the_unit() {
    let text = std::fs::read_to_string(shipped("hole_loaded.toml"))
        .unwrap()
        .replace("[vehicle]\n", "[vehicle]\nfront.tire_stiffness = 200.0\n");
    let dir = dir_with(&text, &[]);
    let load = 9700.0 * G * 1.287 / 3.9 / 2.0 + 30.0 * G;
    let compressed = format!("compressed {:.3} m", load / 200.0);
    for args in [
        &["check", "s.toml"][..],
        &["run", "s.toml", "-o", "out"],
        &["modes", "s.toml"],
        &["sweep", "s.toml", "--stiffness", "1", "-o", "out"],
    ] {
        refused(
            dir.path(),
            args,
            &[
                "s.toml",
                "`vehicle.front.tire_stiffness`",
                "is 200 N/m",
                "the tyre of wheel 1 (front left) carries",
                &compressed,
                "more than 0.19 m",
                "tire_radius` = 0.38 m",
                "kN/m",
            ],
        );
    }
    assert!(!dir.path().join("out").exists());
}

/// Without a `tire_radius` a tyre may be compressed 0.15 m at rest: the front tyres of the test
/// vehicle carry W = 10202.4 N each, so W / 0.16 N/m is refused and W / 0.14 N/m is not.
#[test]
fn a_tyre_compressed_beyond_the_limit_without_a_radius_is_refused() {
    let tyre = |c: f64| {
        front_only(
            "4000.0",
            "tire_stiffness = 5.0e5",
            &format!("tire_stiffness = {}", W / c),
            FLAT_RUN,
        )
    };
    let dir = dir_with(&tyre(0.16), &[]);
    refused(
        dir.path(),
        &["check", "s.toml"],
        &[
            "`vehicle.front.tire_stiffness`",
            "compressed 0.160 m, more than 0.15 m",
            "where no `tire_radius` is given",
        ],
    );
    let dir = dir_with(&tyre(0.14), &[]);
    let (code, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert_eq!(code, 0, "{err}");
}

/// Front springs of 1e4 N/m (1e5 meant) under equal axle loads F = MP g / 4 = 9810 N: the front
/// corners sink F (1 / 1e4 - 1 / 1e5) = 0.8829 m more than the rear ones (the tyres sink alike),
/// a pitch of 0.8829 / 3 = 0.2943 rad over the 3 m wheelbase, beyond 0.2 rad. With 2e4 N/m it
/// is 0.1308 rad, and the scenario is accepted.
#[test]
fn a_static_pitch_beyond_the_limit_is_refused_naming_the_softest_spring() {
    let pitch = |kf: f64| MP * G / 4.0 * (1.0 / kf - 1.0 / 1.0e5) / 3.0;
    let spring = |kf: f64| {
        front_only(
            "4000.0",
            "spring = 1.0e5",
            &format!("spring = {kf:e}"),
            FLAT_RUN,
        )
    };
    let dir = dir_with(&spring(1.0e4), &[]);
    let err = refused(
        dir.path(),
        &["run", "s.toml", "-o", "out"],
        &[
            "`vehicle.front.spring`",
            "pitches the body by",
            "beyond the 0.2 rad",
            "is 10000 N/m",
            "kN/m",
        ],
    );
    let angle = format!("{:.3} rad", pitch(1.0e4));
    assert!(err.contains(&angle), "no `{angle}` in: {err}");
    assert!(!dir.path().join("out").exists());
    assert!((pitch(2.0e4) - 0.1308).abs() < 1e-4);
    let dir = dir_with(&spring(2.0e4), &[]);
    let (code, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert_eq!(code, 0, "{err}");
}

/// The front left wheel on a block of height h at t = 0 warps the body on its four corners of
/// stiffness k = 1 / (1 / 1e5 + 1 / 5e5) = 83333 N/m: the diagonal wheels (rear left, front
/// right) lose k h / 4 of their load W. They carry none from h = 4 W / k = 0.4897 m: 0.50 m is
/// refused (naming the road), 0.48 m is not.
#[test]
fn a_wheel_that_carries_no_load_at_rest_is_refused() {
    let k = 1.0 / (1.0 / 1.0e5 + 1.0 / KT);
    assert!((4.0 * W / k - 0.4897).abs() < 1e-4);
    let block = |h: f64| {
        let profile =
            format!("distance_m,left_m,right_m\n0,0,0\n0.5,0,0\n1,{h},0\n1.5,{h},0\n2,0,0\n");
        let rest = "[road]\nkind = \"profile\"\nfile = \"p.csv\"\nstart = -1.0\n\
                    [run]\nspeed_kmh = 0.0\nduration = 0.1\n";
        dir_with(&scenario("1.0e5", "4000.0", rest), &[("p.csv", &profile)])
    };
    let dir = block(0.50);
    refused(
        dir.path(),
        &["check", "s.toml"],
        &[
            "`road.start`",
            "wheel 2 (rear left) carries no load",
            "lifted off the road",
            "wheel 1 (front left) at 0.5 m",
        ],
    );
    let dir = block(0.48);
    let (code, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert_eq!(code, 0, "{err}");
}

/// Bounce and in-phase wheel hop of the test vehicle (both axles alike, centre of mass in the
/// middle) are the two modes of the body on four corners: body MP on springs 4 ks, wheels 4 MU
/// on tyres 4 KT. Their natural frequencies (Hz), from det(K - w^2 M) = 0.
fn two_mass_frequencies(ks: f64, kt: f64) -> (f64, f64) {
    let (m1, m2) = (MP, 4.0 * MU);
    let (k1, k2) = (4.0 * ks, 4.0 * kt);
    let a = m1 * m2;
    let b = -(m1 * (k1 + k2) + m2 * k1);
    let c = k1 * k2;
    let root = (b * b - 4.0 * a * c).sqrt();
    let hz = |w2: f64| w2.sqrt() / (2.0 * std::f64::consts::PI);
    (hz((-b - root) / (2.0 * a)), hz((-b + root) / (2.0 * a)))
}

/// Springs of 2e3 N/m (2e6 meant) put the bounce at 0.22 Hz, below the 0.5 Hz of body modes;
/// tyres of 5e7 N/m put the wheel hop at 178 Hz, above 60 Hz (the in-phase one exactly). The warnings give the
/// frequencies of the two-mass model, the range, and the bound crossed as `limit`.
#[test]
fn mode_frequencies_out_of_their_ranges_are_implausible() {
    let soft = scenario("2.0e3", "1000.0", FLAT_RUN);
    let dir = dir_with(&soft, &[]);
    let (bounce, _) = two_mass_frequencies(2.0e3, KT);
    let w = the_implausible(&implausible_warnings(dir.path()), "bounce frequency");
    let value = w["value"].as_f64().unwrap();
    assert!((value / bounce - 1.0).abs() < 1e-6, "{value} vs {bounce}");
    assert_eq!(w["limit"], 0.5);
    let message = w["message"].as_str().unwrap();
    assert!(
        message.contains(&format!("{bounce:.3} Hz")) && message.contains("0.5 to 4 Hz"),
        "{message}"
    );
    let (_, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert!(
        err.contains("warning: the bounce mode's natural frequency"),
        "{err}"
    );

    let stiff = scenario("1.0e5", "4000.0", FLAT_RUN).replace("5.0e5", "5.0e7");
    let dir = dir_with(&stiff, &[]);
    let (_, hop) = two_mass_frequencies(1.0e5, 5.0e7);
    let warnings = implausible_warnings(dir.path());
    // All four wheel modes (hop, tramp, warp) are near 178 Hz (the body barely couples them):
    // one warning each.
    let body = ["bounce ", "pitch ", "roll "];
    let hops: Vec<_> = warnings
        .iter()
        .filter(|w| {
            let element = w["element"].as_str().unwrap();
            element.ends_with(" frequency") && !body.iter().any(|b| element.starts_with(b))
        })
        .collect();
    assert_eq!(hops.len(), 4, "{warnings:?}");
    for w in &hops {
        assert_eq!(w["limit"], 60.0);
        assert!(w["message"]
            .as_str()
            .unwrap()
            .contains("3 to 60 Hz of wheel hop"));
    }
    let nearest = hops
        .iter()
        .map(|w| (w["value"].as_f64().unwrap() / hop - 1.0).abs())
        .fold(f64::INFINITY, f64::min);
    assert!(nearest < 1e-9, "{hop} Hz in {hops:?}");
}

/// The damping ratio of the bounce mode is that of the complex eigenvalue pair of the two-mass
/// model's state matrix with dampers 4 c between body and wheels: -Re / |lambda|. With 1000 N s/m
/// dampers it is below 0.05; with 2e5 N s/m far above 1.5.
#[test]
fn body_mode_damping_out_of_its_range_is_implausible() {
    let zeta = |c: f64| {
        let (m1, m2, k1, k2, c1) = (MP, 4.0 * MU, 4.0e5, 4.0 * KT, 4.0 * c);
        #[rustfmt::skip]
        let a = nalgebra::Matrix4::new(
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            -k1 / m1, k1 / m1, -c1 / m1, c1 / m1,
            k1 / m2, -(k1 + k2) / m2, c1 / m2, -c1 / m2,
        );
        let low = a
            .complex_eigenvalues()
            .iter()
            .copied()
            .min_by(|x, y| x.norm().total_cmp(&y.norm()))
            .unwrap();
        -low.re / low.norm()
    };
    let z = zeta(1000.0);
    assert!(z < 0.05, "{z}");
    let dir = dir_with(&scenario("1.0e5", "1000.0", FLAT_RUN), &[]);
    let w = the_implausible(&implausible_warnings(dir.path()), "bounce damping ratio");
    let value = w["value"].as_f64().unwrap();
    assert!((value / z - 1.0).abs() < 1e-6, "{value} vs {z}");
    assert_eq!(w["limit"], 0.05);
    assert!(w["message"]
        .as_str()
        .unwrap()
        .contains(&format!("is {z:.3}, outside the 0.05 to 1.5")));
    let dir = dir_with(&scenario("1.0e5", "2.0e5", FLAT_RUN), &[]);
    let w = the_implausible(&implausible_warnings(dir.path()), "bounce damping ratio");
    assert!(w["value"].as_f64().unwrap() > 1.5, "{w}");
    assert_eq!(w["limit"], 1.5);
}

/// 0.1 s sampled every 10 ms is 11 rows (t = 0 included); 0.099 s every 1 ms is 100, 0.098 s
/// 99. Fewer than 100 are warned about, with the count and the bound.
#[test]
fn a_history_of_fewer_than_100_rows_is_implausible() {
    let rows = |duration: &str, output_step: &str| {
        let rest = FLAT_RUN.replace("duration = 0.1", &format!("duration = {duration}"))
            + &format!("output_step = {output_step}\n");
        let dir = dir_with(&scenario("1.0e5", "4000.0", &rest), &[]);
        implausible_warnings(dir.path())
    };
    let w = the_implausible(&rows("0.1", "0.01"), "history rows");
    assert_eq!(
        (w["value"].clone(), w["limit"].clone()),
        (11.0.into(), 100.0.into())
    );
    assert!(w["message"]
        .as_str()
        .unwrap()
        .contains("gives 11 history rows"));
    let w = the_implausible(&rows("0.098", "0.001"), "history rows");
    assert_eq!(w["value"], 99.0);
    assert!(rows("0.099", "0.001").is_empty());
}

/// With the exact (sin/cos) kinematics the model is 2 pi periodic in pitch and roll; Newton's
/// method may land whole turns away from the pose (the loaded truck on a road 0.025 m lower on
/// the left at t = 0: a roll of 1017.864 rad, 162 turns and -0.0118 rad). The equilibrium is
/// the same pose by its angles nearest zero, which small-angle kinematics give to within the
/// square of the angles (1e-4 rad), and it is accepted as the small roll it is.
#[test]
fn exact_kinematics_rest_at_the_angles_nearest_zero() {
    let profile = "distance_m,left_m,right_m\n0,-0.02,0.005\n10,-0.02,0.005\n";
    let toml = |kinematics: &str| {
        format!(
            "[vehicle]\npreset = \"light-truck-loaded\"\n[suspension]\nkinematics = \
             \"{kinematics}\"\n[road]\nkind = \"profile\"\nfile = \"road.csv\"\nside = \"left\"\n\
             [run]\nspeed_kmh = 30.0\nduration = 0.1\n"
        )
    };
    let dir = dir_with(&toml("exact"), &[("road.csv", profile)]);
    let prepare = |text: &str| {
        let s = vdyn::Scenario::from_toml(text, &dir.path().join("s.toml"), dir.path()).unwrap();
        vdyn::Simulation::prepare(s).unwrap().equilibrium
    };
    let (exact, small) = (prepare(&toml("exact")), prepare(&toml("small-angle")));
    for dof in [5, 6] {
        assert!(small[dof].abs() < 0.05, "{small:?}");
        assert!(
            (exact[dof] - small[dof]).abs() < 1e-4,
            "{exact:?} vs {small:?}"
        );
    }
    let (code, _, err) = vdyn_in(dir.path(), &["check", "s.toml"]);
    assert_eq!(code, 0, "{err}");
}
