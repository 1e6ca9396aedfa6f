//! Validation of the model against independent references: the paper's published static
//! pre-displacements, symmetry, RK4's convergence order, energy conservation, the static
//! equilibrium as a fixed point, the corrected linearisation of paper Eq. (4), and
//! eigenfrequencies against simulated free responses.

use crate::common;

use common::{scenario, shipped, sim, trajectory, Each};
use vdyn::analysis::{self, Difference};
use vdyn::integrate::Sample;
use vdyn::model::{DOF, NSTATE};
use vdyn::{Scenario, Simulation, State};

/// The paper's truck (bilateral tyres, no stops) with the equivalent linear suspension.
fn linear_truck(preset: &str, road_and_run: &str) -> String {
    format!(
        "[vehicle]\npreset = \"{preset}\"\n{PAPER_VEHICLE}[tire]\ncontact = \"bilateral\"\n\
         [suspension]\nmodel = \"linear\"\n{road_and_run}"
    )
}

/// `[vehicle]` keys that remove a preset's stops, as the paper's model has none.
const PAPER_VEHICLE: &str = "front.bump_stop = \"none\"\nfront.rebound_stop = \"none\"\n\
                             rear.bump_stop = \"none\"\nrear.rebound_stop = \"none\"\n";

const FLAT_1S: &str = "[road]\nkind = \"flat\"\n[run]\nspeed_kmh = 0.0\nduration = 1.0\n";

/// Paper Section 3: static pre-displacements (unloaded / loaded), reproduced by the equivalent
/// linear rates within 0.2 % (the reference notes show 0.15 % from rounding of the published
/// digits).
#[test]
fn static_pre_displacements_match_the_paper_table() {
    let table = [
        (
            "light-truck-unloaded",
            [-0.01122, -0.00278, -0.09942, 0.02916],
        ),
        (
            "light-truck-loaded",
            [-0.01599, -0.01624, -0.15412, 0.01514],
        ),
    ];
    for (preset, [front, rear, xp, pitch]) in table {
        let s = sim(&linear_truck(preset, FLAT_1S));
        let q = s.equilibrium;
        let expect = [front, rear, front, rear, xp, pitch];
        for (i, want) in expect.iter().enumerate() {
            let rel = (q[i] - want).abs() / want.abs();
            eprintln!(
                "{preset} {}: vdyn {:.6} paper {want} ({:+.3} %)",
                vdyn::DOF_NAMES[i],
                q[i],
                (q[i] / want - 1.0) * 100.0
            );
            assert!(
                rel < 2e-3,
                "{preset} {}: vdyn {} vs paper {want} ({:.3} %)",
                vdyn::DOF_NAMES[i],
                q[i],
                rel * 100.0
            );
        }
        assert!(q[6].abs() < 1e-12, "{preset}: roll {}", q[6]);
    }
}

/// A speed bump on both tracks is left-right symmetric: no roll and identical left and right
/// wheels at every step (paper Fig. 6).
#[test]
fn speed_bump_on_both_tracks_has_no_roll() {
    for file in ["speed_bump_loaded.toml", "speed_bump_unloaded.toml"] {
        let s = Simulation::prepare(Scenario::from_file(&shipped(file)).unwrap()).unwrap();
        let mut worst = [0.0_f64; 3];
        s.run_with(&mut Each(|sample: &Sample| {
            let y = sample.y;
            worst[0] = worst[0].max(y[6].abs());
            worst[1] = worst[1].max((y[0] - y[2]).abs());
            worst[2] = worst[2].max((y[1] - y[3]).abs());
        }))
        .unwrap();
        assert!(worst[0] < 1e-12, "{file}: |theta2| reached {}", worst[0]);
        // Equal up to rounding: the Newton solution of the static state is symmetric only to
        // the last bits, while the wheels move by 0.2 m.
        assert!(worst[1] < 1e-12, "{file}: |x1 - x3| reached {}", worst[1]);
        assert!(worst[2] < 1e-12, "{file}: |x2 - x4| reached {}", worst[2]);
        let (summary, _) = s.run_summary().unwrap();
        assert!(
            summary.dofs.0[0].amplitude > 0.1,
            "the bump moves the wheels"
        );
    }
}

