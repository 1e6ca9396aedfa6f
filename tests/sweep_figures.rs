//! The figures of a sweep's study: `sweep_metrics` (each seat's comfort, the largest dynamic
//! load coefficient, the largest suspension travel, or the `--metric` columns) beside the DOF
//! amplitudes, axes that reach zero, key axes with their units; and the trade-off chart, whose
//! Pareto-optimal cases are numbered without overlapping labels and listed in `tradeoff.csv`.

use crate::common;

use common::{shipped, vdyn};
use std::collections::HashMap;
use std::path::Path;
use tempfile::TempDir;

/// The texts of an SVG, trimmed, in document order.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let body = &t[t.find('>').unwrap() + 1..];
            body[..body.find("</text>").unwrap()].trim().to_string()
        })
        .collect()
}

/// The rows of a CSV file as maps from column name to cell.
fn rows(path: &Path) -> Vec<HashMap<String, String>> {
    common::csv_rows(path)
}

fn num(row: &HashMap<String, String>, column: &str) -> f64 {
    row[column]
        .parse()
        .unwrap_or_else(|_| panic!("{column}: `{}`", row[column]))
}

/// Run `vdyn sweep ARGS` in `dir`, quietly.
fn sweep(dir: &Path, scenario: &str, args: &[&str]) {
    vdyn()
        .current_dir(dir)
        .arg("sweep")
        .arg(shipped(scenario))
        .arg("-q")
        .args(args)
        .assert()
        .success();
}

/// The height of a PNG, px.
fn png_height(path: &Path) -> u32 {
    let file = std::fs::File::open(path).unwrap();
    png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap()
        .info()
        .height
}

/// A sweep of a scenario with a seat: by default `sweep_metrics` has a panel for the seat's
/// comfort, the largest dynamic load coefficient of the four wheels and the largest travel from
/// static (compression or extension) of the four corners, whose points are those of sweep.csv
/// reduced by hand here; every panel's y axis reaches zero.
#[test]
fn the_default_metrics_are_the_seat_the_wheels_and_the_travel() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "iso8608_class_c_loaded.toml",
        &["--stiffness", "0.8,1.0,1.2", "--plot", "-o", "sw"],
    );
    let dir = t.join("sw");
    // Title, then three panels of 340 px.
    assert_eq!(png_height(&dir.join("sweep_metrics.png")), 50 + 3 * 340);
    let svg = common::read(&dir.join("sweep_metrics.svg"));
    let tx = texts(&svg);
    for label in [
        "comfort.driver.av (m/s^2)",
        "largest dynamic load coefficient (-)",
        "largest suspension travel from static (m)",
        "stiffness factor (-)",
    ] {
        assert!(tx.iter().any(|t| t == label), "no `{label}` in {tx:?}");
    }
    // One line per panel: no legend box repeats the axis title's quantity.
    assert!(!tx.iter().any(|t| t == "comfort.driver.av"), "{tx:?}");
    // Each panel's y axis reaches zero: a `0` tick on each (the x axis runs 0.8 to 1.2).
    assert_eq!(tx.iter().filter(|t| *t == "0").count(), 3, "{tx:?}");
    let amp = texts(&common::read(&dir.join("sweep_amplitudes.svg")));
    assert_eq!(amp.iter().filter(|t| *t == "0").count(), 7, "{amp:?}");

    // The points, from sweep.csv by the definitions.
    let cases = rows(&dir.join("sweep.csv"));
    assert_eq!(cases.len(), 3);
    let wheels = 1..=4;
    let expected: Vec<[(f64, f64); 3]> = cases
        .iter()
        .map(|c| {
            let s = num(c, "stiffness");
            let dlc = wheels
                .clone()
                .map(|i| num(c, &format!("wheels.{i}.dynamic_load_coefficient")))
                .fold(f64::NEG_INFINITY, f64::max);
            let travel = wheels
                .clone()
                .flat_map(|i| {
                    [
                        num(c, &format!("travel.{i}.max_compression_m")),
                        num(c, &format!("travel.{i}.max_extension_m")),
                    ]
                })
                .fold(f64::NEG_INFINITY, f64::max);
            [(s, num(c, "comfort.driver.av")), (s, dlc), (s, travel)]
        })
        .collect();
    let results = vdyn::figures::SweepResults::read(&dir.join("sweep.json")).unwrap();
    let table = vdyn::figures::SweepTable::read_any(&dir).unwrap();
    let fig = vdyn::figures::sweep::metrics_figure(&results, &table, &[])
        .unwrap()
        .expect("a figure");
    assert_eq!(fig.panels.len(), 3);
    for (k, p) in fig.panels.iter().enumerate() {
        assert!(p.include_zero, "{}", p.y_label);
        assert_eq!(p.series.len(), 1);
        let want: Vec<(f64, f64)> = expected.iter().map(|e| e[k]).collect();
        assert_eq!(p.series[0].points, want, "{}", p.y_label);
    }
}

