//! `vdyn psd` and `vdyn::spectrum`: Welch PSDs checked against Parseval, a sine, white noise
//! and a generated ISO 8608 road's class; bad input exits 2 with the file and column named.

use crate::common;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;
use std::path::Path;
use vdyn::spectrum::{psd_file, psd_samples, PsdRequest, Samples, Welch};

/// `n` samples uniform in [-0.5, 0.5) (variance 1/12), seeded.
fn uniform_noise(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
        .collect()
}

fn variance(x: &[f64]) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64
}

/// Write `t = k / rate` and the columns `(name, values)` as CSV.
fn write_csv(path: &Path, rate: f64, columns: &[(&str, &[f64])]) {
    let mut text = String::from("t");
    for (name, _) in columns {
        text.push(',');
        text.push_str(name);
    }
    text.push('\n');
    for k in 0..columns[0].1.len() {
        text.push_str(&format!("{}", k as f64 / rate));
        for (_, v) in columns {
            text.push_str(&format!(",{}", v[k]));
        }
        text.push('\n');
    }
    std::fs::write(path, text).unwrap();
}

#[test]
fn a_sine_integrates_to_half_its_amplitude_squared_and_peaks_at_its_frequency() {
    let (rate, a, f) = (200.0, 0.3, 12.3); // 12.3 Hz falls between bins of 0.5 Hz
    let x: Vec<f64> = (0..20_000)
        .map(|k| a * (2.0 * PI * f * k as f64 / rate).sin())
        .collect();
    let mut w = Welch::new(400).unwrap();
    let g = w.psd(&x, rate).unwrap();
    let df = rate / 400.0;
    let total: f64 = g.iter().sum::<f64>() * df;
    assert!((total / (a * a / 2.0) - 1.0).abs() < 0.01, "{total}");
    let freqs = w.frequencies(rate);
    let peak = (0..g.len()).max_by(|&i, &j| g[i].total_cmp(&g[j])).unwrap();
    assert!((freqs[peak] - f).abs() <= df, "peak at {} Hz", freqs[peak]);
}

#[test]
fn white_noise_has_a_flat_level_of_its_variance_over_the_nyquist_band() {
    let rate = 50.0;
    let x = uniform_noise(200_000, 7);
    let mut w = Welch::new(256).unwrap();
    let g = w.psd(&x, rate).unwrap();
    let want = (1.0 / 12.0) / (rate / 2.0);
    // The bins away from 0 and the Nyquist frequency (which hold half the one-sided level).
    let mid = &g[2..g.len() - 2];
    let mean = mid.iter().sum::<f64>() / mid.len() as f64;
    assert!((mean / want - 1.0).abs() < 0.03, "{mean} vs {want}");
    // Flat: each octave's mean level within 10 % of it.
    for (lo, hi) in [(4, 8), (8, 16), (16, 32), (32, 64), (64, 127)] {
        let m = g[lo..hi].iter().sum::<f64>() / (hi - lo) as f64;
        assert!(
            (m / want - 1.0).abs() < 0.1,
            "bins {lo}..{hi}: {m} vs {want}"
        );
    }
}

#[test]
fn parseval_the_psd_sums_to_the_variance() {
    // Noise through a first-order low-pass (coloured, with a mean): sum G df = variance less
    // the Welch bias (a few % for a segment of 1024 against a correlation of ~10 samples).
    let raw = uniform_noise(100_000, 11);
    let mut y = 0.0;
    let x: Vec<f64> = raw
        .iter()
        .map(|v| {
            y = 0.9 * y + v;
            y + 2.5
        })
        .collect();
    let rate = 1000.0;
    let mut w = Welch::new(1024).unwrap();
    let g = w.psd(&x, rate).unwrap();
    let total: f64 = g.iter().sum::<f64>() * rate / 1024.0;
    let var = variance(&x);
    assert!((total / var - 1.0).abs() < 0.03, "{total} vs {var}");
}