/// A hole under the right wheels only: right and left wheels differ and roll is excited.
#[test]
fn hole_on_the_right_excites_roll() {
    let s =
        Simulation::prepare(Scenario::from_file(&shipped("hole_loaded.toml")).unwrap()).unwrap();
    let (summary, _) = s.run_summary().unwrap();
    let d = &summary.dofs.0;
    assert!(d[6].amplitude > 5e-3, "roll amplitude {}", d[6].amplitude);
    assert!(
        d[2].amplitude > 10.0 * d[0].amplitude,
        "x3 {} vs x1 {}",
        d[2].amplitude,
        d[0].amplitude
    );
    assert!(
        d[3].amplitude > 10.0 * d[1].amplitude,
        "x4 {} vs x2 {}",
        d[3].amplitude,
        d[1].amplitude
    );
    // The right wheels follow the 0.15 m hole closely (tyres are stiff).
    assert!(
        d[2].amplitude > 0.12 && d[2].amplitude < 0.16,
        "x3 {}",
        d[2].amplitude
    );
}

fn final_state(toml: &str) -> State {
    let s = sim(toml);
    s.run_with(&mut vdyn::integrate::NoObserver).unwrap()
}

/// Classic RK4 is fourth order: halving the step divides the global error by about 16. A
/// smooth case: the linear truck dropped from the undeflected state on a flat road.
#[test]
fn rk4_global_error_is_fourth_order() {
    let case = |step: f64| {
        linear_truck(
            "light-truck-loaded",
            &format!(
                "[road]\nkind = \"flat\"\n[run]\nspeed_kmh = 0.0\nduration = 0.4\nstep = {step:e}\n\
                 output_step = 0.04\ninitial = \"zero\"\n"
            ),
        )
    };
    let reference = final_state(&case(2.5e-6));
    let err = |step: f64| {
        let y = final_state(&case(step));
        (0..NSTATE)
            .map(|i| (y[i] - reference[i]).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2, e3) = (err(2e-3), err(1e-3), err(5e-4));
    eprintln!(
        "RK4 errors {e1:e} {e2:e} {e3:e}: ratios {} {}",
        e1 / e2,
        e2 / e3
    );
    for (a, b) in [(e1, e2), (e2, e3)] {
        let ratio = a / b;
        assert!(
            (12.0..=20.0).contains(&ratio),
            "error ratio {ratio} ({a:e} / {b:e})"
        );
    }
}

fn undamped_linear(initial: &str, duration: f64, step: f64) -> String {
    undamped(initial, duration, step, "linear", "small-angle")
}

fn undamped(initial: &str, duration: f64, step: f64, model: &str, kinematics: &str) -> String {
    format!(
        "[vehicle]\npreset = \"light-truck-loaded\"\n\
         front.tire_damping = 0.0\nrear.tire_damping = 0.0\nfront.damper = 0.0\nrear.damper = 0.0\n\
         [suspension]\nmodel = \"{model}\"\nkinematics = \"{kinematics}\"\n\
         [road]\nkind = \"flat\"\n\
         [run]\nspeed_kmh = 0.0\nduration = {duration}\nstep = {step:e}\noutput_step = {step:e}\n\
         initial = {initial}\n"
    )
}

fn equilibrium_of_undamped() -> [f64; DOF] {
    sim(&undamped_linear("\"static\"", 1.0, 1e-4)).equilibrium
}

fn displaced(q: &[f64; DOF], dq: &[f64; DOF]) -> String {
    let v: Vec<String> = (0..DOF).map(|i| format!("{:e}", q[i] + dq[i])).collect();
    format!("[{}]", v.join(", "))
}

/// Without damping or road input, mechanical energy (kinetic + strain + gravity) is conserved:
/// over 3 s of free vibration it drifts by less than 1e-6 of the vibration energy. Checked for
/// the linear model (the case), and also for the nonlinear curves and the exact
/// kinematics, whose platform moments are the Jacobian transpose of Eq. (2) and therefore
/// conservative too.
#[test]
fn undamped_free_vibration_conserves_energy() {
    for (model, kinematics) in [
        ("linear", "small-angle"),
        ("nonlinear", "small-angle"),
        ("linear", "exact"),
    ] {
        energy_drift(model, kinematics);
    }
}

fn energy_drift(model: &str, kinematics: &str) {
    let q = sim(&undamped("\"static\"", 1.0, 1e-4, model, kinematics)).equilibrium;
    let dq = [0.004, -0.003, 0.002, 0.001, 0.02, -0.004, 0.003];
    let s = sim(&undamped(&displaced(&q, &dq), 3.0, 1e-4, model, kinematics));
    let e_static = s.model.energy(0.0, &vdyn::model::rest_state(&q));
    let e0 = s.model.energy(0.0, &s.initial_state) - e_static;
    assert!(e0 > 1.0, "vibration energy {e0} J");
    let mut worst = 0.0_f64;
    s.run_with(&mut Each(|sample: &Sample| {
        let (t, y) = (sample.t, sample.y);
        let e = s.model.energy(t, y) - e_static;
        worst = worst.max(((e - e0) / e0).abs());
    }))
    .unwrap();
    eprintln!("{model}/{kinematics}: relative energy drift {worst:e} of {e0} J");
    assert!(
        worst < 1e-6,
        "{model}/{kinematics}: relative energy drift {worst:e}"
    );
}

/// Started at its static equilibrium on a flat road, the nonlinear truck stays there.
#[test]
fn flat_road_from_static_equilibrium_stays_at_rest() {
    for preset in ["light-truck-loaded", "light-truck-unloaded"] {
        let s = sim(&format!(
            "[vehicle]\npreset = \"{preset}\"\n[road]\nkind = \"flat\"\n[run]\nspeed_kmh = 40.0\nduration = 3.0\n"
        ));
        let (summary, last) = s.run_summary().unwrap();
        let worst = summary
            .dofs
            .0
            .iter()
            .map(|d| d.amplitude)
            .fold(0.0, f64::max);
        eprintln!("{preset}: largest excursion from equilibrium {worst:e}");
        for (i, st) in summary.dofs.0.iter().enumerate() {
            assert!(
                st.amplitude < 1e-12,
                "{preset} {}: moved {:e}",
                vdyn::DOF_NAMES[i],
                st.amplitude
            );
        }
        assert!(
            last[DOF..].iter().all(|v| v.abs() < 1e-12),
            "{preset}: velocities {last:?}"
        );
    }
}

/// The stiffness matrix of paper Eq. (4), with its (7,7) entry corrected to
/// `(k12 + k22 + k32 + k42) a3^2 / 4`, built here by hand from the paper's entries.
fn eq4_stiffness(k1: [f64; 4], k2: [f64; 4], a1: f64, a2: f64, a3: f64) -> [[f64; DOF]; DOF] {
    let [k12, k22, k32, k42] = k2;
    let h = a3 / 2.0;
    let mut k = [[0.0; DOF]; DOF];
    for i in 0..4 {
        k[i][i] = k1[i] + k2[i];
    }
    let col5 = [-k12, -k22, -k32, -k42];
    let col6 = [k12 * a1, -k22 * a2, k32 * a1, -k42 * a2];
    let col7 = [-k12 * h, -k22 * h, k32 * h, k42 * h];
    for i in 0..4 {
        k[i][4] = col5[i];
        k[4][i] = col5[i];
        k[i][5] = col6[i];
        k[5][i] = col6[i];
        k[i][6] = col7[i];
        k[6][i] = col7[i];
    }
    k[4][4] = k12 + k22 + k32 + k42;
    k[4][5] = -k12 * a1 + k22 * a2 - k32 * a1 + k42 * a2;
    k[5][4] = k[4][5];
    k[4][6] = (k12 + k22 - k32 - k42) * h;
    k[6][4] = k[4][6];
    k[5][5] = k12 * a1 * a1 + k22 * a2 * a2 + k32 * a1 * a1 + k42 * a2 * a2;
    k[5][6] = (-k12 * a1 + k22 * a2 + k32 * a1 - k42 * a2) * h;
    k[6][5] = k[5][6];
    k[6][6] = (k12 + k22 + k32 + k42) * a3 * a3 / 4.0;
    k
}

/// The equations of motion, linearised numerically, give exactly the (corrected) stiffness and
/// damping matrices of paper Eq. (4).
#[test]
fn linearisation_matches_corrected_eq4() {
    let s = sim(&linear_truck("light-truck-loaded", FLAT_1S));
    let v = s.model.vehicle();
    let kf = v.front.spring.equivalent_rate();
    let kr = v.rear.spring.equivalent_rate();
    let cf = v.front.damper.equivalent_rate();
    let cr = v.rear.damper.equivalent_rate();
    let (a1, a2, a3) = (v.cg_to_front, v.cg_to_rear, v.track);
    let k = eq4_stiffness([1e6, 2e6, 1e6, 2e6], [kf, kr, kf, kr], a1, a2, a3);
    let c = eq4_stiffness([500.0, 1000.0, 500.0, 1000.0], [cf, cr, cf, cr], a1, a2, a3);
    let a = analysis::jacobian(&s.model, 0.0, &s.initial_state, Difference::Central);
    let m = s.model.mass_diagonal();
    for i in 0..DOF {
        for j in 0..DOF {
            let k_num = -m[i] * a[(DOF + i, j)];
            let c_num = -m[i] * a[(DOF + i, DOF + j)];
            let tol_k = 1e-6 * k[i][i].abs().max(k[j][j].abs());
            let tol_c = 1e-6 * c[i][i].abs().max(c[j][j].abs());
            assert!(
                (k_num - k[i][j]).abs() < tol_k,
                "K[{i}][{j}]: {k_num} vs Eq. (4) {}",
                k[i][j]
            );
            assert!(
                (c_num - c[i][j]).abs() < tol_c,
                "C[{i}][{j}]: {c_num} vs Eq. (4) {}",
                c[i][j]
            );
        }
    }
    // The printed Eq. (4) entry (a3^2 / 2) would be twice the true roll stiffness.
    let printed = (2.0 * kf + 2.0 * kr) * a3 * a3 / 2.0;
    assert!((-m[6] * a[(13, 6)] - printed).abs() > 0.4 * printed);
}

/// Frequency of a sampled signal from its zero crossings (linear interpolation between steps).
fn crossing_frequency(samples: &[(f64, f64)]) -> f64 {
    let mut crossings = Vec::new();
    for w in samples.windows(2) {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        if a < 0.0 && b >= 0.0 {
            crossings.push(t0 + (t1 - t0) * (-a) / (b - a));
        }
    }
    assert!(
        crossings.len() >= 6,
        "only {} upward crossings",
        crossings.len()
    );
    let n = crossings.len() - 1;
    n as f64 / (crossings[n] - crossings[0])
}

/// Each undamped eigenfrequency of the linearised model equals the oscillation frequency of a
/// simulated free response started along that mode shape (to 1e-4).
#[test]
fn eigenfrequencies_match_simulated_free_responses() {
    let q = equilibrium_of_undamped();
    let model_sim = sim(&undamped_linear("\"static\"", 1.0, 1e-4));
    let modes = analysis::modes::undamped_modes(
        &analysis::Linearisation::at(&model_sim.model, &q).unwrap(),
    );
    assert_eq!(modes.len(), DOF);
    for mode in &modes {
        let f = mode.frequency_hz;
        assert!(f > 0.5 && f < 50.0, "frequency {f}");
        let step = (1.0 / (f * 400.0)).min(1e-4);
        let step = 1e-4 / (1e-4 / step).ceil();
        let periods = 12.0;
        let duration = ((periods / f) / step).ceil() * step;
        let dq = mode.shape.map(|x| 1e-3 * x);
        let s = sim(&undamped_linear(&displaced(&q, &dq), duration, step));
        let k = mode
            .shape
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map(|(i, _)| i)
            .unwrap();
        let traj: Vec<(f64, f64)> = trajectory(&s)
            .iter()
            .map(|(t, y)| (*t, y[k] - q[k]))
            .collect();
        let measured = crossing_frequency(&traj);
        eprintln!("mode {f:.6} Hz, measured {measured:.6} Hz");
        assert!(
            (measured / f - 1.0).abs() < 1e-4,
            "mode at {f} Hz (dominant {}): measured {measured} Hz",
            vdyn::DOF_NAMES[k]
        );
    }
}

/// Scenario files with presets resolve to the paper's parameters.
#[test]
fn presets_hold_the_paper_parameters() {
    let s = scenario(
        "[vehicle]\npreset = \"light-truck-unloaded\"\n[run]\nspeed_kmh = 1\nduration = 1\n",
    );
    let v = &s.vehicle;
    assert_eq!(
        (v.sprung_mass, v.cg_to_front, v.cg_to_rear, v.track),
        (3240.0, 1.218, 2.682, 1.7)
    );
    assert_eq!((v.roll_inertia, v.pitch_inertia), (2084.0, 7138.0));
    assert_eq!((v.front.unsprung_mass, v.rear.unsprung_mass), (30.0, 60.0));
    assert_eq!((v.front.tire_stiffness, v.rear.tire_stiffness), (1e6, 2e6));
    assert_eq!((v.front.tire_damping, v.rear.tire_damping), (500.0, 1000.0));
    // Reference notes: least-squares slopes through the origin of the shipped curves.
    let rates = [
        (v.front.spring.equivalent_rate(), 88_350.0),
        (v.rear.spring.equivalent_rate(), 269_200.0),
        (v.front.damper.equivalent_rate(), 5_636.0),
        (v.rear.damper.equivalent_rate(), 12_003.0),
    ];
    for (got, want) in rates {
        assert!((got / want - 1.0).abs() < 1e-4, "{got} vs {want}");
    }
}

/// For small rotations the exact (sin/cos) kinematics agree with the paper's small-angle form:
/// the hole response differs by far less than its size.
#[test]
fn exact_kinematics_agree_with_small_angle_for_small_rotations() {
    let run = |kin: &str| {
        let toml = std::fs::read_to_string(shipped("hole_loaded.toml"))
            .unwrap()
            .replace(
                "model = \"nonlinear\"",
                &format!("model = \"nonlinear\"\nkinematics = \"{kin}\""),
            );
        sim(&toml).run_summary().unwrap().0
    };
    let (a, b) = (run("small-angle"), run("exact"));
    for i in 0..DOF {
        let (x, y) = (a.dofs.0[i].amplitude, b.dofs.0[i].amplitude);
        assert!(
            (x - y).abs() < 0.03 * x,
            "{}: {x} vs {y}",
            vdyn::DOF_NAMES[i]
        );
        assert!(
            x != y || i == 6,
            "the two kinematics should not be identical"
        );
    }
}

/// A measured profile sampled every 5 mm from the hole's formula reproduces the analytic hole
/// run (right track only through the profile's `right_m` column; left flat).
#[test]
fn sampled_profile_reproduces_the_analytic_hole() {
    let tmp = tempfile::TempDir::new().unwrap();
    let mut csv = String::from("distance_m,left_m,right_m\n");
    for k in 0..=200 {
        let s = k as f64 * 0.005;
        let h = -0.15 / 2.0 * (1.0 - (2.0 * std::f64::consts::PI * s).cos());
        csv += &format!("{s},0,{h}\n");
    }
    std::fs::write(tmp.path().join("hole.csv"), csv).unwrap();
    let run = "[run]\nspeed_kmh = 40.0\nduration = 2.0\n";
    let profile = format!(
        "[vehicle]\npreset = \"light-truck-loaded\"\n[road]\nkind = \"profile\"\nfile = \"hole.csv\"\nstart = 2.0\n{run}"
    );
    let analytic = format!(
        "[vehicle]\npreset = \"light-truck-loaded\"\n[road]\nkind = \"hole\"\nlength = 1.0\ndepth = 0.15\nside = \"right\"\nstart = 2.0\n{run}"
    );
    let p = Simulation::prepare(
        Scenario::from_toml(&profile, &tmp.path().join("p.toml"), tmp.path()).unwrap(),
    )
    .unwrap()
    .run_summary()
    .unwrap()
    .0;
    let a = sim(&analytic).run_summary().unwrap().0;
    for i in 0..DOF {
        let (x, y) = (a.dofs.0[i].amplitude, p.dofs.0[i].amplitude);
        assert!(
            (x - y).abs() < 0.01 * x,
            "{}: analytic {x} vs profile {y}",
            vdyn::DOF_NAMES[i]
        );
    }
}

/// A long sine road (1 Hz input) reaches a periodic steady state: after 30 s two successive
/// periods of the bounce response agree to 1e-4 of its amplitude.
#[test]
fn sine_road_steady_state_is_periodic() {
    // lambda = 3.9 m (the wheelbase), 1 Hz at 14.04 km/h.
    let toml = "[vehicle]\npreset = \"light-truck-loaded\"\n[suspension]\nmodel = \"linear\"\n\
        [road]\nkind = \"sine\"\namplitude = 0.01\nwavelength = 3.9\nstart = 0.0\n\
        [run]\nspeed_kmh = 14.04\nduration = 30.0\noutput_step = 0.01\n";
    let s = sim(toml);
    let traj = trajectory(&s);
    // Compare the last two periods.
    let period_steps = (1.0 / 1e-4) as usize;
    let n = traj.len();
    let amp = traj[n - 2 * period_steps..]
        .iter()
        .map(|(_, y)| (y[4] - s.equilibrium[4]).abs())
        .fold(0.0, f64::max);
    let diff = (n - period_steps..n)
        .map(|k| (traj[k].1[4] - traj[k - period_steps].1[4]).abs())
        .fold(0.0, f64::max);
    assert!(amp > 1e-3, "bounce amplitude {amp}");
    assert!(
        diff < 1e-6 * amp.max(1e-3) * 100.0,
        "not periodic: {diff:e} vs amplitude {amp:e}"
    );
}

/// A truck whose wheel hop has a damping ratio of about 0.53 (linear elements: unsprung 60 kg,
/// tyre 2e6 N/m, damper 11 900 N s/m): its fastest eigenvalue lies about 58 degrees from the
/// negative real axis, where RK4's stability region ends near |z| = 2.6, not 2.8.
fn zeta_053_truck(step: f64, steps: u32) -> String {
    let axle = "unsprung_mass = 60.0\ntire_stiffness = 2.0e6\ntire_damping = 0.0\n\
                spring = 1.0e5\ndamper = 11900.0\nbump_stop = \"none\"\nrebound_stop = \"none\"\n";
    format!(
        "[vehicle]\npreset = \"light-truck-loaded\"\n[vehicle.front]\n{axle}\
         [vehicle.rear]\n{axle}[tire]\ncontact = \"bilateral\"\n[run]\nspeed_kmh = 40.0\nstep = {step}\noutput_step = {step}\nduration = {}\n\
         initial = [0.01, 0.01, 0.01, 0.01, 0.0, 0.0, 0.0]\n",
        step * f64::from(steps)
    )
}

/// The stability check tests |R(step lambda)| <= 1 for every eigenvalue: the zeta = 0.53 truck
/// at 0.0145 s (|lambda| step = 2.71, inside a modulus bound of 2.8) is rejected, and integrating
/// it there anyway does diverge; a step just below the reported limit runs and decays.
#[test]
fn rk4_stability_check_uses_the_whole_stability_region() {
    let probe = sim(&zeta_053_truck(1e-4, 100));
    let eig = vdyn::analysis::one_sided_eigenvalues(&probe.model, &probe.initial_state).unwrap();
    let fastest = eig
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap();
    let zeta = -fastest.re / fastest.norm();
    assert!((zeta - 0.53).abs() < 0.02, "zeta {zeta}");
    assert!(
        fastest.norm() * 0.0145 < 2.8,
        "a |lambda| step bound would pass it"
    );
    let limit = probe.stability.expect("rk4 checks its step").step_limit;
    assert!(limit < 0.0145 && limit > 0.0135, "limit {limit}");

    let rejected = Simulation::prepare(scenario(&zeta_053_truck(0.0145, 200)));
    assert!(
        matches!(rejected, Err(vdyn::Error::Unstable { limit: l, .. }) if l == limit),
        "{rejected:?}"
    );
    // Past the limit the integration does blow up: the rejection is not over-cautious.
    let blown = vdyn::integrate::integrate(
        &probe.model,
        &mut vdyn::integrate::Rk4 {
            step: 0.0145,
            steps: 400,
        },
        probe.initial_state,
        &mut vdyn::integrate::NoObserver,
        &mut [],
    );
    assert!(
        matches!(blown, Err(vdyn::Error::Diverged { .. })),
        "{blown:?}"
    );

    // Just below it: runs 400 steps, and the wheels settle towards rest.
    let below = (limit * 0.999 * 1e6).floor() / 1e6;
    let s = sim(&zeta_053_truck(below, 400));
    let y = s.run_with(&mut vdyn::integrate::NoObserver).unwrap();
    for (i, (x, rest)) in y.iter().zip(&s.equilibrium).take(4).enumerate() {
        let moved = (x - rest).abs();
        assert!(
            moved < 1e-3,
            "wheel {i} is {moved} m from rest after 400 steps"
        );
    }
}