/// `--metric` with `*`: one line per wheel, named by the wheel, with the values of its column;
/// a second axis gives one line per value of it and wheel.
#[test]
fn a_metric_with_a_star_draws_one_line_per_wheel() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "hole_loaded.toml",
        &["--stiffness", "0.8,1.2", "--damping", "0.9,1.1", "-o", "sw"],
    );
    vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "sw", "-o", "fig"])
        .args(["--metric", "wheels.*.dynamic_load_coefficient"])
        .args(["--metric", "travel.3.rms_m"])
        .assert()
        .success();
    let tx = texts(&common::read(&t.join("fig/sweep_metrics.svg")));
    assert_eq!(png_height(&t.join("fig/sweep_metrics.png")), 50 + 2 * 340);
    for label in [
        "wheels.*.dynamic_load_coefficient (-)",
        "travel.3.rms_m (m)",
        "wheel 1 (front left), damping = 0.9",
        "wheel 2 (rear left), damping = 1.1",
        "wheel 3 (front right), damping = 0.9",
        "wheel 4 (rear right), damping = 1.1",
        "damping = 0.9",
    ] {
        assert!(tx.iter().any(|t| t == label), "no `{label}` in {tx:?}");
    }
    let dir = t.join("sw");
    let results = vdyn::figures::SweepResults::read(&dir.join("sweep.json")).unwrap();
    let table = vdyn::figures::SweepTable::read_any(&dir).unwrap();
    let fig = vdyn::figures::sweep::metrics_figure(
        &results,
        &table,
        &["wheels.*.dynamic_load_coefficient".to_string()],
    )
    .unwrap()
    .unwrap();
    let cases = rows(&dir.join("sweep.csv"));
    let series = &fig.panels[0].series;
    assert_eq!(series.len(), 8);
    for wheel in 1..=4 {
        for d in ["0.9", "1.1"] {
            let name = format!(", damping = {d}");
            let s = series
                .iter()
                .find(|s| s.name.starts_with(&format!("wheel {wheel} ")) && s.name.ends_with(&name))
                .unwrap();
            let want: Vec<(f64, f64)> = cases
                .iter()
                .filter(|c| c["damping"] == d)
                .map(|c| {
                    (
                        num(c, "stiffness"),
                        num(c, &format!("wheels.{wheel}.dynamic_load_coefficient")),
                    )
                })
                .collect();
            assert_eq!(s.points, want, "{}", s.name);
        }
    }
}

/// An unknown metric, or a column without numbers, is bad input: exit 2 naming sweep.csv and
/// the metric, listing the columns like it (with the `*`), and no figure is written.
#[test]
fn an_unknown_metric_is_exit_2_listing_what_exists() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "hole_loaded.toml",
        &["--stiffness", "0.8,1.2", "-o", "sw"],
    );
    let out = vdyn()
        .current_dir(t)
        .args([
            "plot",
            "sweep",
            "sw",
            "-o",
            "fig",
            "--metric",
            "wheels.*.dlc",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    for want in [
        "sweep.csv",
        "wheels.*.dlc",
        "wheels.*.dynamic_load_coefficient",
        "wheels.*.min_load_n",
    ] {
        assert!(err.contains(want), "no `{want}` in {err}");
    }
    assert!(!err.contains("wheels.1.min_load_n"), "{err}");
    assert!(!t.join("fig/sweep_amplitudes.svg").exists());
    assert!(!t.join("fig/sweep_metrics.svg").exists());

    let out = vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "sw", "-o", "fig", "--metric", "message"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("message") && err.contains("no number"),
        "{err}"
    );
}

