//! Figures: every plotting command writes PNGs that decode to the documented size and are not
//! blank, and SVGs that carry their axis labels; bad arguments are exit code 2.

use crate::common;

use common::{shipped, vdyn};
use std::path::Path;
use tempfile::TempDir;

/// Decode a PNG; check its width, that its height is a whole number of panels, and that it has
/// many colours (a blank or single-colour image fails).
fn check_png(path: &Path, panels: u32) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.width, vdyn::figures::plot::WIDTH, "{}", path.display());
    assert_eq!(
        info.height,
        50 + panels * vdyn::figures::plot::PANEL_HEIGHT,
        "{}",
        path.display()
    );
    let px = info.color_type.samples();
    let mut colours: Vec<&[u8]> = buf[..info.buffer_size()].chunks(px).collect();
    colours.sort();
    colours.dedup();
    assert!(
        colours.len() > 20,
        "{}: only {} colours",
        path.display(),
        colours.len()
    );
}

fn check_svg(path: &Path, labels: &[&str]) {
    let text = common::read(path);
    assert!(text.starts_with("<svg"), "{}", path.display());
    for l in labels {
        assert!(text.contains(l), "{} lacks `{l}`", path.display());
    }
}

#[test]
fn run_plot_draws_the_four_history_figures() {
    let tmp = TempDir::new().unwrap();
    vdyn()
        .arg("run")
        .arg(shipped("hole_loaded.toml"))
        .args(["-q", "--plot", "-o"])
        .arg(tmp.path())
        .assert()
        .success();
    let d = tmp.path().join("hole_loaded");
    for (stem, panels, label) in [
        ("road", 1, "elevation z (m)"),
        ("wheels", 1, "x about static equilibrium (m)"),
        ("bounce", 1, "bounce xp (m)"),
        ("pitch_roll", 2, "roll theta2 (rad)"),
    ] {
        check_png(&d.join(format!("{stem}.png")), panels);
        check_svg(
            &d.join(format!("{stem}.svg")),
            &[label, "time t (s)", "hole_loaded"],
        );
    }
}

#[test]
fn compare_sweep_curves_and_bode_figures() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    vdyn()
        .arg("run")
        .arg(shipped("cobblestone_loaded_linear.toml"))
        .arg(shipped("cobblestone_loaded_nonlinear.toml"))
        .args(["-q", "-o"])
        .arg(t)
        .assert()
        .success();
    vdyn()
        .args(["plot", "compare"])
        .arg(t.join("cobblestone_loaded_linear"))
        .arg(t.join("cobblestone_loaded_nonlinear"))
        .arg("-o")
        .arg(t.join("cmp"))
        .assert()
        .success();
    check_png(&t.join("cmp/compare_wheels.png"), 4);
    check_svg(
        &t.join("cmp/compare_chassis.svg"),
        &["pitch theta1 (rad)", "cobblestone_loaded_nonlinear"],
    );

    vdyn()
        .current_dir(t)
        .args([
            "sweep",
            "-q",
            "--plot",
            "--damping",
            "0.8,1.0,1.2",
            "-o",
            "sw",
        ])
        .assert()
        .success();
    check_png(&t.join("sw/sweep_amplitudes.png"), 7);
    check_svg(
        &t.join("sw/sweep_amplitudes.svg"),
        &["damping factor (-)", "xp amplitude (m)"],
    );
    vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "sw", "-o", "sw2"])
        .assert()
        .success();
    assert_eq!(
        common::read(&t.join("sw/sweep_amplitudes.svg")),
        common::read(&t.join("sw2/sweep_amplitudes.svg"))
    );

    vdyn()
        .args(["plot", "curves"])
        .arg(shipped("hole_loaded.toml"))
        .arg("-o")
        .arg(t)
        .assert()
        .success();
    check_png(&t.join("hole_loaded/springs.png"), 2);
    check_svg(
        &t.join("hole_loaded/dampers.svg"),
        &[
            "velocity (m/s, extension +)",
            "linear fit 5636 N s/m",
            "x 1.3",
        ],
    );

    vdyn()
        .arg("frf")
        .arg(shipped("hole_loaded.toml"))
        .args(["--plot", "--points", "100", "-o"])
        .arg(t)
        .assert()
        .success();
    check_png(&t.join("hole_loaded/bode.png"), 3);
    check_svg(
        &t.join("hole_loaded/bode.svg"),
        &[
            "frequency (Hz)",
            "phase, unwrapped (deg)",
            "magnitude (rad/m)",
        ],
    );
}

