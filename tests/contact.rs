//! Physical contact: unilateral tyres that leave the road, bump and rebound stops, and the
//! road-holding and travel figures that go with them. Expected values come from free fall, hand
//! force balances and conservation of energy.

use crate::common;

use common::{read, rejects, scenario, shipped, sim, trajectory, vdyn, Each};
use tempfile::TempDir;
use vdyn::integrate::Sample;
use vdyn::{Simulation, State};

const G: f64 = 9.81;

/// The loaded truck with linear suspension (no force at zero deflection), on a flat road, every
/// DOF started at +h: springs undeflected, tyres extended by h.
fn dropped(h: f64, contact: &str, step: f64) -> String {
    format!(
        "[vehicle]\npreset = \"light-truck-loaded\"\n[suspension]\nmodel = \"linear\"\n\
         [tire]\ncontact = \"{contact}\"\n[road]\nkind = \"flat\"\n\
         [run]\nspeed_kmh = 0.0\nduration = 0.5\nstep = {step:e}\noutput_step = {step:e}\n\
         initial = [{h}, {h}, {h}, {h}, {h}, 0.0, 0.0]\n"
    )
}

/// Dropped from 1 cm, the unilateral truck falls freely, all together, until its tyres touch
/// the road at t = sqrt(2h/g); that is no lift-off, and the time in the air is exactly that.
#[test]
fn dropped_truck_falls_freely_until_its_tyres_touch() {
    let h = 0.01;
    let step = 1e-4;
    let t_contact = (2.0 * h / G).sqrt();
    let s = sim(&dropped(h, "unilateral", step));
    let mut worst = 0.0_f64;
    s.run_with(&mut Each(|sample: &Sample| {
        if sample.t < t_contact - step {
            let free = h - 0.5 * G * sample.t * sample.t;
            for x in &sample.y[..5] {
                worst = worst.max((x - free).abs());
            }
            assert!(sample.rec.tire_force.iter().all(|f| *f == 0.0));
        }
    }))
    .unwrap();
    assert!(worst < 1e-12, "free fall missed by {worst} m");
    let (summary, _) = s.run_summary().unwrap();
    for w in &summary.wheels.0 {
        let l = &w.load;
        assert_eq!(l.lift_offs, 0, "{}", w.wheel);
        assert_eq!(l.first_lift_off_t, None, "{}", w.wheel);
        assert!(
            (l.airborne_s - t_contact).abs() < step,
            "{}: airborne {} s, free fall {} s",
            w.wheel,
            l.airborne_s,
            t_contact
        );
    }
    // The bilateral tyre, extended by h, pulls at once: the wheels start faster than g.
    let b = sim(&dropped(h, "bilateral", step));
    let rec = b.model.record(0.0, &b.initial_state);
    let dy = b.model.eval(0.0, &b.initial_state);
    for i in 0..4 {
        assert!(rec.tire_force[i] > 0.0, "bilateral tyre {i} pulls");
        assert!(dy[7 + i] < -G - 100.0, "wheel {i}: {} m/s^2", dy[7 + i]);
    }
    let u = s.model.eval(0.0, &s.initial_state);
    assert!(
        (0..5).all(|i| (u[7 + i] + G).abs() < 1e-12),
        "unilateral: free fall"
    );
}

/// Every step of every shipped scenario with unilateral tyres, and of the drop test, has a tyre
/// force <= 0 (the tyre only pushes).
#[test]
fn unilateral_tyres_never_pull() {
    let mut scenarios: Vec<Simulation> = std::fs::read_dir(common::root().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| Simulation::prepare(vdyn::Scenario::from_file(&p).unwrap()).unwrap())
        .filter(|s| s.model.vehicle().tire_contact == vdyn::model::Contact::Unilateral)
        .collect();
    assert!(scenarios.len() >= 2, "shipped unilateral scenarios");
    scenarios.push(sim(&dropped(0.05, "unilateral", 1e-4)));
    for s in &scenarios {
        let mut worst = f64::NEG_INFINITY;
        s.run_with(&mut Each(|sample: &Sample| {
            for f in sample.rec.tire_force {
                worst = worst.max(f);
            }
        }))
        .unwrap();
        assert!(worst <= 0.0, "{}: tyre force {worst} N", s.scenario.name);
    }
}