/// A `--set` key's axis title carries the key's unit, as docs/scenarios.md gives it.
#[test]
fn key_axes_carry_their_units() {
    use vdyn::figures::sweep::key_unit;
    assert_eq!(key_unit("vehicle.sprung_mass"), Some("kg"));
    assert_eq!(key_unit("vehicle.front.tire_stiffness"), Some("N/m"));
    assert_eq!(key_unit("vehicle.rear.tire_damping"), Some("N s/m"));
    assert_eq!(key_unit("vehicle.rear.bump_stop.at"), Some("m"));
    assert_eq!(key_unit("road.depth"), Some("m"));
    assert_eq!(key_unit("road.n_min"), Some("cycles/m"));
    assert_eq!(key_unit("vehicle.roll_inertia"), Some("kg m^2"));
    // Named with its unit already.
    assert_eq!(key_unit("run.speed_kmh"), None);
    assert_eq!(key_unit("vehicle.middle.tire_stiffness"), None);

    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "hole_loaded.toml",
        &[
            "--set",
            "vehicle.sprung_mass=9000,9700",
            "--plot",
            "-o",
            "sw",
        ],
    );
    for f in ["sweep_amplitudes.svg", "sweep_metrics.svg"] {
        let tx = texts(&common::read(&t.join("sw").join(f)));
        assert!(
            tx.iter().any(|t| t == "vehicle.sprung_mass (kg)"),
            "{f}: {tx:?}"
        );
    }
}

/// A hand-made sweep.json without its sweep.csv draws the amplitudes only; asking it for a
/// metric is exit 2 naming the missing sweep.csv.
#[test]
fn a_metric_needs_the_sweep_table() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "hole_loaded.toml",
        &["--stiffness", "0.8,1.2", "-o", "sw"],
    );
    std::fs::remove_file(t.join("sw/sweep.csv")).unwrap();
    vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "sw"])
        .assert()
        .success();
    assert!(t.join("sw/sweep_amplitudes.svg").exists());
    assert!(!t.join("sw/sweep_metrics.svg").exists());
    let out = vdyn()
        .current_dir(t)
        .args(["plot", "sweep", "sw", "--metric", "xp_max"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("sweep.csv"), "{err}");
}

/// One text of an SVG: its content, position, font size (px), anchor and vertical offset.
struct SvgText {
    text: String,
    x: f64,
    y: f64,
    size: f64,
    anchor: String,
    dy: String,
}

fn svg_texts(svg: &str) -> Vec<SvgText> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let end = t.find('>').unwrap();
            let attrs = &t[..end];
            let attr = |name: &str| -> String {
                let key = format!(" {name}=\"");
                let start = attrs.find(&key).unwrap() + key.len();
                attrs[start..].split('"').next().unwrap().to_string()
            };
            let body = &t[end + 1..];
            SvgText {
                text: body[..body.find("</text>").unwrap()].trim().to_string(),
                x: attr("x").parse().unwrap(),
                y: attr("y").parse().unwrap(),
                size: attr("font-size").parse().unwrap(),
                anchor: attr("text-anchor"),
                dy: attr("dy"),
            }
        })
        .collect()
}

/// Left, top, right, bottom, px.
type TextBox = (f64, f64, f64, f64);

/// The box of a text drawn in DejaVu Sans (the embedded font), from its advance widths (in
/// em: digits 1303/2048, `#` 1716/2048, others at most 1) and its ascent and descent
/// (1901/2048 and 483/2048 em): left, top, right, bottom in px.
fn text_box(t: &SvgText) -> TextBox {
    let em: f64 = t
        .text
        .chars()
        .map(|c| match c {
            '0'..='9' => 1303.0 / 2048.0,
            '#' => 1716.0 / 2048.0,
            _ => 1.0,
        })
        .sum();
    let w = em * t.size;
    let left = match t.anchor.as_str() {
        "start" => t.x,
        "middle" => t.x - w / 2.0,
        "end" => t.x - w,
        a => panic!("anchor {a}"),
    };
    // `dy="0.76em"` puts the baseline 0.76 em below y.
    assert_eq!(t.dy, "0.76em", "`{}`", t.text);
    let baseline = t.y + 0.76 * t.size;
    (
        left,
        baseline - 1901.0 / 2048.0 * t.size,
        left + w,
        baseline + 483.0 / 2048.0 * t.size,
    )
}

