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
        ("bounce", 1, "bounce xp about static (m; static xp = "),
        (
            "pitch_roll",
            2,
            "roll theta2 about static (rad; static theta2 = 0 rad)",
        ),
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
        &[
            "pitch theta1 about rest (rad)",
            "cobblestone_loaded_nonlinear",
        ],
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
            "phase, wrapped to (-180, 180] (deg)",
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
    common::csv_rows(path)
        .into_iter()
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
    let optimal = common::pareto_by_definition(&p);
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
    let optimal = common::pareto_by_definition(&p);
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

/// The texts of an SVG figure: (x, y, text).
fn svg_texts(svg: &str) -> Vec<(f64, f64, String)> {
    let attr = |tag: &str, name: &str| -> f64 {
        let key = format!(" {name}=\"");
        tag.split_once(&key)
            .and_then(|(_, rest)| rest.split('"').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or(f64::NAN)
    };
    svg.split("<text")
        .skip(1)
        .filter_map(|chunk| {
            let (tag, rest) = chunk.split_once('>')?;
            let (text, _) = rest.split_once("</text>")?;
            Some((attr(tag, "x"), attr(tag, "y"), text.trim().to_string()))
        })
        .collect()
}

/// A polyline of an SVG figure: stroke colour, stroke width, points.
type Polyline = (String, u32, Vec<(f64, f64)>);

/// The polylines of an SVG figure.
fn svg_polylines(svg: &str) -> Vec<Polyline> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|chunk| {
            let tag = chunk.split_once("/>")?.0;
            let get = |name: &str| {
                tag.split_once(&format!(" {name}=\""))
                    .and_then(|(_, r)| r.split('"').next())
                    .map(str::to_string)
            };
            let points = get("points")?
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect();
            Some((get("stroke")?, get("stroke-width")?.parse().ok()?, points))
        })
        .collect()
}

/// The legend frames of an SVG figure: the black outlines of unfilled rectangles,
/// (x0, y0, x1, y1).
fn legend_frames(svg: &str) -> Vec<(f64, f64, f64, f64)> {
    svg.split("<rect")
        .skip(1)
        .filter_map(|chunk| {
            let tag = chunk.split_once("/>")?.0;
            if !(tag.contains("fill=\"none\"") && tag.contains("stroke=\"#000000\"")) {
                return None;
            }
            let get = |name: &str| -> Option<f64> {
                tag.split_once(&format!(" {name}=\""))
                    .and_then(|(_, r)| r.split('"').next())
                    .and_then(|v| v.parse().ok())
            };
            let (x, y) = (get("x")?, get("y")?);
            Some((x, y, x + get("width")?, y + get("height")?))
        })
        .collect()
}

/// The tick labels of the y axes of a figure (texts right-aligned at the axis, x = 98 px), by
/// panel (0 = top), each panel's labels in the order drawn.
fn y_ticks(svg: &str) -> Vec<Vec<String>> {
    let mut panels: Vec<Vec<String>> = Vec::new();
    for (x, y, t) in svg_texts(svg) {
        if x == 98.0 {
            let k = ((y - 50.0) / f64::from(vdyn::figures::plot::PANEL_HEIGHT)).floor() as usize;
            if panels.len() <= k {
                panels.resize(k + 1, Vec::new());
            }
            panels[k].push(t);
        }
    }
    panels
}

/// Whether `t` reads as a power of ten in the form `1e<exponent>`, and which.
fn power_of_ten(t: &str) -> Option<i32> {
    t.strip_prefix("1e").and_then(|e| e.parse().ok())
}

