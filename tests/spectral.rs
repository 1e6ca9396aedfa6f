//! The spectral method (`vdyn spectral`, `vdyn::analysis::spectral`) against a time-domain run
//! of the linear model on a long generated road, against closed forms (a road band so long in
//! wavelength that the vehicle follows it, a band so narrow that the weighting is one number of
//! ISO 2631-1 Table 3), against the in-phase frequency response for identical tracks, and the
//! command's input errors and files.

use crate::common;

use common::{read, shipped, sim, vdyn, Each};
use std::f64::consts::PI;
use tempfile::TempDir;
use vdyn::analysis::frf::{self, FrfInput};
use vdyn::analysis::spectral::{self, Spectral, DEFAULT_POINTS};
use vdyn::analysis::Linearisation;
use vdyn::comfort::{Axis, AxisEvaluator};
use vdyn::integrate::Sample;
use vdyn::Simulation;

/// ISO 8608 Table 3: `Gd(n0)` of class C, m^3, at `n0 = 0.1` cycles/m.
const GD_C: f64 = 256e-6;
const N0: f64 = 0.1;

/// The linear loaded truck (linear curves, bilateral tyres, no stops) at `speed_kmh` on a class C
/// road of `road` (the rest of `[road]`), with two seat points, `run` appended.
fn linear_truck(road: &str, speed_kmh: f64, run: &str) -> String {
    format!(
        r#"name = "spectral_linear"
[vehicle]
preset = "light-truck-loaded"
front.bump_stop = "none"
front.rebound_stop = "none"
rear.bump_stop = "none"
rear.rebound_stop = "none"
[tire]
contact = "bilateral"
[suspension]
model = "linear"
[road]
kind = "iso8608"
class = "C"
waviness = 2.0
{road}
[run]
speed_kmh = {speed_kmh}
{run}
[comfort]
points = [{{ name = "driver", behind_front_axle = 1.013, left_of_centre = 0.45, above_cg = 0.6 }}, {{ name = "rear", behind_front_axle = 4.113, left_of_centre = -0.6, above_cg = 0.4 }}]
"#
    )
}

fn value(s: &Spectral, name: &str) -> f64 {
    let k = s
        .quantities
        .iter()
        .position(|q| q.name == name)
        .unwrap_or_else(|| panic!("no quantity {name}"));
    s.rms[k]
}

// --- the time-domain run -------------------------------------------------------------------

/// Length of the road of the agreement test, m, and its speed.
const LONG_ROAD: f64 = 2000.0;
const SPEED_KMH: f64 = 72.0;
/// The step; its rate (2 kHz) is the comfort filters' rate too.
const STEP: f64 = 5.0e-4;

/// r.m.s. over the steady part of a run of `sim` (both axles on the road past its fade-in and
/// `settle` m more, the front axle not yet at the fade-out), about the static values: every
/// quantity of `names` (the spectral method's), the weighted accelerations per point and axis,
/// and `av` per point.
struct TimeDomain {
    rms: Vec<(String, f64)>,
    aw: Vec<[f64; 5]>,
}