#[test]
fn bad_plot_arguments_are_exit_2() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    vdyn()
        .current_dir(t)
        .args(["plot", "compare", "nope1", "nope2"])
        .assert()
        .code(2);
    vdyn()
        .current_dir(t)
        .args(["plot", "compare", "only-one"])
        .assert()
        .code(2);
    vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "missing"])
        .assert()
        .code(2);
    vdyn()
        .args(["plot", "curves"])
        .arg(shipped("hole_loaded.toml"))
        .args(["--factors", "0,1"])
        .arg("-o")
        .arg(t)
        .assert()
        .code(2);
    // Three axes cannot be drawn as amplitude vs factor.
    vdyn()
        .current_dir(t)
        .args([
            "sweep",
            "-q",
            "--stiffness",
            "1",
            "--damping",
            "1",
            "--rear-damping",
            "1",
            "-o",
            "s3",
        ])
        .assert()
        .success();
    vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "s3"])
        .assert()
        .code(2);
}

/// Write a sweep file in the layout `vdyn sweep` writes (a header line ending in the opening
/// of the case list, then one case per line), with the given axes and cases.
fn write_sweep(path: &Path, axes: serde_json::Value, cases: &[serde_json::Value]) {
    let header = serde_json::json!({
        "scenario": "hand_made",
        "scenario_toml": "",
        "axes": axes,
        "total_cases": cases.len(),
        "shard": {"index": 0, "count": 1},
    })
    .to_string();
    let mut text = header.strip_suffix('}').unwrap().to_string() + ",\"cases\":[\n";
    let lines: Vec<String> = cases.iter().map(|c| c.to_string()).collect();
    for (k, l) in lines.iter().enumerate() {
        text += l;
        text += if k + 1 < lines.len() { ",\n" } else { "\n" };
    }
    text += "]}\n";
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

/// One successful case whose seven DOFs all have amplitude `amp`.
fn case(k: usize, values: serde_json::Value, amp: f64) -> serde_json::Value {
    let dof = serde_json::json!({
        "initial": 0.0, "min": -amp, "max": amp, "peak_to_peak": 2.0 * amp,
        "amplitude": amp, "rms": amp / 2.0, "t_min": 0.1, "t_max": 0.2,
    });
    serde_json::json!({
        "case": k, "values": values, "status": "ok", "message": "", "dofs": vec![dof; 7],
    })
}

fn damping_axis(values: serde_json::Value) -> serde_json::Value {
    serde_json::json!([{"kind": "damping", "values": values}])
}

/// `vdyn plot sweep DIR`: exit code 2 (not a panic's 101) with the file and `expect` in
/// the message.
fn assert_bad_sweep(dir: &Path, expect: &str) {
    let out = vdyn().args(["plot", "sweep"]).arg(dir).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{}: {stderr}", dir.display());
    assert!(
        stderr.contains(&dir.join("sweep.json").display().to_string()),
        "the file is not named: {stderr}"
    );
    assert!(stderr.contains(expect), "`{expect}` missing: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn malformed_sweep_files_are_exit_2_naming_the_file() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();

    // A well-formed hand-made sweep draws: the checks do not reject what they should accept.
    let good = t.join("good");
    write_sweep(
        &good.join("sweep.json"),
        damping_axis(serde_json::json!([0.5, 1.5])),
        &[
            case(0, serde_json::json!([0.5]), 0.01),
            case(1, serde_json::json!([1.5]), 0.02),
        ],
    );
    vdyn().args(["plot", "sweep"]).arg(&good).assert().success();
    check_svg(
        &good.join("sweep_amplitudes.svg"),
        &["damping factor (-)", "hand_made"],
    );

    let empty_axis = t.join("empty_axis");
    write_sweep(
        &empty_axis.join("sweep.json"),
        damping_axis(serde_json::json!([])),
        &[],
    );
    assert_bad_sweep(&empty_axis, "axes[0].values");

    let no_axes = t.join("no_axes");
    write_sweep(&no_axes.join("sweep.json"), serde_json::json!([]), &[]);
    assert_bad_sweep(&no_axes, "1 or 2 axes");

    let empty_case = t.join("empty_case");
    write_sweep(
        &empty_case.join("sweep.json"),
        damping_axis(serde_json::json!([0.5, 1.5])),
        &[
            case(0, serde_json::json!([0.5]), 0.01),
            case(1, serde_json::json!([]), 0.02),
        ],
    );
    assert_bad_sweep(&empty_case, "cases[1].values");

    // One value too many for one axis.
    let long_case = t.join("long_case");
    write_sweep(
        &long_case.join("sweep.json"),
        damping_axis(serde_json::json!([0.5])),
        &[case(0, serde_json::json!([0.5, 2.0]), 0.01)],
    );
    assert_bad_sweep(&long_case, "2 values for 1 axes");

    // A string where a number belongs: the JSON does not match the schema; the case is on
    // line 3 of the file (header, case 0, case 1).
    let not_number = t.join("not_number");
    write_sweep(
        &not_number.join("sweep.json"),
        damping_axis(serde_json::json!([0.5, 1.5])),
        &[
            case(0, serde_json::json!([0.5]), 0.01),
            case(1, serde_json::json!(["1.5"]), 0.02),
        ],
    );
    assert_bad_sweep(&not_number, "line 3");

    // The same in an axis, in a file reformatted by hand (read whole rather than by line).
    let pretty = t.join("pretty");
    std::fs::create_dir_all(&pretty).unwrap();
    let file = serde_json::json!({
        "scenario": "hand_made", "scenario_toml": "",
        "axes": damping_axis(serde_json::json!([0.5, "x"])),
        "total_cases": 0, "shard": {"index": 0, "count": 1}, "cases": [],
    });
    std::fs::write(
        pretty.join("sweep.json"),
        serde_json::to_string_pretty(&file).unwrap(),
    )
    .unwrap();
    assert_bad_sweep(&pretty, "not a vdyn sweep");

    // A shard cannot be drawn alone.
    let shard = t.join("shard");
    write_sweep(
        &shard.join("sweep.json"),
        damping_axis(serde_json::json!([0.5])),
        &[case(0, serde_json::json!([0.5]), 0.01)],
    );
    let text = common::read(&shard.join("sweep.json")).replace(r#""count":1"#, r#""count":2"#);
    std::fs::write(shard.join("sweep.json"), text).unwrap();
    assert_bad_sweep(&shard, "merge the shards first");
}

/// A short run of a shipped scenario with a CSV history; returns its run directory.
fn short_run(t: &Path) -> std::path::PathBuf {
    let toml =
        common::read(&shipped("hole_loaded.toml")).replace("duration = 3.0", "duration = 0.05");
    assert!(
        toml.contains("duration = 0.05"),
        "the scenario's duration moved"
    );
    let scen = t.join("short.toml");
    std::fs::write(&scen, toml).unwrap();
    vdyn()
        .arg("run")
        .arg(&scen)
        .args(["-q", "--history-format", "csv", "-o"])
        .arg(t.join("runs"))
        .assert()
        .success();
    t.join("runs/hole_loaded")
}

/// `vdyn plot compare A B`: exit code 2 (not a panic) with every string of `expect` in the
/// message.
fn assert_bad_compare(a: &Path, b: &Path, out: &Path, expect: &[&str]) {
    let o = vdyn()
        .args(["plot", "compare"])
        .arg(a)
        .arg(b)
        .arg("-o")
        .arg(out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    for e in expect {
        assert!(stderr.contains(e), "`{e}` missing: {stderr}");
    }
}

#[test]
fn bad_history_cells_and_missing_columns_are_exit_2() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    let good = short_run(t);
    let history = common::read(&good.join("history.csv"));
    let lines: Vec<&str> = history.lines().collect();
    assert!(lines.len() > 10, "the short run has too few rows");
    let header: Vec<&str> = lines[0].split(',').collect();
    let xp = header.iter().position(|c| *c == "xp").unwrap();

    // Line 5 of the file (the header is line 1) gets a cell that is not a number.
    let bad = t.join("bad_cell");
    std::fs::create_dir_all(&bad).unwrap();
    let mut edited: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    let mut cells: Vec<&str> = lines[4].split(',').collect();
    cells[xp] = "0.0x1";
    edited[4] = cells.join(",");
    std::fs::write(bad.join("history.csv"), edited.join("\n") + "\n").unwrap();
    let bad_file = bad.join("history.csv").display().to_string();
    assert_bad_compare(
        &good,
        &bad,
        &t.join("cmp1"),
        &[&bad_file, "line 5", "`xp`", "0.0x1"],
    );

    // `NaN` parses as a float but is no value to draw.
    edited[4] = lines[4].to_string();
    let mut cells: Vec<&str> = lines[7].split(',').collect();
    cells[xp] = "NaN";
    edited[7] = cells.join(",");
    std::fs::write(bad.join("history.csv"), edited.join("\n") + "\n").unwrap();
    assert_bad_compare(&good, &bad, &t.join("cmp2"), &[&bad_file, "line 8"]);

    // Drop the roll column from every line.
    let dropped = t.join("no_roll");
    std::fs::create_dir_all(&dropped).unwrap();
    let roll = header.iter().position(|c| *c == "theta2").unwrap();
    let text: String = lines
        .iter()
        .map(|l| {
            let mut c: Vec<&str> = l.split(',').collect();
            c.remove(roll);
            c.join(",") + "\n"
        })
        .collect();
    std::fs::write(dropped.join("history.csv"), text).unwrap();
    assert_bad_compare(
        &good,
        &dropped,
        &t.join("cmp3"),
        &[
            &dropped.join("history.csv").display().to_string(),
            "`theta2`",
        ],
    );

    // A header without rows.
    let headless = t.join("no_rows");
    std::fs::create_dir_all(&headless).unwrap();
    std::fs::write(headless.join("history.csv"), format!("{}\n", lines[0])).unwrap();
    assert_bad_compare(&good, &headless, &t.join("cmp4"), &["no rows"]);

    // The intact history still draws.
    vdyn()
        .args(["plot", "compare"])
        .arg(&good)
        .arg(&good)
        .arg("-o")
        .arg(t.join("cmp5"))
        .assert()
        .success();
    check_png(&t.join("cmp5/compare_chassis.png"), 3);
}

#[test]
fn a_figure_that_cannot_be_written_is_a_failure_not_bad_input() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    let run = short_run(t);
    // A directory where the PNG should go: the drawn figure cannot be put in place.
    let out = t.join("cmp");
    std::fs::create_dir_all(out.join("compare_wheels.png")).unwrap();
    let o = vdyn()
        .args(["plot", "compare"])
        .arg(&run)
        .arg(&run)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("compare_wheels.png") && stderr.contains("cannot write"),
        "{stderr}"
    );
}

/// A number of a run's `summary.json`, `<group>.<wheel>.<key>`; `None` for `null`.
fn summary_value(summary: &serde_json::Value, group: &str, wheel: usize, key: &str) -> Option<f64> {
    let v = &summary[group][wheel.to_string()][key];
    assert!(
        v.is_null() || v.is_f64(),
        "{group}.{wheel}.{key} is neither a number nor null: {v}"
    );
    v.as_f64()
}

#[test]
fn run_plot_draws_tyre_loads_and_suspension_travel_with_their_levels() {
    let tmp = TempDir::new().unwrap();
    vdyn()
        .arg("run")
        .arg(shipped("hole_loaded_realistic.toml"))
        .args(["-q", "--plot", "-o"])
        .arg(tmp.path())
        .assert()
        .success();
    let d = tmp.path().join("hole_loaded_realistic");
    let summary: serde_json::Value =
        serde_json::from_str(&common::read(&d.join("summary.json"))).unwrap();

    check_png(&d.join("tyre_loads.png"), 4);
    let mut labels = vec![
        "tire_load1 (N)".to_string(),
        "tire_load4 (N)".into(),
        "front right, tyre load".into(),
        "zero (off the road)".into(),
        "time t (s)".into(),
        "hole_loaded_realistic".into(),
    ];
    for i in 1..=4 {
        let fz0 = summary_value(&summary, "wheels", i, "static_load_n").unwrap();
        // A loaded truck: every wheel carries a few tonnes at rest.
        assert!(fz0 > 5_000.0, "wheel {i}: {fz0}");
        labels.push(format!("static load {fz0:.0} N"));
    }
    let labels: Vec<&str> = labels.iter().map(String::as_str).collect();
    check_svg(&d.join("tyre_loads.svg"), &labels);

    check_png(&d.join("suspension_travel.png"), 4);
    let mut labels = vec![
        "susp_defl1 - static (m)".to_string(),
        "susp_defl3 - static (m)".into(),
        "rear left, about static".into(),
    ];
    for i in 1..=4 {
        // The preset has both stops at every corner: each is marked where it is at rest,
        // below (bump, compression) and above (rebound, extension) the static position.
        let bump = summary_value(&summary, "travel", i, "to_bump_stop_at_rest_m").unwrap();
        let rebound = summary_value(&summary, "travel", i, "to_rebound_stop_at_rest_m").unwrap();
        assert!(bump > 0.0 && rebound > 0.0, "wheel {i}: {bump}, {rebound}");
        labels.push(format!("bump stop at rest ({:.4} m)", -bump));
        labels.push(format!("rebound stop at rest (+{rebound:.4} m)"));
    }
    let labels: Vec<&str> = labels.iter().map(String::as_str).collect();
    check_svg(&d.join("suspension_travel.svg"), &labels);

    // This history has no seat-point columns, so no seat figure.
    let seat = std::fs::read_dir(&d)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with("seat_"))
        .count();
    assert_eq!(seat, 0);
}