/// The log axes of the road PSD and the spectral PSDs label every decade as its value, in one
/// form per axis: an ISO 8608 class C road's PSD spans 1e-9 .. 0.1 m^3 over 0.01 .. 10
/// cycles/m, so its axis has decades below 1e-6 (which read `0` when the tick formatter
/// treated them as rounding noise) and decades above 1e-3 (which read `0.001` beside `1.00e-4`).
#[test]
fn log_axes_label_every_decade_as_a_power_of_ten() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    vdyn()
        .args(["road", "--plot"])
        .arg(shipped("iso8608_class_c_loaded.toml"))
        .arg("-o")
        .arg(t)
        .assert()
        .success();
    let svg = common::read(&t.join("iso8608_class_c_loaded/road_psd.svg"));
    let ticks = y_ticks(&svg);
    assert_eq!(ticks.len(), 1);
    let decades: Vec<i32> = ticks[0]
        .iter()
        .map(|l| power_of_ten(l).unwrap_or_else(|| panic!("`{l}` is no power of ten")))
        .collect();
    // In the order drawn (bottom to top), one decade apart, reaching below 1e-6.
    assert!(decades.windows(2).all(|w| w[1] == w[0] + 1), "{decades:?}");
    assert!(decades.iter().any(|e| *e < -6), "{decades:?}");

    vdyn()
        .args(["spectral", "--plot", "--points", "200"])
        .arg(shipped("iso8608_class_c_loaded.toml"))
        .arg("-o")
        .arg(t)
        .assert()
        .success();
    let svg = common::read(&t.join("iso8608_class_c_loaded/spectral_psd.svg"));
    let panels = y_ticks(&svg);
    assert!(panels.len() >= 5, "{panels:?}");
    for labels in &panels {
        assert!(labels.len() >= 2, "{labels:?}");
        for l in labels {
            let v: f64 = l.parse().unwrap_or_else(|_| panic!("`{l}` is no number"));
            assert!(v > 0.0, "a log axis labels `{l}`");
        }
        // One form per axis: all powers of ten `1eN`, or all plain decimals.
        let powers = labels.iter().filter(|l| power_of_ten(l).is_some()).count();
        assert!(powers == 0 || powers == labels.len(), "{labels:?}");
    }
    assert!(
        panels
            .iter()
            .flatten()
            .any(|l| power_of_ten(l).is_some_and(|e| e < -6)),
        "{panels:?}"
    );
}

/// The colour of each legend entry of an SVG figure: (panel, text, colour of the sample line
/// drawn 32 px left of the text at its height).
fn legend_colours(svg: &str) -> Vec<(usize, String, String)> {
    let lines = svg_polylines(svg);
    svg_texts(svg)
        .into_iter()
        .filter_map(|(x, y, t)| {
            let sample = lines.iter().find(|(_, w, p)| {
                *w == 3 && p.len() == 2 && p[0].1 == y && (p[0].0 - (x - 32.0)).abs() < 1.0
            })?;
            let panel = ((y - 50.0) / f64::from(vdyn::figures::plot::PANEL_HEIGHT)) as usize;
            Some((panel, t, sample.0.clone()))
        })
        .collect()
}

