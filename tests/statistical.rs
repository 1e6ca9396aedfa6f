//! Statistical linearisation of the spectral method (`[spectral] linearisation`): the fixed
//! point of a kinked spring against the same equations solved by hand (bisection and
//! quadrature), a linear vehicle unchanged by it, an asymmetric damper's mean force and the
//! shift of the ride height it makes against a time-domain run, and the lift-off warning
//! against the lift-offs of a run.

use crate::common;

use common::{shipped, vdyn};
use std::f64::consts::PI;
use tempfile::TempDir;
use vdyn::analysis::spectral::{self, Spectral, DEFAULT_POINTS};
use vdyn::analysis::statistical::{self, spread_of};
use vdyn::scenario::SpectralLinearisation;
use vdyn::{Scenario, Simulation};

/// The linear loaded truck (linear springs and dampers, bilateral tyres, no stops) on a class C
/// road at 60 km/h; `front_spring` replaces the front spring (a rate or a CSV file) and
/// `extra` is appended to `[vehicle]`.
fn truck(front_spring: &str, extra: &str, linearisation: &str) -> String {
    format!(
        r#"name = "statistical"
[vehicle]
preset = "light-truck-loaded"
front.spring = {front_spring}
rear.spring = 150000.0
front.damper = 9000.0
rear.damper = 14000.0
front.bump_stop = "none"
front.rebound_stop = "none"
rear.bump_stop = "none"
rear.rebound_stop = "none"
{extra}
[tire]
contact = "bilateral"
[spectral]
linearisation = "{linearisation}"
[road]
kind = "iso8608"
class = "C"
waviness = 2.0
length = 200.0
[metrics]
window = "road"
[run]
speed_kmh = 60.0
duration = "road"
[comfort]
points = [{{ name = "driver", behind_front_axle = 0.613, left_of_centre = 0.45, above_cg = 0.8 }}]
"#
    )
}

fn prepare(toml: &str, dir: &TempDir) -> Simulation {
    let file = dir.path().join("case.toml");
    std::fs::write(&file, toml).unwrap();
    Simulation::prepare(Scenario::from_file(&file).unwrap()).unwrap()
}

fn solve(sim: &Simulation) -> Spectral {
    spectral::spectral(&sim.scenario, &sim.model, &sim.equilibrium, DEFAULT_POINTS).unwrap()
}

/// Standard normal density.
fn phi(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * PI).sqrt()
}

/// `E[g(mu + s xi)]`, xi standard normal, for `g` the function `left` below `x = kink` and
/// `right` above it: Simpson's rule on each side over +-12 sigma (one rule over the kink would
/// blur it, and an end point rounded to the wrong side would add a slope jump).
fn expect(
    left: impl Fn(f64) -> f64,
    right: impl Fn(f64) -> f64,
    mu: f64,
    s: f64,
    kink: f64,
) -> f64 {
    let simpson = |g: &dyn Fn(f64) -> f64, a: f64, b: f64| {
        let n = 4_000;
        let h = (b - a) / n as f64;
        let mut sum = 0.0;
        for j in 0..=n {
            let z = a + j as f64 * h;
            let w = if j == 0 || j == n {
                1.0
            } else if j % 2 == 1 {
                4.0
            } else {
                2.0
            };
            sum += w * g(mu + s * z) * phi(z);
        }
        sum * h / 3.0
    };
    let zk = ((kink - mu) / s).clamp(-12.0, 12.0);
    simpson(&left, -12.0, zk) + simpson(&right, zk, 12.0)
}