/// The paper's hole with the physical model: no tyre ever pulls, and the summary reports that
/// the right wheels left the road.
#[test]
fn realistic_hole_reports_the_lift_off() {
    let out = TempDir::new().unwrap();
    let assert = vdyn()
        .args(["run", "-o"])
        .arg(out.path())
        .arg(shipped("hole_loaded_realistic.toml"))
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).into_owned();
    assert!(
        stdout.contains("wheel 3 (front right) left the road"),
        "{stdout}"
    );
    let dir = out.path().join("hole_loaded_realistic");
    let summary: serde_json::Value =
        serde_json::from_str(&read(&dir.join("summary.json"))).unwrap();
    for w in ["3", "4"] {
        let wheel = &summary["wheels"][w];
        assert!(wheel["lift_offs"].as_u64().unwrap() >= 1, "{wheel}");
        assert!(wheel["airborne_s"].as_f64().unwrap() > 0.01, "{wheel}");
        assert!(wheel["first_lift_off_t"].as_f64().is_some(), "{wheel}");
        assert!(wheel["tire_force_max"].as_f64().unwrap() <= 0.0, "{wheel}");
    }
    for w in ["1", "2"] {
        assert_eq!(summary["wheels"][w]["lift_offs"], 0);
        assert!(summary["wheels"][w]["first_lift_off_t"].is_null());
    }
    // The history's tyre forces are never positive and the contact columns show the flight.
    let mut r = csv::Reader::from_path(dir.join("history.csv")).unwrap();
    let names: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let col = |n: &str| names.iter().position(|c| c == n).unwrap();
    let (f3, c3, l3) = (col("tire_force3"), col("contact3"), col("tire_load3"));
    let mut off = 0;
    for rec in r.records() {
        let rec = rec.unwrap();
        let f: f64 = rec[f3].parse().unwrap();
        let load: f64 = rec[l3].parse().unwrap();
        assert!(f <= 0.0 && load == -f);
        off += usize::from(rec[c3].parse::<f64>().unwrap() == 0.0);
    }
    assert!(off > 10, "{off} samples off the road");
}

/// A symmetric vehicle (centre of mass midway, identical axles) whose bump stop is engaged at
/// rest: each corner carries a quarter of the sprung weight, so with a linear spring k_s and a
/// linear stop k_b at `at`, k_s d - k_b (at - d) = -m_p g / 4 gives the static deflection, and
/// the tyre carries the sprung quarter and the wheel.
#[test]
fn static_equilibrium_on_an_engaged_stop_balances_spring_and_stop() {
    let (mp, mu, kt, ks, kb, at) = (4000.0, 40.0, 5.0e5, 1.0e5, 1.0e6, -0.05);
    let axle = format!(
        "unsprung_mass = {mu}\ntire_stiffness = {kt}\nspring = {ks}\ndamper = 1000.0\n\
         bump_stop = {{ at = {at}, force = {kb} }}\n"
    );
    let toml = format!(
        "[vehicle]\nsprung_mass = {mp}\ncg_to_front = 1.5\ncg_to_rear = 1.5\ntrack = 1.6\n\
         roll_inertia = 1500.0\npitch_inertia = 4000.0\n[vehicle.front]\n{axle}\
         [vehicle.rear]\n{axle}[run]\nspeed_kmh = 0.0\nduration = 0.1\n"
    );
    let s = sim(&toml);
    let d = (-mp * G / 4.0 + kb * at) / (ks + kb);
    assert!(d < at, "the stop is engaged at rest: d = {d}");
    let x = -(mp / 4.0 + mu) * G / kt;
    let q = s.equilibrium;
    for (i, xi) in q[..4].iter().enumerate() {
        assert!((xi - x).abs() < 1e-9, "wheel {i}: {xi} vs {x}");
    }
    assert!((q[4] - (x + d)).abs() < 1e-9, "xp {} vs {}", q[4], x + d);
    assert!(q[5].abs() < 1e-12 && q[6].abs() < 1e-12);
    // vdyn check warns about it, and the travel to the stop is negative.
    let tmp = TempDir::new().unwrap();
    std::fs::write(tmp.path().join("s.toml"), &toml).unwrap();
    let a = vdyn()
        .current_dir(tmp.path())
        .args(["check", "s.toml"])
        .assert()
        .success();
    let err = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(
        err.contains("bump stop of wheel 1 (front left) is engaged at rest"),
        "{err}"
    );
}

