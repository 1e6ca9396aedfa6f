//! `vdyn sweep` and `vdyn merge`: determinism across thread counts, shards, agreement with
//! `vdyn run`, the paper's stiffness trends, failed cases and bad ranges.

use crate::common;

use common::{read, shipped, vdyn};
use predicates::prelude::*;
use std::path::Path;
use tempfile::TempDir;

fn sweep(dir: &Path, args: &[&str]) -> assert_cmd::assert::Assert {
    vdyn().current_dir(dir).arg("sweep").args(args).assert()
}

/// Run the sweep of `args` as `n` shards, all writing into `out`.
fn run_shards(dir: &Path, args: &[&str], n: usize, out: &str) {
    for k in 0..n {
        let shard = format!("{k}/{n}");
        sweep(dir, &[args, &["--shard", &shard, "-o", out]].concat()).success();
    }
}

/// Column `name` of sweep.csv as numbers, in row order.
fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn jobs_1_and_jobs_2_give_identical_results() {
    let tmp = TempDir::new().unwrap();
    let args = ["--stiffness", "0.7..1.3", "--rear-damping", "0.8,1.2", "-q"];
    sweep(
        tmp.path(),
        &[&args[..], &["--jobs", "1", "-o", "j1"]].concat(),
    )
    .success();
    sweep(
        tmp.path(),
        &[&args[..], &["--jobs", "2", "-o", "j2"]].concat(),
    )
    .success();
    let a = read(&tmp.path().join("j1/sweep.csv"));
    assert_eq!(a, read(&tmp.path().join("j2/sweep.csv")));
    assert_eq!(
        read(&tmp.path().join("j1/sweep.json")),
        read(&tmp.path().join("j2/sweep.json"))
    );
    assert_eq!(a.lines().count(), 1 + 7 * 2);
}

