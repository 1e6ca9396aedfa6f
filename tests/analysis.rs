//! Modal analysis and frequency response against analytic solutions and time integration.

use crate::common;

use assert_cmd::Command;
use common::{sim, trajectory};
use predicates::prelude::*;
use vdyn::analysis::frf::{self, FrfInput};
use vdyn::analysis::modes::modes;
use vdyn::analysis::Linearisation;

/// A truck reduced to four identical quarter cars: centre of mass midway, identical linear
/// axles, no damping. Its bounce and in-phase wheel-hop frequencies are those of the 2-DOF
/// quarter car with sprung mass m_p / 4.
fn quarter_car_toml(mp: f64, mu: f64, ks: f64, kt: f64) -> String {
    format!(
        "[vehicle]\nsprung_mass = {mp}\ncg_to_front = 1.5\ncg_to_rear = 1.5\ntrack = 1.6\n\
         roll_inertia = 900.0\npitch_inertia = 2500.0\n\
         front = {{ unsprung_mass = {mu}, tire_stiffness = {kt}, tire_damping = 0.0, spring = {ks}, damper = 0.0 }}\n\
         rear = {{ unsprung_mass = {mu}, tire_stiffness = {kt}, tire_damping = 0.0, spring = {ks}, damper = 0.0 }}\n\
         [run]\nspeed_kmh = 0.0\nduration = 1.0\n"
    )
}

/// Analytic quarter car: ms mu w^4 - (ms (ks + kt) + mu ks) w^2 + ks kt = 0.
fn quarter_car_hz(ms: f64, mu: f64, ks: f64, kt: f64) -> (f64, f64) {
    let a = ms * mu;
    let b = -(ms * (ks + kt) + mu * ks);
    let c = ks * kt;
    let disc = (b * b - 4.0 * a * c).sqrt();
    let to_hz = |w2: f64| w2.sqrt() / (2.0 * std::f64::consts::PI);
    (
        to_hz((-b - disc) / (2.0 * a)),
        to_hz((-b + disc) / (2.0 * a)),
    )
}

#[test]
fn quarter_car_frequencies_match_the_analytic_two_dof_solution() {
    let (mp, mu, ks, kt) = (1600.0, 40.0, 30_000.0, 200_000.0);
    let s = sim(&quarter_car_toml(mp, mu, ks, kt));
    let ms = modes(&Linearisation::at(&s.model, &s.equilibrium).unwrap());
    let (f1, f2) = quarter_car_hz(mp / 4.0, mu, ks, kt);
    let bounce = ms
        .iter()
        .find(|m| m.name == "bounce")
        .expect("a bounce mode");
    assert!(
        (bounce.natural_frequency_hz / f1 - 1.0).abs() < 1e-9,
        "{} vs {f1}",
        bounce.natural_frequency_hz
    );
    let hop = ms
        .iter()
        .filter(|m| m.name.contains("in phase"))
        .map(|m| m.natural_frequency_hz)
        .min_by(|a, b| (a - f2).abs().total_cmp(&(b - f2).abs()))
        .unwrap();
    assert!((hop / f2 - 1.0).abs() < 1e-9, "{hop} vs {f2}");
    // Undamped: zero damping ratios.
    assert!(ms.iter().all(|m| m.damping_ratio.abs() < 1e-12));
}

/// The truck is left-right symmetric: its roll mode has no bounce or pitch, and the bounce and
/// pitch modes have no roll.
#[test]
fn truck_roll_mode_is_decoupled_from_bounce_and_pitch() {
    for preset in ["light-truck-loaded", "light-truck-unloaded"] {
        let s = sim(&format!(
            "[vehicle]\npreset = \"{preset}\"\n[run]\nspeed_kmh = 40\nduration = 1\n"
        ));
        let ms = modes(&Linearisation::at(&s.model, &s.equilibrium).unwrap());
        let names: Vec<&str> = ms.iter().map(|m| m.name.as_str()).collect();
        for want in ["bounce", "pitch", "roll"] {
            assert_eq!(
                names.iter().filter(|n| **n == want).count(),
                1,
                "{preset}: {names:?}"
            );
        }
        let roll = ms.iter().find(|m| m.name == "roll").unwrap();
        assert!(
            roll.shape[4].abs() < 1e-9 && roll.shape[5].abs() < 1e-9,
            "{preset} roll {:?}",
            roll.shape
        );
        for m in ms
            .iter()
            .filter(|m| m.name == "bounce" || m.name == "pitch")
        {
            assert!(
                m.shape[6].abs() < 1e-9,
                "{preset} {}: {:?}",
                m.name,
                m.shape
            );
        }
        assert!(ms
            .iter()
            .all(|m| m.damping_ratio > 0.0 && m.natural_frequency_hz > 0.5));
    }
}

