//! ISO 8608 random roads, their PSD and coherence, the IRI, and `vdyn road`, against the
//! formulas they implement and independent references.

use crate::common;

use common::{read, rejects, root, scenario, shipped, vdyn};
use realfft::RealFftPlanner;
use std::f64::consts::PI;
use tempfile::TempDir;
use vdyn::model::Feature;
use vdyn::roadgen::{self, iri, psd};
use vdyn::scenario::defaults;

const VEHICLE: &str = "[vehicle]\npreset = \"light-truck-loaded\"\n";
const RUN: &str = "[run]\nspeed_kmh = 40.0\nduration = 1.0\n";

/// Scenario text with the given `[road]` body.
fn with_road(road: &str) -> String {
    format!("{VEHICLE}[road]\nkind = \"iso8608\"\n{road}\n{RUN}")
}

/// The generated (left, right) tracks of a scenario.
fn tracks(road: &str) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let s = scenario(&with_road(road));
    match s.road.feature {
        Feature::Profile { left, right } => {
            (left.x().to_vec(), left.y().to_vec(), right.y().to_vec())
        }
        other => panic!("not a profile: {other:?}"),
    }
}

/// ISO 8608 Eq. (4) for class C, w = 2.
fn gd_c(n: f64) -> f64 {
    256e-6 * (n / 0.1).powi(-2)
}