/// Undamped and unforced, with the bump stops (a table) and rebound stops (a rate) engaged in
/// turn as the body bounces, the energy including the stops' stays constant to 1e-6.
#[test]
fn energy_is_conserved_through_stop_contacts() {
    let base = "[vehicle]\npreset = \"light-truck-loaded\"\n\
         front.tire_damping = 0.0\nrear.tire_damping = 0.0\nfront.damper = 0.0\nrear.damper = 0.0\n\
         front.bump_stop = { at = -0.19, force = \"builtin:bump_stop\" }\n\
         rear.bump_stop = { at = -0.145, force = \"builtin:bump_stop\" }\n\
         front.rebound_stop = { at = -0.165, force = 2.0e6 }\n\
         rear.rebound_stop = { at = -0.12, force = 2.0e6 }\n\
         [road]\nkind = \"flat\"\n[run]\nspeed_kmh = 0.0\n";
    let rest = sim(&format!("{base}duration = 0.1\n"));
    let q = rest.equilibrium;
    let mut start = q;
    start[4] -= 0.04; // the body pushed 4 cm down: both stops engage as it bounces
    let init: Vec<String> = start.iter().map(|v| format!("{v:e}")).collect();
    let s = sim(&format!(
        "{base}duration = 2.0\nstep = 2e-5\noutput_step = 2e-5\ninitial = [{}]\n",
        init.join(", ")
    ));
    let e_rest = s.model.energy(0.0, &vdyn::model::rest_state(&q));
    let e0 = s.model.energy(0.0, &s.initial_state) - e_rest;
    let (mut bump, mut rebound, mut worst) = (false, false, 0.0_f64);
    s.run_with(&mut Each(|sample: &Sample| {
        bump |= sample.rec.bump_engaged.iter().any(|b| *b);
        rebound |= sample.rec.rebound_engaged.iter().any(|b| *b);
        let e = s.model.energy(sample.t, sample.y) - e_rest;
        worst = worst.max(((e - e0) / e0).abs());
    }))
    .unwrap();
    assert!(bump && rebound, "both stops engaged: {bump} {rebound}");
    assert!(worst < 1e-6, "relative energy drift {worst:e} of {e0} J");
}

/// Scenario and tests of bad stop and tyre input.
#[test]
fn bad_contact_and_stop_input_is_exit_2_naming_the_key() {
    let truck = "[vehicle]\npreset = \"light-truck-loaded\"\n";
    let run = "[run]\nspeed_kmh = 10.0\nduration = 0.1\n";
    rejects(
        &format!("{truck}front.bump_stop = {{ at = -0.1, force = 1e6 }}\nfront.rebound_stop = {{ at = -0.2, force = 1e6 }}\n{run}"),
        &[],
        &["vehicle.front.rebound_stop.at", "bump stop"],
    );
    rejects(
        &format!("{truck}rear.bump_stop = {{ at = -0.2, force = \"stop.csv\" }}\n{run}"),
        &[("stop.csv", "penetration_m,force_n\n0.01,0\n0.02,100\n")],
        &["vehicle.rear.bump_stop.force", "stop.csv", "0,0"],
    );
    rejects(
        &format!("{truck}rear.bump_stop = {{ at = -0.2, force = \"stop.csv\" }}\n{run}"),
        &[(
            "stop.csv",
            "penetration_m,force_n\n0,0\n0.01,500\n0.02,100\n",
        )],
        &["vehicle.rear.bump_stop.force", "decreases"],
    );
    rejects(
        &format!("{truck}rear.bump_stop = {{ at = -0.2, force = -5.0 }}\n{run}"),
        &[],
        &["vehicle.rear.bump_stop.force", "positive"],
    );
    rejects(
        &format!("{truck}[tire]\ncontact = \"glued\"\n{run}"),
        &[],
        &["tire.contact", "glued"],
    );
    let bare = "[vehicle]\nsprung_mass = 1000.0\ncg_to_front = 1.0\ncg_to_rear = 1.0\n\
                track = 1.5\nheight = 1.0\n[vehicle.front]\nunsprung_mass = 30.0\n\
                tire_stiffness = 2e5\nspring = 2e4\ndamper = 1e3\n[vehicle.rear]\n\
                unsprung_mass = 30.0\ntire_stiffness = 2e5\nspring = 2e4\ndamper = 1e3\n";
    rejects(
        &format!("{bare}bump_stop = {{ force = 1e6 }}\n{run}"),
        &[],
        &["vehicle.rear.bump_stop.at", "missing"],
    );
    rejects(
        &format!("{bare}[tire]\nenveloping = \"rolling-circle\"\n{run}"),
        &[],
        &["vehicle.front.tire_radius", "rolling-circle"],
    );
    rejects(
        &format!("{truck}front.tire_radius = 0.0\n{run}"),
        &[],
        &["vehicle.front.tire_radius", "positive"],
    );
    // A radius in mm (or 1e20, which panicked in the envelope) is refused before the envelope
    // is sized by it.
    for radius in ["380.0", "1e20"] {
        rejects(
            &format!(
                "{truck}front.tire_radius = {radius}\n[tire]\nenveloping = \"rolling-circle\"\n{run}"
            ),
            &[],
            &["vehicle.front.tire_radius", "at most 3 m", "in mm"],
        );
    }
}