/// The modes' frequencies equal the oscillation frequency of a simulated free response of the
/// undamped linear truck started along the bounce and roll shapes, to 0.5 %.
#[test]
fn mode_frequencies_match_simulated_free_response() {
    let base = "[vehicle]\npreset = \"light-truck-loaded\"\nfront.tire_damping = 0.0\nrear.tire_damping = 0.0\n\
        front.damper = 0.0\nrear.damper = 0.0\n[suspension]\nmodel = \"linear\"\n";
    let s = sim(&format!("{base}[run]\nspeed_kmh = 0\nduration = 1\n"));
    for m in modes(&Linearisation::at(&s.model, &s.equilibrium).unwrap())
        .iter()
        .filter(|m| m.name == "bounce" || m.name == "roll")
    {
        let q: Vec<String> = (0..7)
            .map(|i| format!("{:e}", s.equilibrium[i] + 1e-3 * m.shape[i]))
            .collect();
        let run = sim(&format!(
            "{base}[run]\nspeed_kmh = 0\nduration = 8.0\ninitial = [{}]\n",
            q.join(", ")
        ));
        let k = if m.name == "bounce" { 4 } else { 6 };
        let x: Vec<(f64, f64)> = trajectory(&run)
            .iter()
            .map(|(t, y)| (*t, y[k] - s.equilibrium[k]))
            .collect();
        let ups: Vec<f64> = x
            .windows(2)
            .filter(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
            .map(|w| w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1))
            .collect();
        let measured = (ups.len() - 1) as f64 / (ups[ups.len() - 1] - ups[0]);
        assert!(
            (measured / m.natural_frequency_hz - 1.0).abs() < 5e-3,
            "{}: {measured} vs {}",
            m.name,
            m.natural_frequency_hz
        );
    }
}

#[test]
fn bounce_transmissibility_is_one_at_zero_frequency() {
    let s =
        sim("[vehicle]\npreset = \"light-truck-loaded\"\n[run]\nspeed_kmh = 40\nduration = 1\n");
    let r = frf::response(
        &s.model,
        &Linearisation::at(&s.model, &s.equilibrium).unwrap(),
        FrfInput::Road { delay: 0.0 },
        [0.0, 0.0],
        &[1e-4],
    );
    let row = &r[0];
    assert!(
        (row[4].norm() - 1.0).abs() < 1e-6,
        "xp gain {}",
        row[4].norm()
    );
    for (i, x) in row[..4].iter().enumerate() {
        assert!((x.norm() - 1.0).abs() < 1e-6, "wheel {i} gain {}", x.norm());
    }
    assert!(
        row[5].norm() < 1e-6 && row[6].norm() < 1e-6,
        "pitch/roll {} {}",
        row[5],
        row[6]
    );
}