fn rms(y: &[f64]) -> f64 {
    (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt()
}

const KM_ROAD: &str = "class = \"C\"\nn_min = 0.01\nn_max = 2.0\nspacing = 0.05\nlength = 1000.0";

#[test]
fn a_km_road_has_the_rms_and_octave_band_psd_of_its_class() {
    let (x, left, right) = tracks(KM_ROAD);
    assert_eq!(x.len(), 20001);
    // sqrt(int_{n_min}^{n_max} Gd(n0) (n/n0)^-2 dn) = sqrt(Gd(n0) n0^2 (1/n_min - 1/n_max)).
    let target = (256e-6_f64 * 0.01 * (1.0 / 0.01 - 1.0 / 2.0)).sqrt();
    for (name, y) in [("left", &left), ("right", &right)] {
        let r = rms(y);
        eprintln!(
            "{name}: rms {r:.6} m vs {target:.6} m ({:+.2} %)",
            (r / target - 1.0) * 100.0
        );
        assert!((r / target - 1.0).abs() < 0.03, "{name}: {r} vs {target}");
    }
    // The Welch PSD (409.6 m Hann segments, 50 % overlap) of the ensemble of `SEEDS` such roads,
    // averaged over each octave band of [n_min, n_max], vs Gd averaged over the same bins. (One
    // road alone scatters by 20-30 % in the lowest octaves, which hold only 10-20 cosines, and
    // the right track's cosines have random amplitudes by construction.)
    const SEEDS: u64 = 8;
    let seg = 8192;
    let mut ensemble: Vec<Vec<f64>> = vec![Vec::new(), Vec::new()];
    let mut n = Vec::new();
    for seed in 0..SEEDS {
        let (_, l, r) = tracks(&format!("{KM_ROAD}\nseed = {seed}"));
        for (i, y) in [l, r].iter().enumerate() {
            let p = psd::welch(y, 0.05, seg);
            if ensemble[i].is_empty() {
                ensemble[i] = vec![0.0; p.g.len()];
                n = p.n.clone();
            }
            for (e, g) in ensemble[i].iter_mut().zip(&p.g) {
                *e += g / SEEDS as f64;
            }
        }
    }
    let mut worst: f64 = 0.0;
    for (name, g) in ["left", "right"].iter().zip(&ensemble) {
        let mut lo: f64 = 0.01;
        while lo < 2.0 {
            let hi = (2.0 * lo).min(2.0);
            let bins: Vec<usize> = (0..n.len()).filter(|&k| n[k] >= lo && n[k] < hi).collect();
            assert!(!bins.is_empty());
            let est = bins.iter().map(|&k| g[k]).sum::<f64>() / bins.len() as f64;
            let want = bins.iter().map(|&k| gd_c(n[k])).sum::<f64>() / bins.len() as f64;
            let e = est / want - 1.0;
            eprintln!(
                "{name} octave [{lo:.3}, {hi:.3}): {} bins, PSD error {:+.1} %",
                bins.len(),
                e * 100.0
            );
            worst = worst.max(e.abs());
            lo = hi;
        }
    }
    eprintln!("worst octave-band PSD error {:.1} %", worst * 100.0);
    assert!(worst < 0.15, "worst octave-band PSD error {worst}");
}

#[test]
fn ensemble_coherence_is_isotropic() {
    // For each seed, the complex amplitude of each synthesis frequency n_k (exactly orthogonal
    // over the road's length) from a zero-padded DFT; the ensemble coherence over a band is
    // Re sum X_L X_R* / sqrt(sum |X_L|^2 sum |X_R|^2), whose expectation is the
    // power-weighted mean of rho over the band.
    let (length, spacing, n_min) = (1000.0, 0.1, 0.01);
    let track = 1.7; // the preset's
    let m = (length / spacing) as usize;
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(2 * m);
    let bands = [0.05, 0.1, 0.2, 0.4];
    let mut sums = vec![(0.0, 0.0, 0.0); bands.len()];
    let seeds = 24;
    for seed in 0..seeds {
        let (_, left, right) = tracks(&format!(
            "class = \"C\"\nn_min = {n_min}\nn_max = 1.0\nspacing = {spacing}\nlength = {length}\nseed = {seed}"
        ));
        let dft = |y: &[f64]| {
            let mut input = fft.make_input_vec();
            input[..m].copy_from_slice(&y[..m]);
            let mut out = fft.make_output_vec();
            fft.process(&mut input, &mut out).unwrap();
            out
        };
        let (xl, xr) = (dft(&left), dft(&right));
        for (b, &c) in bands.iter().enumerate() {
            let (lo, hi) = (c / 2f64.sqrt(), c * 2f64.sqrt());
            // n_k = n_min + (k + 1/2)/L is bin 2 (n_min L + k) + 1 of the 2M-point DFT.
            for k in 0.. {
                let n = n_min + (k as f64 + 0.5) / length;
                if n >= hi {
                    break;
                }
                if n < lo {
                    continue;
                }
                let bin = 2 * ((n_min * length).round() as usize + k) + 1;
                let (l, r) = (xl[bin], xr[bin]);
                sums[b].0 += (l * r.conj()).re;
                sums[b].1 += l.norm_sqr();
                sums[b].2 += r.norm_sqr();
            }
        }
    }
    let mut worst: f64 = 0.0;
    for (b, &c) in bands.iter().enumerate() {
        let (lo, hi) = (c / 2f64.sqrt(), c * 2f64.sqrt());
        let est = sums[b].0 / (sums[b].1 * sums[b].2).sqrt();
        // Kamash & Robson for w = 2: rho = x K1(x), x = 2 pi n B, weighted by Gd(n_k).
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0.. {
            let n = n_min + (k as f64 + 0.5) / length;
            if n >= hi {
                break;
            }
            if n >= lo {
                let x = 2.0 * PI * n * track;
                num += gd_c(n) * x * puruspe::besselik(1.0, x).1;
                den += gd_c(n);
            }
        }
        let want = num / den;
        eprintln!("coherence at {c} cycles/m: {est:.4} vs {want:.4}");
        worst = worst.max((est - want).abs());
        assert!((est - want).abs() < 0.05, "n = {c}: {est} vs {want}");
    }
    eprintln!("worst coherence error {worst:.4}");
}

/// A PSD whose integral over `[n_min, n_max]` is more than a metre r.m.s. is refused, naming
/// the keys and the r.m.s. it implies: by ISO 8608 Eq. (4) with w = 2 the integral is
/// `Gd(n0) n0^2 (1/n_min - 1/n_max)`, so class C (256e-6 m^3) reaches 1 m^2 at n_min of
/// about 2.56e-6 cycles/m. Below it (n_min = 1e-160: `Gd` overflows) every command that reads
/// the scenario refuses it: `spectral` gave every r.m.s. as infinity.
#[test]
fn roads_beyond_a_metre_rms_are_refused_with_their_keys() {
    let gd = 256e-6 * 0.1f64.powi(2);
    let rms = |n_min: f64| (gd * (1.0 / n_min - 1.0 / 2.0)).sqrt();
    assert!(rms(2.4e-6) > 1.0 && rms(2.7e-6) < 1.0);
    let road = |n_min: f64| {
        with_road(&format!(
            "class = \"C\"\nn_min = {n_min:e}\nn_max = 2.0\nlength = 50.0"
        ))
    };
    rejects(
        &road(2.4e-6),
        &[],
        &["road.n_min", "road.class", "1.0", "m, more than the 1 m"],
    );
    // Just inside the bound the scenario is accepted (checked, not run: 50 m of road).
    let tmp = TempDir::new().unwrap();
    std::fs::write(tmp.path().join("ok.toml"), road(2.7e-6)).unwrap();
    std::fs::write(tmp.path().join("tiny.toml"), road(1e-160)).unwrap();
    vdyn()
        .current_dir(tmp.path())
        .args(["check", "ok.toml"])
        .assert()
        .success();
    for command in ["check", "run", "spectral", "road"] {
        let mut args = vec![command, "tiny.toml"];
        if command != "check" {
            args.extend(["-o", "out"]);
        }
        let out = vdyn().current_dir(tmp.path()).args(args).assert().code(2);
        let err = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        assert!(
            err.contains("road.n_min") && err.contains("r.m.s."),
            "{command}: {err}"
        );
    }
    assert!(!tmp.path().join("out").exists());
}

/// The `road.csv` of a scenario's road.
fn csv_of(s: &vdyn::Scenario) -> Option<String> {
    roadgen::road_csv(s.road_generator.as_ref(), &s.road)
}

#[test]
fn the_same_seed_writes_the_same_bytes_and_another_seed_another_road() {
    let road = "class = \"B\"\nlength = 30.0\nn_max = 4.0";
    let a = csv_of(&scenario(&with_road(&format!("{road}\nseed = 5")))).unwrap();
    let b = csv_of(&scenario(&with_road(&format!("{road}\nseed = 5")))).unwrap();
    let c = csv_of(&scenario(&with_road(&format!("{road}\nseed = 6")))).unwrap();
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert!(a.starts_with("distance_m,left_m,right_m\n0,0,0\n"));
    // 30 m at 1 / (10 * 4) = 0.025 m.
    assert_eq!(a.lines().count(), 1 + 1201);
    // Not a generated road: no road.csv.
    assert!(csv_of(&scenario(&format!("{VEHICLE}{RUN}"))).is_none());
    // `vdyn road` twice: the same bytes.
    let tmp = TempDir::new().unwrap();
    std::fs::write(
        tmp.path().join("r.toml"),
        with_road(&format!("{road}\nseed = 5")),
    )
    .unwrap();
    for out in ["o1", "o2"] {
        vdyn()
            .current_dir(tmp.path())
            .args(["road", "r.toml", "-o", out])
            .assert()
            .success();
    }
    let one = std::fs::read(tmp.path().join("o1/r/road.csv")).unwrap();
    let two = std::fs::read(tmp.path().join("o2/r/road.csv")).unwrap();
    assert!(one == two, "two runs of `vdyn road` differ");
    assert!(one == a.as_bytes(), "`vdyn road` and road_csv differ");
}

#[test]
fn a_profile_of_the_generated_road_runs_the_same() {
    let tmp = TempDir::new().unwrap();
    let head = "[vehicle]\npreset = \"light-truck-loaded\"\n[tire]\ncontact = \"unilateral\"\n";
    // The same window for both: by default the generated road's leaves out its fades, which
    // the profile does not know of.
    let run = "[run]\nspeed_kmh = 60.0\nduration = 3.0\n[metrics]\nwindow = \"run\"\n";
    let generated =
        format!("{head}[road]\nkind = \"iso8608\"\nclass = \"D\"\nlength = 40.0\nn_max = 5.0\nright_offset = 0.3\n{run}");
    std::fs::write(tmp.path().join("gen.toml"), &generated).unwrap();
    let s = vdyn::Scenario::from_file(&tmp.path().join("gen.toml")).unwrap();
    std::fs::write(tmp.path().join("road.csv"), csv_of(&s).unwrap()).unwrap();
    let profile =
        format!("{head}[road]\nkind = \"profile\"\nfile = \"road.csv\"\nright_offset = 0.3\n{run}");
    std::fs::write(tmp.path().join("prof.toml"), profile).unwrap();
    vdyn()
        .current_dir(tmp.path())
        .args(["run", "-q", "gen.toml", "prof.toml", "-o", "out"])
        .assert()
        .success();
    let json = |name: &str| -> serde_json::Value {
        serde_json::from_str(&read(&tmp.path().join(format!("out/{name}/summary.json")))).unwrap()
    };
    let (a, b) = (json("gen"), json("prof"));
    let mut compared = 0;
    fn walk(a: &serde_json::Value, b: &serde_json::Value, path: &str, n: &mut usize) {
        match (a, b) {
            (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
                for (k, v) in x {
                    if k != "scenario" {
                        walk(v, &y[k], &format!("{path}.{k}"), n);
                    }
                }
            }
            (serde_json::Value::Array(x), serde_json::Value::Array(y)) => {
                for (i, (v, w)) in x.iter().zip(y).enumerate() {
                    walk(v, w, &format!("{path}[{i}]"), n);
                }
            }
            (serde_json::Value::Number(x), serde_json::Value::Number(y)) => {
                let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
                assert!(
                    (x - y).abs() <= 1e-12 * (1.0 + x.abs()),
                    "{path}: {x} vs {y}"
                );
                *n += 1;
            }
            (x, y) => assert_eq!(x, y, "{path}"),
        }
    }
    walk(&a, &b, "", &mut compared);
    assert!(compared > 50, "{compared}");
    // The road did move the truck.
    assert!(a["dofs"]["xp"]["amplitude"].as_f64().unwrap() > 1e-3);
}

#[test]
fn bad_generated_roads_are_rejected_naming_the_key() {
    for (road, needles) in [
        ("class = \"Z\"", vec!["road.class", "`Z`", "A, B, C"]),
        (
            "class = \"C\"\ngd_n0 = 1e-4",
            vec!["road.gd_n0", "road.class"],
        ),
        ("length = 10.0", vec!["road.class", "missing"]),
        (
            "class = \"C\"\nn_min = 2.0\nn_max = 1.0",
            vec!["road.n_min", "road.n_max"],
        ),
        ("class = \"C\"\nn_min = 0.0", vec!["road.n_min"]),
        (
            "class = \"C\"\nn_max = 10.0\nspacing = 0.02",
            vec!["road.n_max", "road.spacing"],
        ),
        (
            "class = \"C\"\ncoherence = \"partial\"",
            vec!["road.coherence", "partial"],
        ),
        ("class = \"C\"\nwaviness = 0.0", vec!["road.waviness"]),
        // Outside the physical range (a road of 1e42 m r.m.s.; a coherence that never ended).
        (
            "class = \"C\"\nwaviness = 100.0",
            vec!["road.waviness", "100", "0.5 to 5"],
        ),
        (
            "class = \"C\"\nwaviness = 1e10",
            vec!["road.waviness", "10000000000"],
        ),
        (
            "class = \"C\"\nwaviness = 0.4",
            vec!["road.waviness", "0.5 to 5"],
        ),
        ("class = \"C\"\nlength = -5.0", vec!["road.length"]),
        ("class = \"C\"\nseed = -1", vec!["road.seed"]),
        ("class = \"C\"\nseed = 1.5", vec!["road.seed"]),
        ("gd_n0 = -1e-4", vec!["road.gd_n0"]),
        (
            "class = \"C\"\nfile = \"p.csv\"",
            vec!["road.file", "iso8608"],
        ),
    ] {
        rejects(&with_road(road), &[], &needles);
    }
}

/// The golden car's steady-state IRI for a sine `a sin(2 pi s / lambda)`, from its frequency
/// response solved here by hand: the 0.25 m moving average of the slope has amplitude
/// `a k |sin(k b/2) / (k b/2)|`, `k = 2 pi / lambda`; the relative motion `z_s - z_u` responds
/// with `|H(omega)|`, `omega = k V`; the mean of a rectified cosine is `2/pi` of its amplitude.
fn sine_iri(a: f64, lambda: f64) -> f64 {
    let (k1, k2, c, mu, v) = (653.0, 63.3, 6.0, 0.15, 80.0 / 3.6);
    let k = 2.0 * PI / lambda;
    let w = k * v;
    // [k2 - w^2 + i w c, -(k2 + i w c)] [Zs]   [0 ]
    // [-(k2 + i w c), k1 + k2 - mu w^2 + i w c] [Zu] = [k1]   (per unit input)
    type C = realfft::num_complex::Complex<f64>;
    let s = C::new(k2, w * c);
    let a11 = C::new(-w * w, 0.0) + s;
    let a22 = C::new(k1 - mu * w * w, 0.0) + s;
    let det = a11 * a22 - s * s;
    let zs = s * k1 / det;
    let zu = a11 * k1 / det;
    let h = (zs - zu).norm();
    let u = k * 0.25 / 2.0;
    let slope = a * k * (u.sin() / u).abs();
    2.0 / PI * h * slope * 1000.0
}

#[test]
fn iri_of_sines_matches_the_golden_cars_frequency_response() {
    let dx = 0.05;
    for (a, lambda) in [(0.005, 2.0), (0.01, 5.0), (0.01, 12.5), (0.02, 25.0)] {
        let n = (4000.0 / dx) as usize;
        let p: Vec<f64> = (0..=n)
            .map(|j| a * (2.0 * PI * j as f64 * dx / lambda).sin())
            .collect();
        let got = iri::iri(&p, dx).unwrap();
        let want = sine_iri(a, lambda);
        eprintln!("sine a {a} m, wavelength {lambda} m: IRI {got:.4} vs {want:.4} m/km");
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "lambda {lambda}: {got} vs {want}"
        );
    }
    assert_eq!(iri::iri(&vec![0.0; 1000], 0.25), Some(0.0));
}

