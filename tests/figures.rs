//! Figures: every plotting command writes PNGs that decode to the documented size and are not
//! blank, and SVGs that carry their axis labels; bad arguments are exit code 2.

mod common;

use assert_cmd::Command;
use common::shipped;
use std::path::Path;
use tempfile::TempDir;

fn vdyn() -> Command {
    Command::cargo_bin("vdyn").expect("binary built")
}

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
