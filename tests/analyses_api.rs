//! The analyses in memory (`vdyn::check`, `modes`, `frf`, `spectral`, `road`, `comfort`) give
//! the files their commands write, byte for byte, and the commands' errors.

use crate::common::{read, shipped, vdyn};
use vdyn::comfort::Axis;
use vdyn::{FrfOptions, Scenario, SpectralOptions};

fn scenario(name: &str) -> Scenario {
    Scenario::from_file(&shipped(&format!("{name}.toml"))).unwrap()
}

fn path(name: &str) -> String {
    shipped(&format!("{name}.toml"))
        .to_str()
        .unwrap()
        .to_string()
}

#[test]
fn modes_in_memory_are_the_json_of_vdyn_modes() {
    let tmp = tempfile::TempDir::new().unwrap();
    for name in ["hole_loaded", "cobblestone_loaded_nonlinear"] {
        let json = tmp.path().join(format!("{name}.json"));
        vdyn()
            .args(["modes", &path(name), "--json"])
            .arg(&json)
            .assert()
            .success();
        let out = vdyn::modes(&scenario(name)).unwrap();
        assert_eq!(out.json, read(&json), "{name}");
        // Seven modes, each shape's largest component 1.
        assert_eq!(out.report.modes.len(), 7);
        for m in &out.report.modes {
            let top = m.shape.iter().fold(0.0f64, |a, s| a.max(s.abs()));
            assert!((top - 1.0).abs() < 1e-12, "{name}: {}", m.name);
        }
    }
}

#[test]
fn frf_in_memory_is_the_csv_of_vdyn_frf() {
    let tmp = tempfile::TempDir::new().unwrap();
    let cases: [(&[&str], FrfOptions); 2] = [
        (&[], FrfOptions::default()),
        (
            &[
                "--input", "wheel3", "--fmin", "0.5", "--fmax", "30", "--points", "200",
            ],
            FrfOptions {
                input: "wheel3".into(),
                fmin: 0.5,
                fmax: 30.0,
                points: 200,
                ..FrfOptions::default()
            },
        ),
    ];
    for (k, (flags, options)) in cases.iter().enumerate() {
        let dir = tmp.path().join(k.to_string());
        vdyn()
            .args(["frf", &path("hole_loaded"), "-o"])
            .arg(&dir)
            .args(*flags)
            .assert()
            .success();
        let out = vdyn::frf(&scenario("hole_loaded"), options).unwrap();
        assert_eq!(out.csv, read(&dir.join("hole_loaded/frf.csv")), "case {k}");
        assert_eq!(out.f_hz.len(), options.points);
    }
}

#[test]
fn spectral_in_memory_is_the_files_of_vdyn_spectral() {
    let tmp = tempfile::TempDir::new().unwrap();
    let name = "iso8608_class_c_loaded";
    vdyn()
        .args(["spectral", &path(name), "--points", "300", "-o"])
        .arg(tmp.path())
        .assert()
        .success();
    let out = vdyn::spectral(&scenario(name), &SpectralOptions { points: 300 }).unwrap();
    let dir = tmp.path().join(name);
    assert_eq!(out.json, read(&dir.join("spectral.json")));
    assert_eq!(out.csv, read(&dir.join("spectral_psd.csv")));
    assert!(out
        .notes
        .iter()
        .any(|n| n.contains("statistical linearisation")));
}

#[test]
fn road_in_memory_is_the_files_of_vdyn_road() {
    let tmp = tempfile::TempDir::new().unwrap();
    for name in ["iso8608_class_c_loaded", "hole_loaded"] {
        vdyn()
            .args(["road", &path(name), "-o"])
            .arg(tmp.path())
            .assert()
            .success();
        let out = vdyn::road(&scenario(name)).unwrap();
        let dir = tmp.path().join(name);
        assert_eq!(out.json, read(&dir.join("road.json")), "{name}");
        assert_eq!(out.csv, read(&dir.join("road.csv")), "{name}");
        assert_eq!(out.report.not_random.is_none(), name.starts_with("iso"));
    }
}