/// At three frequencies the FRF magnitude equals the steady-state amplitude of a long sine road
/// run (wavelength 5 m at the matching speed, rear wheels delayed by the wheelbase), to 1 %.
#[test]
fn frf_matches_steady_state_sine_runs() {
    let amplitude = 0.005;
    let wavelength = 5.0;
    for f in [0.8, 1.5, 3.0] {
        let v = f * wavelength;
        let toml = format!(
            "[vehicle]\npreset = \"light-truck-loaded\"\n[suspension]\nmodel = \"linear\"\n\
             [road]\nkind = \"sine\"\namplitude = {amplitude}\nwavelength = {wavelength}\nstart = 0.0\n\
             [run]\nspeed_kmh = {}\nduration = 25.0\noutput_step = 0.01\n",
            v * 3.6
        );
        let s = sim(&toml);
        let delay = s.model.vehicle().wheelbase() / s.model.speed();
        let h = frf::response(
            &s.model,
            &Linearisation::at(&s.model, &s.equilibrium).unwrap(),
            FrfInput::Road { delay },
            [0.0, 0.0],
            &[f],
        );
        let traj = trajectory(&s);
        let tail = &traj[traj.len() - (5.0 / f / 1e-4) as usize..];
        for (k, name) in [(4, "xp"), (5, "theta1")] {
            let (lo, hi) = tail
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, y)| {
                    (a.min(y[k]), b.max(y[k]))
                });
            let measured = (hi - lo) / 2.0;
            let predicted = h[0][k].norm() * amplitude;
            assert!(
                (measured / predicted - 1.0).abs() < 0.01,
                "{f} Hz {name}: run {measured:e} vs FRF {predicted:e}"
            );
        }
    }
}

#[test]
fn modes_and_frf_commands_work_and_reject_bad_arguments() {
    let tmp = tempfile::TempDir::new().unwrap();
    let scenario = common::shipped("hole_loaded.toml");
    Command::cargo_bin("vdyn")
        .unwrap()
        .args(["modes"])
        .arg(&scenario)
        .arg("--json")
        .arg(tmp.path().join("m.json"))
        .assert()
        .success()
        .stdout(
            predicate::str::contains("bounce")
                .and(predicate::str::contains("roll"))
                .and(predicate::str::contains("front axle hop")),
        );
    let m: serde_json::Value =
        serde_json::from_str(&common::read(&tmp.path().join("m.json"))).unwrap();
    assert_eq!(m["modes"].as_array().unwrap().len(), 7);
    Command::cargo_bin("vdyn")
        .unwrap()
        .args(["frf"])
        .arg(&scenario)
        .args(["--points", "50", "-o"])
        .arg(tmp.path())
        .assert()
        .success();
    let csv = common::read(&tmp.path().join("hole_loaded/frf.csv"));
    assert_eq!(csv.lines().count(), 51);
    assert!(csv.starts_with("f_hz,x1_mag,x1_phase_deg"));
    for bad in [
        &["--fmin", "0"][..],
        &["--fmin", "10", "--fmax", "5"],
        // Past the bound: at 1e150 Hz a third of the rows were NaN, written and drawn.
        &["--fmax", "1e150"],
        &["--fmax", "inf"],
        &["--points", "1"],
        &["--input", "wheel9"],
    ] {
        Command::cargo_bin("vdyn")
            .unwrap()
            .arg("frf")
            .arg(&scenario)
            .args(bad)
            .arg("-o")
            .arg(tmp.path().join("bad"))
            .assert()
            .code(2);
    }
    assert!(!tmp.path().join("bad").exists());
}

/// The loaded truck's static equilibrium with both axles' springs given as `points`.
fn equilibrium_with_springs(points: &[(f64, f64)]) -> ([f64; 7], vdyn::model::CornerRecord) {
    let dir = tempfile::TempDir::new().unwrap();
    let table: String = points.iter().map(|(d, f)| format!("{d},{f}\n")).collect();
    std::fs::write(
        dir.path().join("s.csv"),
        format!("deflection_m,force_n\n{table}"),
    )
    .unwrap();
    let toml = "[vehicle]\npreset = \"light-truck-loaded\"\nfront.spring = \"s.csv\"\n\
                rear.spring = \"s.csv\"\n[road]\nkind = \"flat\"\n[run]\nspeed_kmh = 40.0\n\
                duration = 1.0\n";
    let file = dir.path().join("case.toml");
    let scenario = vdyn::Scenario::from_toml(toml, &file, dir.path()).unwrap();
    let sim = vdyn::Simulation::prepare(scenario).expect("an equilibrium is found");
    let rec = sim
        .model
        .record(0.0, &vdyn::model::rest_state(&sim.equilibrium));
    (sim.equilibrium, rec)
}