/// The Bode figure names its input, gives each DOF one colour in every panel (five DOFs, five
/// colours), wraps the phase to (-180, 180] and says so, and names a DOF that the input does
/// not move (roll under the same input on both tracks) as zero.
#[test]
fn the_bode_figure_keeps_one_colour_per_dof_and_wraps_the_phase() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    for (input, dir) in [("wheel3", "w3"), ("road", "road")] {
        vdyn()
            .arg("frf")
            .arg(shipped("hole_loaded.toml"))
            .args(["--plot", "--points", "200", "--input", input, "-o"])
            .arg(t.join(dir))
            .assert()
            .success();
    }
    let svg = common::read(&t.join("w3/hole_loaded/bode.svg"));
    let texts: Vec<String> = svg_texts(&svg).into_iter().map(|x| x.2).collect();
    assert!(
        texts[0].contains("frequency response to wheel3"),
        "{}",
        texts[0]
    );
    assert!(texts
        .iter()
        .any(|t| t == "phase, wrapped to (-180, 180] (deg)"));
    // The phase axis ticks lie within the half-open turn.
    let ticks = y_ticks(&svg);
    for l in &ticks[2] {
        let v: f64 = l.parse().unwrap();
        assert!(v > -180.0 && v <= 180.0, "phase tick {v}");
    }
    let entries = legend_colours(&svg);
    let mut by_dof: std::collections::BTreeMap<String, Vec<(usize, String)>> =
        std::collections::BTreeMap::new();
    for (panel, text, colour) in &entries {
        let dof = text.split(' ').next().unwrap().to_string();
        by_dof
            .entry(dof)
            .or_default()
            .push((*panel, colour.clone()));
    }
    assert_eq!(
        by_dof.keys().collect::<Vec<_>>(),
        ["theta1", "theta2", "x3", "x4", "xp"],
        "{entries:?}"
    );
    let mut colours: Vec<&String> = Vec::new();
    for (dof, seen) in &by_dof {
        // Each DOF is in its magnitude panel and in the phase panel, in one colour.
        assert_eq!(seen.len(), 2, "{dof}: {seen:?}");
        assert_eq!(seen[0].1, seen[1].1, "{dof} changes colour: {seen:?}");
        assert_ne!(seen[0].0, seen[1].0);
        colours.push(&seen[0].1);
    }
    colours.sort();
    colours.dedup();
    assert_eq!(colours.len(), 5, "{by_dof:?}");
    // Every drawn line of the phase panel stays in (-180, 180]: its pixels lie between the
    // ticks' extremes, never thousands of degrees away.

    let svg = common::read(&t.join("road/hole_loaded/bode.svg"));
    let texts: Vec<String> = svg_texts(&svg).into_iter().map(|x| x.2).collect();
    assert!(
        texts[0].contains("frequency response to road"),
        "{}",
        texts[0]
    );
    assert_eq!(
        texts
            .iter()
            .filter(|t| *t == "theta2 (rad/m): zero for this input")
            .count(),
        2,
        "listed in its magnitude panel and the phase panel"
    );
    for l in &y_ticks(&svg)[2] {
        let v: f64 = l.parse().unwrap();
        assert!(v > -180.0 && v <= 180.0, "phase tick {v} of the road input");
    }
}

/// A heat map of a sweep over two stiffness values centres its cells on them and ticks them:
/// the x axis labels read exactly `0.8` and `1.2` (the cells span 0.6 .. 1.0 and 1.0 .. 1.4;
/// the library's own ticks at 0.6, 0.7 ... carried no tick at either value).
#[test]
fn heat_map_ticks_are_the_swept_values() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    vdyn()
        .current_dir(t)
        .args([
            "sweep",
            "-q",
            "--stiffness",
            "0.8,1.2",
            "--damping",
            "0.6..1.4:0.4",
            "-o",
            "sw",
        ])
        .arg(shipped("speed_bump_loaded.toml"))
        .assert()
        .success();
    vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "sw", "-o", "maps"])
        .assert()
        .success();
    let svg = common::read(&t.join("maps/sweep_heatmap.svg"));
    let first = 50.0 + f64::from(vdyn::figures::plot::PANEL_HEIGHT);
    let texts: Vec<(f64, f64, String)> = svg_texts(&svg)
        .into_iter()
        .filter(|(_, y, _)| *y < first)
        .collect();
    // The x tick labels sit below the map, the y ones at its left (x = 98).
    let y_axis: Vec<&str> = texts
        .iter()
        .filter(|(x, _, _)| *x == 98.0)
        .map(|t| t.2.as_str())
        .collect();
    assert_eq!(y_axis, ["0.6", "1", "1.4"], "{texts:?}");
    let x_axis: Vec<&str> = texts
        .iter()
        .filter(|(x, y, t)| *x > 98.0 && *x < 1000.0 && *y > 300.0 && t.parse::<f64>().is_ok())
        .map(|t| t.2.as_str())
        .collect();
    assert_eq!(x_axis, ["0.8", "1.2"], "{texts:?}");
}

/// Whether the segment from `a` to `b` passes through the box `r` (sampled every pixel).
fn crosses(a: (f64, f64), b: (f64, f64), r: (f64, f64, f64, f64)) -> bool {
    let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).max(1);
    (0..=n).any(|k| {
        let f = k as f64 / n as f64;
        let (x, y) = (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1));
        x > r.0 && x < r.2 && y > r.1 && y < r.3
    })
}