fn time_domain(sim: &Simulation, names: &[String], settle: f64) -> TimeDomain {
    let s = &sim.scenario;
    let v = s.run.speed();
    let wheelbase = s.vehicle.cg_to_front + s.vehicle.cg_to_rear;
    let fade = vdyn::roadgen::iso8608::FADE_LENGTH;
    let length = s.road_generator.as_ref().expect("generated road").length;
    // The front axle is at road distance v t - start; the rear one wheelbase behind it.
    let t0 = (s.road.start + wheelbase + fade + settle) / v;
    let t1 = (s.road.start + length - fade) / v;
    assert!(t1 <= s.run.duration && t0 < t1);
    let reference = sim.reference();
    let eq = sim.equilibrium;
    let seats: Vec<[f64; 3]> = s.comfort_points.iter().map(|p| [p.x, p.y, p.z]).collect();
    let rate = 1.0 / s.run.step;
    let mut filters: Vec<[AxisEvaluator; 5]> = seats
        .iter()
        .map(|_| Axis::ALL.map(|a| AxisEvaluator::for_axis(a, rate).expect("rate")))
        .collect();
    let nq = 7 + 4 + 4 + 5 * seats.len();
    let mut sums = vec![0.0; nq];
    let mut wsums = vec![[0.0; 5]; seats.len()];
    let mut count = 0usize;
    let mut observe = |sample: &Sample| {
        let y = sample.y;
        let a = &sample.dy[7..];
        let mut vals = Vec::with_capacity(nq);
        vals.extend((0..7).map(|i| y[i] - eq[i]));
        vals.extend((0..4).map(|i| sample.rec.susp_defl[i] - reference.static_deflection[i]));
        vals.extend((0..4).map(|i| -sample.rec.tire_force[i] - reference.static_load[i]));
        let mut point_acc = Vec::with_capacity(seats.len());
        for &[x, yp, z] in &seats {
            // Small angle, paper Eq. (2) conventions: a_x = z theta1'', a_y = -z theta2'',
            // a_z = xp'' - x theta1'' + y theta2'', roll theta2'', pitch theta1''.
            let acc = [z * a[5], -z * a[6], a[4] - x * a[5] + yp * a[6], a[6], a[5]];
            vals.extend(acc);
            point_acc.push(acc);
        }
        let inside = sample.t >= t0 && sample.t <= t1;
        for (p, acc) in point_acc.iter().enumerate() {
            for (k, f) in filters[p].iter_mut().enumerate() {
                let w = f.push(acc[k]);
                if inside {
                    wsums[p][k] += w * w;
                }
            }
        }
        if inside {
            for (s, v) in sums.iter_mut().zip(&vals) {
                *s += v * v;
            }
            count += 1;
        }
    };
    sim.run_with(&mut Each(|s: &Sample| observe(s)))
        .expect("run succeeds");
    assert!(count > 1000);
    let n = count as f64;
    TimeDomain {
        rms: names
            .iter()
            .cloned()
            .zip(sums.iter().map(|s| (s / n).sqrt()))
            .collect(),
        aw: wsums.iter().map(|w| w.map(|s| (s / n).sqrt())).collect(),
    }
}

#[test]
fn spectral_method_agrees_with_a_long_time_domain_run_of_the_linear_model() {
    // 2 km of class C road, 0.01 .. 3 cycles/m (3 samples of 1/30 m per shortest wave: the
    // profile's linear interpolation passes its shortest waves at 97 %), isotropic tracks, at
    // 72 km/h: 0.2 .. 60 Hz.
    let road = format!(
        "n_min = 0.01\nn_max = 3.0\nlength = {LONG_ROAD}\nseed = 11\ncoherence = \"isotropic\""
    );
    let run = format!("duration = 100.0\nstep = {STEP:e}\noutput_step = {STEP:e}");
    let sim = sim(&linear_truck(&road, SPEED_KMH, &run));
    let started = std::time::Instant::now();
    let s = spectral::spectral(&sim.scenario, &sim.model, &sim.equilibrium, DEFAULT_POINTS)
        .expect("spectral");
    eprintln!(
        "spectral method: {:.1} ms (this build)",
        started.elapsed().as_secs_f64() * 1e3
    );
    let names: Vec<String> = s.quantities.iter().map(|q| q.name.clone()).collect();
    // 60 m (3 s) past the fade-in before measuring: the slowest mode (body bounce, about 1.2 Hz,
    // 25 % damping) has decayed by e^-6 by then.
    let td = time_domain(&sim, &names, 60.0);
    let mut worst: (f64, String) = (0.0, String::new());
    let mut check = |what: String, time: f64, spec: f64, tol: f64| {
        let ratio = time / spec;
        eprintln!("{what:<24} time {time:>12.6e}  spectral {spec:>12.6e}  ratio {ratio:.4}");
        assert!(
            (ratio - 1.0).abs() < tol,
            "{what}: time domain {time} vs spectral {spec} (ratio {ratio})"
        );
        if (ratio - 1.0).abs() > worst.0 {
            worst = ((ratio - 1.0).abs(), what);
        }
    };
    for ((name, time), spec) in td.rms.iter().zip(&s.rms) {
        check(name.clone(), *time, *spec, 0.05);
    }
    let static_load = sim.reference().static_load;
    for (i, (load, dlc)) in static_load
        .iter()
        .zip(s.dynamic_load_coefficient)
        .enumerate()
    {
        let time = td.rms[7 + 4 + i].1 / load;
        check(format!("dlc{}", i + 1), time, dlc, 0.05);
    }
    for (p, c) in s.comfort.iter().enumerate() {
        for (k, axis) in Axis::ALL.into_iter().enumerate() {
            check(
                format!("aw_{}_{}", c.name, axis.name()),
                td.aw[p][k],
                c.aw[k],
                0.05,
            );
        }
        let av_time = Axis::ALL
            .into_iter()
            .enumerate()
            .map(|(k, a)| (a.comfort_factor() * td.aw[p][k]).powi(2))
            .sum::<f64>()
            .sqrt();
        check(format!("av_{}", c.name), av_time, c.metrics.av, 0.05);
    }
    eprintln!("largest deviation: {:.2} % ({})", worst.0 * 100.0, worst.1);
}

