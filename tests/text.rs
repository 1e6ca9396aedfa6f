//! Names and numbers in terminal text and JSON, checked against the rules they follow.

mod common;

use common::{shipped, vdyn};
use tempfile::TempDir;

/// Significant digits of a number written in decimals or exponent form (`255.25` 5,
/// `-0.0349446` 6, `1.5e6` 2).
fn significant_digits(token: &str) -> usize {
    let mantissa = token.split(['e', 'E']).next().unwrap_or_default();
    let digits: String = mantissa.chars().filter(|c| c.is_ascii_digit()).collect();
    digits.trim_start_matches('0').len()
}

/// The decimal numbers of `text` (tokens with a `.` or an exponent that read as numbers).
fn decimals(text: &str) -> Vec<String> {
    text.split(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e')))
        .map(|t| t.trim_end_matches('.'))
        .filter(|t| (t.contains('.') || t.contains('e')) && t.parse::<f64>().is_ok())
        .filter(|t| t.chars().any(|c| c.is_ascii_digit()))
        .map(str::to_string)
        .collect()
}

/// `vdyn check` writes a value that is not a short decimal (a scaled inertia, a window end
/// computed from the road, the range of generated elevations) with at most six significant
/// digits: `roll_inertia 255.25`, never `255.25000000000003`.
#[test]
fn check_writes_numbers_with_at_most_six_significant_digits() {
    let tmp = TempDir::new().unwrap();
    let path = tmp.path().join("inertia.toml");
    std::fs::write(
        &path,
        "[vehicle]\npreset = \"light-truck-loaded\"\nroll_inertia = 255.25000000000003\n\
         [run]\nspeed_kmh = 40.0\nduration = 1.0\n",
    )
    .unwrap();
    let out = vdyn().arg("check").arg(&path).assert().success();
    let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    assert!(stdout.contains("roll_inertia   255.25 kg m^2"), "{stdout}");
    assert!(!stdout.contains("255.250000"), "{stdout}");
    for scenario in [
        shipped("iso8608_class_c_loaded.toml"),
        shipped("hole_loaded_realistic.toml"),
        path,
    ] {
        let out = vdyn().arg("check").arg(&scenario).assert().success();
        let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
        let long: Vec<String> = decimals(&stdout)
            .into_iter()
            .filter(|t| significant_digits(t) > 6)
            .collect();
        assert!(
            long.is_empty(),
            "{}: {long:?} in\n{stdout}",
            scenario.display()
        );
    }
    // The generated road's elevations: 17 digits in the file, six in the text.
    let out = vdyn()
        .arg("check")
        .arg(shipped("iso8608_class_c_loaded.toml"))
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    assert!(
        stdout.contains("elevation left [-0.0349446, 0.0429851] m"),
        "{stdout}"
    );
}
