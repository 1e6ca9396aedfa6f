//! Figures: every plotting command writes PNGs that decode to the documented size and are not
//! blank, and SVGs that carry their axis labels; bad arguments are exit code 2.

mod common;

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
        ("wheels", 1, "displacement x (m)"),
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
    check_png(&t.join("hole_loaded/bode.png"), 2);
    check_svg(
        &t.join("hole_loaded/bode.svg"),
        &["frequency (Hz)", "phase (deg)"],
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
    // A directory where the PNG should go: the plotting library cannot write it.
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
        stderr.contains("compare_wheels.png") && stderr.contains("cannot draw the figure"),
        "{stderr}"
    );
}