/// The root of increasing `f` in `[lo, hi]` by bisection.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    assert!(f(lo) < 0.0 && f(hi) > 0.0, "no sign change");
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The fixed point of a front spring of rate `k1` below a kink and `k2` above it, the kink
/// `kink_force` N above the static corner force, against the hand solution; its iterations.
fn kinked_spring_fixed_point(k1: f64, k2: f64, kink_force: f64) -> usize {
    // One nonlinear element: the front springs, 200 kN/m in deep compression and 100 kN/m above
    // a kink just on the soft side of the static state; everything else linear. A synthetic
    // spectral solution gives each corner's deflection sigma A / sqrt(k_eq) (a spring-mass
    // under white noise: sigma^2 ~ 1/k), so that the fixed point is two scalar equations:
    //   E[G(mu + sigma xi)] = F_s   (the mean force balances the static load)
    //   sigma = A / sqrt(E[G'(mu + sigma xi)])
    // with F_s the front corner's static force, which for a left-right symmetric vehicle the
    // body's bounce and pitch balance alone fix, whatever the springs.
    let dir = TempDir::new().unwrap();
    let linear = prepare(&truck("150000.0", "", "statistical"), &dir);
    let rec = linear
        .model
        .record(0.0, &vdyn::model::rest_state(&linear.equilibrium));
    let f_s = rec.susp_force[0];
    assert!(f_s < -1e4, "{f_s}");
    let f_kink = f_s + kink_force; // the kink's force, N
    let x_kink = f_kink / k2;
    let table = format!(
        "deflection_m,force_n\n{},{}\n{x_kink},{f_kink}\n0.1,{}\n",
        x_kink - 0.3,
        f_kink - k1 * 0.3,
        k2 * 0.1
    );
    std::fs::write(dir.path().join("spring.csv"), table).unwrap();
    let (g1, g2) = (
        |x: f64| f_kink + k1 * (x - x_kink),
        |x: f64| f_kink + k2 * (x - x_kink),
    );
    let (s1, s2) = (|_: f64| k1, |_: f64| k2);
    let a = 0.01 * 1.5e5f64.sqrt(); // sigma 1 cm at 150 kN/m
    let sim = prepare(&truck("\"spring.csv\"", "", "statistical"), &dir);
    let mut evaluate = |m: &vdyn::model::Model, mean: &[f64; 7]| {
        let k: [f64; 4] = std::array::from_fn(|i| m.suspensions()[i].spring.tangent(0.0));
        let sd = k.map(|k| a / k.sqrt());
        Ok(spread_of(m, mean, sd, [0.0; 4], [0.0; 4]))
    };
    let eq = statistical::fixed_point(
        &sim.scenario.source,
        &sim.model,
        &sim.equilibrium,
        &mut evaluate,
    )
    .unwrap();

    // By hand: for a sigma, the mean that balances F_s (E[G] increases with mu); then the
    // sigma that is A / sqrt(E[G']) at that mean.
    let mean_for = |s: f64| {
        bisect(
            |mu| expect(g1, g2, mu, s, x_kink) - f_s,
            x_kink - 0.2,
            x_kink + 0.2,
        )
    };
    let sigma = bisect(
        |s| s - a / expect(s1, s2, mean_for(s), s, x_kink).sqrt(),
        0.0005,
        0.03,
    );
    let mu = mean_for(sigma);
    let got = eq.spread;
    assert!(
        (got.deflection_sd[0] - sigma).abs() < 1e-6 * sigma,
        "sigma {} against {sigma}",
        got.deflection_sd[0]
    );
    assert!(
        (got.deflection_mean[0] - mu).abs() < 1e-6 * sigma,
        "mean {} against {mu}",
        got.deflection_mean[0]
    );
    // Left and right alike; the rear, linear, at 1 cm exactly with its static deflection.
    assert_eq!(got.deflection_sd[0], got.deflection_sd[2]);
    assert!((got.deflection_sd[1] - 0.01).abs() < 1e-12);
    let rear_static = rec.susp_defl[1];
    assert!((got.deflection_mean[1] - rear_static).abs() < 1e-9);
    // The kink is felt: the gain lies strictly between the two slopes, and the mean moved off
    // the tangent's static deflection.
    let k_eq = eq.model.suspensions()[0].spring.tangent(0.0);
    assert!(k_eq > k2 && k_eq < k1, "{k_eq}");
    eq.iterations
}

#[test]
fn the_fixed_point_of_a_kinked_spring_is_the_hand_solved_one() {
    let iterations = kinked_spring_fixed_point(2.0e5, 1.0e5, 300.0);
    assert!(iterations >= 3, "{iterations}");
}