#[test]
fn four_shards_merged_equal_the_unsharded_sweep() {
    let tmp = TempDir::new().unwrap();
    let args = [
        "--damping",
        "0.7..1.3",
        "--front-stiffness",
        "0.9,1.1",
        "-q",
    ];
    sweep(tmp.path(), &[&args[..], &["-o", "whole"]].concat()).success();
    run_shards(tmp.path(), &args, 4, "shards");
    assert!(
        !tmp.path().join("shards/sweep.csv").exists(),
        "a shard is not a whole sweep"
    );
    vdyn()
        .current_dir(tmp.path())
        .args(["merge", "shards", "-o", "merged"])
        .assert()
        .success();
    assert_eq!(
        read(&tmp.path().join("whole/sweep.csv")),
        read(&tmp.path().join("merged/sweep.csv"))
    );
    assert_eq!(
        read(&tmp.path().join("whole/sweep.json")),
        read(&tmp.path().join("merged/sweep.json"))
    );
    // Three of four shards are not a sweep.
    std::fs::remove_file(tmp.path().join("shards/shard-2-of-4.json")).unwrap();
    vdyn()
        .current_dir(tmp.path())
        .args(["merge", "shards", "-o", "bad"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("missing"));
}

/// Shards that do not make up one sweep are refused before anything is written, naming the
/// file; a file reformatted by hand still merges; a corrupted case leaves no output file.
#[test]
fn merge_checks_its_shards_and_writes_nothing_on_error() {
    let tmp = TempDir::new().unwrap();
    let base = ["--stiffness", "0.8..1.2", "-q"];
    run_shards(tmp.path(), &base, 3, "s");
    sweep(tmp.path(), &[&base[..], &["-o", "whole"]].concat()).success();
    sweep(
        tmp.path(),
        &[
            "--stiffness",
            "0.8..1.2",
            "-q",
            "--shard",
            "0/2",
            "-o",
            "two",
        ],
    )
    .success();
    sweep(
        tmp.path(),
        &[
            "--damping",
            "0.8..1.2",
            "-q",
            "--shard",
            "1/3",
            "-o",
            "other",
        ],
    )
    .success();
    let merge = |args: &[&str]| {
        vdyn()
            .current_dir(tmp.path())
            .arg("merge")
            .args(args)
            .args(["-o", "m"])
            .assert()
    };
    let refused = [
        (
            vec![
                "s/shard-0-of-3.json",
                "s/shard-1-of-3.json",
                "s/shard-1-of-3.json",
            ],
            "also",
        ),
        (
            vec![
                "s/shard-0-of-3.json",
                "s/shard-1-of-3.json",
                "two/shard-0-of-2.json",
            ],
            "split 3 ways",
        ),
        (
            vec![
                "s/shard-0-of-3.json",
                "s/shard-2-of-3.json",
                "other/shard-1-of-3.json",
            ],
            "another sweep",
        ),
        (
            vec!["s/shard-0-of-3.json", "s/shard-2-of-3.json"],
            "shard(s) 1 of 3 absent",
        ),
    ];
    for (files, why) in refused {
        merge(&files).code(2).stderr(predicate::str::contains(why));
        assert!(!tmp.path().join("m").exists(), "{why}: nothing written");
    }

    // Pretty-printed by hand: read whole, same result.
    let text = read(&tmp.path().join("s/shard-1-of-3.json"));
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    std::fs::create_dir(tmp.path().join("pretty")).unwrap();
    std::fs::write(
        tmp.path().join("pretty/shard-1-of-3.json"),
        serde_json::to_string_pretty(&value).unwrap(),
    )
    .unwrap();
    let files = [
        "s/shard-0-of-3.json",
        "pretty/shard-1-of-3.json",
        "s/shard-2-of-3.json",
    ];
    merge(&files).success();
    assert_eq!(
        read(&tmp.path().join("m/sweep.csv")),
        read(&tmp.path().join("whole/sweep.csv"))
    );
    std::fs::remove_dir_all(tmp.path().join("m")).unwrap();

    // A case line damaged after the headers were checked: the error names file and line.
    let broken = text.replacen("\"status\":\"ok\"", "\"status\":\"fine\"", 1);
    std::fs::write(tmp.path().join("s/shard-1-of-3.json"), broken).unwrap();
    merge(&["s"])
        .code(2)
        .stderr(predicate::str::contains("shard-1-of-3.json, line 2"));
    assert!(!tmp.path().join("m").exists());
}

/// A sweep case is the same computation as `vdyn run` with that factor in the scenario:
/// identical amplitudes, to the last bit.
#[test]
fn a_sweep_case_equals_the_corresponding_run() {
    let tmp = TempDir::new().unwrap();
    sweep(tmp.path(), &["--stiffness", "1.2", "-q", "-o", "s"]).success();
    let text = std::fs::read_to_string(shipped("hole_loaded.toml"))
        .unwrap()
        .replace(
            "model = \"nonlinear\"",
            "model = \"nonlinear\"\nstiffness_factor = 1.2",
        );
    std::fs::write(tmp.path().join("h12.toml"), text).unwrap();
    vdyn()
        .current_dir(tmp.path())
        .args(["run", "h12.toml", "-q", "-o", "r"])
        .assert()
        .success();
    let summary: serde_json::Value =
        serde_json::from_str(&read(&tmp.path().join("r/hole_loaded/summary.json"))).unwrap();
    let csv = read(&tmp.path().join("s/sweep.csv"));
    for dof in vdyn::DOF_NAMES {
        let from_run = summary["dofs"][dof]["amplitude"].as_f64().unwrap();
        assert_eq!(
            column(&csv, &format!("{dof}_amplitude")),
            vec![from_run],
            "{dof}"
        );
    }
}

/// Paper Fig. 9: increasing the stiffness increases the amplitudes of x1, x2 and theta1 and
/// reduces those of x3, x4 and (considerably) xp, and slightly reduces theta2.
#[test]
fn stiffness_sweep_follows_the_papers_trends() {
    let tmp = TempDir::new().unwrap();
    sweep(tmp.path(), &["--stiffness", "0.7..1.3", "-q", "-o", "s"]).success();
    let csv = read(&tmp.path().join("s/sweep.csv"));
    assert_eq!(
        column(&csv, "stiffness"),
        vec![0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3]
    );
    let amp = |d: &str| column(&csv, &format!("{d}_amplitude"));
    let increasing = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]);
    let decreasing = |v: &[f64]| v.windows(2).all(|w| w[1] < w[0]);
    for d in ["x1", "x2", "theta1"] {
        assert!(increasing(&amp(d)), "{d}: {:?}", amp(d));
    }
    for d in ["x3", "x4", "xp"] {
        assert!(decreasing(&amp(d)), "{d}: {:?}", amp(d));
    }
    let (xp, x3, th2) = (amp("xp"), amp("x3"), amp("theta2"));
    // "considerable" for bounce, "slight" for the right wheels and roll.
    assert!(xp[0] / xp[6] > 1.2, "xp {xp:?}");
    assert!(x3[0] / x3[6] < 1.1, "x3 {x3:?}");
    assert!(th2[6] < th2[0] && th2[0] / th2[6] < 1.1, "theta2 {th2:?}");
}