/// An analytic road driven for 1e5 s at 100 km/h is 2.8e6 m: 2.8e8 samples at 1 cm (over
/// 6 GB of tracks, and a 1e8 s run asked for 2.2 TB and aborted). `vdyn road` refuses it
/// before sampling, naming `run.duration`; `check` accepts the scenario.
#[test]
fn road_command_refuses_a_road_too_long_to_sample() {
    let tmp = TempDir::new().unwrap();
    std::fs::write(
        tmp.path().join("long.toml"),
        format!(
            "{VEHICLE}[road]\nkind = \"sine\"\namplitude = 0.01\nwavelength = 5.0\n\
             [run]\nspeed_kmh = 100.0\nduration = 1e5\n"
        ),
    )
    .unwrap();
    let out = vdyn()
        .current_dir(tmp.path())
        .args(["road", "long.toml", "-o", "out"])
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(
        err.contains("run.duration") && err.contains("2e8 samples"),
        "{err}"
    );
    assert!(!tmp.path().join("out").exists());
}

#[test]
fn road_command_reports_an_analytic_road() {
    let tmp = TempDir::new().unwrap();
    let out = vdyn()
        .args(["road"])
        .arg(shipped("hole_loaded.toml"))
        .arg("-o")
        .arg(tmp.path())
        .arg("--plot")
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    assert!(stdout.contains("IRI"), "{stdout}");
    let dir = tmp.path().join("hole_loaded");
    let json: serde_json::Value = serde_json::from_str(&read(&dir.join("road.json"))).unwrap();
    // The hole is under the right wheels: the left track is flat.
    assert_eq!(json["left"]["rms_m"].as_f64(), Some(0.0));
    assert_eq!(json["left"]["iri_m_per_km"].as_f64(), Some(0.0));
    // A single obstacle (and the flat track beside it) has no spectrum: no class.
    assert!(json["left"]["class"].is_null(), "{json}");
    assert!(
        json["not_random"].as_str().unwrap().contains("hole"),
        "{json}"
    );
    // 40 km/h for 3 s: 33.33 m at 1 cm, from -start.
    let csv = read(&dir.join("road.csv"));
    assert_eq!(csv.lines().count(), 1 + 3334);
    assert!(csv.lines().nth(1).unwrap().starts_with("-2,"));
    // A 1 m x 0.15 m haversine: mean square 3 D^2 / 8 over its metre.
    let want = (3.0 * 0.15f64.powi(2) / 8.0 / 33.33).sqrt();
    let got = json["right"]["rms_m"].as_f64().unwrap();
    assert!((got / want - 1.0).abs() < 0.01, "{got} vs {want}");
    assert!(json["right"]["iri_m_per_km"].as_f64().unwrap() > 1.0);
    for f in ["road_profile.png", "road_psd.svg"] {
        assert!(std::fs::metadata(dir.join(f)).unwrap().len() > 1000, "{f}");
    }
}