#[test]
fn a_stiff_stop_two_sigmas_away_still_reaches_the_hand_solved_fixed_point() {
    // 100 times the spring's rate 2 cm (two sigmas) below the static deflection: the gain
    // jumps with the sigma, and plain substitution falls into a 2-cycle there (the map's slope
    // passes -1); the halved steps reach the fixed point.
    let iterations = kinked_spring_fixed_point(1.0e7, 1.0e5, -0.02 * 1.0e5);
    assert!(iterations < statistical::MAX_ITERATIONS, "{iterations}");
}

#[test]
fn a_linear_vehicle_gives_the_same_results_with_both_linearisations() {
    let dir = TempDir::new().unwrap();
    let tangent = solve(&prepare(&truck("150000.0", "", "tangent"), &dir));
    let statistical = solve(&prepare(&truck("150000.0", "", "statistical"), &dir));
    assert_eq!(
        statistical.linearisation,
        SpectralLinearisation::Statistical
    );
    assert_eq!(tangent.linearisation, SpectralLinearisation::Tangent);
    assert_eq!(statistical.iterations, 0);
    assert_eq!(tangent.psd, statistical.psd);
    assert_eq!(tangent.weighted_psd, statistical.weighted_psd);
    assert_eq!(tangent.rms, statistical.rms);
    assert_eq!(tangent.sd, statistical.sd);
    assert_eq!(tangent.comfort, statistical.comfort);
    assert_eq!(tangent.mean, statistical.mean);
    assert_eq!(
        tangent.dynamic_load_coefficient,
        statistical.dynamic_load_coefficient
    );
    // And so are the files but for the word naming the method.
    let json = |s: &Spectral| spectral::to_json("case", s).unwrap();
    assert_eq!(
        json(&tangent).replace("\"tangent\"", "\"statistical\""),
        json(&statistical)
    );
    assert_eq!(spectral::to_csv(&tangent), spectral::to_csv(&statistical));
}

#[test]
fn an_asymmetric_damper_lowers_the_mean_ride_height_as_a_run_does() {
    // Dampers twice as stiff in rebound (v > 0) as in bump, kinked at 0: E[D'] = (c1 + c2) / 2
    // whatever the sigma, and the mean force E[D] = (c2 - c1) sigma_v / sqrt(2 pi) pulls each
    // corner together by E[D] / k (linear springs; the corner forces are the static ones).
    let dir = TempDir::new().unwrap();
    let (c1, c2) = (6000.0, 12000.0);
    for (name, c) in [("front", (c1, c2)), ("rear", (1.5 * c1, 1.5 * c2))] {
        std::fs::write(
            dir.path().join(format!("{name}_damper.csv")),
            format!(
                "velocity_m_s,force_n\n-2.0,{}\n0.0,0.0\n2.0,{}\n",
                -2.0 * c.0,
                2.0 * c.1
            ),
        )
        .unwrap();
    }
    let dampers = "front.damper = \"front_damper.csv\"\nrear.damper = \"rear_damper.csv\"";
    let toml = truck("150000.0", "", "statistical")
        .replace("front.damper = 9000.0\nrear.damper = 14000.0\n", "")
        .replace("[tire]", &format!("{dampers}\n[tire]"));
    let s = solve(&prepare(&toml, &dir));
    // Against the linear dampers of the mean slopes.
    let mean_slopes = truck("150000.0", "", "tangent").replace(
        "front.damper = 9000.0\nrear.damper = 14000.0",
        &format!(
            "front.damper = {}\nrear.damper = {}",
            0.5 * (c1 + c2),
            0.75 * (c1 + c2)
        ),
    );
    let lin_sim = prepare(&mean_slopes, &dir);
    let lin = solve(&lin_sim);
    let rest = lin_sim
        .model
        .record(0.0, &vdyn::model::rest_state(&lin_sim.equilibrium));
    let rate_sd = |s: &Spectral, i: usize| {
        let k = 7 + i;
        let w2: Vec<f64> = s.psd[k]
            .iter()
            .zip(&s.f_hz)
            .map(|(p, f)| p * (2.0 * PI * f).powi(2))
            .collect();
        s.n.windows(2)
            .zip(w2.windows(2))
            .map(|(n, y)| 0.5 * (y[0] + y[1]) * (n[1] - n[0]))
            .sum::<f64>()
            .sqrt()
    };
    for i in 0..4 {
        let (lo, hi) = if i % 2 == 0 {
            (c1, c2)
        } else {
            (1.5 * c1, 1.5 * c2)
        };
        let force = (hi - lo) * rate_sd(&lin, i) / (2.0 * PI).sqrt();
        let want = rest.susp_defl[i] - force / 150_000.0;
        assert!(
            (s.mean_deflection[i] - want).abs() < 1e-9,
            "corner {i}: {} against {want}",
            s.mean_deflection[i]
        );
        assert!((s.sd[7 + i] - lin.sd[7 + i]).abs() < 1e-9 * lin.sd[7 + i]);
    }
    // A run on 1 km of the road lowers the body too: its mean deflection over the road window
    // within 25 % of the shift the method gives, on every corner.
    let out = TempDir::new().unwrap();
    let file = dir.path().join("case.toml");
    std::fs::write(&file, &toml).unwrap();
    vdyn()
        .args(["run", "-q", "--set", "road.length=1000", "-o"])
        .arg(out.path())
        .arg(&file)
        .assert()
        .success();
    let run = out.path().join("statistical");
    let summary: serde_json::Value =
        serde_json::from_str(&common::read(&run.join("summary.json"))).unwrap();
    let (t0, t1) = (
        summary["window"]["from_s"].as_f64().unwrap(),
        summary["window"]["to_s"].as_f64().unwrap(),
    );
    let rows = common::csv_rows(&run.join("history.csv"));
    for i in 0..4 {
        let col = format!("susp_defl{}", i + 1);
        let x: Vec<f64> = rows
            .iter()
            .filter(|r| (t0..=t1).contains(&r["t"].parse::<f64>().unwrap()))
            .map(|r| r[&col].parse().unwrap())
            .collect();
        let run_shift = x.iter().sum::<f64>() / x.len() as f64 - rest.susp_defl[i];
        let shift = s.mean_deflection[i] - rest.susp_defl[i];
        assert!(shift < -1e-3, "corner {i}: shift {shift}");
        assert!(
            (run_shift - shift).abs() < 0.25 * shift.abs(),
            "corner {i}: the run's shift {run_shift} against {shift}"
        );
    }
}

