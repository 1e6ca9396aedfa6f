//! The adaptive Dormand–Prince method (`run.integrator = "dopri5"`): agreement with fixed-step
//! RK4 on every shipped scenario, convergence with the tolerance, road breakpoints, located
//! contact events, outputs on any grid, and its cost. References are RK4 runs (at the shipped
//! 1e-4 s and, for sampled peaks, at 1e-5 s), free fall, and the method's own tighter runs.

use crate::common;

use common::{read, scenario, shipped, shipped_names, sim, vdyn, Each};
use std::collections::HashMap;
use std::path::Path;
use tempfile::TempDir;
use vdyn::integrate::{Method, Sample};
use vdyn::{Scenario, Simulation, DOF_NAMES};

/// Columns of a history CSV by name.
fn history(path: &Path) -> HashMap<String, Vec<f64>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let names: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let mut cols = vec![Vec::new(); names.len()];
    for rec in r.records() {
        for (j, cell) in rec.unwrap().iter().enumerate() {
            cols[j].push(cell.parse::<f64>().unwrap());
        }
    }
    names.into_iter().zip(cols).collect()
}

fn summary(dir: &Path, name: &str) -> serde_json::Value {
    serde_json::from_str(&read(&dir.join(name).join("summary.json"))).unwrap()
}

/// Run every shipped scenario with `method` into `out`.
fn run_all(method: &str, out: &Path) {
    let files: Vec<String> = shipped_names()
        .iter()
        .map(|n| shipped(&format!("{n}.toml")).display().to_string())
        .collect();
    let mut args = vec!["run", "-q", "--integrator", method, "-o"];
    let out_s = out.display().to_string();
    args.push(&out_s);
    args.extend(files.iter().map(String::as_str));
    vdyn().args(&args).assert().success();
}

/// Absolute tolerance floor of the comparison, m or rad: ten times the default `atol`. The
/// enveloped cobblestone scenario moves the wheels by 1.4e-6 m in all, so 1e-3 of its range
/// (1.4e-9 m) is below what the default tolerances (atol 1e-9) resolve.
const FLOOR: f64 = 1e-8;

/// With the default tolerances every shipped scenario's history stays within 1e-3 of each
/// DOF's range of the RK4 run (or within [`FLOOR`]), its amplitudes and times in the air within
/// 1 % (or the same floor, or two RK4 steps for the time), and its extreme tyre loads within 1 %
/// of an RK4 run at 1e-5 s. (RK4 at 1e-4 s samples a 10 mm cobblestone groove, crossed in 0.9
/// ms, at nine points and misses the peak load there by up to 7 %: the finer run is the
/// reference for peaks.)
#[test]
fn dopri5_matches_rk4_on_every_shipped_scenario() {
    let tmp = TempDir::new().unwrap();
    let (rk4, d5) = (tmp.path().join("rk4"), tmp.path().join("dopri5"));
    run_all("rk4", &rk4);
    run_all("dopri5", &d5);
    for name in shipped_names() {
        let a = history(&rk4.join(&name).join("history.csv"));
        let b = history(&d5.join(&name).join("history.csv"));
        assert_eq!(a["t"].len(), b["t"].len(), "{name}: grid");
        let mut range = HashMap::new();
        for dof in DOF_NAMES {
            let (x, y) = (&a[dof], &b[dof]);
            let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            range.insert(dof, hi - lo);
            let worst = x
                .iter()
                .zip(y)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            let allowed = (1e-3 * (hi - lo)).max(FLOOR);
            assert!(
                worst <= allowed,
                "{name} {dof}: history differs by {worst:e}, allowed {allowed:e}"
            );
        }
        let (sa, sb) = (summary(&rk4, &name), summary(&d5, &name));
        for dof in DOF_NAMES {
            let x = sa["dofs"][dof]["amplitude"].as_f64().unwrap();
            let y = sb["dofs"][dof]["amplitude"].as_f64().unwrap();
            let allowed = (0.01 * x.abs()).max(1e-3 * range[dof]).max(FLOOR);
            assert!(
                (x - y).abs() <= allowed,
                "{name} {dof}: amplitude {y} vs RK4 {x}"
            );
        }
        for w in ["1", "2", "3", "4"] {
            if let Some(x) = sa["wheels"][w]["airborne_s"].as_f64() {
                let y = sb["wheels"][w]["airborne_s"].as_f64().unwrap();
                assert!(
                    (x - y).abs() <= (0.01 * x).max(2e-4),
                    "{name} wheel {w}: airborne {y} s vs RK4 {x} s"
                );
            }
        }
        // Peaks against RK4 at a tenth of the step.
        let mut fine: Scenario = Scenario::from_file(&shipped(&format!("{name}.toml"))).unwrap();
        fine.run.step = 1e-5;
        let (reference, _) = Simulation::prepare(fine).unwrap().run_summary().unwrap();
        for (i, r) in reference.wheels.0.iter().enumerate() {
            let w = (i + 1).to_string();
            for (key, x) in [
                ("min_load_n", r.load.min_load_n),
                ("max_load_n", r.load.max_load_n),
            ] {
                let y = sb["wheels"][&w][key].as_f64().unwrap();
                let scale = r.load.static_load_n.abs().max(x.abs());
                assert!(
                    (x - y).abs() <= 0.01 * scale,
                    "{name} wheel {w}: {key} {y} N vs RK4 at 1e-5 s {x} N"
                );
            }
        }
    }
}