#[test]
fn road_command_finds_the_class_of_the_shipped_random_road() {
    let tmp = TempDir::new().unwrap();
    vdyn()
        .args(["road"])
        .arg(shipped("iso8608_class_c_loaded.toml"))
        .arg("-o")
        .arg(tmp.path())
        .assert()
        .success();
    let json: serde_json::Value =
        serde_json::from_str(&read(&tmp.path().join("iso8608_class_c_loaded/road.json"))).unwrap();
    for side in ["left", "right"] {
        assert_eq!(json[side]["class"].as_str(), Some("C"), "{side}");
        let gd = json[side]["gd_n0_m3"].as_f64().unwrap();
        assert!((gd / 256e-6).ln().abs() < 2f64.ln(), "{side}: {gd}");
    }
}

// ---- docs/scenarios.md states the iso8608 defaults ----

#[test]
fn docs_state_the_iso8608_defaults() {
    let doc = read(&root().join("docs/scenarios.md"));
    let row = doc
        .lines()
        .find(|l| l.starts_with("| `iso8608` |"))
        .expect("a row for iso8608 in the kinds table");
    let keys = row.split('|').nth(2).unwrap();
    let value = |key: &str| -> String {
        let start = keys
            .find(&format!("`{key}` ("))
            .unwrap_or_else(|| panic!("no default for `{key}` in `{keys}`"))
            + key.len()
            + 4;
        let len = keys[start..].find(')').unwrap();
        keys[start..start + len].to_string()
    };
    let num = |key: &str| -> f64 { value(key).parse().unwrap_or_else(|_| panic!("{key}")) };
    assert_eq!(num("waviness"), defaults::ISO8608_WAVINESS);
    assert_eq!(num("n_min"), defaults::ISO8608_N_MIN);
    assert_eq!(num("n_max"), defaults::ISO8608_N_MAX);
    assert_eq!(num("length"), defaults::ISO8608_LENGTH);
    assert_eq!(value("seed"), defaults::ISO8608_SEED.to_string());
    assert_eq!(
        value("coherence"),
        format!("`{}`", defaults::ISO8608_COHERENCE)
    );
    assert_eq!(
        value("spacing"),
        format!("{}/n_max", 1.0 / defaults::ISO8608_SAMPLES_PER_WAVELENGTH)
    );
    // And the defaults take effect.
    let s = scenario(&with_road("class = \"C\""));
    let g = s.road_generator.unwrap();
    assert_eq!(g.waviness, defaults::ISO8608_WAVINESS);
    assert_eq!(g.length, defaults::ISO8608_LENGTH);
    assert_eq!(g.spacing, 1.0 / (10.0 * defaults::ISO8608_N_MAX));
    assert_eq!(g.seed, 1);
}