/// Curves where Newton's iteration from the undeflected state stalls (free play or a rigid stop
/// at zero deflection, a very stiff bump stop already engaged at rest) have the equilibrium of
/// the curve they coincide with over the range the loaded truck sits in: a straight line, for
/// which the force balance is linear.
#[test]
fn equilibrium_is_found_past_free_play_and_stiff_stops() {
    let k = 88_350.0;
    let mut cases = vec![
        (
            "free play of +-10 mm".to_string(),
            vec![
                (-0.3, -0.29 * k),
                (-0.01, 0.0),
                (0.01, 0.0),
                (0.3, 0.29 * k),
            ],
            vec![(-0.3, -0.29 * k), (0.3, 0.31 * k)],
            -0.01,
        ),
        (
            "a rigid stop (1e12 N/m) at the free length".to_string(),
            vec![
                (-0.3, -0.3 * k),
                (0.0, 0.0),
                (0.001, 1e9),
                (0.3, 1e9 + 0.299 * k),
            ],
            vec![(-0.3, -0.3 * k), (0.3, 0.3 * k)],
            0.0,
        ),
    ];
    for stop in [1e9, 1e10] {
        for edge in [0.001, 0.03] {
            let line = |d: f64| -edge * k + stop * (d + edge);
            cases.push((
                format!("a {stop:e} N/m bump stop engaged from {edge} m"),
                vec![
                    (-0.3, line(-0.3)),
                    (-edge, -edge * k),
                    (0.0, 0.0),
                    (0.3, 0.3 * k),
                ],
                vec![(-0.3, line(-0.3)), (0.3, line(0.3))],
                -edge,
            ));
        }
    }
    for (what, curve, same_where_it_rests, below) in cases {
        let (q, rec) = equilibrium_with_springs(&curve);
        let (q_ref, _) = equilibrium_with_springs(&same_where_it_rests);
        for d in rec.susp_defl {
            assert!(
                d < below,
                "{what}: deflection {d} is where the curves coincide"
            );
        }
        for (a, b) in q.iter().zip(&q_ref) {
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1e-3),
                "{what}: {q:?} vs {q_ref:?}"
            );
        }
    }
}

/// A shipped scenario with `[suspension] stiffness_scaling` set, and the given stiffness factors
/// (front, rear).
fn scaled(name: &str, scaling: &str, front: f64, rear: f64) -> vdyn::Simulation {
    let text = std::fs::read_to_string(common::shipped(&format!("{name}.toml"))).unwrap();
    assert!(text.contains("[suspension]\n"), "{name}");
    let text = text.replace(
        "[suspension]\n",
        &format!("[suspension]\nstiffness_scaling = \"{scaling}\"\n"),
    );
    let mut s = common::scenario(&text);
    s.suspension.factors.front_stiffness = front;
    s.suspension.factors.rear_stiffness = rear;
    vdyn::Simulation::prepare(s).unwrap()
}

/// `stiffness_scaling = "ride-height"`: the static equilibrium, all seven DOFs, is the same for
/// every stiffness factor (to 1e-9 m or rad), on the nonlinear curves, with the stops and
/// unilateral tyres, and on the linear model; with the default `"free-length"` it is not.
/// The tangent stiffness is still the factor times the curve's.
#[test]
fn ride_height_scaling_keeps_the_static_equilibrium_for_every_factor() {
    let factors = [(0.7, 0.7), (1.3, 1.3), (0.8, 1.25), (2.0, 0.5)];
    for name in [
        "hole_loaded",
        "hole_loaded_realistic",
        "cobblestone_loaded_linear",
    ] {
        let at_one = scaled(name, "ride-height", 1.0, 1.0).equilibrium;
        assert_eq!(at_one, scaled(name, "free-length", 1.0, 1.0).equilibrium);
        for (front, rear) in factors {
            let s = scaled(name, "ride-height", front, rear);
            for (k, (got, want)) in s.equilibrium.iter().zip(at_one).enumerate() {
                assert!(
                    (got - want).abs() < 1e-9,
                    "{name} x{front}/x{rear}: DOF {k} {got} vs {want}"
                );
            }
            let free = scaled(name, "free-length", front, rear).equilibrium;
            assert!(
                (free[4] - at_one[4]).abs() > 1e-3,
                "{name}: free-length ride height changed by only {}",
                free[4] - at_one[4]
            );
            // Same deflection at rest, `factor` times the slope there.
            let base = scaled(name, "free-length", 1.0, 1.0);
            let d = base.reference().static_deflection;
            for (i, f) in [front, rear, front, rear].into_iter().enumerate() {
                let slope =
                    |sim: &vdyn::Simulation| sim.model.suspensions()[i].spring.tangent(d[i]);
                let (got, want) = (slope(&s), f * slope(&base));
                assert!(
                    (got / want - 1.0).abs() < 1e-9,
                    "{name} wheel {i}: {got} vs {want}"
                );
            }
        }
    }
}