/// A column of a history evaluated in memory gives the `--json` of `vdyn comfort` on the file,
/// and `comfort_file` the same.
#[test]
fn comfort_of_samples_is_the_json_of_vdyn_comfort() {
    let tmp = tempfile::TempDir::new().unwrap();
    let name = "iso8608_class_c_loaded";
    vdyn()
        .args(["run", &path(name), "-q", "--set", "road.length=60", "-o"])
        .arg(tmp.path())
        .assert()
        .success();
    let history = tmp.path().join(name).join("history.csv");
    let json = tmp.path().join("z.json");
    vdyn()
        .args([
            "comfort",
            history.to_str().unwrap(),
            "--column",
            "a_driver_z",
            "--json",
        ])
        .arg(&json)
        .assert()
        .success();
    let text = read(&history);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (jt, jz) = (
        header.iter().position(|h| *h == "t").unwrap(),
        header.iter().position(|h| *h == "a_driver_z").unwrap(),
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let z: Vec<f64> = rows.iter().map(|r| r[jz]).collect();
    let rate = 1.0 / (rows[1][jt] - rows[0][jt]);
    let out = vdyn::comfort(&z, rate, Axis::Z).unwrap();
    assert_eq!(out.json, read(&json));
    let file = vdyn::comfort_file(&vdyn::comfort::CsvSignal {
        path: history,
        column: "a_driver_z".into(),
        time_column: "t".into(),
        axis: Axis::Z,
        rate_hz: None,
    })
    .unwrap();
    assert_eq!(file.json, out.json);
    assert_eq!(file.point, out.point);
}

/// A 2 Hz sine sampled at 500 Hz is raised to 1000 Hz as a file would be: the same values as
/// the sine sampled at 1000 Hz, within the interpolation's error.
#[test]
fn comfort_raises_a_low_rate_to_the_minimum() {
    let sine = |rate: f64| -> Vec<f64> {
        (0..=(4.0 * rate) as usize)
            .map(|k| (2.0 * std::f64::consts::PI * 2.0 * k as f64 / rate).sin())
            .collect()
    };
    let low = vdyn::comfort(&sine(500.0), 500.0, Axis::Z).unwrap();
    let high = vdyn::comfort(&sine(1000.0), 1000.0, Axis::Z).unwrap();
    assert_eq!(low.resampling, vdyn::comfort::Resampling::RaisedToMinimum);
    assert_eq!(low.rate_hz, 1000.0);
    assert!((low.metrics.aw / high.metrics.aw - 1.0).abs() < 1e-3);
    let short = vdyn::comfort(&sine(1000.0)[..900], 1000.0, Axis::Z).unwrap_err();
    assert!(
        short.is_input() && short.to_string().contains("at least 1 s"),
        "{short}"
    );
    let nan = vdyn::comfort(&[f64::NAN; 2000], 1000.0, Axis::Z).unwrap_err();
    assert!(
        nan.is_input() && nan.to_string().contains("sample 0"),
        "{nan}"
    );
}

/// `check` holds the numbers `vdyn check` prints: the static equilibrium and the stability.
#[test]
fn check_in_memory_has_the_numbers_vdyn_check_prints() {
    let out = vdyn::check(&scenario("hole_loaded")).unwrap();
    let done = vdyn()
        .args(["check", &path("hole_loaded")])
        .output()
        .unwrap();
    let stdout = String::from_utf8(done.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    let k = lines
        .iter()
        .position(|l| *l == "static equilibrium (m, rad):")
        .unwrap();
    for (j, q) in out.report.equilibrium.iter().enumerate() {
        let want = format!("{} {q:.6}", out.report.dofs[j]);
        assert_eq!(
            lines[k + 1 + j]
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" "),
            want
        );
    }
    let st = out.report.stability.as_ref().unwrap();
    assert!(stdout.contains(&format!("RK4 step limit {:.3e} s", st.step_limit_s)));
    assert_eq!(out.report.wheels.len(), 4);
    // The loads at rest carry the weight: sum = total mass x g.
    let v = &out.scenario.vehicle;
    let weight = (v.sprung_mass + 2.0 * (v.front.unsprung_mass + v.rear.unsprung_mass)) * v.gravity;
    let loads: f64 = out.report.wheels.iter().map(|w| w.load_n).sum();
    assert!((loads / weight - 1.0).abs() < 1e-9, "{loads} vs {weight}");
}

#[test]
fn bad_options_are_input_errors_with_the_commands_messages() {
    let sc = scenario("hole_loaded");
    let points = vdyn::frf(
        &sc,
        &FrfOptions {
            points: 1,
            ..FrfOptions::default()
        },
    )
    .unwrap_err();
    assert!(points.is_input());
    assert_eq!(points.to_string(), "--points 1: expected 2 .. 1000000");
    let input = vdyn::frf(
        &sc,
        &FrfOptions {
            input: "wheel5".into(),
            ..FrfOptions::default()
        },
    )
    .unwrap_err();
    assert!(input.is_input() && input.to_string().contains("wheel1 .. wheel4"));
    let spectral = vdyn::spectral(&sc, &SpectralOptions::default()).unwrap_err();
    assert!(spectral.is_input() && spectral.to_string().contains("iso8608"));
    let zero = SpectralOptions { points: 0 }.check().unwrap_err();
    assert!(zero.is_input());
}