// --- runs that cover the road, metrics over the road -------------------------------------------

/// The loaded truck's wheelbase, m (preset light-truck-loaded: cg_to_front + cg_to_rear).
const WHEELBASE: f64 = 2.613 + 1.287;

/// `duration = "road"` ends `settle` after the rear wheels leave the last feature: at
/// (start + end + wheelbase) / v + settle, rounded up to whole output steps, then to whole RK4
/// steps; the right track's offset moves the end of the road.
#[test]
fn a_road_duration_ends_when_the_rear_wheels_have_left_the_road() {
    // A hole from 2 m to 3 m at 36 km/h (10 m/s): the rear wheels leave it at 6.9 m / 10 m/s.
    let run = |extra: &str| {
        scenario(&format!(
            "{VEHICLE}[road]\nkind = \"hole\"\nlength = 1.0\ndepth = 0.05\n{extra}\n[run]\n\
             speed_kmh = 36.0\nduration = \"road\"\n"
        ))
        .run
    };
    let r = run("");
    assert_eq!(r.settle, Some(2.0));
    assert!(
        (r.duration - (6.9 / 10.0 + 2.0)).abs() < 1e-12,
        "{}",
        r.duration
    );
    // The right track 0.7 m later: the road ends there.
    let r = run("right_offset = 0.7");
    assert!(
        (r.duration - (7.6 / 10.0 + 2.0)).abs() < 1e-12,
        "{}",
        r.duration
    );
    // Left only: the right offset is of no track that carries the hole.
    let r = run("right_offset = 0.7\nside = \"left\"");
    assert!(
        (r.duration - (6.9 / 10.0 + 2.0)).abs() < 1e-12,
        "{}",
        r.duration
    );
    // 0.69 s + 0.5 s = 1.19 s: 297.5 output steps of 4 ms -> 298 (1.192 s), which is 397.3 RK4
    // steps of 3 ms -> 398 (1.194 s).
    let s = scenario(&format!(
        "{VEHICLE}[road]\nkind = \"hole\"\nlength = 1.0\ndepth = 0.05\n[run]\nspeed_kmh = 36.0\n\
         duration = \"road\"\nsettle = 0.5\nstep = 0.003\noutput_step = 0.004\n"
    ));
    assert!((s.run.duration - 1.194).abs() < 1e-12, "{}", s.run.duration);
    assert_eq!(s.run.steps(), 398);
    // A generated road ends at start + length.
    let s = scenario(&format!(
        "{VEHICLE}[road]\nkind = \"iso8608\"\nclass = \"C\"\nlength = 30.0\n[run]\n\
         speed_kmh = 36.0\nduration = \"road\"\nsettle = 0.0\n"
    ));
    assert!(
        (s.run.duration - 35.9 / 10.0).abs() < 1e-12,
        "{}",
        s.run.duration
    );
}