/// Paper Fig. 10, the part the representative curves reproduce: more damping, larger x1 and
/// smaller right-wheel (x3, x4) amplitudes.
#[test]
fn damping_sweep_follows_the_papers_wheel_trends() {
    let tmp = TempDir::new().unwrap();
    sweep(tmp.path(), &["--damping", "0.7..1.3", "-q", "-o", "s"]).success();
    let csv = read(&tmp.path().join("s/sweep.csv"));
    let amp = |d: &str| column(&csv, &format!("{d}_amplitude"));
    assert!(amp("x1").windows(2).all(|w| w[1] > w[0]), "{:?}", amp("x1"));
    for d in ["x3", "x4"] {
        assert!(amp(d).windows(2).all(|w| w[1] < w[0]), "{d}: {:?}", amp(d));
    }
}

/// A case that cannot run (a damping factor that puts the step past the stability limit) is
/// recorded with its status and message; the others run; the command exits 1.
#[test]
fn a_failed_case_is_recorded_and_the_others_still_run() {
    let tmp = TempDir::new().unwrap();
    sweep(tmp.path(), &["--damping", "1,1000", "-q", "-o", "s"])
        .code(1)
        .stderr(predicate::str::contains("case 1 failed"))
        .stderr(predicate::str::contains("stability limit"));
    let csv = read(&tmp.path().join("s/sweep.csv"));
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert!(rows[0].starts_with("0,1.0,ok,,"), "{}", rows[0]);
    assert!(rows[1].starts_with("1,1000.0,failed,"), "{}", rows[1]);
    assert!(
        rows[1].contains("stability limit") && rows[1].ends_with(",,,,"),
        "{}",
        rows[1]
    );
}

#[test]
fn bad_ranges_and_arguments_are_exit_2() {
    let tmp = TempDir::new().unwrap();
    let cases: [(&[&str], &str); 9] = [
        (&["--stiffness", "1.3..0.7"], "empty"),
        (&["--stiffness", "0.7..1.3:0"], "step must be > 0"),
        (&["--damping", "0,1"], "must be > 0"),
        (&["--damping", "0.5..x"], "not a number"),
        (
            &[
                "--stiffness",
                "0.001..1000:0.001",
                "--damping",
                "0.001..1000:0.001",
            ],
            "1000000",
        ),
        (&[], "no sweep axis"),
        (&["--stiffness", "1", "--shard", "4/4"], "K/N"),
        (&["--stiffness", "1", "--jobs", "0"], "--jobs"),
        (&["--stiffness", "1", "--step", "0"], "--step"),
    ];
    for (args, needle) in cases {
        sweep(tmp.path(), &[args, &["-o", "out"]].concat())
            .code(2)
            .stderr(predicate::str::contains(needle));
    }
    assert!(!tmp.path().join("out").exists());
    sweep(tmp.path(), &["missing.toml", "--stiffness", "1"]).code(2);
}

/// The default scenario is built in: the documented command works in an empty directory, and
/// the progress bar stays off when stderr is not a terminal.
#[test]
fn default_sweep_runs_from_any_directory() {
    let tmp = TempDir::new().unwrap();
    let done = sweep(tmp.path(), &["--stiffness", "0.9..1.1", "--keep-histories"])
        .success()
        .stdout(predicate::str::contains("3 of 3 cases (0 failed)"));
    // No progress bar: stderr has only the lines of the cases' warnings (the paper's dampers
    // are extrapolated over the hole).
    let err = String::from_utf8_lossy(&done.get_output().stderr).into_owned();
    assert!(err.lines().all(|l| l.starts_with("warning: ")), "{err}");
    assert!(tmp.path().join("out/sweep/sweep.csv").exists());
    for c in 0..3 {
        assert!(tmp
            .path()
            .join(format!("out/sweep/cases/{c}/history.csv"))
            .exists());
    }
    // Kept histories in the binary format; the CSVs of the previous sweep are replaced.
    let args = [
        "--stiffness",
        "0.9..1.1",
        "--keep-histories",
        "--history-format",
        "npy",
    ];
    sweep(tmp.path(), &args).success();
    for c in 0..3 {
        let case = tmp.path().join(format!("out/sweep/cases/{c}"));
        assert!(case.join("history.npy").exists());
        assert!(!case.join("history.csv").exists());
    }
    // The format without histories to keep is a usage error.
    sweep(tmp.path(), &["--stiffness", "1", "--history-format", "npy"]).code(2);
}

