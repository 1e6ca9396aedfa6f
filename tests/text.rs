//! Names and numbers in terminal text and JSON, checked against the rules they follow.

use crate::common;

use common::{read, shipped, vdyn};
use std::path::Path;
use tempfile::TempDir;

/// The modes JSON of `vdyn modes SCENARIO`.
fn modes_json(scenario: &Path) -> serde_json::Value {
    let tmp = TempDir::new().unwrap();
    let json = tmp.path().join("m.json");
    vdyn()
        .arg("modes")
        .arg(scenario)
        .arg("--json")
        .arg(&json)
        .assert()
        .success();
    serde_json::from_str(&read(&json)).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Whether `name` says what `shape` (x1 front left, x2 rear left, x3 front right, x4 rear
/// right, xp, theta1, theta2) and its kinetic energy `share` show: a body mode is named by the
/// body DOF with the largest share (the body holding most of the energy); a wheel mode by its
/// wheel components as fractions of the largest: one axle's two wheels at 0.5 or more and the
/// other axle's at 0.25 or less (hop: the same sign, tramp: opposite signs); all four at 0.5
/// or more with the sign pattern of the name; else a mix.
fn name_fits_shape(name: &str, shape: &[f64], share: &[f64]) -> bool {
    let body: f64 = share[4..7].iter().sum();
    let body_dof = |k: usize| body > 0.5 && (4..7).all(|j| share[k] >= share[j]);
    let big = shape[..4].iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let u: Vec<f64> = shape[..4].iter().map(|x| x / big).collect();
    let large = |i: usize| u[i].abs() >= 0.5;
    let small = |i: usize| u[i].abs() <= 0.25;
    let signs = |p: [f64; 4]| (0..4).all(large) && (0..4).all(|i| u[i] * p[i] * u[0] > 0.0);
    let axle = |on: [usize; 2], off: [usize; 2]| {
        body <= 0.5 && large(on[0]) && large(on[1]) && small(off[0]) && small(off[1])
    };
    let four = |p: [f64; 4]| body <= 0.5 && signs(p);
    let patterns: [[f64; 4]; 4] = [
        [1.0, 1.0, 1.0, 1.0],
        [1.0, -1.0, 1.0, -1.0],
        [1.0, 1.0, -1.0, -1.0],
        [1.0, -1.0, -1.0, 1.0],
    ];
    match name {
        "bounce" => body_dof(4),
        "pitch" => body_dof(5),
        "roll" => body_dof(6),
        "front axle hop (in phase)" => axle([0, 2], [1, 3]) && u[0] * u[2] > 0.0,
        "front axle tramp (anti-phase)" => axle([0, 2], [1, 3]) && u[0] * u[2] < 0.0,
        "rear axle hop (in phase)" => axle([1, 3], [0, 2]) && u[1] * u[3] > 0.0,
        "rear axle tramp (anti-phase)" => axle([1, 3], [0, 2]) && u[1] * u[3] < 0.0,
        "axle hop (both axles in phase)" => four(patterns[0]),
        "axle hop (front against rear)" => four(patterns[1]),
        "axle tramp (both axles in phase)" => four(patterns[2]),
        "warp (diagonal)" => four(patterns[3]),
        mix if mix.starts_with("wheel mix (") => {
            body <= 0.5
                && !axle([0, 2], [1, 3])
                && !axle([1, 3], [0, 2])
                && !patterns.iter().any(|p| signs(*p))
        }
        _ => false,
    }
}

/// Every mode's name checked against its shape; the names, sorted.
fn checked_names(json: &serde_json::Value) -> Vec<String> {
    let mut names = Vec::new();
    for m in json["modes"].as_array().unwrap() {
        let name = m["name"].as_str().unwrap();
        let (shape, share) = (floats(&m["shape"]), floats(&m["energy_share"]));
        assert!(
            name_fits_shape(name, &shape, &share),
            "`{name}` does not fit the shape {shape:?} (energy {share:?})"
        );
        names.push(name.to_string());
    }
    names.sort();
    names
}

/// The paper's truck, loaded and unloaded: each axle's wheels hop together or tramp against
/// each other with the other axle nearly still (its wheels at 0.02 of the largest or less).
#[test]
fn truck_modes_are_named_by_their_shapes() {
    for scenario in ["hole_loaded.toml", "speed_bump_unloaded.toml"] {
        let names = checked_names(&modes_json(&shipped(scenario)));
        let mut want = vec![
            "bounce",
            "front axle hop (in phase)",
            "front axle tramp (anti-phase)",
            "pitch",
            "rear axle hop (in phase)",
            "rear axle tramp (anti-phase)",
            "roll",
        ];
        want.sort();
        assert_eq!(names, want, "{scenario}");
    }
}

/// Four identical corners with the centre of mass midway: the wheels move all four together,
/// front against rear, left against right, or diagonally (warp), never one axle alone. The warp
/// `[1, -1, -1, 1]` moves neither the body's centre nor its pitch or roll, so its frequency is
/// that of an unsprung mass between the spring and the tyre, sqrt((ks + kt) / mu) / (2 pi).
#[test]
fn identical_corners_give_four_wheel_patterns() {
    let (mu, ks, kt): (f64, f64, f64) = (45.0, 30_000.0, 200_000.0);
    let corner = format!(
        "{{ unsprung_mass = {mu}, tire_stiffness = {kt}, tire_damping = 0.0, spring = {ks}, \
         damper = 1500.0 }}"
    );
    let toml = format!(
        "[vehicle]\nsprung_mass = 1600.0\ncg_to_front = 1.5\ncg_to_rear = 1.5\ntrack = 1.6\n\
         roll_inertia = 900.0\npitch_inertia = 2500.0\nfront = {corner}\nrear = {corner}\n\
         [suspension]\nmodel = \"linear\"\n[run]\nspeed_kmh = 0.0\nduration = 1.0\n"
    );
    let tmp = TempDir::new().unwrap();
    let path = tmp.path().join("corners.toml");
    std::fs::write(&path, toml).unwrap();
    let json = modes_json(&path);
    let names = checked_names(&json);
    let mut want = vec![
        "axle hop (both axles in phase)",
        "axle hop (front against rear)",
        "axle tramp (both axles in phase)",
        "bounce",
        "pitch",
        "roll",
        "warp (diagonal)",
    ];
    want.sort();
    assert_eq!(names, want);
    let warp = json["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "warp (diagonal)")
        .unwrap();
    let shape = floats(&warp["shape"]);
    let sign = shape[0].signum();
    for (i, want) in [1.0, -1.0, -1.0, 1.0, 0.0, 0.0, 0.0].iter().enumerate() {
        assert!((shape[i] - sign * want).abs() < 1e-6, "{shape:?}");
    }
    let f = warp["natural_frequency_hz"].as_f64().unwrap();
    let analytic = ((ks + kt) / mu).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((f / analytic - 1.0).abs() < 1e-9, "{f} vs {analytic}");
}

/// Significant digits of a number written in decimals or exponent form (`255.25` 5,
/// `-0.0349446` 6, `1.5e6` 2).
fn significant_digits(token: &str) -> usize {
    let mantissa = token.split(['e', 'E']).next().unwrap_or_default();
    let digits: String = mantissa.chars().filter(|c| c.is_ascii_digit()).collect();
    digits.trim_start_matches('0').len()
}

/// The decimal numbers of `text` (tokens with a `.` or an exponent that read as numbers).
fn decimals(text: &str) -> Vec<String> {
    text.split(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e')))
        .map(|t| t.trim_end_matches('.'))
        .filter(|t| (t.contains('.') || t.contains('e')) && t.parse::<f64>().is_ok())
        .filter(|t| t.chars().any(|c| c.is_ascii_digit()))
        .map(str::to_string)
        .collect()
}

/// `vdyn check` writes a value that is not a short decimal (a scaled inertia, a window end
/// computed from the road, the range of generated elevations) with at most six significant
/// digits: `roll_inertia 255.25`, never `255.25000000000003`.
#[test]
fn check_writes_numbers_with_at_most_six_significant_digits() {
    let tmp = TempDir::new().unwrap();
    let path = tmp.path().join("inertia.toml");
    std::fs::write(
        &path,
        "[vehicle]\npreset = \"light-truck-loaded\"\nroll_inertia = 255.25000000000003\n\
         [run]\nspeed_kmh = 40.0\nduration = 1.0\n",
    )
    .unwrap();
    let out = vdyn().arg("check").arg(&path).assert().success();
    let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    assert!(stdout.contains("roll_inertia   255.25 kg m^2"), "{stdout}");
    assert!(!stdout.contains("255.250000"), "{stdout}");
    for scenario in [
        shipped("iso8608_class_c_loaded.toml"),
        shipped("hole_loaded_realistic.toml"),
        path,
    ] {
        let out = vdyn().arg("check").arg(&scenario).assert().success();
        let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
        let long: Vec<String> = decimals(&stdout)
            .into_iter()
            .filter(|t| significant_digits(t) > 6)
            .collect();
        assert!(
            long.is_empty(),
            "{}: {long:?} in\n{stdout}",
            scenario.display()
        );
    }
    // The generated road's elevations: 17 digits in the file, six in the text.
    let out = vdyn()
        .arg("check")
        .arg(shipped("iso8608_class_c_loaded.toml"))
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    assert!(
        stdout.contains("elevation left [-0.0349446, 0.0429851] m"),
        "{stdout}"
    );
}

/// On a random road every axis of the driver's seat trips the MTVV/aw > 1.5 check of ISO
/// 2631-1 6.3 or not; `vdyn run` says so in one line for the run, naming each seat axis whose
/// ratio (from summary.json's mtvv and aw) is past the limit and no other.
#[test]
fn comfort_notes_take_one_line_per_run() {
    let tmp = TempDir::new().unwrap();
    let out = vdyn()
        .arg("run")
        .arg(shipped("iso8608_class_c_loaded.toml"))
        .arg("-o")
        .arg(tmp.path())
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    let notes: Vec<&str> = stdout
        .lines()
        .filter(|l| l.contains("ISO 2631-1 6.3"))
        .collect();
    assert_eq!(notes.len(), 1, "{stdout}");
    let summary: serde_json::Value = serde_json::from_str(&read(
        &tmp.path().join("iso8608_class_c_loaded/summary.json"),
    ))
    .unwrap();
    let driver = &summary["comfort"]["driver"];
    let mut tripped = 0;
    for axis in ["x", "y", "z", "roll", "pitch"] {
        let m = &driver[axis];
        let ratio = m["mtvv"].as_f64().unwrap() / m["aw"].as_f64().unwrap();
        let named = notes[0].contains(&format!("driver {axis} ("));
        assert_eq!(
            named,
            ratio > 1.5,
            "{axis}: MTVV/aw {ratio} in {}",
            notes[0]
        );
        tripped += usize::from(ratio > 1.5);
    }
    assert!(
        tripped > 0,
        "the shipped random road trips no 6.3 check any more"
    );
    assert_eq!(notes[0].matches("MTVV/aw").count(), 1, "{}", notes[0]);
}

/// `road.json` and the stdout of `vdyn road` of `toml`, written as `r.toml` in `tmp`.
fn road_json(tmp: &Path, toml: &str) -> (serde_json::Value, String) {
    std::fs::write(tmp.join("r.toml"), toml).unwrap();
    let out = vdyn()
        .current_dir(tmp)
        .args(["road", "r.toml", "-o", "out"])
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    let json = serde_json::from_str(&read(&tmp.join("out/r/road.json"))).unwrap();
    (json, stdout)
}

const TRUCK: &str = "[vehicle]\npreset = \"light-truck-loaded\"\n";

/// A flat road, a hole and a profile of 100 m (shorter than three wavelengths of the 0.011
/// cycles/m the ISO 8608 fit starts at, 273 m) have no spectrum: no class, and the text says
/// the road is not a random road. A generated road of either length is classified, and so is
/// its profile of 400 m, with the class of the generated road (the same samples, fitted over
/// the same band: 0.011-2.83 cycles/m, inside n_min = 0.01 and n_max = 3).
#[test]
fn roads_without_a_spectrum_are_not_classified() {
    let run = "[run]\nspeed_kmh = 60.0\nduration = 3.0\n";
    for (road, why) in [
        ("kind = \"flat\"", "flat"),
        ("kind = \"hole\"\nlength = 1.0\ndepth = 0.15", "hole"),
    ] {
        let tmp = TempDir::new().unwrap();
        let (json, stdout) = road_json(tmp.path(), &format!("{TRUCK}[road]\n{road}\n{run}"));
        for side in ["left", "right"] {
            assert!(json[side]["class"].is_null(), "{road}: {json}");
            assert!(json[side]["gd_n0_m3"].is_null(), "{road}: {json}");
        }
        assert!(json["not_random"].as_str().unwrap().contains(why), "{json}");
        assert!(stdout.contains("not a random road"), "{stdout}");
        for class in 'A'..='H' {
            assert!(!stdout.contains(&format!("class {class}")), "{stdout}");
        }
    }
    for (length, classified) in [(100.0, false), (400.0, true)] {
        let tmp = TempDir::new().unwrap();
        let generated = format!(
            "{TRUCK}[road]\nkind = \"iso8608\"\nclass = \"C\"\nn_min = 0.01\nn_max = 3.0\n\
             length = {length}\nseed = 2\n{run}"
        );
        let (json, _) = road_json(tmp.path(), &generated);
        assert!(json["not_random"].is_null(), "{json}");
        let class = json["left"]["class"].as_str().map(str::to_string);
        assert!(class.is_some(), "{json}");
        std::fs::copy(tmp.path().join("out/r/road.csv"), tmp.path().join("p.csv")).unwrap();
        let profile = format!("{TRUCK}[road]\nkind = \"profile\"\nfile = \"p.csv\"\n{run}");
        let (json, stdout) = road_json(tmp.path(), &profile);
        if classified {
            assert!(json["not_random"].is_null(), "{json}");
            assert_eq!(json["left"]["class"].as_str(), class.as_deref(), "{json}");
        } else {
            assert!(json["left"]["class"].is_null(), "{json}");
            assert!(
                json["not_random"].as_str().unwrap().contains("273 m"),
                "{json}"
            );
            assert!(stdout.contains("not a random road"), "{stdout}");
        }
    }
}

/// A 4 Hz sine of amplitude 1 (m/s^2) over 10 s at 1 kHz in a column `name`, the time in
/// column `time`.
fn sine_csv(path: &Path, time: &str, name: &str) {
    let mut text = format!("{time},{name}\n");
    for i in 0..=10_000 {
        let t = i as f64 / 1000.0;
        text += &format!("{t},{}\n", (2.0 * std::f64::consts::PI * 4.0 * t).sin());
    }
    std::fs::write(path, text).unwrap();
}

/// `vdyn comfort` weights a column ending in `_z` by Wk and one ending in `_x` by Wd when no
/// `--axis` is given, and says so; ISO 2631-1 Table 3: Wk(4 Hz) = 0.967, Wd(4 Hz) = 0.512, so
/// aw = W / sqrt(2) for a unit sine.
#[test]
fn comfort_takes_the_axis_from_the_column_name() {
    let tmp = TempDir::new().unwrap();
    for (name, factor, weighting) in [("a_seat_z", 0.967, "Wk"), ("a_seat_x", 0.512, "Wd")] {
        let csv = tmp.path().join(format!("{name}.csv"));
        let json = tmp.path().join(format!("{name}.json"));
        sine_csv(&csv, "t", name);
        let out = vdyn()
            .args(["comfort", "--column", name, "--json"])
            .arg(&json)
            .arg(&csv)
            .assert()
            .success();
        let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        let axis = &name[name.len() - 1..];
        assert!(
            stderr.contains(&format!("axis {axis} ({weighting}) from the column name")),
            "{stderr}"
        );
        let aw = serde_json::from_str::<serde_json::Value>(&read(&json)).unwrap()["aw"]
            .as_f64()
            .unwrap();
        assert!(
            (aw / (factor / std::f64::consts::SQRT_2) - 1.0).abs() < 0.01,
            "{name}: {aw}"
        );
    }
}

/// A column whose name says no axis is refused (exit 2, asking for --axis), not weighted by
/// Wk unasked; nothing is written.
#[test]
fn comfort_asks_for_the_axis_of_a_column_that_does_not_say_it() {
    let tmp = TempDir::new().unwrap();
    let csv = tmp.path().join("s.csv");
    let json = tmp.path().join("s.json");
    sine_csv(&csv, "t", "accel");
    let out = vdyn()
        .args(["comfort", "--column", "accel", "--json"])
        .arg(&json)
        .arg(&csv)
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(
        stderr.contains("--column accel") && stderr.contains("--axis"),
        "{stderr}"
    );
    assert!(!json.exists());
}

/// `--time-column NAME` reads the times from another column: the same signal gives the same
/// aw as with `t`; without it the file is refused naming the missing `t`.
#[test]
fn comfort_reads_the_time_column_it_is_given() {
    let tmp = TempDir::new().unwrap();
    let csv = tmp.path().join("rec.csv");
    let json = tmp.path().join("rec.json");
    sine_csv(&csv, "time_s", "accel");
    vdyn()
        .args(["comfort", "--column", "accel", "--axis", "z"])
        .args(["--time-column", "time_s", "--json"])
        .arg(&json)
        .arg(&csv)
        .assert()
        .success();
    let aw = serde_json::from_str::<serde_json::Value>(&read(&json)).unwrap()["aw"]
        .as_f64()
        .unwrap();
    assert!(
        (aw / (0.967 / std::f64::consts::SQRT_2) - 1.0).abs() < 0.01,
        "{aw}"
    );
    let out = vdyn()
        .args(["comfort", "--column", "accel", "--axis", "z"])
        .arg(&csv)
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(stderr.contains("`t`"), "{stderr}");
}