#[test]
fn pareto_front_of_hand_made_points() {
    use vdyn::figures::pareto_front;
    let points = [
        (1.0, 5.0),
        (2.0, 3.0),
        (3.0, 4.0), // dominated by (2, 3)
        (4.0, 1.0),
        (2.0, 3.0), // equal to point 1: both on the front
        (5.0, 0.5),
        (0.5, 6.0),
        (6.0, 0.5), // same y as (5, 0.5), larger x: dominated
        (2.0, 3.5), // same x as (2, 3), larger y: dominated
        (f64::NAN, 0.0),
    ];
    assert_eq!(pareto_front(&points), [6, 0, 1, 4, 3, 5]);
    assert!(pareto_front(&[]).is_empty());
    assert_eq!(pareto_front(&[(1.0, 1.0)]), [0]);
    // One point better in both than all others: the front is that point alone.
    assert_eq!(pareto_front(&[(2.0, 2.0), (1.0, 1.0), (1.5, 3.0)]), [1]);
}

/// The cases of a `sweep.csv` (case, columns by name): ok cases only.
fn sweep_cases(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = common::read(path);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, c)| (h.to_string(), c.to_string()))
                .collect::<std::collections::HashMap<_, _>>()
        })
        .filter(|c| c["status"] == "ok")
        .collect()
}

