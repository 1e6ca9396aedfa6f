//! ISO 2631-1 whole-body vibration: the weightings against the standards' tabulated values,
//! the digital filters' sine gains, the metrics against closed forms, and `vdyn comfort` on
//! written CSV files and on bad input.

use crate::common;

use common::vdyn;
use std::f64::consts::{PI, SQRT_2};
use std::path::Path;
use tempfile::TempDir;
use vdyn::comfort::{
    analog_magnitude, Axis, AxisEvaluator, BasicMethodIndicator, ComfortLabel, MetricsAccumulator,
    PointAxes, PointMetrics, Weighting, WeightingFilter,
};

/// One-third-octave band centre n: 10^(n/10) Hz (ISO 8041-1 Annex B tabulates the weightings
/// at these exact frequencies: n = -3 is "0.501 Hz", n = 15 is "31.6 Hz").
fn band(n: i32) -> f64 {
    10f64.powf(n as f64 / 10.0)
}

/// Wk at the exact band centres, ISO 8041-1:2017 Annex B.
const WK_8041: [(i32, f64); 8] = [
    (-3, 0.4188),
    (0, 0.4825),
    (3, 0.5308),
    (6, 0.9648),
    (8, 1.054),
    (9, 1.037),
    (12, 0.7743),
    (15, 0.4031),
];

/// Wd at the nominal frequencies, ISO 2631-1:1997 Table 3 (factors x 1000 given to three
/// significant figures).
const WD_2631: [(f64, f64); 7] = [
    (0.5, 0.853),
    (1.0, 1.011),
    (2.0, 0.890),
    (4.0, 0.512),
    (8.0, 0.253),
    (16.0, 0.125),
    (31.5, 0.0632),
];

/// We at 1 Hz, ISO 8041-1 Annex B.
const WE_8041: (f64, f64) = (1.0, 0.8798);

/// The reference points of every weighting: (weighting, frequency in Hz, |W|).
fn references() -> Vec<(Weighting, f64, f64)> {
    let mut r: Vec<_> = WK_8041
        .iter()
        .map(|&(n, w)| (Weighting::Wk, band(n), w))
        .collect();
    r.extend(WD_2631.iter().map(|&(f, w)| (Weighting::Wd, f, w)));
    r.push((Weighting::We, WE_8041.0, WE_8041.1));
    r
}

#[test]
fn analog_magnitudes_match_the_standards_tables() {
    for (w, f, want) in references() {
        let got = analog_magnitude(w, f);
        // The tables give 3 to 4 significant figures.
        assert!(
            (got / want - 1.0).abs() < 0.005,
            "{} at {f} Hz: {got} vs {want}",
            w.name()
        );
    }
    // Limits: Wk is 0.5 (= (2.37 / 3.35)^2) below the step and 1 above it, before the
    // band limits act; Wd and We are 1 in their plateau.
    assert!((analog_magnitude(Weighting::Wk, 1.0) / (2.37f64 / 3.35).powi(2) - 1.0).abs() < 0.04);
    // The band limits are Butterworth: 1 / sqrt 2 at f1 = 0.4 Hz, relative to the plateau.
    let at_f1 = analog_magnitude(Weighting::Wd, 0.4) / analog_magnitude(Weighting::Wd, 0.9);
    assert!((at_f1 - 1.0 / SQRT_2).abs() < 0.02, "{at_f1}");
}

/// Amplitude of the steady-state response of `filter` to a unit sine at `f` Hz: a least-squares
/// fit of a sin + b cos over the last `measure` s of a run of `settle + measure` s.
fn sine_gain(mut filter: WeightingFilter, f: f64) -> f64 {
    let fs = filter.rate_hz();
    let (settle, measure) = (20.0, 10.0);
    let n_settle = (settle * fs) as usize;
    let n = n_settle + (measure * fs) as usize;
    let (mut ss, mut cc, mut sc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        let phase = 2.0 * PI * f * k as f64 / fs;
        let y = filter.push(phase.sin());
        if k >= n_settle {
            let (s, c) = phase.sin_cos();
            ss += s * s;
            cc += c * c;
            sc += s * c;
            ys += y * s;
            yc += y * c;
        }
    }
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    a.hypot(b)
}