/// Every axis has its flag with a help line; the no-axis message names all of them.
#[test]
fn every_axis_has_a_flag_with_help_and_is_named_when_none_is_given() {
    let flags = [
        (
            "--stiffness <RANGE>",
            "Stiffness factors for both axles: START..END",
        ),
        ("--damping <RANGE>", "Damping factors for both axles"),
        ("--front-stiffness <RANGE>", "Front stiffness factors"),
        ("--rear-stiffness <RANGE>", "Rear stiffness factors"),
        ("--front-damping <RANGE>", "Front damping factors"),
        ("--rear-damping <RANGE>", "Rear damping factors"),
    ];
    let out = vdyn().args(["sweep", "--help"]).assert().success();
    let help = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    let set = help
        .lines()
        .find(|l| l.trim_start().starts_with("--set <KEY=RANGE>"))
        .unwrap_or_else(|| panic!("no --set in\n{help}"));
    assert!(set.contains("numeric key"), "{set}");
    assert!(help.contains("--set run.speed_kmh=10..80:5"), "{help}");
    for (flag, text) in flags {
        let line = help
            .lines()
            .find(|l| l.trim_start().starts_with(flag))
            .unwrap_or_else(|| panic!("no {flag} in\n{help}"));
        assert!(line.contains(text), "{line}");
    }
    let tmp = TempDir::new().unwrap();
    sweep(tmp.path(), &["-q"])
        .code(2)
        .stderr(predicate::str::contains(
            "no sweep axis given: use --set KEY=RANGE, --stiffness, --damping, --front-stiffness, \
         --rear-stiffness, --front-damping or --rear-damping",
        ));
}

/// Axis columns follow the fixed axis order, not the order of the flags.
#[test]
fn axis_columns_follow_the_axis_order() {
    let tmp = TempDir::new().unwrap();
    let args = [
        "--rear-damping",
        "1",
        "--front-stiffness",
        "1",
        "--damping",
        "0.9",
        "-q",
        "-o",
        "s",
    ];
    sweep(tmp.path(), &args).success();
    let csv = read(&tmp.path().join("s/sweep.csv"));
    assert!(
        csv.starts_with(
            "case,damping,front_stiffness,rear_damping,status,message,warnings,warning_kinds,\
             x1_amplitude,"
        ),
        "{}",
        csv.lines().next().unwrap_or("")
    );
    assert_eq!(column(&csv, "damping"), vec![0.9]);
}