/// The centres of the filled circles of colour `fill` (`#RRGGBB`) in an SVG.
fn circles(svg: &str, fill: &str) -> Vec<(i64, i64)> {
    svg.split("<circle ")
        .skip(1)
        .filter(|c| c.contains(&format!("fill=\"{fill}\"")))
        .map(|c| {
            let attr = |name: &str| -> i64 {
                let start = c.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
                c[start..].split('"').next().unwrap().parse().unwrap()
            };
            (attr("cx"), attr("cy"))
        })
        .collect()
}

#[test]
fn tradeoff_draws_the_cases_and_marks_the_pareto_front() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    vdyn()
        .current_dir(t)
        .arg("sweep")
        .arg(shipped("hole_loaded_realistic.toml"))
        .args([
            "-q",
            "--stiffness",
            "0.8,1,1.2",
            "--damping",
            "0.8,1.2",
            "-o",
            "sw",
        ])
        .assert()
        .success();
    let (xc, yc) = (
        "wheels.3.dynamic_load_coefficient",
        "travel.3.max_extension_m",
    );
    vdyn()
        .current_dir(t)
        .args(["plot", "tradeoff", "sw", "--x", xc, "--y", yc, "-o", "fig"])
        .assert()
        .success();
    check_png(&t.join("fig/tradeoff.png"), 1);
    let svg_path = t.join("fig/tradeoff.svg");
    check_svg(
        &svg_path,
        &[
            "wheels.3.dynamic_load_coefficient (-)",
            "travel.3.max_extension_m (m)",
            "Pareto front",
            "hole_loaded_realistic",
            "6 cases",
        ],
    );
    let svg = common::read(&svg_path);

    // Every case is labelled with its factors (6 cases: few enough to label all).
    let cases = sweep_cases(&t.join("sw/sweep.csv"));
    assert_eq!(cases.len(), 6);
    for c in &cases {
        let label = format!("s={} d={}", c["stiffness"], c["damping"]);
        assert!(svg.contains(&label), "no label `{label}`");
    }

    // The Pareto-optimal cases, by the definition (no other case at least as good in both
    // and better in one), are the ones marked again in the front's colour (the third of the
    // palette); the legend holds one more marker of each colour.
    let p: Vec<(f64, f64)> = cases
        .iter()
        .map(|c| (c[xc].parse().unwrap(), c[yc].parse().unwrap()))
        .collect();
    let optimal = pareto_by_definition(&p);
    assert!(!optimal.is_empty() && optimal.len() < p.len());
    let all = circles(&svg, "#1F77B4");
    let front = circles(&svg, "#2CA02C");
    assert_eq!(all.len(), p.len() + 1);
    assert_eq!(front.len(), optimal.len() + 1);
    // Each front marker sits on a case marker.
    assert!(front[..optimal.len()].iter().all(|f| all.contains(f)));
    // Pixel x grows with the x value: the front markers are the optimal cases' x ranks.
    let mut case_px: Vec<(i64, i64)> = all[..p.len()].to_vec();
    case_px.sort();
    let mut by_x: Vec<usize> = (0..p.len()).collect();
    by_x.sort_by(|&a, &b| p[a].0.total_cmp(&p[b].0));
    let mut expected: Vec<(i64, i64)> = optimal
        .iter()
        .map(|i| case_px[by_x.iter().position(|j| j == i).unwrap()])
        .collect();
    expected.sort();
    let mut marked = front[..optimal.len()].to_vec();
    marked.sort();
    assert_eq!(marked, expected);

    // The default output directory is the sweep's.
    vdyn()
        .current_dir(t)
        .args(["plot", "tradeoff", "sw", "--x", xc, "--y", yc])
        .assert()
        .success();
    check_png(&t.join("sw/tradeoff.png"), 1);

    // The default y axis is the largest dynamic load coefficient of the four wheels.
    vdyn()
        .current_dir(t)
        .args(["plot", "tradeoff", "sw", "--x", "damping", "-o", "fig2"])
        .assert()
        .success();
    check_svg(
        &t.join("fig2/tradeoff.svg"),
        &["largest dynamic load coefficient (-)", "damping"],
    );

    // A failed case is left out: the figure is drawn from the other five.
    let csv = common::read(&t.join("sw/sweep.csv"));
    let mut lines: Vec<String> = csv.lines().map(String::from).collect();
    let status = lines[0].split(',').position(|h| h == "status").unwrap();
    let mut cells: Vec<String> = lines[2].split(',').map(String::from).collect();
    for (k, c) in cells.iter_mut().enumerate().skip(status) {
        *c = match k - status {
            0 => "failed".into(),
            1 => "diverged".into(),
            _ => String::new(),
        };
    }
    lines[2] = cells.join(",");
    std::fs::write(t.join("sw/sweep.csv"), lines.join("\n") + "\n").unwrap();
    vdyn()
        .current_dir(t)
        .args(["plot", "tradeoff", "sw", "--x", xc, "--y", yc, "-o", "fig3"])
        .assert()
        .success();
    let svg = common::read(&t.join("fig3/tradeoff.svg"));
    assert!(svg.contains("5 cases, 1 failed left out"));
    assert_eq!(circles(&svg, "#1F77B4").len(), 5 + 1);
}