/// A 25-case sweep whose comfort vs travel trade-off has a long Pareto front: only the
/// Pareto-optimal cases are labelled, by their case number, no two labels overlap, the table
/// beside the chart lists their factors, and tradeoff.csv holds every case with its values and
/// Pareto flag.
#[test]
fn tradeoff_numbers_the_pareto_cases_with_no_two_labels_overlapping() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    let range = "0.8,0.9,1,1.1,1.2";
    sweep(
        t,
        "iso8608_class_c_loaded.toml",
        &["--stiffness", range, "--damping", range, "-o", "sw"],
    );
    let (xc, yc) = ("comfort.driver.av", "travel.2.rms_m");
    vdyn()
        .current_dir(t)
        .args(["plot", "tradeoff", "sw", "--x", xc, "--y", yc])
        .assert()
        .success();
    let cases = rows(&t.join("sw/sweep.csv"));
    assert_eq!(cases.len(), 25);
    let p: Vec<(f64, f64)> = cases.iter().map(|c| (num(c, xc), num(c, yc))).collect();
    let optimal = common::pareto_by_definition(&p);
    assert!(optimal.len() >= 8, "a long front: {optimal:?}");
    let mut want: Vec<String> = optimal
        .iter()
        .map(|&i| format!("#{}", cases[i]["case"]))
        .collect();
    want.sort();

    let svg = common::read(&t.join("sw/tradeoff.svg"));
    let all = svg_texts(&svg);
    // The table is right of the chart: its heading's x splits the two.
    let table_x = all
        .iter()
        .find(|s| s.text.contains("swept values"))
        .expect("a table")
        .x;
    let numbered = |s: &&SvgText| {
        s.text.len() > 1
            && s.text.starts_with('#')
            && s.text[1..].bytes().all(|b| b.is_ascii_digit())
    };
    let labels: Vec<&SvgText> = all
        .iter()
        .filter(numbered)
        .filter(|s| s.x < table_x)
        .collect();
    let mut got: Vec<String> = labels.iter().map(|s| s.text.clone()).collect();
    got.sort();
    assert_eq!(got, want, "the labels are the Pareto-optimal case numbers");
    // No two label boxes overlap (nor do the table's numbers).
    let boxes: Vec<(&str, TextBox)> = all
        .iter()
        .filter(numbered)
        .map(|s| (s.text.as_str(), text_box(s)))
        .collect();
    for (i, (a, ba)) in boxes.iter().enumerate() {
        for (b, bb) in &boxes[i + 1..] {
            let apart = ba.2 <= bb.0 || bb.2 <= ba.0 || ba.3 <= bb.1 || bb.3 <= ba.1;
            assert!(apart, "`{a}` {ba:?} overlaps `{b}` {bb:?}");
        }
    }
    // The table: the factors of the Pareto-optimal cases, as many as fit, then how many more.
    let table: Vec<&str> = all
        .iter()
        .filter(|s| s.x >= table_x)
        .map(|s| s.text.as_str())
        .collect();
    let listed = optimal
        .iter()
        .filter(|&&i| {
            let f = format!("s={} d={}", cases[i]["stiffness"], cases[i]["damping"]);
            table.contains(&f.as_str())
        })
        .count();
    assert!(listed >= 8, "{table:?}");
    if listed < optimal.len() {
        let more = format!(
            "{} more, and every case: tradeoff.csv",
            optimal.len() - listed
        );
        assert!(table.contains(&more.as_str()), "{table:?}");
    }
    // No non-optimal case is in the table (more cases than the table lists in full).
    for (i, c) in cases.iter().enumerate() {
        if !optimal.contains(&i) {
            let f = format!("s={} d={}", c["stiffness"], c["damping"]);
            assert!(!table.contains(&f.as_str()), "{f}");
        }
    }

    // tradeoff.csv: every case, its factors, both measures and the flag.
    let out = rows(&t.join("sw/tradeoff.csv"));
    let header = common::read(&t.join("sw/tradeoff.csv"));
    assert_eq!(
        header.lines().next().unwrap(),
        format!("case,stiffness,damping,{xc},{yc},pareto")
    );
    assert_eq!(out.len(), 25);
    for (k, (o, c)) in out.iter().zip(&cases).enumerate() {
        assert_eq!(o["case"], c["case"]);
        for col in ["stiffness", "damping", xc, yc] {
            assert_eq!(num(o, col), num(c, col), "{col} of case {}", c["case"]);
        }
        assert_eq!(o["pareto"], optimal.contains(&k).to_string());
    }
}