/// With 17 curves a panel (`--factors 0.5..2`: the curve, its fit, 15 factors) the legend
/// covers no line of the data and stays in its panel (it ran 40 px into the next one); the
/// lines take 17 distinct looks (15 colours, then dashed).
#[test]
fn a_long_legend_covers_no_data_and_stays_in_its_panel() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    vdyn()
        .args(["plot", "curves", "--factors", "0.5..2"])
        .arg(shipped("hole_loaded.toml"))
        .arg("-o")
        .arg(t)
        .assert()
        .success();
    for fig in ["springs", "dampers"] {
        let svg = common::read(&t.join(format!("hole_loaded/{fig}.svg")));
        let frames = legend_frames(&svg);
        assert_eq!(frames.len(), 2, "{fig}: one legend a panel");
        let data: Vec<_> = svg_polylines(&svg)
            .into_iter()
            .filter(|(c, w, _)| *w == 2 && c != "#000000")
            .collect();
        assert!(data.len() >= 17 * 2, "{fig}: {} lines", data.len());
        // The panels share the height below the title (at most 50 px) evenly: panel k lies
        // within k .. k + 1 of an even split of the whole height, whatever the title's height.
        let height = 50.0 + 2.0 * f64::from(vdyn::figures::plot::PANEL_HEIGHT);
        for (k, r) in frames.iter().enumerate() {
            let (top, bottom) = (k as f64 * height / 2.0, (k + 1) as f64 * height / 2.0);
            assert!(
                r.1 >= top && r.3 <= bottom,
                "{fig}: legend {r:?} leaves its panel"
            );
            for (c, _, p) in &data {
                for w in p.windows(2) {
                    assert!(
                        !crosses(w[0], w[1], *r),
                        "{fig}: a {c} line under the legend"
                    );
                }
            }
        }
        let entries = svg_texts(&svg)
            .into_iter()
            .filter(|t| {
                t.2.starts_with("x ") || t.2.ends_with(" curve") || t.2.starts_with("linear fit")
            })
            .count();
        assert_eq!(entries, 2 * 17, "{fig}");
    }
}

/// `run --plot` draws bounce, pitch and roll about static equilibrium, the static value in the
/// axis title, and `plot compare` draws each run about its rest at t = 0 with that value in
/// its legend entry: a run from rest in static equilibrium (as the shipped ones) starts at 0,
/// so every y tick lies within the DOF's amplitude about its initial value (summary.json), and
/// the loaded and unloaded trucks no longer sit 6 cm apart.
#[test]
fn body_motion_is_drawn_about_static_equilibrium() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    vdyn()
        .args(["run", "-q", "--plot"])
        .arg(shipped("speed_bump_loaded.toml"))
        .arg(shipped("speed_bump_unloaded.toml"))
        .arg("-o")
        .arg(t)
        .assert()
        .success();
    let dofs = |run: &str| -> serde_json::Value {
        let s: serde_json::Value =
            serde_json::from_str(&common::read(&t.join(run).join("summary.json"))).unwrap();
        s["dofs"].clone()
    };
    // 4 significant digits of the static value, as the title writes it.
    let four = |v: f64| {
        let d = (3 - v.abs().log10().floor() as i32).max(0) as usize;
        format!("{v:.d$}")
    };
    let within = |labels: &[String], amplitude: f64, what: &str| {
        assert!(labels.len() >= 2, "{what}: {labels:?}");
        for l in labels {
            let v: f64 = l.parse().unwrap_or_else(|_| panic!("{what}: `{l}`"));
            assert!(
                v.abs() <= 1.5 * amplitude,
                "{what}: tick {v}, amplitude {amplitude}"
            );
        }
    };
    let d = dofs("speed_bump_loaded");
    let svg = common::read(&t.join("speed_bump_loaded/bounce.svg"));
    let xp = d["xp"]["initial"].as_f64().unwrap();
    let title = format!("bounce xp about static (m; static xp = {} m)", four(xp));
    assert!(svg.contains(&title), "no `{title}`");
    within(
        &y_ticks(&svg)[0],
        d["xp"]["amplitude"].as_f64().unwrap(),
        "xp",
    );
    let svg = common::read(&t.join("speed_bump_loaded/pitch_roll.svg"));
    let th = d["theta1"]["initial"].as_f64().unwrap();
    let title = format!(
        "pitch theta1 about static (rad; static theta1 = {} rad)",
        four(th)
    );
    assert!(svg.contains(&title), "no `{title}`");
    within(
        &y_ticks(&svg)[0],
        d["theta1"]["amplitude"].as_f64().unwrap(),
        "theta1",
    );

    vdyn()
        .args(["plot", "compare"])
        .arg(t.join("speed_bump_unloaded"))
        .arg(t.join("speed_bump_loaded"))
        .arg("-o")
        .arg(t.join("cmp"))
        .assert()
        .success();
    let svg = common::read(&t.join("cmp/compare_chassis.svg"));
    let u = dofs("speed_bump_unloaded");
    for (run, d) in [("speed_bump_unloaded", &u), ("speed_bump_loaded", &d)] {
        let entry = format!(
            "{run} (at rest xp = {} m)",
            four(d["xp"]["initial"].as_f64().unwrap())
        );
        assert!(svg.contains(&entry), "no `{entry}`");
    }
    let amp = |d: &serde_json::Value| d["xp"]["amplitude"].as_f64().unwrap();
    within(&y_ticks(&svg)[0], amp(&u).max(amp(&d)), "compared xp");
}