#[test]
fn the_command_writes_what_the_library_computes_at_the_files_rate() {
    // A measured signal at 128 Hz (not a vdyn rate): the CSV's PSD is the estimator's on the
    // same values, its f_hz the bins of a 2 s segment.
    let t = tempfile::tempdir().unwrap();
    let input = t.path().join("rec.csv");
    let rate = 128.0;
    let x: Vec<f64> = uniform_noise(4096, 3);
    write_csv(&input, rate, &[("acc", &x)]);
    common::vdyn()
        .arg("psd")
        .arg(&input)
        .args(["--column", "acc", "--segment", "2"])
        .assert()
        .success();
    let rows = common::csv_rows(&t.path().join("psd.csv"));
    let mut w = Welch::new(256).unwrap();
    let want = w.psd(&x, rate).unwrap();
    assert_eq!(rows.len(), 129);
    for (k, r) in rows.iter().enumerate() {
        let f: f64 = r["f_hz"].parse().unwrap();
        assert!((f - k as f64 * 0.5).abs() < 1e-9, "{k}: {f}");
        let g: f64 = r["acc_psd"].parse().unwrap();
        assert!((g / want[k] - 1.0).abs() < 1e-9, "{k}: {g} vs {}", want[k]);
    }
    let json: serde_json::Value =
        serde_json::from_str(&common::read(&t.path().join("psd.json"))).unwrap();
    assert_eq!(json["df_hz"], 0.5);
    assert_eq!(json["segment_samples"], 256);
    assert_eq!(json["segments"], 31); // 1 + (4096 - 256) / 128
}

#[test]
fn the_spatial_psd_of_a_class_c_road_lies_in_class_c() {
    let t = tempfile::tempdir().unwrap();
    common::vdyn()
        .args(["run", "--history-format", "npy"])
        .arg(common::shipped("iso8608_class_c_loaded.toml"))
        .arg("-o")
        .arg(t.path())
        .assert()
        .success();
    let history = t.path().join("iso8608_class_c_loaded/history.npy");
    let out = psd_file(&PsdRequest {
        path: history.clone(),
        columns: vec!["z1".into(), "x1".into()],
        time_column: "t".into(),
        segment_s: vdyn::spectrum::DEFAULT_SEGMENT_S,
        // The scenario's run.speed_kmh.
        speed_kmh: Some(60.0),
    })
    .unwrap();
    let s = out.spatial.as_ref().expect("z1 is a road column");
    assert_eq!(s.psd.len(), 1, "x1 is not a road column");
    assert_eq!(s.psd[0].0, 0);
    // Class C: Gd(n0) from 128e-6 to 512e-6 m^3 at n0 = 0.1 cycles/m (ISO 8608 Table 3), w = 2.
    let n0 = 0.1;
    for (lo, hi) in [(0.1, 0.2), (0.2, 0.4), (0.4, 0.8), (0.5, 1.0)] {
        let at_n0: Vec<f64> =
            s.n.iter()
                .zip(&s.psd[0].1)
                .filter(|(n, _)| **n >= lo && **n < hi)
                .map(|(n, g)| g * (n / n0).powi(2))
                .collect();
        assert!(at_n0.len() >= 5, "{lo}..{hi}: {} bins", at_n0.len());
        let mean = at_n0.iter().sum::<f64>() / at_n0.len() as f64;
        assert!(
            (128e-6..512e-6).contains(&mean),
            "{lo}..{hi} cycles/m: Gd(n0) {mean:e} m^3 outside class C"
        );
    }
    // The command's files: the same numbers, and the road column's spatial columns.
    common::vdyn()
        .arg("psd")
        .arg(&history)
        .args([
            "--column",
            "z1",
            "--column",
            "x1",
            "--speed-kmh",
            "60",
            "--plot",
        ])
        .assert()
        .success();
    let dir = t.path().join("iso8608_class_c_loaded");
    let rows = common::csv_rows(&dir.join("psd.csv"));
    assert_eq!(rows.len(), out.f_hz.len());
    let k = 10;
    let n: f64 = rows[k]["n_cycles_per_m"].parse().unwrap();
    let g: f64 = rows[k]["z1_psd_spatial"].parse().unwrap();
    let gt: f64 = rows[k]["z1_psd"].parse().unwrap();
    let f: f64 = rows[k]["f_hz"].parse().unwrap();
    let v = 60.0 / 3.6;
    assert!((n - f / v).abs() < 1e-12 && (g / (gt * v) - 1.0).abs() < 1e-12);
    assert!(!rows[k].contains_key("x1_psd_spatial"));
    for (stem, labels) in [
        ("psd", &["z1", "x1", "frequency f (Hz)"][..]),
        ("psd_spatial", &["z1", "B/C boundary", "C/D boundary"][..]),
    ] {
        let texts = svg_texts(&common::read(&dir.join(format!("{stem}.svg"))));
        for l in labels {
            assert!(
                texts.iter().any(|t| t == l),
                "{stem}.svg: no `{l}` in {texts:?}"
            );
        }
    }
    let spatial = svg_texts(&common::read(&dir.join("psd_spatial.svg")));
    assert!(!spatial.iter().any(|t| t == "x1"), "x1 is not a road");
}