/// Ride-height scaling of linear springs against the quarter car: the spring deflection at
/// rest stays -(m_p / 4) g / k_s whatever the factor, and the frequencies are those of the
/// quarter car with the spring rate times the factor.
#[test]
fn ride_height_scaling_of_a_quarter_car_matches_the_analytic_solution() {
    let (mp, mu, ks, kt) = (1600.0, 40.0, 30_000.0, 200_000.0);
    let g = 9.81;
    let text = quarter_car_toml(mp, mu, ks, kt)
        + "[suspension]\nstiffness_scaling = \"ride-height\"\nstiffness_factor = 1.5\n";
    let s = sim(&text);
    let want = -(mp / 4.0) * g / ks;
    for d in s.reference().static_deflection {
        assert!((d - want).abs() < 1e-9, "{d} vs {want}");
    }
    let ms = modes(&Linearisation::at(&s.model, &s.equilibrium).unwrap());
    let (f1, _) = quarter_car_hz(mp / 4.0, mu, 1.5 * ks, kt);
    let bounce = ms.iter().find(|m| m.name == "bounce").unwrap();
    assert!(
        (bounce.natural_frequency_hz / f1 - 1.0).abs() < 1e-9,
        "{} vs {f1}",
        bounce.natural_frequency_hz
    );
}

// ---- a preset's inertias follow an overridden sprung mass ----

/// The presets' sprung masses and inertias (paper Section 3): (preset, m_p, I_xx, I_yy).
const PRESET_MASSES: [(&str, f64, f64, f64); 2] = [
    ("light-truck-unloaded", 3240.0, 2084.0, 7138.0),
    ("light-truck-loaded", 9700.0, 6240.0, 20432.0),
];

/// A scenario on `preset` with the `[vehicle]` keys `vehicle` added.
fn preset_toml(preset: &str, vehicle: &str) -> String {
    format!(
        "[vehicle]\npreset = \"{preset}\"\n{vehicle}\n[run]\nspeed_kmh = 30.0\nduration = 1.0\n"
    )
}

/// Natural frequencies (Hz) and damping ratios of every mode, by name.
fn modal(s: &vdyn::Simulation) -> Vec<(String, f64, f64)> {
    modes(&Linearisation::at(&s.model, &s.equilibrium).unwrap())
        .into_iter()
        .map(|m| (m.name, m.natural_frequency_hz, m.damping_ratio))
        .collect()
}

/// Asserts that two mode lists are the same modes within `tol` (relative).
fn same_modes(a: &[(String, f64, f64)], b: &[(String, f64, f64)], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    for ((na, fa, za), (nb, fb, zb)) in a.iter().zip(b) {
        assert_eq!(na, nb, "{what}");
        assert!(
            (fa / fb - 1.0).abs() < tol,
            "{what}: {na} {fa} Hz vs {fb} Hz"
        );
        assert!(
            (za - zb).abs() < tol * zb.abs().max(1.0),
            "{what}: {na} {za} vs {zb}"
        );
    }
}