/// The default y axis in tradeoff.csv is named for what it is, and a few cases are all listed
/// in the table, the Pareto-optimal ones starred, while only those are numbered on the chart.
#[test]
fn a_small_tradeoff_lists_every_case_and_numbers_the_optimal() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "iso8608_class_c_loaded.toml",
        &["--stiffness", "0.8,1.2", "--damping", "0.8,1.2", "-o", "sw"],
    );
    vdyn()
        .current_dir(t)
        .args(["plot", "tradeoff", "sw", "-o", "fig"])
        .assert()
        .success();
    let cases = rows(&t.join("sw/sweep.csv"));
    let xc = "comfort.driver.av";
    let largest = |c: &HashMap<String, String>| {
        (1..=4)
            .map(|i| num(c, &format!("wheels.{i}.dynamic_load_coefficient")))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let p: Vec<(f64, f64)> = cases.iter().map(|c| (num(c, xc), largest(c))).collect();
    let optimal = common::pareto_by_definition(&p);
    let out = rows(&t.join("fig/tradeoff.csv"));
    assert_eq!(out.len(), 4);
    for (k, (o, c)) in out.iter().zip(&cases).enumerate() {
        assert_eq!(num(o, "largest_dynamic_load_coefficient"), largest(c));
        assert_eq!(o["pareto"], optimal.contains(&k).to_string());
    }
    let all = svg_texts(&common::read(&t.join("fig/tradeoff.svg")));
    let table_x = all
        .iter()
        .find(|s| s.text.contains("swept values"))
        .unwrap()
        .x;
    for (k, c) in cases.iter().enumerate() {
        let n = format!("#{}", c["case"]);
        let on_chart = all.iter().any(|s| s.x < table_x && s.text == n);
        assert_eq!(on_chart, optimal.contains(&k), "{n}");
        let in_table = if optimal.contains(&k) {
            format!("{n}*")
        } else {
            n.clone()
        };
        assert!(
            all.iter().any(|s| s.x >= table_x && s.text == in_table),
            "{in_table}"
        );
    }

    // A new sweep in the directory removes the trade-off drawn from the old one, table too.
    vdyn()
        .current_dir(t)
        .args(["plot", "tradeoff", "sw"])
        .assert()
        .success();
    assert!(t.join("sw/tradeoff.csv").is_file());
    sweep(
        t,
        "iso8608_class_c_loaded.toml",
        &["--stiffness", "0.9,1.1", "-o", "sw"],
    );
    for f in ["tradeoff.csv", "tradeoff.svg", "tradeoff.png"] {
        assert!(!t.join("sw").join(f).exists(), "{f}");
    }
}

/// `vdyn sweep --plot --metric`: the sweep draws the named columns; `--metric` without
/// `--plot` is a usage error.
#[test]
fn sweep_plot_takes_metrics_too() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "hole_loaded.toml",
        &[
            "--stiffness",
            "0.8,1.2",
            "--plot",
            "--metric",
            "travel.*.rms_m",
            "-o",
            "sw",
        ],
    );
    let tx = texts(&common::read(&t.join("sw/sweep_metrics.svg")));
    assert!(tx.iter().any(|t| t == "travel.*.rms_m (m)"), "{tx:?}");
    for w in ["front left", "rear left", "front right", "rear right"] {
        assert!(
            tx.iter().any(|t| t.ends_with(&format!("({w})"))),
            "{w}: {tx:?}"
        );
    }
    vdyn()
        .current_dir(t)
        .arg("sweep")
        .arg(shipped("hole_loaded.toml"))
        .args(["-q", "--stiffness", "1", "--metric", "xp_max", "-o", "sw2"])
        .assert()
        .code(2);
    assert!(!t.join("sw2/sweep.csv").exists());
}

/// A sweep's figures do not call its curves "representative": the sweep file does not say
/// whether the base scenario used the preset's shipped tables (a linear model has none).
#[test]
fn sweep_titles_make_no_claim_about_the_curves() {
    let tmp = TempDir::new().unwrap();
    let t = tmp.path();
    sweep(
        t,
        "cobblestone_loaded_linear.toml",
        &[
            "--stiffness",
            "0.8,1.2",
            "--damping",
            "0.9,1.1",
            "--plot",
            "-o",
            "sw",
        ],
    );
    for f in [
        "sweep_amplitudes.svg",
        "sweep_heatmap.svg",
        "sweep_metrics.svg",
    ] {
        let path = t.join("sw").join(f);
        if !path.exists() {
            assert_ne!(f, "sweep_amplitudes.svg", "no amplitude figure");
            continue;
        }
        let svg = common::read(&path);
        assert!(!svg.contains("representative"), "{f}");
        assert!(svg.contains("cobblestone_loaded_linear: "), "{f}");
    }
}