/// The text of each `<text>` element of an SVG, trimmed.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = t.split_once('>')?.1;
            Some(body.split_once("</text>")?.0.trim().to_string())
        })
        .collect()
}

/// `vdyn psd ARGS` fails with exit 2, its message holding every needle, and writes no psd.csv.
fn refused(dir: &Path, args: &[&str], needles: &[&str]) {
    let out = common::vdyn().arg("psd").args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(!dir.join("psd.csv").exists() && !dir.join("psd.json").exists());
}

#[test]
fn bad_input_exits_2_naming_the_file_and_column() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let good = d.join("rec.csv");
    write_csv(&good, 100.0, &[("a", &uniform_noise(1000, 1))]);
    let g = good.to_str().unwrap();
    refused(
        d,
        &[g, "--column", "b"],
        &["rec.csv", "no column `b`", "t, a"],
    );
    refused(
        d,
        &[g, "--column", "a", "--time-column", "time"],
        &["rec.csv", "`time`"],
    );
    refused(
        d,
        &[g, "--column", "a", "--segment", "20"],
        &["rec.csv", "fewer than one segment", "--segment 20"],
    );
    refused(d, &[g, "--column", "a", "--segment=-1"], &["--segment -1"]);
    refused(
        d,
        &[g, "--column", "a", "--segment", "0.01"],
        &["--segment 0.01"],
    );
    refused(
        d,
        &[g, "--column", "a", "--speed-kmh", "0"],
        &["--speed-kmh 0"],
    );
    refused(
        d,
        &[g, "--column", "a", "--column", "a"],
        &["--column a", "twice"],
    );
    refused(
        d,
        &[g, "--column", "a", "-o", g],
        &["names the input file itself"],
    );
    refused(d, &[g], &["--column"]);
    let uneven = d.join("uneven.csv");
    std::fs::write(&uneven, "t,a\n0,1\n0.1,2\n0.2,3\n0.35,4\n").unwrap();
    refused(
        d,
        &[
            uneven.to_str().unwrap(),
            "--column",
            "a",
            "--segment",
            "0.1",
        ],
        &["uneven.csv", "line 5", "not uniform"],
    );
    let text = d.join("text.csv");
    std::fs::write(&text, "t,a\n0,1\n0.1,x\n").unwrap();
    refused(
        d,
        &[text.to_str().unwrap(), "--column", "a"],
        &["text.csv", "line 3", "`a` = `x`"],
    );
    refused(
        d,
        &[d.join("none.csv").to_str().unwrap(), "--column", "a"],
        &["none.csv"],
    );
}

/// The request of `vdyn psd --column <columns>` for `path`, with the other options given.
fn request(path: &Path, columns: &[&str], speed_kmh: Option<f64>) -> PsdRequest {
    PsdRequest {
        path: path.to_path_buf(),
        columns: columns.iter().map(|c| c.to_string()).collect(),
        time_column: "t".into(),
        segment_s: 2.0,
        speed_kmh,
    }
}