/// The final state of `toml` run with dopri5 at `rtol`, `atol`.
fn final_state(toml: &str, rtol: f64, atol: f64) -> vdyn::State {
    let mut s = scenario(toml).with_integrator(Method::Dopri5).unwrap();
    s.run.adaptive.rtol = rtol;
    s.run.adaptive.atol = atol;
    Simulation::prepare(s).unwrap().run_summary().unwrap().1
}

/// Halving both tolerances twice reduces the error of the final state each time, and by at
/// least 40 % in all (against a run at 1e-10 / 1e-13), on the realistic hole case with its
/// lift-offs, stops and enveloping. (Measured: 5.6e-10, 4.5e-10, 3.0e-10 m or m/s; less than
/// proportional to the tolerance, as the error of the switching steps and of the kinks of the
/// tables adds to that of the smooth steps.)
#[test]
fn halving_the_tolerance_converges() {
    let toml = read(&shipped("hole_loaded_realistic.toml"));
    let reference = final_state(&toml, 1e-10, 1e-13);
    let err = |rtol: f64, atol: f64| {
        let y = final_state(&toml, rtol, atol);
        y.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let e1 = err(1e-6, 1e-9);
    let e2 = err(5e-7, 5e-10);
    let e4 = err(2.5e-7, 2.5e-10);
    assert!(e1 < 1e-5, "default tolerances: final state off by {e1:e}");
    assert!(
        e2 < e1 && e4 < e2 && e4 < 0.6 * e1,
        "no convergence: {e1:e}, {e2:e}, {e4:e}"
    );
}

/// The counts of two runs with the default tolerances, pinned so that a change of the method,
/// its controller, breakpoints or events cannot change them unnoticed. These are not a
/// validation (the other tests are): when a change is meant, update them with the reason.
#[test]
fn evaluation_counts_are_pinned() {
    let tmp = TempDir::new().unwrap();
    for (name, steps, rejected, evaluations, events) in [
        ("hole_loaded", 1_352_u64, 276_u64, 9_774_u64, 0_u64),
        ("speed_bump_unloaded_realistic", 1_448, 268, 10_364, 8),
    ] {
        vdyn()
            .args(["run", "-q", "--integrator", "dopri5", "-o"])
            .arg(tmp.path())
            .arg(shipped(&format!("{name}.toml")))
            .assert()
            .success();
        let it = &summary(tmp.path(), name)["integrator"];
        let got = |k: &str| it[k].as_u64().unwrap();
        assert_eq!(it["method"], "dopri5");
        assert_eq!(
            (
                got("steps"),
                got("rejected"),
                got("evaluations"),
                got("events")
            ),
            (steps, rejected, evaluations, events),
            "{name}"
        );
    }
}

/// On the hole cases dopri5 needs at most a tenth of RK4-at-1e-4's evaluations.
#[test]
fn dopri5_needs_a_tenth_of_rk4s_evaluations_on_the_hole_cases() {
    let tmp = TempDir::new().unwrap();
    for name in ["hole_loaded", "hole_loaded_realistic"] {
        for method in ["rk4", "dopri5"] {
            vdyn()
                .args(["run", "-q", "--integrator", method, "-o"])
                .arg(tmp.path().join(method))
                .arg(shipped(&format!("{name}.toml")))
                .assert()
                .success();
        }
        let rk4 = summary(&tmp.path().join("rk4"), name)["integrator"]["evaluations"]
            .as_u64()
            .unwrap();
        let d5 = summary(&tmp.path().join("dopri5"), name)["integrator"]["evaluations"]
            .as_u64()
            .unwrap();
        // 3 s at 1e-4 s: 30 000 steps of four stages, and the first derivative.
        assert_eq!(rk4, 120_001, "{name}");
        assert!(10 * d5 <= rk4, "{name}: {d5} evaluations against {rk4}");
    }
}

/// A 0.3 m hole 50 m down an otherwise flat road, with steps allowed up to 1 s: without
/// breakpoints the first long step would jump over it. The wheel drops into it as with RK4.
#[test]
fn a_short_hole_after_a_long_flat_approach_is_not_skipped() {
    let toml = |integrator: &str| {
        format!(
            "[vehicle]\npreset = \"light-truck-loaded\"\n[tire]\ncontact = \"bilateral\"\n\
             [road]\nkind = \"hole\"\nstart = 50.0\nlength = 0.3\ndepth = 0.05\nside = \"right\"\n\
             [run]\nspeed_kmh = 60.0\nduration = 4.0\nintegrator = \"{integrator}\"\nmax_step = 1.0\n"
        )
    };
    let d5 = sim(&toml("dopri5")).run_summary().unwrap().0;
    let rk4 = sim(&toml("rk4")).run_summary().unwrap().0;
    let (a, b) = (d5.dofs.0[2], rk4.dofs.0[2]);
    assert!(
        b.initial - b.min > 0.01,
        "RK4: the wheel drops {}",
        b.initial - b.min
    );
    assert!(
        ((a.initial - a.min) / (b.initial - b.min) - 1.0).abs() < 0.01,
        "dopri5 drop {} m, RK4 {} m",
        a.initial - a.min,
        b.initial - b.min
    );
    // The front wheels reach the hole at 3.0 s.
    assert!((a.t_min - b.t_min).abs() < 2e-3 && a.t_min > 3.0);
}

/// Dropped from 1 cm with unilateral tyres, the truck falls freely and touches the road at
/// sqrt(2h/g): dopri5 integrates the free fall exactly and locates the touch-down to 1e-6 s.
#[test]
fn the_drop_tests_contact_time_is_located_to_a_microsecond() {
    let (h, g) = (0.01_f64, 9.81_f64);
    let t_contact = (2.0 * h / g).sqrt();
    let toml = format!(
        "[vehicle]\npreset = \"light-truck-loaded\"\n[suspension]\nmodel = \"linear\"\n\
         [tire]\ncontact = \"unilateral\"\n[road]\nkind = \"flat\"\n\
         [run]\nspeed_kmh = 0.0\nduration = 0.5\nintegrator = \"dopri5\"\n\
         initial = [{h}, {h}, {h}, {h}, {h}, 0.0, 0.0]\n"
    );
    let s = sim(&toml);
    let mut touch = None;
    s.run_with(&mut Each(|sample: &Sample| {
        if touch.is_none() && sample.rec.tire_defl.iter().any(|d| *d < 0.0) {
            touch = Some(sample.t);
        }
    }))
    .unwrap();
    let touch = touch.expect("the tyres touch the road");
    assert!(
        (touch - t_contact).abs() < 1e-6,
        "touch-down at {touch} s, free fall {t_contact} s"
    );
    let (summary, _) = s.run_summary().unwrap();
    assert!(summary.integrator.events >= 1);
    for w in &summary.wheels.0 {
        assert!(
            (w.load.airborne_s - t_contact).abs() < 1e-6,
            "{}: {} s in the air",
            w.wheel,
            w.load.airborne_s
        );
    }
}

/// An output step that is no multiple of any step (1.37 ms): the history's times are the grid's
/// and its values agree with RK4's on the same grid (interpolated inside RK4's steps).
#[test]
fn history_on_a_grid_no_step_divides() {
    let tmp = TempDir::new().unwrap();
    let text =
        read(&shipped("hole_loaded.toml")).replace("output_step = 1.0e-3", "output_step = 1.37e-3");
    assert!(text.contains("1.37e-3"));
    let file = tmp.path().join("hole_loaded.toml");
    std::fs::write(&file, text).unwrap();
    for method in ["rk4", "dopri5"] {
        vdyn()
            .args(["run", "-q", "--integrator", method, "-o"])
            .arg(tmp.path().join(method))
            .arg(&file)
            .assert()
            .success();
    }
    let a = history(&tmp.path().join("rk4/hole_loaded/history.csv"));
    let b = history(&tmp.path().join("dopri5/hole_loaded/history.csv"));
    let n = (3.0_f64 / 1.37e-3).floor() as usize + 1;
    assert_eq!(b["t"].len(), n);
    for (k, t) in b["t"].iter().enumerate() {
        assert!((t - k as f64 * 1.37e-3).abs() < 1e-12, "row {k}: t = {t}");
    }
    for dof in DOF_NAMES {
        let range = a[dof].iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - a[dof].iter().copied().fold(f64::INFINITY, f64::min);
        let worst = a[dof]
            .iter()
            .zip(&b[dof])
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(worst <= (1e-3 * range).max(FLOOR), "{dof}: {worst:e}");
    }
}

/// An adaptive run that cannot finish within the method's 1e7 steps even at `max_step`, or
/// whose `max_step` is below 1e-12 s, is bad input found before the run, naming `run.max_step`
/// (a 1 s run at 1e-8 s failed after 20 s at t = 0.0999 s naming neither key; `max_step =
/// 1e-13` failed at t = 0): `check` and `run` refuse it, and so does `--integrator dopri5` on a
/// file written for RK4. 3 s / 1e-8 s is 3e8 steps, 2e5 s / 0.01 s (the default) 2e7.
#[test]
fn adaptive_runs_past_the_step_limit_are_refused_before_they_start() {
    let tmp = TempDir::new().unwrap();
    let base = read(&shipped("hole_loaded.toml"));
    let dopri5 =
        |extra: &str| base.replace("[run]", &format!("[run]\nintegrator = \"dopri5\"\n{extra}"));
    std::fs::write(tmp.path().join("tiny.toml"), dopri5("max_step = 1e-13")).unwrap();
    std::fs::write(tmp.path().join("fine.toml"), dopri5("max_step = 1e-8")).unwrap();
    let long = base
        .replace("duration = 3.0", "duration = 2e5")
        .replace("output_step = 1.0e-3", "output_step = 10.0");
    assert_ne!(long, base, "the shipped duration changed");
    std::fs::write(tmp.path().join("long.toml"), &long).unwrap();
    for (args, needles) in [
        (
            vec!["check", "tiny.toml"],
            vec!["run.max_step", "1e-13", "at least 1e-12"],
        ),
        (
            vec!["run", "tiny.toml", "-o", "out"],
            vec!["run.max_step", "1e-13"],
        ),
        (
            vec!["check", "fine.toml"],
            vec!["run.max_step", "3e8", "1e7"],
        ),
        (
            vec!["run", "fine.toml", "-o", "out"],
            vec!["run.max_step", "3e8"],
        ),
        (
            vec!["run", "long.toml", "--integrator", "dopri5", "-o", "out"],
            vec!["run.max_step", "2e7"],
        ),
    ] {
        let out = vdyn().current_dir(tmp.path()).args(&args).assert().code(2);
        let err = String::from_utf8_lossy(&out.get_output().stderr).to_string();
        for n in needles {
            assert!(err.contains(n), "{args:?}: no `{n}` in {err}");
        }
    }
    assert!(!tmp.path().join("out").exists());
    // With RK4 the long file is accepted (2e9 steps): max_step is not its concern.
    vdyn()
        .current_dir(tmp.path())
        .args(["check", "long.toml"])
        .assert()
        .success();
}

/// With dopri5 the summary's r.m.s. values are integrals of the squared dense output over every
/// step, not sums over a sampling grid: on the hole case (first second) each DOF's r.m.s.
/// equals the r.m.s. of the same run's history, sampled from the dense output every 20 µs and
/// integrated by the trapezoidal rule (its error, of order (dt omega)^2 / 12, is near 1e-7 at
/// the wheel hop), to 1e-6 relative, and agrees with RK4 at 1e-5 s to 2e-5 relative (the sums
/// over the 1 ms grid that the summary used before were off by 8e-5 to 5e-4).
#[test]
fn dopri5_rms_is_the_integral_of_its_dense_output() {
    let toml = read(&shipped("hole_loaded.toml"))
        .replace("duration = 3.0", "duration = 1.0")
        .replace("output_step = 1.0e-3", "output_step = 2.0e-5");
    assert!(toml.contains("duration = 1.0") && toml.contains("output_step = 2.0e-5"));
    let d5 = scenario(&toml).with_integrator(Method::Dopri5).unwrap();
    let with_history = vdyn::RunOptions {
        history: true,
        ..Default::default()
    };
    let out = vdyn::run(&d5, &with_history).unwrap();
    let history = out.history.as_ref().unwrap();
    let t = history.column("t").unwrap();
    assert_eq!(t.len(), 50_001);
    let mut fine = scenario(&toml);
    fine.run.step = 1e-5;
    let rk4 = vdyn::run(&fine, &vdyn::RunOptions::default()).unwrap();
    for (i, dof) in DOF_NAMES.iter().enumerate() {
        let x = history.column(dof).unwrap();
        let x0 = x[0];
        let integral: f64 = (1..t.len())
            .map(|k| {
                let (a, b) = (x[k - 1] - x0, x[k] - x0);
                0.5 * (a * a + b * b) * (t[k] - t[k - 1])
            })
            .sum();
        let sampled = (integral / t[t.len() - 1]).sqrt();
        let rms = out.summary.dofs.0[i].rms;
        assert!(
            (rms / sampled - 1.0).abs() < 1e-6,
            "{dof}: r.m.s. {rms} against {sampled} from the dense output every 20 us"
        );
        let reference = rk4.summary.dofs.0[i].rms;
        assert!(
            (rms / reference - 1.0).abs() < 2e-5,
            "{dof}: r.m.s. {rms} against {reference} with RK4 at 1e-5 s"
        );
    }
}