/// The pitch mode's natural frequency, Hz.
fn pitch_hz(modes: &[(String, f64, f64)]) -> f64 {
    modes
        .iter()
        .find(|m| m.0 == "pitch")
        .expect("a pitch mode")
        .1
}

/// A scenario that overrides a preset's `sprung_mass` and writes no inertia has the modes of
/// the same scenario written with the preset's inertias scaled by the mass ratio (radii of
/// gyration kept), not those of the preset's inertias with the new mass.
#[test]
fn an_overridden_preset_mass_scales_its_inertias_as_if_written() {
    for (preset, m0, ixx, iyy) in PRESET_MASSES {
        for m in [0.8 * m0, 1.25 * m0] {
            let (roll, pitch) = (ixx * m / m0, iyy * m / m0);
            let overridden = modal(&sim(&preset_toml(preset, &format!("sprung_mass = {m:?}"))));
            let written = modal(&sim(&preset_toml(
                preset,
                &format!("sprung_mass = {m:?}\nroll_inertia = {roll:?}\npitch_inertia = {pitch:?}"),
            )));
            same_modes(&overridden, &written, 1e-9, &format!("{preset} at {m} kg"));
            // The test can tell: the preset's inertias with the new mass pitch at another
            // frequency.
            let kept = modal(&sim(&preset_toml(
                preset,
                &format!("sprung_mass = {m:?}\nroll_inertia = {ixx:?}\npitch_inertia = {iyy:?}"),
            )));
            let (a, b) = (pitch_hz(&overridden), pitch_hz(&kept));
            assert!(
                (a / b - 1.0).abs() > 0.03,
                "{preset} at {m} kg: pitch {a} Hz vs {b} Hz"
            );
        }
    }
}

/// An inertia the scenario writes is kept; the other one is scaled.
#[test]
fn an_inertia_written_with_an_overridden_mass_is_kept_and_the_other_scaled() {
    let (preset, m0, ixx, _) = PRESET_MASSES[1];
    let m = 8000.0;
    let s = common::scenario(&preset_toml(
        preset,
        &format!("sprung_mass = {m:?}\npitch_inertia = 18000.0"),
    ));
    assert_eq!(s.vehicle.pitch_inertia, 18000.0);
    assert!((s.vehicle.roll_inertia / (ixx * m / m0) - 1.0).abs() < 1e-12);
    let sc = s.scaled_inertias.expect("roll_inertia was scaled");
    assert_eq!((sc.roll, sc.pitch), (Some(ixx), None));
    // Both written, the mass not overridden, or overridden to the preset's own: nothing scaled.
    for vehicle in [
        format!("sprung_mass = {m:?}\nroll_inertia = 5000.0\npitch_inertia = 18000.0"),
        "cg_to_front = 2.5".to_string(),
        format!("sprung_mass = {m0:?}"),
    ] {
        let s = common::scenario(&preset_toml(preset, &vehicle));
        assert_eq!(s.scaled_inertias, None, "{vehicle}");
    }
}

/// Each case of a `--set vehicle.sprung_mass` sweep is the scenario written with the scaled
/// inertias: the library's sweep path (`ScenarioSource::with_numbers`) gives its modes.
#[test]
fn each_case_of_a_sprung_mass_sweep_scales_the_presets_inertias() {
    let (preset, m0, ixx, iyy) = PRESET_MASSES[1];
    let dir = common::root().join("scenarios");
    let file = dir.join("test.toml");
    let source = vdyn::scenario::ScenarioSource::new(preset_toml(preset, ""), &file, &dir).unwrap();
    for m in [8000.0, 11000.0] {
        let case = source.with_numbers(&[("vehicle.sprung_mass", m)]).unwrap();
        let case = modal(&vdyn::Simulation::prepare(case).unwrap());
        let written = modal(&sim(&preset_toml(
            preset,
            &format!(
                "sprung_mass = {m:?}\nroll_inertia = {:?}\npitch_inertia = {:?}",
                ixx * m / m0,
                iyy * m / m0
            ),
        )));
        same_modes(&case, &written, 1e-9, &format!("case {m} kg"));
    }
}
