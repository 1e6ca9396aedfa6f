//! What a new user meets first: numbers written readably, terminal text that uses the output
//! files' names, messages that say where a value came from, and figures that show the data
//! (zero signals, many series, two-axis sweeps, Bode phase, wheels about static equilibrium).

use crate::common;

use common::{read, rejects, shipped, vdyn};
use std::path::Path;
use tempfile::TempDir;

/// Run `scenario` into `out`, returning the terminal output.
fn run_into(scenario: &Path, out: &Path) -> String {
    let o = vdyn()
        .arg("run")
        .arg(scenario)
        .arg("-o")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// The speed bump drives both tracks alike: roll is zero but for rounding (its summary holds
/// values of 1e-18 rad). summary.csv writes them in exponent form, not as 36-character
/// decimals, and every cell still reads back as the number summary.json holds.
#[test]
fn summary_csv_writes_tiny_numbers_in_exponent_form() {
    let tmp = TempDir::new().unwrap();
    run_into(&shipped("speed_bump_loaded.toml"), tmp.path());
    let dir = tmp.path().join("speed_bump_loaded");
    let csv = read(&dir.join("summary.csv"));
    let json: serde_json::Value = serde_json::from_str(&read(&dir.join("summary.json"))).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut tiny = 0;
    for line in lines.filter(|l| !l.starts_with("a_")) {
        let cells: Vec<&str> = line.split(',').collect();
        for (name, cell) in header.iter().zip(&cells).skip(1) {
            if cell.is_empty() {
                continue;
            }
            assert!(cell.len() <= 24, "{}: {name} = {cell}", cells[0]);
            let x: f64 = cell.parse().unwrap();
            if x != 0.0 && x.abs() < 1e-7 {
                assert!(cell.contains('e'), "{}: {name} = {cell}", cells[0]);
                tiny += 1;
            }
            if let Some(j) = json["dofs"][cells[0]][*name].as_f64() {
                assert_eq!(x, j, "{}: {name}", cells[0]);
            }
        }
    }
    assert!(tiny > 0, "the roll row should hold rounding-noise values");
}

/// The terminal table: a unit per DOF (m for the wheels and bounce, rad for pitch and roll),
/// no `-0.000000`, and the peak acceleration and extrapolation count under their summary.json
/// names.
#[test]
fn the_run_table_has_units_no_negative_zero_and_the_summary_names() {
    let tmp = TempDir::new().unwrap();
    let text = run_into(&shipped("speed_bump_loaded.toml"), tmp.path());
    assert!(!text.contains("-0.000000"), "{text}");
    let row = |dof: &str| {
        text.lines()
            .map(str::trim)
            .find(|l| l.split_whitespace().next() == Some(dof))
            .unwrap_or_else(|| panic!("no row {dof}: {text}"))
            .split_whitespace()
            .map(str::to_string)
            .collect::<Vec<_>>()
    };
    assert_eq!(row("dof")[1], "unit");
    for dof in ["x1", "x2", "x3", "x4", "xp"] {
        assert_eq!(row(dof)[1], "m", "{dof}");
    }
    assert_eq!(row("theta1")[1], "rad");
    // Roll is zero on a symmetric bump: every statistic prints 0.
    assert_eq!(row("theta2")[1..], ["rad", "0", "0", "0", "0"]);
    let json: serde_json::Value =
        serde_json::from_str(&read(&tmp.path().join("speed_bump_loaded/summary.json"))).unwrap();
    assert!(text.contains("peak_platform_acceleration "), "{text}");
    assert!(!text.contains("bounce acceleration"), "{text}");
    let n = json["extrapolated_samples"].as_u64().unwrap();
    assert!(n > 0, "the speed bump drives the curves past their tables");
    assert!(
        text.contains(&format!("extrapolated_samples {n} ")),
        "{text}"
    );
}

/// A `run.output_step` the file does not set fails with a message saying it is the default,
/// and its value (1e-3 s, docs/scenarios.md): 1e6 s at 1 ms would be 1e9 + 1 rows.
#[test]
fn a_message_about_an_unset_output_step_says_it_is_the_default() {
    rejects(
        "vehicle.preset = \"light-truck-loaded\"\n[road]\nkind = \"flat\"\n\
         [run]\nspeed_kmh = 40\nduration = 1e6\nstep = 0.05\n",
        &[],
        &[
            "run.output_step",
            "run.output_step is not set: 0.001 s is its default",
        ],
    );
    // Set in the file, it is not called a default.
    let tmp = TempDir::new().unwrap();
    std::fs::write(
        tmp.path().join("case.toml"),
        "vehicle.preset = \"light-truck-loaded\"\n[road]\nkind = \"flat\"\n\
         [run]\nspeed_kmh = 40\nduration = 1e6\nstep = 0.05\noutput_step = 1e-3\n",
    )
    .unwrap();
    let o = vdyn()
        .current_dir(tmp.path())
        .args(["check", "case.toml"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("run.output_step"), "{stderr}");
    assert!(!stderr.contains("default"), "{stderr}");
}

/// A step past RK4's stability limit is reported with 4 significant digits, not 17.
#[test]
fn the_stability_message_has_four_significant_digits() {
    let tmp = TempDir::new().unwrap();
    let text = read(&shipped("hole_loaded.toml"))
        .replace("step = 1.0e-4", "step = 2.4164228127596905e-2")
        .replace("duration = 3.0", "duration = 2.4164228127596905");
    std::fs::write(tmp.path().join("case.toml"), text).unwrap();
    let o = vdyn()
        .current_dir(tmp.path())
        .args(["check", "case.toml"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("`run.step` = 0.02416 s"), "{stderr}");
    assert!(!stderr.contains("2.4164228127596905"), "{stderr}");
}

/// `vdyn merge --help` names what it merges: the shard files, not sweep.json.
#[test]
fn merge_help_names_the_shard_files() {
    let o = vdyn().args(["merge", "--help"]).output().unwrap();
    let help = String::from_utf8(o.stdout).unwrap();
    assert!(help.contains("shard-K-of-N.json"), "{help}");
    assert!(help.contains("<SHARD>"), "{help}");
}

/// A two-axis sweep gets a heat map per DOF: the grid of the two axes' values, each cell the
/// amplitude of its case, and a failed case an empty cell.
#[test]
fn a_two_axis_sweep_is_drawn_as_heat_maps() {
    let tmp = TempDir::new().unwrap();
    let path = tmp.path().join("sweep.json");
    let stiffness = [0.8, 1.0, 1.2];
    let damping = [0.5, 1.5];
    let mut cases = Vec::new();
    for (i, s) in stiffness.iter().enumerate() {
        for (j, d) in damping.iter().enumerate() {
            let k = i * damping.len() + j;
            let amp = 10.0 * s + d;
            let dof = serde_json::json!({
                "initial": 0.0, "min": -amp, "max": amp, "peak_to_peak": 2.0 * amp,
                "amplitude": amp, "rms": amp / 2.0, "t_min": 0.1, "t_max": 0.2,
            });
            cases.push(if k == 5 {
                serde_json::json!({"case": k, "values": [s, d], "status": "failed",
                    "message": "diverged", "dofs": null})
            } else {
                serde_json::json!({"case": k, "values": [s, d], "status": "ok",
                    "message": "", "dofs": vec![dof; 7]})
            });
        }
    }
    let header = serde_json::json!({
        "scenario": "hand_made", "scenario_toml": "",
        "axes": [{"kind": "stiffness", "values": stiffness},
                 {"kind": "damping", "values": damping}],
        "total_cases": cases.len(), "shard": {"index": 0, "count": 1},
    })
    .to_string();
    let mut text = header.strip_suffix('}').unwrap().to_string() + ",\"cases\":[\n";
    let lines: Vec<String> = cases.iter().map(|c| c.to_string()).collect();
    text += &lines.join(",\n");
    text += "\n]}\n";
    std::fs::write(&path, text).unwrap();

    let sweep = vdyn::figures::SweepResults::read(&path).unwrap();
    let heat = vdyn::figures::heat_figure(&sweep).expect("two axes give heat maps");
    assert_eq!(heat.x_label, "stiffness factor (-)");
    assert_eq!(heat.y_label, "damping factor (-)");
    assert_eq!(heat.panels.len(), 7);
    for (p, dof) in heat.panels.iter().zip(vdyn::DOF_NAMES) {
        assert!(
            p.label.starts_with(&format!("{dof} amplitude")),
            "{}",
            p.label
        );
        assert_eq!(p.x, stiffness);
        assert_eq!(p.y, damping);
        for (j, d) in damping.iter().enumerate() {
            for (i, s) in stiffness.iter().enumerate() {
                let want = (!(i == 2 && j == 1)).then_some(10.0 * s + d);
                assert_eq!(p.z[j * 3 + i], want, "{dof} at ({s}, {d})");
            }
        }
    }
    // `vdyn plot sweep` draws them beside the amplitude lines.
    let out = tmp.path().join("fig");
    vdyn()
        .args(["plot", "sweep"])
        .arg(tmp.path())
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    for f in [
        "sweep_amplitudes.png",
        "sweep_heatmap.png",
        "sweep_heatmap.svg",
    ] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
}

/// The Bode chart keeps m/m and rad/m on separate magnitude axes and wraps the phase to
/// (-180, 180]: the line breaks where it wraps, and no jump of 180 degrees or more is drawn
/// between neighbouring frequencies of 400 log-spaced points.
#[test]
fn the_bode_chart_separates_units_and_wraps_the_phase() {
    let tmp = TempDir::new().unwrap();
    vdyn()
        .args(["frf", "-o"])
        .arg(tmp.path())
        .arg(shipped("hole_loaded.toml"))
        .assert()
        .success();
    // The chart is drawn from the responses; rebuild them from frf.csv (magnitude, phase).
    let csv = read(&tmp.path().join("hole_loaded/frf.csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let names = vdyn::analysis::frf::output_names();
    let f: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let resp: Vec<[nalgebra::Complex<f64>; vdyn::analysis::frf::NOUT]> = rows
        .iter()
        .map(|r| {
            std::array::from_fn(|k| {
                let m = r[col(&format!("{}_mag", names[k]))];
                let p = r[col(&format!("{}_phase_deg", names[k]))];
                nalgebra::Complex::from_polar(m, p.to_radians())
            })
        })
        .collect();
    let fig =
        vdyn::figures::bode_chart("hole_loaded", "road", &f, &resp, Path::new("bode")).unwrap();
    let labels: Vec<&str> = fig.panels.iter().map(|p| p.y_label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "magnitude (m/m)",
            "magnitude (rad/m)",
            "phase, wrapped to (-180, 180] (deg)"
        ]
    );
    for s in &fig.panels[0].series {
        assert!(s.name.contains("(m/m)"), "{}", s.name);
    }
    for s in &fig.panels[1].series {
        assert!(s.name.contains("(rad/m)"), "{}", s.name);
    }
    let wrapped = |s: &str| {
        let k = col(&format!("{s}_phase_deg"));
        rows.iter().any(|r| r[k] > 90.0) && rows.iter().any(|r| r[k] < -90.0)
    };
    assert!(wrapped("xp"), "the bounce phase passes through ±180 deg");
    for s in &fig.panels[2].series {
        let drawn: Vec<f64> = s
            .points
            .iter()
            .map(|p| p.1)
            .filter(|p| p.is_finite())
            .collect();
        assert!(
            drawn.iter().all(|p| *p > -180.0 && *p <= 180.0),
            "{}: a phase outside (-180, 180]",
            s.name
        );
        // A point that is not finite breaks the line: no segment joins across it.
        for w in s
            .points
            .windows(2)
            .filter(|w| w[0].1.is_finite() && w[1].1.is_finite())
        {
            assert!(
                (w[1].1 - w[0].1).abs() < 180.0,
                "{}: {} -> {} deg at {} Hz",
                s.name,
                w[0].1,
                w[1].1,
                w[1].0
            );
        }
    }
}

/// The wheel figure of `run --plot` shows the motion about static equilibrium: a run from
/// rest starts at exactly 0, and the label says what 0 is.
#[test]
fn run_plot_wheels_are_drawn_about_static_equilibrium() {
    let tmp = TempDir::new().unwrap();
    run_into(&shipped("speed_bump_loaded.toml"), tmp.path());
    let dir = tmp.path().join("speed_bump_loaded");
    let h = vdyn::figures::History::read(&dir.join("history.csv")).unwrap();
    let sim = vdyn::Simulation::prepare(
        vdyn::Scenario::from_file(&shipped("speed_bump_loaded.toml")).unwrap(),
    )
    .unwrap();
    let fig = vdyn::figures::wheel_figure("speed_bump_loaded", &h, &sim.equilibrium).unwrap();
    let p = &fig.panels[0];
    assert!(p.y_label.contains("static equilibrium"), "{}", p.y_label);
    assert_eq!(p.series.len(), 4);
    let json: serde_json::Value = serde_json::from_str(&read(&dir.join("summary.json"))).unwrap();
    for (s, dof) in p.series.iter().zip(["x1", "x2", "x3", "x4"]) {
        assert_eq!(s.points[0].1, 0.0, "{dof} starts at rest");
        // The largest distance from 0 is the DOF's amplitude about its initial (static) value.
        let peak = s.points.iter().map(|q| q.1.abs()).fold(0.0, f64::max);
        let amp = json["dofs"][dof]["amplitude"].as_f64().unwrap();
        assert!(
            peak <= amp * (1.0 + 1e-12) && peak > 0.9 * amp,
            "{dof}: {peak} vs {amp}"
        );
    }
}

/// The sweep's terminal table names the unit of each amplitude column, and `vdyn modes` prints
/// a mode-shape component that rounds to zero as `0.000`, never `-0.000`.
#[test]
fn the_sweep_table_has_units_and_mode_shapes_no_negative_zero() {
    let out = vdyn()
        .args(["sweep", "--stiffness", "0.9,1.1", "-o"])
        .arg(tempfile::TempDir::new().unwrap().path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(
        stdout.contains("xp_amp (m)") && stdout.contains("theta2_amp (rad)"),
        "{stdout}"
    );
    let out = vdyn()
        .args(["modes"])
        .arg(common::shipped("speed_bump_unloaded.toml"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(stdout.contains("0.000"), "{stdout}");
    assert!(
        !stdout.split_whitespace().any(|w| w == "-0.000"),
        "{stdout}"
    );
}