/// Columns in memory, timed by their `t` column or by a rate, give the PSD that `vdyn psd`
/// writes for the same values in a file: psd.csv and psd.json text for text.
#[test]
fn samples_in_memory_give_the_psd_of_the_same_values_in_a_file() {
    let t = tempfile::tempdir().unwrap();
    let input = t.path().join("rec.csv");
    let rate = 128.0;
    let (a, z1) = (uniform_noise(3000, 7), uniform_noise(3000, 8));
    write_csv(&input, rate, &[("acc", &a), ("z1", &z1)]);
    common::vdyn()
        .arg("psd")
        .arg(&input)
        .args(["--column", "z1", "--column", "acc", "--segment", "2"])
        .args(["--speed-kmh", "36"])
        .assert()
        .success();
    let csv = common::read(&t.path().join("psd.csv"));
    let json = common::read(&t.path().join("psd.json"));
    // The times as the file holds them (its text read back).
    let times: Vec<f64> = (0..a.len())
        .map(|k| format!("{}", k as f64 / rate).parse().unwrap())
        .collect();
    let names = vec!["t".to_string(), "acc".into(), "z1".into()];
    let timed = Samples {
        names: names.clone(),
        values: vec![Some(times), Some(a.clone()), Some(z1.clone())],
        rate_hz: None,
    };
    let asked = request(Path::new("data"), &["z1", "acc"], Some(36.0));
    let out = psd_samples(&asked, &timed).unwrap();
    assert_eq!(out.to_csv(), csv);
    assert_eq!(out.to_json(), json);
    // By a rate, without the time column.
    let rated = Samples {
        names: names[1..].to_vec(),
        values: vec![Some(a), Some(z1)],
        rate_hz: Some(rate),
    };
    let out = psd_samples(&asked, &rated).unwrap();
    assert_eq!(out.to_csv(), csv);
    assert_eq!(out.to_json(), json);
}

/// Bad samples in memory are refused as a file's are, with the same messages (the samples'
/// name in place of the file's), and rows counted from 1.
#[test]
fn bad_samples_in_memory_are_refused_with_the_commands_messages() {
    let rate = 100.0;
    let x = uniform_noise(1000, 2);
    let t: Vec<f64> = (0..x.len()).map(|k| k as f64 / rate).collect();
    let samples = |t: Vec<f64>, x: Vec<f64>| Samples {
        names: vec!["t".into(), "a".into()],
        values: vec![Some(t), Some(x)],
        rate_hz: None,
    };
    let data = Path::new("data");
    let err = |r: &PsdRequest, s: &Samples| {
        let e = psd_samples(r, s).unwrap_err();
        assert!(e.is_input(), "{e}");
        e.to_string()
    };
    assert_eq!(
        err(&request(data, &["b"], None), &samples(t.clone(), x.clone())),
        "data: no column `b`; the columns are: t, a"
    );
    assert_eq!(
        err(
            &request(data, &["a", "a"], None),
            &samples(t.clone(), x.clone())
        ),
        "--column a: given twice"
    );
    let mut uneven = t.clone();
    uneven[500] += 0.005;
    let e = err(&request(data, &["a"], None), &samples(uneven, x.clone()));
    assert!(
        e.starts_with("data: `t` is not uniform: t = 5.005 follows 4.99"),
        "{e}"
    );
    let mut nan = x.clone();
    nan[9] = f64::NAN;
    assert_eq!(
        err(&request(data, &["a"], None), &samples(t.clone(), nan)),
        "data: row 10 (counted from 1), column `a`: NaN is not a finite number"
    );
    let e = err(
        &request(data, &["a"], None),
        &samples(t.clone(), x[..999].to_vec()),
    );
    assert_eq!(e, "data: column `a` has 999 values, the first 1000");
    let mut long = request(data, &["a"], None);
    long.segment_s = 20.0;
    let e = err(&long, &samples(t.clone(), x.clone()));
    assert!(
        e.starts_with("data: 1000 samples at 100 Hz (10 s) are fewer than one segment"),
        "{e}"
    );
    let by_rate = Samples {
        names: vec!["a".into()],
        values: vec![Some(x)],
        rate_hz: Some(0.0),
    };
    assert_eq!(
        err(&request(data, &["a"], None), &by_rate),
        "rate 0: expected a sample rate > 0 Hz"
    );
}