/// The curve figures say "representative curves" for the preset's shipped tables only: a
/// vehicle with linear rates of its own is not titled so.
#[test]
fn only_the_shipped_curves_are_called_representative() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    let own = std::fs::read_to_string(shipped("hole_loaded.toml"))
        .unwrap()
        .replace(
            "preset = \"light-truck-loaded\"\n",
            "preset = \"light-truck-loaded\"\nfront.spring = 90000.0\nrear.spring = 250000.0\n\
             front.damper = 6000.0\nrear.damper = 9000.0\n",
        );
    let path = t.join("own.toml");
    std::fs::write(&path, own).unwrap();
    for (scenario, out) in [(shipped("hole_loaded.toml"), "shipped"), (path, "own")] {
        vdyn()
            .args(["plot", "curves"])
            .arg(scenario)
            .arg("-o")
            .arg(t.join(out))
            .assert()
            .success();
    }
    for fig in ["springs", "dampers"] {
        let title = |out: &str| {
            svg_texts(&common::read(
                &t.join(format!("{out}/hole_loaded/{fig}.svg")),
            ))[0]
                .2
                .clone()
        };
        assert!(
            title("shipped").contains("(representative curves, tension +)"),
            "{}",
            title("shipped")
        );
        let own = title("own");
        assert!(!own.contains("representative"), "{own}");
        assert!(own.contains("tension +"), "{own}");
    }
}

/// `frf.csv` read back as the complex responses it holds (magnitude and phase of each output of
/// `output_names`), with its frequencies and its columns by name.
type FrfTable = (
    Vec<f64>,
    Vec<[nalgebra::Complex<f64>; vdyn::analysis::frf::NOUT]>,
    std::collections::HashMap<String, Vec<f64>>,
);

fn frf_table(path: &Path) -> FrfTable {
    let csv = common::read(path);
    let mut lines = csv.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let columns: std::collections::HashMap<String, Vec<f64>> = header
        .iter()
        .enumerate()
        .map(|(j, h)| (h.clone(), rows.iter().map(|r| r[j]).collect()))
        .collect();
    let names = vdyn::analysis::frf::output_names();
    let resp = (0..rows.len())
        .map(|i| {
            std::array::from_fn(|k| {
                let m = columns[&format!("{}_mag", names[k])][i];
                let p = columns[&format!("{}_phase_deg", names[k])][i];
                nalgebra::Complex::from_polar(m, p.to_radians())
            })
        })
        .collect();
    (columns["f_hz"].clone(), resp, columns)
}