/// The summary of a run that covers the road (`duration = "road"`, metrics over the `"road"`
/// window, the default of a generated road) agrees with the spectral method at every speed of
/// a sweep, and rises with the speed as the spectral values do. With a fixed duration the
/// slow runs would cover part of the road and the fast ones dilute their r.m.s. with flat road.
#[test]
fn a_road_covering_run_agrees_with_the_spectral_method_at_every_speed() {
    // 1 km of class C road, 0.01 .. 3 cycles/m, isotropic tracks.
    let road = "n_min = 0.01\nn_max = 3.0\nlength = 1000.0\nseed = 11\ncoherence = \"isotropic\"";
    let run = format!("duration = \"road\"\nstep = {STEP:e}\noutput_step = 0.01");
    let mut previous = (0.0, 0.0);
    for speed in [30.0, 60.0, 90.0] {
        let sim = sim(&linear_truck(road, speed, &run));
        let spec = spectral::spectral(&sim.scenario, &sim.model, &sim.equilibrium, DEFAULT_POINTS)
            .expect("spectral");
        let (summary, _) = sim.run_summary().expect("run");
        let comfort = summary.comfort.as_ref().expect("seat points");
        let av_time = comfort.0[0].combined.av;
        let av_spec = spec.comfort[0].metrics.av;
        let bounce_time = summary.dofs.0[4].rms;
        let bounce_spec = value(&spec, "xp");
        let w = summary.window;
        eprintln!(
            "{speed} km/h: {} s, window {:.3} .. {:.3} s: driver av time {av_time:.4} spectral \
             {av_spec:.4} ({:+.2} %), xp rms time {bounce_time:.5e} spectral {bounce_spec:.5e} \
             ({:+.2} %)",
            summary.duration,
            w.from,
            w.to,
            100.0 * (av_time / av_spec - 1.0),
            100.0 * (bounce_time / bounce_spec - 1.0)
        );
        assert!(
            (av_time / av_spec - 1.0).abs() < 0.08,
            "{speed} km/h: av {av_time} vs {av_spec}"
        );
        assert!(
            (bounce_time / bounce_spec - 1.0).abs() < 0.08,
            "{speed} km/h: xp rms {bounce_time} vs {bounce_spec}"
        );
        assert!(
            av_time > previous.0 && bounce_time > previous.1,
            "{speed} km/h: av {av_time} and xp rms {bounce_time} do not rise from {previous:?}"
        );
        previous = (av_time, bounce_time);
    }
}

// --- closed forms ----------------------------------------------------------------------------