/// The indices of the cases no other case dominates (at least as small in both coordinates
/// and smaller in one): the Pareto set by its definition, in O(n^2).
fn pareto_by_definition(p: &[(f64, f64)]) -> Vec<usize> {
    (0..p.len())
        .filter(|&i| {
            !(0..p.len()).any(|j| {
                p[j].0 <= p[i].0 && p[j].1 <= p[i].1 && (p[j].0 < p[i].0 || p[j].1 < p[i].1)
            })
        })
        .collect()
}

#[test]
fn tradeoff_of_many_cases_labels_only_the_pareto_optimal() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    vdyn()
        .current_dir(t)
        .arg("sweep")
        .arg(shipped("hole_loaded_realistic.toml"))
        .args([
            "-q",
            "--stiffness",
            "0.8,0.9,1,1.1,1.2",
            "--damping",
            "0.8,1,1.2",
            "-o",
            "sw",
        ])
        .assert()
        .success();
    let (xc, yc) = ("xp_amplitude", "wheels.4.dynamic_load_coefficient");
    vdyn()
        .current_dir(t)
        .args(["plot", "tradeoff", "sw", "--x", xc, "--y", yc])
        .assert()
        .success();
    let svg = common::read(&t.join("sw/tradeoff.svg"));
    let cases = sweep_cases(&t.join("sw/sweep.csv"));
    assert_eq!(cases.len(), 15);
    let p: Vec<(f64, f64)> = cases
        .iter()
        .map(|c| (c[xc].parse().unwrap(), c[yc].parse().unwrap()))
        .collect();
    let optimal = pareto_by_definition(&p);
    assert!(!optimal.is_empty() && optimal.len() < cases.len());
    for (i, c) in cases.iter().enumerate() {
        let label = format!("s={} d={}", c["stiffness"], c["damping"]);
        assert_eq!(
            svg.contains(&format!("\n{label}\n")),
            optimal.contains(&i),
            "`{label}`"
        );
    }
    assert_eq!(circles(&svg, "#2CA02C").len(), optimal.len() + 1);
}