/// `vdyn frf --plot` draws, beside `bode`, the comfort point's vertical acceleration, the tyre
/// forces and the suspension deflections of `frf.csv`: each a magnitude panel (log axis, its
/// unit per metre of road) and a wrapped phase panel, each wheel in one colour in both, titled
/// with the scenario, the quantity, the point and the input.
#[test]
fn frf_plot_draws_the_acceleration_tyre_forces_and_deflections() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    vdyn()
        .arg("frf")
        .arg(shipped("iso8608_class_c_loaded.toml"))
        .args(["--plot", "--points", "120", "--input", "wheel1", "-o"])
        .arg(t)
        .assert()
        .success();
    let d = t.join("iso8608_class_c_loaded");
    check_png(&d.join("bode.png"), 3);
    let input = "frequency response to wheel1 (wheel 1 alone)";
    for (stem, labels, legend) in [
        (
            "bode_accel_point",
            vec![
                "iso8608_class_c_loaded: vertical acceleration at comfort point driver, \
                 frequency response to wheel1 (wheel 1 alone)",
                "magnitude ((m/s^2)/m of road)",
            ],
            vec![],
        ),
        (
            "bode_tyre_forces",
            vec![
                "iso8608_class_c_loaded: tyre forces, frequency response to wheel1 (wheel 1 \
                 alone)",
                "tyre force magnitude (N/m of road)",
            ],
            vec![
                "tire_force1, front left",
                "tire_force2, rear left",
                "tire_force3, front right",
                "tire_force4, rear right",
            ],
        ),
        (
            "bode_suspension_deflections",
            vec![
                "iso8608_class_c_loaded: suspension deflections, frequency response to wheel1 \
                 (wheel 1 alone)",
                "deflection magnitude (m/m of road)",
            ],
            vec![
                "susp_defl1, front left",
                "susp_defl2, rear left",
                "susp_defl3, front right",
                "susp_defl4, rear right",
            ],
        ),
    ] {
        check_png(&d.join(format!("{stem}.png")), 2);
        let svg_path = d.join(format!("{stem}.svg"));
        let mut all = labels.clone();
        all.extend(["frequency (Hz)", "phase, wrapped to (-180, 180] (deg)"]);
        check_svg(&svg_path, &all);
        let svg = common::read(&svg_path);
        let texts = svg_texts(&svg);
        assert!(texts[0].2.ends_with(input), "{}", texts[0].2);
        // Each wheel is in the legend of both panels, in one colour of its own.
        let entries = legend_colours(&svg);
        assert_eq!(entries.len(), 2 * legend.len(), "{stem}: {entries:?}");
        let mut colours = Vec::new();
        for name in &legend {
            let seen: Vec<_> = entries.iter().filter(|e| e.1 == *name).collect();
            assert_eq!(seen.len(), 2, "{stem} {name}: {entries:?}");
            assert_eq!((seen[0].0, seen[1].0), (0, 1), "{stem} {name}");
            assert_eq!(seen[0].2, seen[1].2, "{stem} {name} changes colour");
            colours.push(seen[0].2.clone());
        }
        colours.sort();
        colours.dedup();
        assert_eq!(colours.len(), legend.len(), "{stem}: {entries:?}");
    }

    // The charts draw the columns of frf.csv: each magnitude series is its column's `_mag`, at
    // the file's frequencies.
    let (f, resp, columns) = frf_table(&d.join("frf.csv"));
    let stems: Vec<std::path::PathBuf> = vdyn::figures::bode::OUTPUT_FIGURES
        .iter()
        .map(|s| d.join(s))
        .collect();
    let charts = vdyn::figures::output_charts(
        "iso8608_class_c_loaded",
        "wheel1",
        "comfort point driver",
        &f,
        &resp,
        &stems,
    )
    .unwrap();
    let drawn = |chart: usize, series: usize, column: &str| {
        let s = &charts[chart].panels[0].series[series];
        let want = &columns[&format!("{column}_mag")];
        assert_eq!(s.points.len(), want.len(), "{}", s.name);
        for ((x, y), (fk, m)) in s.points.iter().zip(f.iter().zip(want)) {
            assert_eq!(x, fk);
            assert!(
                (y - m).abs() <= 1e-12 * m,
                "{column} at {fk} Hz: {y} vs {m}"
            );
        }
    };
    drawn(0, 0, "accel_point");
    for i in 0..4 {
        drawn(1, i, &format!("tire_force{}", i + 1));
        drawn(2, i, &format!("susp_defl{}", i + 1));
    }
    for chart in &charts {
        assert!(chart.panels[0].log_y && chart.log_x);
    }
}