#[test]
fn a_wheel_that_leaves_the_road_is_warned_of() {
    // The unloaded truck's rear wheels leave the class C road at 60 km/h (the run counts the
    // lift-offs); its front wheels do not.
    let out = TempDir::new().unwrap();
    vdyn()
        .arg("spectral")
        .arg(shipped("iso8608_class_c_unloaded.toml"))
        .arg("-o")
        .arg(out.path())
        .assert()
        .success()
        .stdout(predicates::str::contains(
            "warning: wheel 2 (rear left) leaves the road",
        ));
    let json: serde_json::Value = serde_json::from_str(&common::read(
        &out.path().join("iso8608_class_c_unloaded/spectral.json"),
    ))
    .unwrap();
    let warned: Vec<u64> = json["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|w| w["kind"] == "spectral_lift_off")
        .map(|w| w["wheel"].as_u64().unwrap())
        .collect();
    assert_eq!(warned, vec![2, 4]);
    let p = &json["lift_off_probability"];
    assert!(p["2"].as_f64().unwrap() > statistical::LIFT_OFF_LIMIT);
    assert!(p["1"].as_f64().unwrap() < statistical::LIFT_OFF_LIMIT);
    vdyn()
        .arg("run")
        .arg(shipped("iso8608_class_c_unloaded.toml"))
        .arg("-q")
        .arg("-o")
        .arg(out.path())
        .assert()
        .success();
    let summary: serde_json::Value = serde_json::from_str(&common::read(
        &out.path().join("iso8608_class_c_unloaded/summary.json"),
    ))
    .unwrap();
    let lift_offs = |w: &str| summary["wheels"][w]["lift_offs"].as_u64().unwrap();
    assert!(lift_offs("2") > 0 && lift_offs("4") > 0);
    assert_eq!(lift_offs("1") + lift_offs("3"), 0);
}