#[test]
fn digital_filters_pass_sines_with_the_tabulated_gains() {
    for fs in [1000.0, 10_000.0] {
        for (w, f, want) in references() {
            let filter = WeightingFilter::new(w, fs).unwrap();
            let got = sine_gain(filter.clone(), f);
            assert!(
                (got / want - 1.0).abs() < 0.01,
                "{} at {f} Hz, fs {fs}: {got} vs {want}",
                w.name()
            );
            // The measured gain is the filter's own frequency response.
            assert!((got / filter.magnitude(f) - 1.0).abs() < 1e-4);
        }
    }
}

#[test]
fn digital_filters_match_the_analog_weightings_at_the_band_centres() {
    for fs in [1000.0, 10_000.0] {
        for w in Weighting::ALL {
            let filter = WeightingFilter::new(w, fs).unwrap();
            let worst = (-3..=15)
                .map(|n| (filter.magnitude(band(n)) / analog_magnitude(w, band(n)) - 1.0).abs())
                .fold(0.0, f64::max);
            eprintln!(
                "{} at {fs} Hz: largest |digital/analog - 1| = {worst:.2e}",
                w.name()
            );
            assert!(worst < 0.01, "{} at {fs} Hz: {worst}", w.name());
            // Bilinear transform: the error falls as 1/fs^2.
            if fs > 1000.0 {
                assert!(worst < 1e-3, "{} at {fs} Hz: {worst}", w.name());
            }
        }
    }
}

#[test]
fn sample_rates_below_one_kilohertz_are_refused() {
    let e = AxisEvaluator::new(Weighting::Wk, 500.0).unwrap_err();
    assert!(e.is_input());
    assert!(e.to_string().contains("500"), "{e}");
    assert!(WeightingFilter::new(Weighting::Wd, f64::NAN).is_err());
    // A step of exactly 1 ms is enough.
    assert!(AxisEvaluator::new(Weighting::We, 1.0 / 0.001).is_ok());
}

/// The unweighted metrics of `a(t)` sampled at `fs` for `t` in [0, duration).
fn plain_metrics(fs: f64, duration: f64, a: impl Fn(f64) -> f64) -> vdyn::comfort::AxisMetrics {
    let mut acc = MetricsAccumulator::new(fs);
    for k in 0..(duration * fs).round() as usize {
        acc.push(a(k as f64 / fs));
    }
    acc.metrics()
}

#[test]
fn metrics_of_a_sine_match_their_closed_forms() {
    // A = 2 m/s^2 at 5 Hz for T = 10 s, 200 samples per period.
    let (amp, f, t_end) = (2.0, 5.0, 10.0);
    let m = plain_metrics(1000.0, t_end, |t| amp * (2.0 * PI * f * t).sin());
    assert!((m.duration_s - t_end).abs() < 1e-12);
    assert!((m.aw - amp / SQRT_2).abs() < 1e-9 * amp, "{}", m.aw);
    // integral sin^4 over whole periods = 3 T / 8.
    let vdv = (3.0 * t_end / 8.0).powf(0.25) * amp;
    assert!((m.vdv - vdv).abs() < 1e-9 * vdv, "{} vs {vdv}", m.vdv);
    assert!((m.mtvv / m.aw - 1.0).abs() < 0.01, "{}", m.mtvv);
    assert!((m.crest - SQRT_2).abs() < 1e-9, "{}", m.crest);
    assert!((m.peak - amp).abs() < 1e-9);
    assert!(m.basic_method_notes().is_empty());

    // A constant amplitude through Wk: MTVV equals aw (the start-up transient is small).
    let mut ev = AxisEvaluator::for_axis(Axis::Z, 1000.0).unwrap();
    for k in 0..20_000 {
        ev.push((2.0 * PI * 4.0 * k as f64 / 1000.0).sin());
    }
    let m = ev.finish();
    assert!((m.mtvv / m.aw - 1.0).abs() < 0.01, "{} vs {}", m.mtvv, m.aw);
    // (Its crest factor is not sqrt 2: the filter starting from rest overshoots in the
    // first periods.)
}