#[test]
fn on_waves_kilometres_long_the_vehicle_follows_the_road() {
    // 5 .. 10 km waves at 72 km/h (0.002 .. 0.004 Hz), identical tracks: the whole vehicle rides
    // the road quasi-statically (its lowest mode is near 1 Hz), so every wheel and the body move
    // as the road, H = 1, and the centre of mass accelerates as its second derivative, H = -w^2:
    // with Gd = Gd(n0) n0^2 n^-2 (w = 2),
    //   sigma_z^2 = int Gd dn = Gd(n0) n0^2 (1/n_min - 1/n_max),
    //   sigma_a^2 = int (2 pi v n)^4 Gd dn = (2 pi v)^4 Gd(n0) n0^2 (n_max^3 - n_min^3) / 3.
    let (n_min, n_max) = (1.0e-4, 2.0e-4);
    let toml = format!(
        r#"[vehicle]
preset = "light-truck-loaded"
[tire]
contact = "bilateral"
[suspension]
model = "linear"
[road]
kind = "iso8608"
class = "C"
n_min = {n_min:e}
n_max = {n_max:e}
coherence = "identical"
[run]
speed_kmh = 72.0
duration = 1.0
[comfort]
points = [{{ name = "cg", behind_front_axle = 2.613, left_of_centre = 0.0, above_cg = 0.0 }}]
"#
    );
    let sim = sim(&toml);
    let s = spectral::spectral(&sim.scenario, &sim.model, &sim.equilibrium, DEFAULT_POINTS)
        .expect("spectral");
    let v = 20.0;
    let sigma_z = (GD_C * N0 * N0 * (1.0 / n_min - 1.0 / n_max)).sqrt();
    let sigma_a =
        ((2.0 * PI * v).powi(4) * GD_C * N0 * N0 * (n_max.powi(3) - n_min.powi(3)) / 3.0).sqrt();
    for name in ["x1", "x2", "x3", "x4", "xp"] {
        let r = value(&s, name);
        assert!((r / sigma_z - 1.0).abs() < 1e-4, "{name}: {r} vs {sigma_z}");
    }
    let a = value(&s, "a_cg_z");
    assert!((a / sigma_a - 1.0).abs() < 1e-3, "a_cg_z: {a} vs {sigma_a}");
    // Identical tracks do not roll the vehicle; the suspension barely moves.
    assert!(value(&s, "theta2") < 1e-9 * sigma_z, "roll");
    for i in 1..=4 {
        assert!(value(&s, &format!("susp_defl{i}")) < 1e-3 * sigma_z);
    }
}