/// `vdyn plot tradeoff ARGS` in `dir`: exit code 2 with every string of `expect` in stderr.
fn assert_bad_tradeoff(dir: &Path, args: &[&str], expect: &[&str]) {
    let o = vdyn()
        .current_dir(dir)
        .args(["plot", "tradeoff"])
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
    for e in expect {
        assert!(stderr.contains(e), "{args:?}: `{e}` missing: {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn bad_tradeoff_arguments_are_exit_2() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    vdyn()
        .current_dir(t)
        .args(["sweep", "-q", "--damping", "0.8,1.2", "-o", "sw"])
        .assert()
        .success();
    let csv = Path::new("sw").join("sweep.csv").display().to_string();
    // Without comfort columns the x axis must be given, and the message says how.
    assert_bad_tradeoff(t, &["sw"], &[&csv, "comfort", "--x", "x1_amplitude"]);
    // An unknown column lists the numeric ones; so does one that is not numeric.
    assert_bad_tradeoff(
        t,
        &["sw", "--x", "nope", "--y", "xp_max"],
        &[
            &csv,
            "`nope`",
            "numeric columns",
            "wheels.2.dynamic_load_coefficient",
        ],
    );
    assert_bad_tradeoff(
        t,
        &["sw", "--x", "xp_max", "--y", "message"],
        &[&csv, "`message`", "numeric columns"],
    );
    assert!(!t.join("sw/tradeoff.png").exists());
    assert_bad_tradeoff(t, &["missing", "--x", "xp_max"], &["sweep.json"]);

    // One case is too few for a trade-off.
    vdyn()
        .current_dir(t)
        .args(["sweep", "-q", "--damping", "1", "-o", "one"])
        .assert()
        .success();
    assert_bad_tradeoff(
        t,
        &["one", "--x", "xp_max"],
        &[
            &Path::new("one").join("sweep.csv").display().to_string(),
            "at least 2",
        ],
    );
}

/// A history sampled at `rate_hz` for `seconds` with seat point `driver`: z and x a unit
/// sine at 4 Hz, y a unit sine at 2 Hz.
fn seat_history(path: &Path, rate_hz: f64, seconds: f64) {
    let w = |f: f64, t: f64| (2.0 * std::f64::consts::PI * f * t).sin();
    let mut text = String::from("t,a_xp,a_driver_z,a_driver_x,a_driver_y\n");
    let n = (seconds * rate_hz).round() as usize;
    for k in 0..=n {
        let t = k as f64 / rate_hz;
        text += &format!("{t},0,{},{},{}\n", w(4.0, t), w(4.0, t), w(2.0, t));
    }
    std::fs::write(path, text).unwrap();
}

/// Largest |value| after `from` s.
fn peak_after(points: &[(f64, f64)], from: f64) -> f64 {
    points
        .iter()
        .filter(|p| p.0 >= from)
        .map(|p| p.1.abs())
        .fold(0.0, f64::max)
}

#[test]
fn seat_signals_are_weighted_by_their_axis() {
    use vdyn::comfort::Axis;
    let tmp = TempDir::new().unwrap();
    // ISO 2631-1 Table 3: Wk(4 Hz) = 0.967, Wd(4 Hz) = 0.512, Wd(2 Hz) = 0.890. A slower
    // history is resampled to 1000 Hz; a faster one is filtered at its own rate.
    for (rate, filtered_at) in [(500.0, 1000.0), (2000.0, 2000.0)] {
        let path = tmp.path().join(format!("history_{rate}.csv"));
        seat_history(&path, rate, 6.0);
        let points = vdyn::figures::seat::seat_signals(&path).unwrap();
        assert_eq!(points.len(), 1, "a_xp is a DOF, not a seat point");
        assert_eq!(points[0].name, "driver");
        let axes: Vec<Axis> = points[0].axes.iter().map(|a| a.axis).collect();
        assert_eq!(axes, [Axis::Z, Axis::X, Axis::Y]);
        for (a, gain) in points[0].axes.iter().zip([0.967, 0.512, 0.890]) {
            assert_eq!(a.rate_hz, filtered_at);
            // After the filters' transient: the unit sine's peak, weighted.
            let raw = peak_after(&a.unweighted, 3.0);
            let weighted = peak_after(&a.weighted, 3.0);
            assert!((raw - 1.0).abs() < 0.01, "{}: {raw}", a.column);
            assert!(
                (weighted / gain - 1.0).abs() < 0.03,
                "{} at {rate} Hz: {weighted}, ISO {gain}",
                a.column
            );
            // The signal covers the whole history.
            let last = a.weighted.last().unwrap().0;
            assert!((last - 6.0).abs() < 2.0 / filtered_at, "{last}");
        }
    }

    // The figure: one panel per axis, labelled with the column and the weighting.
    let path = tmp.path().join("history_500.csv");
    let dir = tmp.path().join("fig");
    std::fs::create_dir_all(&dir).unwrap();
    vdyn::figures::seat_figures("hand_made", &path, &dir).unwrap();
    check_png(&dir.join("seat_driver.png"), 3);
    check_svg(
        &dir.join("seat_driver.svg"),
        &[
            "a_driver_z (m/s^2)",
            "a_driver_y (m/s^2)",
            "Wk-weighted (ISO 2631-1)",
            "Wd-weighted (ISO 2631-1)",
            "unweighted",
            "seat point driver",
        ],
    );
}

/// A sweep over a key (`--set`): every DOF's amplitude against the key's values, the x axis
/// labelled by the key. The points are those of the (hand-made) sweep file.
#[test]
fn a_set_sweep_figure_plots_every_dof_against_the_key() {
    let tmp = TempDir::new().unwrap();
    let path = tmp.path().join("speed/sweep.json");
    let speeds = [10.0, 25.0, 80.0];
    let amps = [0.01, 0.03, 0.02];
    let cases: Vec<_> = (0..3)
        .map(|k| case(k, serde_json::json!([speeds[k]]), amps[k]))
        .collect();
    write_sweep(
        &path,
        serde_json::json!([{"key": "run.speed_kmh", "values": speeds}]),
        &cases,
    );
    let sweep = vdyn::figures::SweepResults::read(&path).unwrap();
    let fig = vdyn::figures::amplitude_figure(&sweep);
    assert_eq!(fig.x_label, "run.speed_kmh");
    assert!(
        fig.title.contains("amplitude vs run.speed_kmh"),
        "{}",
        fig.title
    );
    assert_eq!(fig.panels.len(), 7);
    let want: Vec<(f64, f64)> = speeds.into_iter().zip(amps).collect();
    for (p, dof) in fig.panels.iter().zip(vdyn::DOF_NAMES) {
        assert!(
            p.y_label.starts_with(&format!("{dof} amplitude")),
            "{}",
            p.y_label
        );
        assert_eq!(p.series.len(), 1);
        assert_eq!(p.series[0].points, want, "{dof}");
    }

    // The command: a speed sweep of a shipped scenario, drawn by --plot and by plot sweep.
    let t = tmp.path();
    vdyn()
        .current_dir(t)
        .arg("sweep")
        .arg(shipped("hole_loaded.toml"))
        .args(["--set", "run.speed_kmh=20,40", "-q", "--plot", "-o", "sp"])
        .assert()
        .success();
    check_png(&t.join("sp/sweep_amplitudes.png"), 7);
    check_svg(
        &t.join("sp/sweep_amplitudes.svg"),
        &[
            "run.speed_kmh",
            "xp amplitude (m)",
            "amplitude vs run.speed_kmh",
        ],
    );
    vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "sp", "-o", "sp2"])
        .assert()
        .success();
    assert_eq!(
        common::read(&t.join("sp/sweep_amplitudes.svg")),
        common::read(&t.join("sp2/sweep_amplitudes.svg"))
    );
}