#[test]
fn mtvv_is_the_largest_one_second_rms() {
    // 1 m/s^2 r.m.s. for 1 s in the middle of 10 s of 0.1 m/s^2 r.m.s. (square waves of
    // +-level, so the r.m.s. of any whole window is exact).
    let m = plain_metrics(1000.0, 10.0, |t| {
        let level = if (4.0..5.0).contains(&t) { 1.0 } else { 0.1 };
        if (t * 1000.0).round() as i64 % 2 == 0 {
            level
        } else {
            -level
        }
    });
    assert!((m.mtvv - 1.0).abs() < 1e-9, "{}", m.mtvv);
    let aw = ((0.01 * 9.0 + 1.0) / 10.0f64).sqrt();
    assert!((m.aw - aw).abs() < 1e-9, "{}", m.aw);
}

#[test]
fn the_basic_method_check_trips_on_a_spike() {
    // 0.1 m/s^2 r.m.s. noise-free sine with one 20 m/s^2 sample at t = 5 s, unweighted.
    let m = plain_metrics(1000.0, 10.0, |t| {
        if (t - 5.0).abs() < 1e-9 {
            20.0
        } else {
            0.1 * SQRT_2 * (2.0 * PI * 3.0 * t).sin()
        }
    });
    let notes = m.basic_method_notes();
    let crest = notes
        .iter()
        .find(|n| n.indicator == BasicMethodIndicator::Crest)
        .expect("the crest factor trips");
    // aw = sqrt(0.01 + 400 / 10000).
    let aw = (0.01f64 + 400.0 / 10_000.0).sqrt();
    assert!(
        (crest.value - 20.0 / aw).abs() < 1e-6 * crest.value,
        "{}",
        crest.value
    );
    assert_eq!(crest.limit, 9.0);
    // sum a^4 dt is dominated by the spike: 20^4 / 1000 = 160; VDV / (aw T^1/4) > 1.75.
    assert!(notes
        .iter()
        .any(|n| n.indicator == BasicMethodIndicator::VdvRatio && n.value > 1.75));
    assert!(notes[0].to_string().contains("6.3"));

    // The same spike through Wk on a vertical axis also trips.
    let mut ev = AxisEvaluator::for_axis(Axis::Z, 1000.0).unwrap();
    for k in 0..10_000 {
        let t = k as f64 / 1000.0;
        ev.push(if k == 5000 {
            200.0
        } else {
            0.1 * (2.0 * PI * 5.0 * t).sin()
        });
    }
    assert!(!ev.finish().basic_method_notes().is_empty());
}

fn with_aw(aw: f64) -> Option<vdyn::comfort::AxisMetrics> {
    Some(vdyn::comfort::AxisMetrics {
        aw,
        vdv: 0.0,
        mtvv: 0.0,
        crest: 0.0,
        peak: 0.0,
        duration_s: 1.0,
    })
}