#[test]
fn in_a_narrow_band_the_weighted_rms_is_the_weighting_times_the_rms() {
    // 0.1995 .. 0.2005 cycles/m at 72 km/h is 3.99 .. 4.01 Hz: aw / a = |Wk(4 Hz)| = 0.967 and,
    // for the fore-aft axis, |Wd(4 Hz)| = 0.512 (ISO 2631-1:1997 Table 3, three digits).
    let road = "n_min = 0.1995\nn_max = 0.2005\nlength = 200.0\ncoherence = \"isotropic\"";
    let sim = sim(&linear_truck(road, 72.0, "duration = 1.0"));
    let s = spectral::spectral(&sim.scenario, &sim.model, &sim.equilibrium, DEFAULT_POINTS)
        .expect("spectral");
    let driver = &s.comfort[0];
    let z = driver.aw[2] / value(&s, "a_driver_z");
    assert!((z / 0.967 - 1.0).abs() < 0.01, "Wk(4 Hz) = {z}");
    let x = driver.aw[0] / value(&s, "a_driver_x");
    assert!((x / 0.512 - 1.0).abs() < 0.01, "Wd(4 Hz) = {x}");
    // av combines the axes as ISO 2631-1 8.2 does: k = 1, 1, 1, 0.63, 0.40.
    let k = [1.0, 1.0, 1.0, 0.63, 0.40];
    let av = (0..5)
        .map(|i| (k[i] * driver.aw[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!((driver.metrics.av / av - 1.0).abs() < 1e-12);
}

#[test]
fn identical_tracks_give_the_in_phase_frequency_response() {
    // With coherence 1 the two-track formula is |H_L + H_R|^2 Gd: the response to both tracks in
    // phase (`FrfInput::Road`), integrated here over the same grid.
    let road = "n_min = 0.02\nn_max = 5.0\nlength = 200.0\ncoherence = \"identical\"";
    let sim = sim(&linear_truck(road, 60.0, "duration = 1.0"));
    let points = 500;
    let s =
        spectral::spectral(&sim.scenario, &sim.model, &sim.equilibrium, points).expect("spectral");
    let v = 60.0 / 3.6;
    let delay = sim.scenario.vehicle.cg_to_front + sim.scenario.vehicle.cg_to_rear;
    let n = frf::log_frequencies(0.02, 5.0, points);
    let f: Vec<f64> = n.iter().map(|n| v * n).collect();
    let lin = Linearisation::at(&sim.model, &sim.equilibrium).unwrap();
    let h = frf::response(
        &sim.model,
        &lin,
        FrfInput::Road { delay: delay / v },
        [0.0, 0.0],
        &f,
    );
    let names = frf::output_names();
    for (k, name) in names.iter().enumerate().take(7 + 4) {
        let psd: Vec<f64> = n
            .iter()
            .zip(&h)
            .map(|(n, r)| GD_C * (n / N0).powi(-2) * r[k].norm_sqr())
            .collect();
        let want = n
            .windows(2)
            .zip(psd.windows(2))
            .map(|(n, p)| 0.5 * (p[0] + p[1]) * (n[1] - n[0]))
            .sum::<f64>()
            .sqrt();
        let got = value(&s, name);
        if name == "theta2" {
            assert!(got < 1e-9 * value(&s, "theta1"), "roll {got}");
        } else {
            assert!((got / want - 1.0).abs() < 1e-9, "{name}: {got} vs {want}");
        }
    }
}

// --- the command -----------------------------------------------------------------------------

#[test]
fn a_road_that_is_not_iso8608_is_bad_input() {
    let tmp = TempDir::new().unwrap();
    let assert = vdyn()
        .args(["spectral"])
        .arg(shipped("hole_loaded.toml"))
        .arg("-o")
        .arg(tmp.path().join("out"))
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
    assert!(stderr.contains("iso8608"), "{stderr}");
    assert!(stderr.contains("hole"), "{stderr}");
    assert!(!tmp.path().join("out").exists());
    // A generated road at standstill has no time frequencies.
    let case = tmp.path().join("still.toml");
    std::fs::write(
        &case,
        "[vehicle]\npreset = \"light-truck-loaded\"\n[road]\nkind = \"iso8608\"\nclass = \"B\"\n\
         [run]\nspeed_kmh = 0.0\nduration = 1.0\n",
    )
    .unwrap();
    let assert = vdyn()
        .arg("spectral")
        .arg(&case)
        .arg("-o")
        .arg(tmp.path().join("out"))
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
    assert!(stderr.contains("speed_kmh"), "{stderr}");
    vdyn()
        .args(["spectral", "--points", "1"])
        .arg(shipped("iso8608_class_c_loaded.toml"))
        .assert()
        .code(2);
}

#[test]
fn the_command_writes_json_and_psds_of_one_schema() {
    let tmp = TempDir::new().unwrap();
    let toml = linear_truck(
        "n_min = 0.02\nn_max = 5.0\nlength = 200.0\ncoherence = \"isotropic\"",
        60.0,
        "duration = 1.0",
    );
    let case = tmp.path().join("case.toml");
    std::fs::write(&case, &toml).unwrap();
    let out = tmp.path().join("out");
    let assert = vdyn()
        .arg("spectral")
        .arg(&case)
        .arg("-o")
        .arg(&out)
        .args(["--points", "400", "--plot"])
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).into_owned();
    assert!(stdout.contains("a_driver_z"), "{stdout}");
    let dir = out.join("spectral_linear");
    let json: serde_json::Value =
        serde_json::from_str(&read(&dir.join("spectral.json"))).expect("json");
    let csv = read(&dir.join("spectral_psd.csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 400);
    assert_eq!(&header[..2], &["n_cycles_per_m", "f_hz"]);
    // f = v n.
    for r in &rows {
        assert!((r[1] - r[0] * 60.0 / 3.6).abs() < 1e-9 * r[1]);
    }
    assert!((rows[0][0] - 0.02).abs() < 1e-12 && (rows[399][0] - 5.0).abs() < 1e-12);
    // Every r.m.s. of the JSON is the square root of the integral of its CSV column, and the
    // columns are the JSON's keys, then the weighted accelerations.
    let rms = json["rms"].as_object().expect("rms");
    let keys: Vec<&str> = header[2..2 + rms.len()].to_vec();
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, rms.keys().map(|k| k.as_str()).collect::<Vec<_>>());
    let integral = |j: usize| {
        rows.windows(2)
            .map(|w| 0.5 * (w[0][j] + w[1][j]) * (w[1][0] - w[0][0]))
            .sum::<f64>()
            .sqrt()
    };
    for (j, key) in keys.iter().enumerate() {
        let want = rms[*key].as_f64().unwrap();
        let got = integral(2 + j);
        assert!((got - want).abs() <= 1e-9 * want.max(1e-300), "{key}");
    }
    for point in ["driver", "rear"] {
        for axis in ["x", "y", "z", "roll", "pitch"] {
            let name = format!("a_{point}_{axis}_weighted");
            let j = header.iter().position(|h| *h == name).expect(&name);
            let want = json["comfort"][point][axis].as_f64().unwrap();
            assert!((integral(j) - want).abs() <= 1e-9 * want, "{name}");
        }
        assert!(json["comfort"][point]["av"].as_f64().unwrap() > 0.0);
    }
    // The dynamic load coefficient is the load's r.m.s. over the static load.
    for i in 1..=4 {
        let dlc = json["dynamic_load_coefficient"][i.to_string()]
            .as_f64()
            .unwrap();
        let load = rms[&format!("tire_load{i}")].as_f64().unwrap();
        let stat = json["static_load_n"][i.to_string()].as_f64().unwrap();
        assert!((dlc - load / stat).abs() < 1e-12 * dlc);
    }
    // The loaded truck's static loads add up to its weight.
    let weight: f64 = (1..=4)
        .map(|i| json["static_load_n"][i.to_string()].as_f64().unwrap())
        .sum();
    let m: f64 = sim(&toml).model.mass_diagonal()[..5].iter().sum();
    assert!(
        (weight / (m * 9.81) - 1.0).abs() < 1e-6,
        "{weight} vs {}",
        m * 9.81
    );
    assert!(dir.join("spectral_psd.png").exists() && dir.join("spectral_psd.svg").exists());
}

#[test]
fn the_shipped_random_road_runs() {
    let tmp = TempDir::new().unwrap();
    let assert = vdyn()
        .arg("spectral")
        .arg(shipped("iso8608_class_c_loaded.toml"))
        .arg("-o")
        .arg(tmp.path())
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).into_owned();
    // Its tyres are unilateral and its curves nonlinear: the method says what it assumes.
    assert!(stdout.contains("unilateral"), "{stdout}");
    assert!(stdout.contains("statistical linearisation"), "{stdout}");
    let json: serde_json::Value = serde_json::from_str(&read(
        &tmp.path().join("iso8608_class_c_loaded/spectral.json"),
    ))
    .unwrap();
    let x1 = json["rms"]["x1"].as_f64().unwrap();
    // The wheel follows the road below its hop frequency: its r.m.s. is close to the road's,
    // sqrt(Gd(n0) n0^2 (1/n_min - 1/n_max)) over 0.01 .. 10 cycles/m.
    let road = (GD_C * N0 * N0 * (1.0 / 0.01 - 1.0 / 10.0)).sqrt();
    assert!((x1 / road - 1.0).abs() < 0.05, "{x1} vs {road}");
}