/// A sweep over the speed drives the same road at every speed: each case's duration is
/// computed for its own speed.
#[test]
fn a_speed_sweep_of_a_road_duration_drives_the_whole_road_at_every_speed() {
    let text = format!(
        "{VEHICLE}[road]\nkind = \"iso8608\"\nclass = \"C\"\nlength = 100.0\n[run]\n\
         speed_kmh = 60.0\nduration = \"road\"\n"
    );
    let dir = root().join("scenarios");
    let source = vdyn::scenario::ScenarioSource::new(text, &dir.join("t.toml"), &dir).unwrap();
    for kmh in [18.0, 36.0, 72.0, 108.0] {
        let s = source.with_numbers(&[("run.speed_kmh", kmh)]).unwrap();
        let v = kmh / 3.6;
        // Rear wheels off the road's end (2 m + 100 m + wheelbase), then 2 s, on the 1 ms grid.
        let expected = ((102.0 + WHEELBASE) / v + 2.0) * 1000.0;
        assert!(
            (s.run.duration * 1000.0 - expected.ceil()).abs() < 1e-6,
            "{kmh} km/h: {} s",
            s.run.duration
        );
        let w = s.metrics_window;
        // Fade-ins of 5 m: all four wheels on [7, 97] m from (7 + wheelbase) / v to 97 / v.
        assert!((w.from - (7.0 + WHEELBASE) / v).abs() < 1e-12, "{w:?}");
        assert!((w.to - 97.0 / v).abs() < 1e-12, "{w:?}");
    }
}