#[test]
fn point_totals_and_labels_by_hand() {
    let axes = PointAxes {
        x: with_aw(0.3),
        y: with_aw(0.4),
        z: with_aw(0.5),
        roll: with_aw(1.0),
        pitch: with_aw(0.5),
    };
    let p = PointMetrics::from_axes(&axes);
    // 0.09 + 0.16 + 0.25 + (0.63 * 1)^2 + (0.4 * 0.5)^2 = 0.9369.
    assert!((p.av - 0.9369f64.sqrt()).abs() < 1e-12, "{}", p.av);
    // (1.4 * 0.3)^2 + (1.4 * 0.4)^2 + 0.5^2 = 0.74.
    assert!(
        (p.av_health - 0.74f64.sqrt()).abs() < 1e-12,
        "{}",
        p.av_health
    );
    assert_eq!(p.label, ComfortLabel::Uncomfortable);
    let json = serde_json::to_value(p).unwrap();
    assert_eq!(json["label"], "uncomfortable");

    // z alone: av = aw.
    let p = PointMetrics::from_axes(&PointAxes {
        z: with_aw(0.6),
        ..Default::default()
    });
    assert_eq!(p.av, 0.6);
    assert_eq!(p.av_health, 0.6);

    let cases = [
        (0.0, "not uncomfortable"),
        (0.3149, "not uncomfortable"),
        (0.315, "a little uncomfortable"),
        (0.4999, "a little uncomfortable"),
        (0.5, "fairly uncomfortable"),
        (0.63, "fairly uncomfortable"),
        (0.8, "uncomfortable"),
        (1.0, "uncomfortable"),
        (1.25, "very uncomfortable"),
        (1.99, "very uncomfortable"),
        (2.0, "extremely uncomfortable"),
        (10.0, "extremely uncomfortable"),
    ];
    for (av, want) in cases {
        assert_eq!(ComfortLabel::of(av).as_str(), want, "av = {av}");
    }
}

#[test]
fn axis_metrics_serialise_with_the_documented_keys() {
    let json = serde_json::to_value(with_aw(1.0).unwrap()).unwrap();
    let mut keys: Vec<&str> = json
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort();
    assert_eq!(keys, ["aw", "crest", "duration_s", "mtvv", "peak", "vdv"]);
}

// ---- vdyn comfort ----

/// A history-like CSV: `t` at `fs` for `duration` s, `a_xp` = `amp` sin(2 pi f t), and two
/// other columns. `edit(row, t, a)` may change a row's cells.
fn write_csv(
    path: &Path,
    fs: f64,
    duration: f64,
    f: f64,
    edit: impl Fn(usize, String, String) -> (String, String),
) {
    let mut text = String::from("t,xp,a_xp,a_theta1\n");
    for k in 0..=(duration * fs).round() as usize {
        let t = k as f64 / fs;
        let a = (2.0 * PI * f * t).sin();
        let (tc, ac) = edit(k, format!("{t}"), format!("{a}"));
        text += &format!("{tc},0.0,{ac},0.0\n");
    }
    std::fs::write(path, text).unwrap();
}