/// `vdyn merge DIR` takes the shard files of DIR and nothing else found there.
#[test]
fn merge_of_a_directory_takes_only_shard_files() {
    let tmp = TempDir::new().unwrap();
    let args = ["--stiffness", "0.9,1.1", "-q"];
    run_shards(tmp.path(), &args, 2, "s");
    sweep(tmp.path(), &[&args[..], &["-o", "whole"]].concat()).success();
    for stray in ["shard-notes.json", "shard-2-of-2.json.bak", "sweep.json"] {
        std::fs::write(tmp.path().join("s").join(stray), "not a shard").unwrap();
    }
    vdyn()
        .current_dir(tmp.path())
        .args(["merge", "s", "-o", "m"])
        .assert()
        .success()
        .stdout(predicate::str::contains("merged 2 cases (0 failed)"));
    assert_eq!(
        read(&tmp.path().join("m/sweep.json")),
        read(&tmp.path().join("whole/sweep.json"))
    );
    std::fs::create_dir(tmp.path().join("empty")).unwrap();
    vdyn()
        .current_dir(tmp.path())
        .args(["merge", "empty", "-o", "m2"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no shard-*-of-*.json files"));
}

/// Bad `--set` keys and values are exit 2 naming the key and the value, before any case runs:
/// no output directory, no case history.
#[test]
fn bad_set_keys_and_values_are_exit_2_before_any_case_runs() {
    let tmp = TempDir::new().unwrap();
    let base = shipped("hole_loaded.toml");
    let base = base.to_str().unwrap();
    let cases: [(&str, &[&str]); 9] = [
        // Unknown keys: in the file's tables, in the preset's vehicle, at the top.
        (
            "vehicle.sprung=1",
            &["vehicle.sprung=1", "unknown field `sprung`"],
        ),
        (
            "run.speedkmh=40",
            &["run.speedkmh=40", "unknown field `speedkmh`"],
        ),
        (
            "nonsense.key=1",
            &["nonsense.key=1", "unknown field `nonsense`"],
        ),
        // Keys that are not numbers.
        (
            "road.kind=1",
            &["road.kind=1", "is not a number", "\"hole\""],
        ),
        (
            "vehicle.front.spring=1e5",
            &[
                "vehicle.front.spring",
                "is not a number",
                "builtin:front_spring",
            ],
        ),
        (
            "vehicle.front.bump_stop.at=-0.2",
            &["vehicle.front.bump_stop.at=-0.2", "\"none\""],
        ),
        // Values out of their range, the first bad one named.
        (
            "vehicle.sprung_mass=-1",
            &[
                "vehicle.sprung_mass=-1",
                "is -1, expected a positive value in kg",
            ],
        ),
        (
            "vehicle.rear.unsprung_mass=60,0,-5",
            &[
                "vehicle.rear.unsprung_mass=0",
                "is 0, expected a positive value",
            ],
        ),
        ("road.depth=0.1..x", &["road.depth=0.1..x", "not a number"]),
    ];
    for (set, needles) in cases {
        let out = sweep(
            tmp.path(),
            &[base, "--set", set, "--keep-histories", "-q", "-o", "out"],
        )
        .code(2);
        let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        for n in needles {
            assert!(stderr.contains(n), "{set}: stderr lacks `{n}`:\n{stderr}");
        }
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!tmp.path().join("out").exists(), "{set}: output written");
    }
    for (args, needle) in [
        (&["--set", "run.speed_kmh"][..], "expected KEY=RANGE"),
        (
            &["--set", "run.speed_kmh=10", "--set", "run.speed_kmh=20"],
            "given twice",
        ),
    ] {
        sweep(tmp.path(), &[&[base][..], args, &["-o", "out"]].concat())
            .code(2)
            .stderr(predicate::str::contains(needle));
    }
    assert!(!tmp.path().join("out").exists());
    // A mistake in the base file itself is named with its line, as `vdyn run` names it.
    let typo = read(&shipped("hole_loaded.toml")).replace("speed_kmh", "sped_kmh");
    std::fs::write(tmp.path().join("typo.toml"), typo).unwrap();
    sweep(
        tmp.path(),
        &["typo.toml", "--set", "road.depth=0.1", "-o", "out"],
    )
    .code(2)
    .stderr(predicate::str::contains("unknown field `sped_kmh`"))
    .stderr(predicate::str::contains("line"));
    assert!(!tmp.path().join("out").exists());
}

/// The summary value of a sweep column: `x1_amplitude` is `dofs.x1.amplitude`,
/// `wheels.3.min_load_n` is `wheels.3.min_load_n`.
fn summary_value(summary: &serde_json::Value, column: &str) -> Option<f64> {
    if let Some((dof, metric)) = vdyn::DOF_NAMES
        .iter()
        .find_map(|d| Some((*d, column.strip_prefix(d)?.strip_prefix('_')?)))
    {
        return summary["dofs"][dof][metric].as_f64();
    }
    let mut v = summary;
    for part in column.split('.') {
        v = v.get(part)?;
    }
    v.as_f64()
}

/// A speed sweep's rows are `vdyn run`s of the scenario with that speed written in, value for
/// value, in every column the run's summary has (the DOF statistics, the wheel loads and the
/// suspension travel).
#[test]
fn a_speed_sweep_equals_single_runs_with_the_speed_written_in() {
    let tmp = TempDir::new().unwrap();
    let base = shipped("hole_loaded.toml");
    let speeds = [20.0, 40.0, 60.0];
    sweep(
        tmp.path(),
        &[
            base.to_str().unwrap(),
            "--set",
            "run.speed_kmh=20..60:20",
            "-q",
            "-o",
            "s",
        ],
    )
    .success();
    let csv = read(&tmp.path().join("s/sweep.csv"));
    assert_eq!(column(&csv, "run.speed_kmh"), speeds);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let text = read(&base);
    assert!(text.contains("speed_kmh = 40.0"));
    for (row, speed) in speeds.iter().enumerate() {
        let name = format!("v{row}");
        let toml = text
            .replace("speed_kmh = 40.0", &format!("speed_kmh = {speed:.1}"))
            .replace("name = \"hole_loaded\"", &format!("name = \"{name}\""));
        std::fs::write(tmp.path().join(format!("{name}.toml")), toml).unwrap();
        vdyn()
            .current_dir(tmp.path())
            .args(["run", &format!("{name}.toml"), "-q", "-o", "r"])
            .assert()
            .success();
        let summary: serde_json::Value =
            serde_json::from_str(&read(&tmp.path().join(format!("r/{name}/summary.json"))))
                .unwrap();
        let mut compared = 0;
        for name in &header[4..] {
            let Some(want) = summary_value(&summary, name) else {
                continue;
            };
            assert_eq!(column(&csv, name)[row], want, "{name} at {speed} km/h");
            compared += 1;
        }
        assert!(
            compared >= 7 * 4 + 4 * 4,
            "only {compared} columns compared"
        );
    }
}

/// A key the vehicle preset sets and the file does not is set over the preset, as a written
/// key would be: the case equals the run of the file with the key written under [vehicle].
#[test]
fn a_preset_key_absent_in_the_file_is_set_over_the_preset() {
    let tmp = TempDir::new().unwrap();
    let base = shipped("hole_loaded.toml");
    sweep(
        tmp.path(),
        &[
            base.to_str().unwrap(),
            "--set",
            "vehicle.sprung_mass=9000",
            "-q",
            "-o",
            "s",
        ],
    )
    .success();
    let text = read(&base).replace(
        "preset = \"light-truck-loaded\"",
        "preset = \"light-truck-loaded\"\nsprung_mass = 9000.0",
    );
    std::fs::write(tmp.path().join("m.toml"), text).unwrap();
    vdyn()
        .current_dir(tmp.path())
        .args(["run", "m.toml", "-q", "-o", "r"])
        .assert()
        .success();
    let summary: serde_json::Value =
        serde_json::from_str(&read(&tmp.path().join("r/hole_loaded/summary.json"))).unwrap();
    let csv = read(&tmp.path().join("s/sweep.csv"));
    for dof in vdyn::DOF_NAMES {
        let want = summary["dofs"][dof]["amplitude"].as_f64().unwrap();
        assert_eq!(
            column(&csv, &format!("{dof}_amplitude")),
            vec![want],
            "{dof}"
        );
    }
    // Not the preset's own 9700 kg: the key did something.
    sweep(
        tmp.path(),
        &[base.to_str().unwrap(), "--stiffness", "1", "-q", "-o", "p"],
    )
    .success();
    let preset = read(&tmp.path().join("p/sweep.csv"));
    assert_ne!(
        column(&preset, "xp_amplitude"),
        column(&csv, "xp_amplitude")
    );
}

/// Shards of a sweep with a `--set` axis and a factor axis merge into the unsharded sweep;
/// the key names its column and its axis in sweep.json.
#[test]
fn shards_of_a_set_sweep_merge_into_the_whole_sweep() {
    let tmp = TempDir::new().unwrap();
    let base = shipped("hole_loaded.toml");
    let args = [
        base.to_str().unwrap(),
        "--set",
        "run.speed_kmh=30,50",
        "--stiffness",
        "0.9,1.1",
        "-q",
    ];
    sweep(tmp.path(), &[&args[..], &["-o", "whole"]].concat()).success();
    run_shards(tmp.path(), &args, 3, "shards");
    vdyn()
        .current_dir(tmp.path())
        .args(["merge", "shards", "-o", "merged"])
        .assert()
        .success()
        .stdout(predicate::str::contains("merged 4 cases (0 failed)"));
    let whole = read(&tmp.path().join("whole/sweep.csv"));
    assert_eq!(whole, read(&tmp.path().join("merged/sweep.csv")));
    assert_eq!(
        read(&tmp.path().join("whole/sweep.json")),
        read(&tmp.path().join("merged/sweep.json"))
    );
    assert!(
        whole.starts_with("case,run.speed_kmh,stiffness,status,"),
        "{}",
        whole.lines().next().unwrap()
    );
    assert_eq!(column(&whole, "run.speed_kmh"), [30.0, 30.0, 50.0, 50.0]);
    assert_eq!(column(&whole, "stiffness"), [0.9, 1.1, 0.9, 1.1]);
    let json: serde_json::Value = serde_json::from_str(
        &read(&tmp.path().join("whole/sweep.json"))
            .replace(",\n", ",")
            .replace('\n', ""),
    )
    .unwrap();
    assert_eq!(
        json["axes"],
        serde_json::json!([
            {"key": "run.speed_kmh", "values": [30.0, 50.0]},
            {"kind": "stiffness", "values": [0.9, 1.1]}
        ])
    );
    // A shard of another key is another sweep.
    sweep(
        tmp.path(),
        &[
            base.to_str().unwrap(),
            "--set",
            "road.depth=0.1,0.2",
            "--stiffness",
            "0.9,1.1",
            "-q",
            "--shard",
            "1/3",
            "-o",
            "other",
        ],
    )
    .success();
    vdyn()
        .current_dir(tmp.path())
        .args([
            "merge",
            "shards/shard-0-of-3.json",
            "other/shard-1-of-3.json",
            "shards/shard-2-of-3.json",
            "-o",
            "bad",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("another sweep"));
}

/// Each case of a `--set vehicle.sprung_mass` sweep over a preset scales the preset's inertias
/// by the mass ratio (paper Section 3: 9700 kg, I_xx 6240, I_yy 20432 kg m^2 loaded): its
/// amplitudes are those of `vdyn run` on the scenario written with the scaled inertias, and not
/// those of the preset's inertias with the new mass.
#[test]
fn a_sprung_mass_sweep_scales_the_presets_inertias_in_every_case() {
    let tmp = TempDir::new().unwrap();
    let base = "[vehicle]\npreset = \"light-truck-loaded\"\n{vehicle}\n\
        [road]\nkind = \"speed_bump\"\nstart = 0.3\nlength = 1.0\nheight = 0.03\nside = \"left\"\n\
        [run]\nspeed_kmh = 30.0\nduration = 0.8\n";
    let write = |name: &str, vehicle: &str| {
        let text = base
            .replace("{vehicle}", vehicle)
            .replace("[vehicle]", &format!("name = \"{name}\"\n[vehicle]"));
        std::fs::write(tmp.path().join(format!("{name}.toml")), text).unwrap();
    };
    write("base", "");
    sweep(
        tmp.path(),
        &[
            "base.toml",
            "--set",
            "vehicle.sprung_mass=8000,11000",
            "-q",
            "-o",
            "s",
        ],
    )
    .success();
    let csv = read(&tmp.path().join("s/sweep.csv"));
    let (m0, ixx, iyy) = (9700.0, 6240.0, 20432.0);
    let amplitudes = |name: &str| -> Vec<f64> {
        vdyn()
            .current_dir(tmp.path())
            .args(["run", &format!("{name}.toml"), "-q", "-o", "r"])
            .assert()
            .success();
        let path = tmp.path().join(format!("r/{name}/summary.json"));
        let summary: serde_json::Value = serde_json::from_str(&read(&path)).unwrap();
        ["xp", "theta1", "theta2"]
            .iter()
            .map(|d| summary["dofs"][d]["amplitude"].as_f64().unwrap())
            .collect()
    };
    for (case, m) in [8000.0_f64, 11000.0].into_iter().enumerate() {
        let (roll, pitch) = (ixx * m / m0, iyy * m / m0);
        write(
            "scaled",
            &format!("sprung_mass = {m:?}\nroll_inertia = {roll:?}\npitch_inertia = {pitch:?}"),
        );
        write(
            "kept",
            &format!("sprung_mass = {m:?}\nroll_inertia = {ixx:?}\npitch_inertia = {iyy:?}"),
        );
        let (scaled, kept) = (amplitudes("scaled"), amplitudes("kept"));
        for (k, dof) in ["xp", "theta1", "theta2"].into_iter().enumerate() {
            let swept = column(&csv, &format!("{dof}_amplitude"))[case];
            assert!(
                (swept / scaled[k] - 1.0).abs() < 1e-9,
                "{m} kg, {dof}: sweep {swept}, scaled inertias {}",
                scaled[k]
            );
        }
        // The pitch of the body the preset's inertias would give is another one.
        assert!(
            (kept[1] / scaled[1] - 1.0).abs() > 0.01,
            "{m} kg: theta1 amplitude {} with the preset's inertias, {} scaled",
            kept[1],
            scaled[1]
        );
    }
}

/// The unloaded truck over a speed bump for 0.5 s: a case that takes a moment.
const SHORT: &str = "name = \"short\"\n[vehicle]\npreset = \"light-truck-unloaded\"\n\
    [suspension]\nmodel = \"nonlinear\"\n[road]\nkind = \"speed_bump\"\nlength = 0.5\n\
    height = 0.1\nstart = 0.5\n[run]\nspeed_kmh = 20.0\nduration = 0.5\n";

/// Two `--set` axes of a million values each are 1e12 cases: refused by their count, with the
/// message of the same product of factor axes, before any value is validated (every speed
/// here is negative: validated first, the first one would be named instead).
#[test]
fn a_product_of_key_axes_past_the_limit_is_refused_before_its_values_are_validated() {
    let tmp = TempDir::new().unwrap();
    std::fs::write(tmp.path().join("short.toml"), SHORT).unwrap();
    let expected = "the axes give 1000000000000 cases, more than the 1000000 allowed";
    for axes in [
        [
            "--set",
            "run.speed_kmh=-1000000..-1:1",
            "--set",
            "vehicle.sprung_mass=1..1000000:1",
        ],
        ["--stiffness", "1..1000000:1", "--damping", "1..1000000:1"],
    ] {
        let out = sweep(
            tmp.path(),
            &[&["short.toml"][..], &axes, &["-o", "out"]].concat(),
        )
        .code(2);
        let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        assert!(stderr.contains(expected), "{axes:?}:\n{stderr}");
        assert!(!stderr.contains("speed_kmh=-"), "{axes:?}:\n{stderr}");
        assert!(!tmp.path().join("out").exists(), "{axes:?}: output written");
    }
}

/// `--shard 0/1` (a one-task array job) writes `shard-0-of-1.json` like any other shard
/// count, and `vdyn merge` of its directory gives the unsharded sweep's files.
#[test]
fn a_single_shard_writes_its_shard_file_and_merges_into_the_whole_sweep() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("short.toml"), SHORT).unwrap();
    let args = ["short.toml", "--stiffness", "0.8,1.2", "-q"];
    sweep(d, &[&args[..], &["-o", "whole"]].concat()).success();
    sweep(d, &[&args[..], &["--shard", "0/1", "-o", "one"]].concat()).success();
    let mut names: Vec<String> = std::fs::read_dir(d.join("one"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["shard-0-of-1.json"]);
    vdyn()
        .current_dir(d)
        .args(["merge", "one", "-o", "merged"])
        .assert()
        .success();
    for name in ["sweep.csv", "sweep.json"] {
        assert_eq!(
            read(&d.join("whole").join(name)),
            read(&d.join("merged").join(name)),
            "{name}"
        );
    }
    // An unsharded sweep into that directory replaces the shard file, as for any split.
    sweep(d, &[&args[..], &["-o", "one"]].concat()).success();
    assert!(!d.join("one/shard-0-of-1.json").exists());
    assert_eq!(
        read(&d.join("one/sweep.csv")),
        read(&d.join("whole/sweep.csv"))
    );
}

/// `--resume` from a sweep file whose case is past the plan (case 99 of a 10-case sweep) is
/// refused before any case runs (no history kept), naming the file and the case; the
/// directory stays as it was.
#[test]
fn resume_refuses_a_case_past_the_plan_before_any_case_runs() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("short.toml"), SHORT).unwrap();
    let args = [
        "short.toml",
        "--stiffness",
        "0.5..1.4:0.1",
        "--keep-histories",
        "-q",
        "-o",
        "s",
    ];
    sweep(d, &args).success();
    let path = d.join("s/sweep.json");
    let written = read(&path);
    let lines: Vec<&str> = written.lines().collect();
    assert_eq!(lines.len(), 12, "a head, 10 cases and the end, a line each");
    assert!(lines[10].starts_with("{\"case\":9,"), "{}", lines[10]);
    let missing = "],\"complete\":false,\"missing\":[0,1,2,3,4,5,6,7,8,9]}";
    let stray = lines[10].replacen("{\"case\":9,", "{\"case\":99,", 1);
    // One case per line, as vdyn writes it (the file is streamed and the line named)...
    let streamed = format!("{}\n{stray}\n{missing}\n", lines[0]);
    // ...and the same file in one line (read whole).
    let whole = streamed.replace('\n', "");
    for (text, line) in [(streamed, ", line 2"), (whole, "")] {
        std::fs::write(&path, &text).unwrap();
        std::fs::remove_dir_all(d.join("s/cases")).ok();
        let out = sweep(d, &[&args[..], &["--resume"]].concat()).code(2);
        let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        assert!(!d.join("s/cases").exists(), "cases ran:\n{stderr}");
        let named = format!("s/sweep.json{line}: case 99: the sweep has 10 cases");
        assert!(stderr.contains(&named), "lacks `{named}`:\n{stderr}");
        assert_eq!(read(&path), text, "the previous file changed");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}