/// The r.m.s. values and the comfort metrics are taken over the window, the extremes over the
/// whole run: both recomputed here from every step of the run.
#[test]
fn rms_and_comfort_are_taken_over_the_window_and_extremes_over_the_run() {
    // 30 m of road at 36 km/h: fades of 3 m, all four wheels on [5, 29] m from 0.89 s to 2.9 s.
    let text = |window: &str| {
        format!(
            "{VEHICLE}[road]\nkind = \"iso8608\"\nclass = \"D\"\nlength = 30.0\nseed = 3\n\
             [run]\nspeed_kmh = 36.0\nduration = \"road\"\nsettle = 0.5\n{window}\n\
             [comfort]\npoints = [{{ name = \"seat\", behind_front_axle = 1.113, \
             left_of_centre = 0.4, above_cg = 0.7 }}]\n"
        )
    };
    let sim = vdyn::Simulation::prepare(scenario(&text(""))).unwrap();
    let (t0, t1) = ((5.0 + WHEELBASE) / 10.0, 2.9);
    let w = sim.scenario.metrics_window;
    assert!(
        (w.from - t0).abs() < 1e-12 && (w.to - t1).abs() < 1e-12,
        "{w:?}"
    );
    let (summary, _) = sim.run_summary().unwrap();
    assert_eq!((summary.window.from, summary.window.to), (w.from, w.to));
    // Every RK4 step: xp about its initial value, and the seat's vertical acceleration through
    // the ISO 2631-1 Wk weighting from the start, squared within the window only.
    let eq = sim.equilibrium;
    // The seat in the centre-of-mass frame (its conversion is tested with the seat keys).
    let (px, py) = (
        sim.scenario.comfort_points[0].x,
        sim.scenario.comfort_points[0].y,
    );
    assert!((px - 1.5).abs() < 1e-12 && py == 0.4, "{px} {py}");
    let mut wk = vdyn::comfort::AxisEvaluator::for_axis(vdyn::comfort::Axis::Z, 1.0e4).unwrap();
    let (mut sum, mut sum_w, mut n, mut largest) = (0.0, 0.0, 0usize, 0.0_f64);
    sim.run_with(&mut common::Each(|s: &vdyn::integrate::Sample| {
        let d = s.y[4] - eq[4];
        largest = largest.max(d.abs());
        // Small angle (docs/model.md): a_z = xp'' - x theta1'' + y theta2''.
        let az = s.dy[11] - px * s.dy[12] + py * s.dy[13];
        let aw = wk.push(az);
        if s.t >= t0 - 1e-9 && s.t <= t1 + 1e-9 {
            sum += d * d;
            sum_w += aw * aw;
            n += 1;
        }
    }))
    .unwrap();
    let rms = (sum / n as f64).sqrt();
    let xp = summary.dofs.0[4];
    assert!((xp.rms - rms).abs() < 1e-12 * rms, "{} vs {rms}", xp.rms);
    assert!(
        (xp.amplitude - largest).abs() < 1e-15,
        "{} vs {largest}",
        xp.amplitude
    );
    let comfort = summary.comfort.as_ref().unwrap();
    let z = comfort.0[0].axes.get(vdyn::comfort::Axis::Z).unwrap();
    let aw = (sum_w / n as f64).sqrt();
    assert!((z.aw - aw).abs() < 1e-9 * aw, "{} vs {aw}", z.aw);
    assert!(
        (z.duration_s - n as f64 * 1e-4).abs() < 1e-9,
        "{}",
        z.duration_s
    );
    // "run" takes the whole run: a different r.m.s., the same extremes.
    let whole = vdyn::Simulation::prepare(scenario(&text("[metrics]\nwindow = \"run\"")))
        .unwrap()
        .run_summary()
        .unwrap()
        .0;
    assert_eq!(whole.window.from, 0.0);
    assert_eq!(whole.window.to, sim.scenario.run.duration);
    assert_eq!(whole.dofs.0[4].amplitude, xp.amplitude);
    assert_eq!(whole.dofs.0[4].max, xp.max);
    assert!(
        whole.dofs.0[4].rms < 0.9 * xp.rms,
        "{} {}",
        whole.dofs.0[4].rms,
        xp.rms
    );
    // An interval written in the file is taken as it is.
    let part = scenario(&text("[metrics]\nwindow = { from = 1.0, to = 2.5 }"));
    assert_eq!(
        (part.metrics_window.from, part.metrics_window.to),
        (1.0, 2.5)
    );
}