fn keep(_: usize, t: String, a: String) -> (String, String) {
    (t, a)
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn cli_evaluates_a_history_column() {
    let dir = TempDir::new().unwrap();
    let csv = dir.path().join("history.csv");
    let json = dir.path().join("comfort.json");
    write_csv(&csv, 1000.0, 10.0, 4.0, keep);
    let out = vdyn()
        .args(["comfort", "--axis", "z", "--column", "a_xp", "--json"])
        .arg(&json)
        .arg(&csv)
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    assert!(stdout.contains("Wk"), "{stdout}");
    let m = read_json(&json);
    // ISO 2631-1 Table 3: Wk(4 Hz) = 0.967.
    let aw = m["aw"].as_f64().unwrap();
    assert!((aw / (0.967 / SQRT_2) - 1.0).abs() < 0.01, "{aw}");
    let (crest, peak) = (m["crest"].as_f64().unwrap(), m["peak"].as_f64().unwrap());
    assert!((crest - peak / aw).abs() < 1e-9 * crest);
    assert!((m["mtvv"].as_f64().unwrap() / aw - 1.0).abs() < 0.01);
    // 10001 samples at 1 kHz.
    assert!((m["duration_s"].as_f64().unwrap() - 10.001).abs() < 1e-9);
    let vdv = m["vdv"].as_f64().unwrap();
    assert!((vdv / ((3.0 * 10.0f64 / 8.0).powf(0.25) * 0.967) - 1.0).abs() < 0.01);
    // With a rate of its own, the same signal gives the same aw; on x (Wd) it is Wd(4 Hz).
    let json2 = dir.path().join("x.json");
    vdyn()
        .args([
            "comfort", "--axis", "x", "--rate", "2000", "--column", "a_xp", "--json",
        ])
        .arg(&json2)
        .arg(&csv)
        .assert()
        .success()
        .stdout(predicates::str::contains("resampled"));
    let aw_x = read_json(&json2)["aw"].as_f64().unwrap();
    assert!((aw_x / (0.512 / SQRT_2) - 1.0).abs() < 0.01, "{aw_x}");
}

#[test]
fn cli_raises_a_low_rate_to_one_kilohertz() {
    let dir = TempDir::new().unwrap();
    let csv = dir.path().join("slow.csv");
    let json = dir.path().join("slow.json");
    write_csv(&csv, 400.0, 10.0, 4.0, keep);
    vdyn()
        .args(["comfort", "--axis", "z", "--column", "a_xp", "--json"])
        .arg(&json)
        .arg(&csv)
        .assert()
        .success()
        .stdout(predicates::str::contains("resampled to 1000 Hz"));
    let aw = read_json(&json)["aw"].as_f64().unwrap();
    assert!((aw / (0.967 / SQRT_2) - 1.0).abs() < 0.01, "{aw}");
}

/// `vdyn comfort FILE ARGS` on a file `bad.csv` written by `write` exits 2, says
/// each of `needles`, and writes no JSON.
fn cli_rejects(args: &[&str], write: impl Fn(&Path), needles: &[&str]) {
    let dir = TempDir::new().unwrap();
    let csv = dir.path().join("bad.csv");
    let json = dir.path().join("out.json");
    write(&csv);
    let out = vdyn()
        .arg("comfort")
        .args(args)
        .arg("--json")
        .arg(&json)
        .arg(&csv)
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    for n in needles {
        assert!(stderr.contains(n), "no `{n}` in: {stderr}");
    }
    assert!(!json.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "only the input is left"
    );
}

#[test]
fn cli_rejects_a_missing_column_and_lists_the_others() {
    cli_rejects(
        &["--axis", "z", "--column", "a_zz"],
        |p| write_csv(p, 1000.0, 2.0, 4.0, keep),
        &["bad.csv", "`a_zz`", "t, xp, a_xp, a_theta1"],
    );
}

#[test]
fn cli_rejects_a_non_uniform_time_column() {
    // Row 500 (line 502, after the header) lies half a step late.
    cli_rejects(
        &["--axis", "z", "--column", "a_xp"],
        |p| {
            write_csv(p, 1000.0, 2.0, 4.0, |k, t, a| {
                if k == 500 {
                    ("0.5005".into(), a)
                } else {
                    (t, a)
                }
            })
        },
        &["bad.csv, line 502", "not uniform", "0.5005"],
    );
}

#[test]
fn cli_rejects_less_than_a_second() {
    cli_rejects(
        &["--axis", "z", "--column", "a_xp"],
        |p| write_csv(p, 1000.0, 0.5, 4.0, keep),
        &["bad.csv", "0.5 s", "at least 1 s"],
    );
}

#[test]
fn cli_rejects_a_cell_that_is_not_a_number() {
    cli_rejects(
        &["--axis", "z", "--column", "a_xp"],
        |p| {
            write_csv(p, 1000.0, 2.0, 4.0, |k, t, a| {
                if k == 300 {
                    (t, "abc".into())
                } else {
                    (t, a)
                }
            })
        },
        &["bad.csv, line 302", "`a_xp` = `abc`"],
    );
}

#[test]
fn cli_rejects_a_rate_below_one_kilohertz() {
    cli_rejects(
        &["--axis", "z", "--column", "a_xp", "--rate", "500"],
        |p| write_csv(p, 1000.0, 2.0, 4.0, keep),
        &["--rate", "500 Hz", "1000 Hz"],
    );
}

#[test]
fn cli_help_has_an_example_and_unknown_axes_are_refused() {
    vdyn()
        .args(["comfort", "--help"])
        .assert()
        .success()
        .stdout(predicates::str::contains("Example"));
    vdyn()
        .args(["comfort", "x.csv", "--column", "a", "--axis", "yaw"])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("roll"));
}