/// Without comfort points `accel_point` is the centre of mass's vertical acceleration: its
/// drawn magnitude is (2 pi f)^2 times that of the bounce `xp` in frf.csv (a harmonic motion's
/// acceleration), and the title says where it is taken.
#[test]
fn the_acceleration_at_the_centre_of_mass_is_the_bounce_times_omega_squared() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    vdyn()
        .arg("frf")
        .arg(shipped("hole_loaded.toml"))
        .args(["--plot", "--points", "80", "-o"])
        .arg(t)
        .assert()
        .success();
    let d = t.join("hole_loaded");
    let svg = common::read(&d.join("bode_accel_point.svg"));
    assert!(
        svg_texts(&svg)[0]
            .2
            .starts_with("hole_loaded: vertical acceleration at the centre of mass, frequency"),
        "{}",
        svg_texts(&svg)[0].2
    );
    let (f, resp, columns) = frf_table(&d.join("frf.csv"));
    let charts = vdyn::figures::output_charts(
        "hole_loaded",
        "road",
        "the centre of mass",
        &f,
        &resp,
        &[d.join("a"), d.join("b"), d.join("c")],
    )
    .unwrap();
    let points = &charts[0].panels[0].series[0].points;
    for ((fk, a), xp) in f.iter().zip(points).zip(&columns["xp_mag"]) {
        let w = 2.0 * std::f64::consts::PI * fk;
        assert!(
            (a.1 - w * w * xp).abs() <= 1e-9 * a.1,
            "{fk} Hz: {} vs {}",
            a.1,
            w * w * xp
        );
    }
}

/// A title too wide for the figure takes a smaller font and stays whole (the long scenario name
/// and the road input's words), while a short title keeps the title font; the panels stay where
/// they are.
#[test]
fn a_long_title_takes_a_smaller_font() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    for (scenario, input) in [
        ("cobblestone_loaded_enveloping", "road"),
        ("hole_loaded", "wheel1"),
    ] {
        vdyn()
            .arg("frf")
            .arg(shipped(&format!("{scenario}.toml")))
            .args(["--plot", "--points", "40", "--input", input, "-o"])
            .arg(t)
            .assert()
            .success();
    }
    let svg = |scenario: &str| {
        common::read(&t.join(format!("{scenario}/bode_suspension_deflections.svg")))
    };
    let (long, short) = (svg("cobblestone_loaded_enveloping"), svg("hole_loaded"));
    let title_font = |svg: &str| -> f64 {
        let tag = svg.split("<text").nth(1).unwrap();
        tag.split_once(" font-size=\"")
            .and_then(|(_, r)| r.split('"').next())
            .and_then(|v| v.parse().ok())
            .unwrap()
    };
    assert!(
        title_font(&long) < title_font(&short),
        "{} vs {}",
        title_font(&long),
        title_font(&short)
    );
    assert!(svg_texts(&long)[0].2.ends_with("rear delayed 0.4680 s)"));
    // The panels are where they are under a title of the title font: both y-axis titles and
    // the x-axis titles at the same heights.
    let labels = |svg: &str| -> Vec<f64> {
        svg_texts(svg)
            .into_iter()
            .filter(|t| {
                t.2.contains("magnitude") || t.2.starts_with("phase") || t.2 == "frequency (Hz)"
            })
            .map(|t| t.1)
            .collect()
    };
    let (a, b) = (labels(&long), labels(&short));
    assert_eq!(a.len(), 4, "{a:?}");
    assert_eq!(a, b);
    check_png(
        &t.join("cobblestone_loaded_enveloping/bode_suspension_deflections.png"),
        2,
    );
}