/// Runs that cannot cover the road and windows that are empty or outside the run are bad input
/// naming the key.
#[test]
fn impossible_road_durations_and_windows_are_bad_input() {
    let hole = "[road]\nkind = \"hole\"\nlength = 1.0\ndepth = 0.05\n";
    let iso = "[road]\nkind = \"iso8608\"\nclass = \"C\"\nlength = 100.0\n";
    let case = |road: &str, run: &str, extra: &str| format!("{VEHICLE}{road}[run]\n{run}\n{extra}");
    let cases: &[(String, &[&str])] = &[
        (
            case("", "speed_kmh = 40.0\nduration = \"road\"", ""),
            &["run.duration", "flat"],
        ),
        (
            case(hole, "speed_kmh = 0.0\nduration = \"road\"", ""),
            &["run.duration", "speed_kmh is 0"],
        ),
        (
            case(hole, "speed_kmh = 1e-320\nduration = \"road\"", ""),
            &["run.duration", "after inf s", "a larger speed"],
        ),
        (
            case(
                "[road]\nkind = \"cobblestone\"\n",
                "speed_kmh = 30.0\nduration = \"road\"",
                "",
            ),
            &["run.duration", "never ends"],
        ),
        (
            case(hole, "speed_kmh = 40.0\nduration = 2.0\nsettle = 1.0", ""),
            &["run.settle", "duration = \"road\""],
        ),
        (
            case(
                hole,
                "speed_kmh = 40.0\nduration = \"road\"\nsettle = -1.0",
                "",
            ),
            &["run.settle", ">= 0"],
        ),
        (
            case(hole, "speed_kmh = 40.0\nduration = \"later\"", ""),
            &["run.duration", "\"road\""],
        ),
        (
            case(
                hole,
                "speed_kmh = 40.0\nduration = 2.0",
                "[metrics]\nwindow = { from = 1.0, to = 3.0 }",
            ),
            &["metrics.window", "to <= 2 s"],
        ),
        (
            case(
                hole,
                "speed_kmh = 40.0\nduration = 2.0",
                "[metrics]\nwindow = { from = 1.0, to = 1.0 }",
            ),
            &["metrics.window", "from < to"],
        ),
        (
            case(
                hole,
                "speed_kmh = 40.0\nduration = 2.0",
                "[metrics]\nwindow = { from = 1.0 }",
            ),
            &["metrics.window", "to"],
        ),
        (
            case(
                hole,
                "speed_kmh = 40.0\nduration = 2.0",
                "[metrics]\nwindow = \"road\"",
            ),
            &["metrics.window", "shorter than the wheelbase"],
        ),
        (
            case(
                iso,
                "speed_kmh = 40.0\nduration = 3.0",
                "[metrics]\nwindow = \"road\"",
            ),
            &[
                "metrics.window",
                "run.duration is 3 s",
                "duration = \"road\"",
            ],
        ),
        (
            case(
                iso,
                "speed_kmh = 40.0\nduration = 3.0",
                "[metrics]\nwindow = \"all\"",
            ),
            &["metrics.window", "\"run\", \"road\""],
        ),
    ];
    for (toml, needles) in cases {
        rejects(toml, &[], needles);
    }
}

/// The shipped random-road scenarios drive their whole road and take their metrics over it.
#[test]
fn the_shipped_random_road_runs_cover_the_road() {
    let tmp = TempDir::new().unwrap();
    vdyn()
        .args(["run", "-q", "-o"])
        .arg(tmp.path())
        .arg(shipped("iso8608_class_c_loaded.toml"))
        .assert()
        .success();
    let summary: serde_json::Value = serde_json::from_str(&read(
        &tmp.path().join("iso8608_class_c_loaded/summary.json"),
    ))
    .unwrap();
    // 60 km/h: rear wheels off 2 m + 200 m + wheelbase after 12.354 s, then 2 s; all four
    // wheels on [7, 197] m (5 m fades) from 10.9 m / v to 197 m / v.
    let v = 60.0 / 3.6;
    assert!(
        (summary["duration"].as_f64().unwrap() - 14.354).abs() < 1e-9,
        "{summary}"
    );
    let w = &summary["window"];
    assert!(
        (w["from_s"].as_f64().unwrap() - (7.0 + WHEELBASE) / v).abs() < 1e-9,
        "{w}"
    );
    assert!(
        (w["to_s"].as_f64().unwrap() - 197.0 / v).abs() < 1e-9,
        "{w}"
    );
    for name in ["iso8608_class_c_loaded", "iso8608_class_c_unloaded"] {
        let text = read(&shipped(&format!("{name}.toml")));
        assert!(text.contains("duration = \"road\""), "{name}");
    }
}