/// A file whose rows are 1e-10 s apart would need a 1 s MTVV window of 1e10 samples (80 GB):
/// refused at its second row, before anything is allocated, with the rate and the way out.
#[test]
fn cli_rejects_a_file_rate_past_the_bound_before_allocating() {
    cli_rejects(
        &["--axis", "z", "--column", "a_xp"],
        |p| {
            let mut text = String::from("t,a_xp\n");
            for k in 0..2001 {
                text += &format!("{:e},0.5\n", k as f64 * 1e-10);
            }
            std::fs::write(p, text).unwrap();
        },
        &["bad.csv, line 3", "1e6 Hz", "--rate"],
    );
    cli_rejects(
        &["--axis", "z", "--column", "a_xp", "--rate", "2e6"],
        |p| write_csv(p, 1000.0, 2.0, 4.0, keep),
        &["2000000 Hz", "1e6 Hz", "lower --rate"],
    );
}

/// Rows 1e9 s apart resampled to 1 kHz would be 1e12 filter samples per row (days of work):
/// refused at the second row.
#[test]
fn cli_rejects_a_file_too_sparse_to_resample() {
    cli_rejects(
        &["--axis", "z", "--column", "a_xp"],
        |p| {
            let mut text = String::from("t,a_xp\n");
            for k in 0..11 {
                text += &format!("{:e},0.5\n", k as f64 * 1e9);
            }
            std::fs::write(p, text).unwrap();
        },
        &["bad.csv, line 3", "1e9 s", "1e4 samples"],
    );
}

/// An acceleration of 1e100 m/s^2 (finite) has a fourth power past double precision: the VDV
/// would be written as infinity. Refused, naming the row and the bound.
#[test]
fn cli_rejects_accelerations_whose_powers_overflow() {
    cli_rejects(
        &["--axis", "z", "--column", "a_xp"],
        |p| {
            write_csv(p, 1000.0, 2.0, 4.0, |k, t, a| {
                if k == 10 {
                    (t, "1e100".into())
                } else {
                    (t, a)
                }
            })
        },
        &["bad.csv, line 12", "1e100", "1e50"],
    );
}

/// `--rate inf` is said to be not finite (it was called "below 1000 Hz").
#[test]
fn cli_rejects_an_infinite_rate_as_not_finite() {
    cli_rejects(
        &["--axis", "z", "--column", "a_xp", "--rate", "inf"],
        |p| write_csv(p, 1000.0, 2.0, 4.0, keep),
        &["--rate", "not a finite rate"],
    );
}

/// A header that names a column twice is refused with both positions (the first was used).
#[test]
fn cli_rejects_a_column_named_twice() {
    cli_rejects(
        &["--axis", "z", "--column", "a_xp"],
        |p| {
            let mut text = String::from("t,a_xp,a_xp\n");
            for k in 0..=2000 {
                text += &format!("{},0.5,1.0\n", k as f64 / 1000.0);
            }
            std::fs::write(p, text).unwrap();
        },
        &["bad.csv, line 1", "`a_xp` twice", "column 2 and column 3"],
    );
}

/// `--json` naming the input file is refused; the input is left as it was.
#[test]
fn cli_refuses_to_write_its_json_over_the_input() {
    let dir = TempDir::new().unwrap();
    let csv = dir.path().join("history.csv");
    write_csv(&csv, 1000.0, 2.0, 4.0, keep);
    let before = std::fs::read(&csv).unwrap();
    let out = vdyn()
        .current_dir(dir.path())
        .args([
            "comfort",
            "--axis",
            "z",
            "--column",
            "a_xp",
            "--json",
            "./history.csv",
        ])
        .arg(&csv)
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(
        stderr.contains("--json") && stderr.contains("input file"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(&csv).unwrap(), before);
}