/// The bilateral runs of the paper report where their tyres pulled instead of lift-offs.
#[test]
fn bilateral_summary_reports_tension_not_lift_offs() {
    let s = Simulation::prepare(scenario(&read(&shipped("hole_loaded.toml")))).unwrap();
    let (summary, _) = s.run_summary().unwrap();
    let json = serde_json::to_value(&summary).unwrap();
    let w4 = &json["wheels"]["4"];
    assert!(w4.get("lift_offs").is_none() && w4.get("airborne_s").is_none());
    let tension = w4["max_tension_n"].as_f64().unwrap();
    assert_eq!(tension, w4["tire_force_max"].as_f64().unwrap());
    assert!(
        tension > 1.2 * w4["static_load_n"].as_f64().unwrap(),
        "{w4}"
    );
    assert!(w4["tension_s"].as_f64().unwrap() > 0.01);
    let _: State = trajectory(&s).last().unwrap().1;
}

/// The r.m.s. of wheel 1's vertical acceleration over a run, from every step.
fn wheel_acceleration_rms(s: &Simulation) -> f64 {
    let (mut sum, mut n) = (0.0, 0.0);
    s.run_with(&mut Each(|sample: &Sample| {
        sum += sample.dy[7] * sample.dy[7];
        n += 1.0;
    }))
    .unwrap();
    (sum / n).sqrt()
}

/// On the paper's cobblestones a 0.38 m tyre bridges the 10 mm grooves: the wheel acceleration
/// r.m.s. falls by more than 90 % against point contact, all else equal.
#[test]
fn enveloping_bridges_the_cobblestone_grooves() {
    let text = read(&shipped("cobblestone_loaded_enveloping.toml"));
    let enveloped = sim(&text);
    let point = sim(&text.replace("enveloping = \"rolling-circle\"", "enveloping = \"none\""));
    assert!(enveloped.model.enveloped_road().is_some() && point.model.enveloped_road().is_none());
    let (e, p) = (
        wheel_acceleration_rms(&enveloped),
        wheel_acceleration_rms(&point),
    );
    eprintln!("wheel 1 acceleration r.m.s.: point contact {p} m/s^2, enveloped {e} m/s^2");
    assert!(e < 0.1 * p, "enveloped {e} vs point contact {p}");
}

/// On a flat road the envelope is the road itself: the static equilibrium is identical.
#[test]
fn enveloping_leaves_the_static_equilibrium_on_a_flat_road() {
    let toml = |env: &str| {
        format!(
            "[vehicle]\npreset = \"light-truck-loaded\"\n[tire]\nenveloping = \"{env}\"\n\
             [road]\nkind = \"flat\"\n[run]\nspeed_kmh = 20.0\nduration = 0.5\n"
        )
    };
    let (a, b) = (sim(&toml("rolling-circle")), sim(&toml("none")));
    assert!(a.model.enveloped_road().is_some());
    assert_eq!(a.equilibrium, b.equilibrium);
    let y_a = a.run_with(&mut vdyn::integrate::NoObserver).unwrap();
    let y_b = b.run_with(&mut vdyn::integrate::NoObserver).unwrap();
    assert_eq!(y_a, y_b);
}
