//! The scenario format as documented: the defaults in docs/scenarios.md are the code's, `vdyn
//! check` speaks in the format's own words, presets merge key by key.

use crate::common;

use common::{root, shipped, vdyn};
use std::path::Path;
use tempfile::TempDir;
use vdyn::model::{Kinematics, Side};
use vdyn::scenario::{defaults, Initial, SuspensionModel};
use vdyn::Scenario;

// ---- docs/scenarios.md states every default with the code's value ----

/// The markdown tables of section `heading` (a `## ` line), each as rows of trimmed cells, the
/// header row first.
fn tables(doc: &str, heading: &str) -> Vec<Vec<Vec<String>>> {
    let mut lines = doc.lines().skip_while(|l| l.trim() != heading);
    assert!(
        lines.next().is_some(),
        "docs/scenarios.md has no `{heading}`"
    );
    let mut out: Vec<Vec<Vec<String>>> = Vec::new();
    let mut in_table = false;
    for line in lines.take_while(|l| !l.starts_with("## ")) {
        if !line.starts_with('|') {
            in_table = false;
            continue;
        }
        let cells: Vec<String> = line
            .trim()
            .trim_matches('|')
            .split('|')
            .map(|c| c.trim().to_string())
            .collect();
        if cells.iter().all(|c| c.chars().all(|ch| ch == '-')) {
            continue; // the separator row
        }
        if !in_table {
            out.push(Vec::new());
            in_table = true;
        }
        out.last_mut().unwrap().push(cells);
    }
    out
}

/// The cell in column `column` of the row for `` `key` `` in the `n`-th table of `heading`.
fn cell(doc: &str, heading: &str, n: usize, key: &str, column: &str) -> String {
    let ts = tables(doc, heading);
    let t = &ts[n];
    let col = t[0]
        .iter()
        .position(|h| h == column)
        .unwrap_or_else(|| panic!("`{heading}` table {n} has no column `{column}`"));
    let row = t[1..]
        .iter()
        .find(|r| r[0] == format!("`{key}`"))
        .unwrap_or_else(|| panic!("`{heading}` table {n} has no row `{key}`"));
    row[col].clone()
}

fn number(s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|_| panic!("`{s}` is not a number"))
}

/// The value in parentheses after `` `key` `` in a cell like "`gap` (0.01), `depth` (0.01)".
fn parenthesised(cell: &str, key: &str) -> String {
    let start = cell
        .find(&format!("`{key}` ("))
        .unwrap_or_else(|| panic!("no default for `{key}` in `{cell}`"))
        + key.len()
        + 4;
    let len = cell[start..].find(')').unwrap();
    cell[start..start + len].to_string()
}

/// `unbounded` for infinity, else a number.
fn extent(s: &str) -> f64 {
    if s == "unbounded" {
        f64::INFINITY
    } else {
        number(s)
    }
}

#[test]
fn docs_state_every_default_of_the_code() {
    let doc = std::fs::read_to_string(root().join("docs/scenarios.md")).unwrap();
    let doc = doc.as_str();
    let vehicle = "## `[vehicle]`";
    assert_eq!(
        number(&cell(doc, vehicle, 0, "gravity", "default")),
        defaults::GRAVITY
    );
    let tire = cell(doc, vehicle, 1, "tire_damping", "default");
    let tire = tire.strip_prefix("preset, else ").unwrap();
    assert_eq!(number(tire), defaults::TIRE_DAMPING);

    let susp = "## `[suspension]`";
    assert_eq!(
        cell(doc, susp, 0, "model", "default"),
        format!("`{}`", defaults::SUSPENSION_MODEL)
    );
    assert_eq!(
        cell(doc, susp, 0, "kinematics", "default"),
        format!("`{}`", defaults::KINEMATICS)
    );
    assert_eq!(
        number(&cell(doc, susp, 0, "stiffness_factor", "default")),
        defaults::STIFFNESS_FACTOR
    );
    assert_eq!(
        number(&cell(doc, susp, 0, "damping_factor", "default")),
        defaults::DAMPING_FACTOR
    );
    assert_eq!(
        cell(doc, susp, 0, "stiffness_scaling", "default"),
        format!("`{}`", defaults::STIFFNESS_SCALING)
    );
    assert_eq!(
        cell(doc, susp, 0, "linear_fit", "default"),
        format!("`{}`", defaults::LINEAR_FIT)
    );

    let road = "## `[road]`";
    assert_eq!(
        cell(doc, road, 0, "kind", "default"),
        format!("`{}`", defaults::ROAD_KIND.name())
    );
    assert_eq!(
        number(&cell(doc, road, 0, "start", "default")),
        defaults::ROAD_START
    );
    assert_eq!(
        cell(doc, road, 0, "side", "default"),
        format!("`{}`", defaults::ROAD_SIDE)
    );
    // "0 (cobblestone: stone_width / 2)"
    let offset = cell(doc, road, 0, "right_offset", "default");
    let (plain, cobble) = offset.split_once(" (cobblestone: stone_width / ").unwrap();
    assert_eq!(number(plain), defaults::RIGHT_OFFSET);
    assert_eq!(
        1.0 / number(cobble.trim_end_matches(')')),
        defaults::COBBLESTONE_RIGHT_OFFSET_PER_STONE_WIDTH
    );
    let cobble = cell(doc, road, 1, "cobblestone", "keys");
    for (key, value) in [
        ("stone_width", defaults::COBBLESTONE_STONE_WIDTH),
        ("gap", defaults::COBBLESTONE_GAP),
        ("depth", defaults::COBBLESTONE_DEPTH),
        ("length", defaults::COBBLESTONE_LENGTH),
    ] {
        assert_eq!(
            extent(&parenthesised(&cobble, key)),
            value,
            "cobblestone {key}"
        );
    }
    let sine = cell(doc, road, 1, "sine", "keys");
    assert_eq!(
        extent(&parenthesised(&sine, "cycles")),
        defaults::SINE_CYCLES
    );

    let tire = "## `[tire]`";
    assert_eq!(
        cell(doc, tire, 0, "contact", "default"),
        format!("`{}`", defaults::TIRE_CONTACT)
    );
    assert_eq!(
        cell(doc, tire, 0, "enveloping", "default"),
        format!("`{}`", defaults::TIRE_ENVELOPING)
    );
    assert_eq!(
        cell(doc, "## `[spectral]`", 0, "linearisation", "default"),
        format!("`{}`", defaults::SPECTRAL_LINEARISATION)
    );

    let run = "## `[run]`";
    assert_eq!(
        number(&cell(doc, run, 0, "step", "default")),
        defaults::RUN_STEP
    );
    assert_eq!(
        number(&cell(doc, run, 0, "output_step", "default")),
        defaults::RUN_OUTPUT_STEP
    );
    assert_eq!(
        cell(doc, run, 0, "history_format", "default"),
        format!("`{}`", defaults::HISTORY_FORMAT.name())
    );
    assert_eq!(
        cell(doc, run, 0, "integrator", "default"),
        format!("`{}`", defaults::RUN_INTEGRATOR.name())
    );
    for (key, value) in [
        ("rtol", defaults::RUN_RTOL),
        ("atol", defaults::RUN_ATOL),
        ("max_step", defaults::RUN_MAX_STEP),
    ] {
        assert_eq!(number(&cell(doc, run, 0, key, "default")), value, "{key}");
    }
    let initial = match defaults::RUN_INITIAL {
        Initial::Static => "`static`",
        Initial::Zero => "`zero`",
        Initial::Displacements(_) => "a vector",
    };
    assert_eq!(cell(doc, run, 0, "initial", "default"), initial);

    // `point` is written from the front axle, its default is the centre of mass: x = y = 0 in
    // the centre-of-mass frame.
    let point = cell(doc, "## `[comfort]`", 0, "point", "default");
    assert_eq!(point, "the centre of mass");
    assert_eq!(defaults::COMFORT_POINT, [0.0, 0.0]);
}

/// The defaults take effect: a scenario that sets nothing optional gets them.
#[test]
fn an_empty_scenario_gets_the_documented_defaults() {
    let s = common::scenario(
        "[vehicle]\npreset = \"light-truck-unloaded\"\n\
         [road]\nkind = \"cobblestone\"\n\
         [run]\nspeed_kmh = 30.0\nduration = 1.0\n",
    );
    assert_eq!(s.vehicle.gravity, 9.81);
    assert_eq!(s.suspension.model, SuspensionModel::Nonlinear);
    assert_eq!(s.suspension.kinematics, Kinematics::SmallAngle);
    assert_eq!(s.suspension.factors, vdyn::scenario::Factors::ONE);
    assert_eq!(
        s.suspension.stiffness_scaling,
        vdyn::scenario::StiffnessScaling::FreeLength
    );
    assert_eq!(s.suspension.linear_fit, vdyn::scenario::LinearFit::Table);
    assert_eq!(
        s.road.feature,
        vdyn::model::Feature::Cobblestone {
            stone_width: 0.1,
            gap: 0.01,
            depth: 0.01,
            length: f64::INFINITY
        }
    );
    assert_eq!(
        (s.road.start, s.road.side, s.road.right_offset),
        (2.0, Side::Both, 0.05)
    );
    assert_eq!((s.run.step, s.run.output_step), (1e-4, 1e-3));
    assert_eq!(s.run.initial, Initial::Static);
    assert_eq!(s.comfort_point, [0.0, 0.0]);
    assert_eq!(s.name, "test");
}

// ---- presets: the user's keys overlay the preset's, one by one ----

#[test]
fn a_preset_key_is_overridden_alone() {
    let s = common::scenario(
        "[vehicle]\npreset = \"light-truck-loaded\"\nsprung_mass = 9000.0\n\
         front.tire_damping = 0.0\n\
         [run]\nspeed_kmh = 30.0\nduration = 1.0\n",
    );
    let v = &s.vehicle;
    assert_eq!(v.sprung_mass, 9000.0);
    assert_eq!((v.cg_to_front, v.cg_to_rear), (2.613, 1.287)); // paper Section 3, loaded
    assert_eq!(v.front.tire_damping, 0.0);
    assert_eq!(v.front.unsprung_mass, 30.0);
    assert_eq!(v.front.tire_stiffness, 1.0e6);
    assert_eq!(v.rear.tire_damping, 1000.0);
    assert!(matches!(v.front.spring, vdyn::Element::Table(_)));
}

fn error_of(toml: &str) -> String {
    let dir = root().join("scenarios");
    Scenario::from_toml(toml, &dir.join("t.toml"), &dir)
        .unwrap_err()
        .to_string()
}

#[test]
fn errors_in_keys_over_a_preset_name_the_key_path() {
    let e = error_of(
        "[vehicle]\npreset = \"light-truck-loaded\"\n[vehicle.front]\nunsprung_mass = -3.0\n\
         [run]\nspeed_kmh = 30.0\nduration = 1.0\n",
    );
    assert!(
        e.contains("`vehicle.front.unsprung_mass`: is -3, expected a positive value in kg"),
        "{e}"
    );
    let e = error_of(
        "[vehicle]\npreset = \"light-truck-loaded\"\nfront.sprung = 3\n\
         [run]\nspeed_kmh = 30.0\nduration = 1.0\n",
    );
    assert!(e.contains("in `vehicle.front.sprung`"), "{e}");
    assert!(e.contains("line 3, column 7"), "{e}");
    let e = error_of(
        "[vehicle]\npreset = \"light-truck-loaded\"\nrear.damper = true\n\
         [run]\nspeed_kmh = 30.0\nduration = 1.0\n",
    );
    assert!(e.contains("in `vehicle.rear.damper`"), "{e}");
}

// ---- road kinds ----

#[test]
fn a_key_of_another_road_kind_is_named_with_the_kinds_keys() {
    let run =
        "[vehicle]\npreset = \"light-truck-loaded\"\n[run]\nspeed_kmh = 30.0\nduration = 1.0\n";
    for (road, key, kind, keys) in [
        (
            "kind = \"hole\"\nlength = 1.0\ndepth = 0.1\nheight = 0.2",
            "height",
            "hole",
            "length, depth",
        ),
        ("gap = 0.1", "gap", "flat", "none"),
        (
            "kind = \"cobblestone\"\nwavelength = 2.0",
            "wavelength",
            "cobblestone",
            "stone_width, gap, depth, length",
        ),
        (
            "kind = \"sine\"\namplitude = 0.1\nwavelength = 1.0\nfile = \"p.csv\"",
            "file",
            "sine",
            "amplitude, wavelength, cycles",
        ),
        (
            "kind = \"profile\"\nfile = \"p.csv\"\nlength = 1.0",
            "length",
            "profile",
            "file",
        ),
        (
            "kind = \"speed_bump\"\nlength = 1.0\nheight = 0.1\ndepth = 0.1",
            "depth",
            "speed_bump",
            "length, height",
        ),
    ] {
        let e = error_of(&format!("{run}[road]\n{road}\n"));
        let want = format!("`road.{key}`: is not a key of road kind `{kind}` (its keys: {keys})");
        assert!(e.ends_with(&want), "{e}\nwanted: {want}");
    }
}

// ---- `vdyn check` speaks the format's words ----

const DEBUG_SPELLINGS: [&str; 7] = [
    "Profile {",
    "Curve {",
    "Nonlinear",
    "SmallAngle",
    "Hole {",
    "Right",
    "Some(",
];

fn check(path: &Path) -> String {
    let out = vdyn().arg("check").arg(path).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn line_starting<'a>(text: &'a str, prefix: &str) -> &'a str {
    text.lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line `{prefix}...` in\n{text}"))
}

#[test]
fn check_on_the_shipped_scenarios_prints_toml_spellings() {
    // (file, model, road line, placement line), from the scenario files.
    let cases = [
        (
            "hole_loaded",
            "nonlinear",
            "road: hole 1 m x 0.15 m",
            "  start 2 m, side right, right_offset 0 m",
        ),
        (
            "speed_bump_loaded",
            "nonlinear",
            "road: speed_bump 1.5 m x 0.2 m",
            "  start 2 m, side both, right_offset 0 m",
        ),
        (
            "speed_bump_unloaded",
            "nonlinear",
            "road: speed_bump 1.5 m x 0.2 m",
            "  start 2 m, side both, right_offset 0 m",
        ),
        (
            "cobblestone_loaded_linear",
            "linear",
            "road: cobblestone stone_width 0.1 m, gap 0.01 m, depth 0.01 m, length unbounded",
            "  start 2 m, side both, right_offset 0.05 m",
        ),
        (
            "cobblestone_loaded_nonlinear",
            "nonlinear",
            "road: cobblestone stone_width 0.1 m, gap 0.01 m, depth 0.01 m, length unbounded",
            "  start 2 m, side both, right_offset 0.05 m",
        ),
    ];
    for (name, model, road, placement) in cases {
        let out = check(&shipped(&format!("{name}.toml")));
        for bad in DEBUG_SPELLINGS {
            assert!(!out.contains(bad), "{name}: `{bad}` in\n{out}");
        }
        assert_eq!(line_starting(&out, "road:"), road, "{name}");
        let i = out.lines().position(|l| l.starts_with("road:")).unwrap();
        assert_eq!(out.lines().nth(i + 1), Some(placement), "{name}");
        assert!(
            line_starting(&out, "suspension:")
                .starts_with(&format!("suspension: {model}, small-angle kinematics, ")),
            "{name}: {out}"
        );
    }
}

#[test]
fn modes_names_the_suspension_model_as_written() {
    let out = vdyn()
        .arg("modes")
        .arg(shipped("cobblestone_loaded_linear.toml"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let out = String::from_utf8(out.stdout).unwrap();
    assert!(
        out.lines().next().unwrap().ends_with("(linear suspension)"),
        "{out}"
    );
}

#[test]
fn check_summarises_a_long_profile_in_one_short_line() {
    let tmp = TempDir::new().unwrap();
    // 100 000 points 1 cm apart; left a ramp from -0.02 m up to 0.079999 m, right constant.
    let n = 100_000;
    let mut csv = String::from("distance_m,left_m,right_m\n");
    for i in 0..n {
        csv += &format!(
            "{},{},{}\n",
            i as f64 / 100.0,
            (i as f64 - 20_000.0) / 1e6,
            0.005
        );
    }
    std::fs::write(tmp.path().join("road.csv"), csv).unwrap();
    let toml = "[vehicle]\npreset = \"light-truck-loaded\"\n\
                [suspension]\nkinematics = \"exact\"\n\
                [road]\nkind = \"profile\"\nfile = \"road.csv\"\nside = \"left\"\n\
                [run]\nspeed_kmh = 30.0\nduration = 0.01\n";
    let scenario = tmp.path().join("p.toml");
    std::fs::write(&scenario, toml).unwrap();
    let out = check(&scenario);
    assert!(out.len() < 4096, "{} bytes:\n{out}", out.len());
    for bad in DEBUG_SPELLINGS {
        assert!(!out.contains(bad), "`{bad}` in\n{out}");
    }
    let file = tmp.path().join("road.csv");
    assert_eq!(
        line_starting(&out, "road:"),
        format!(
            "road: profile {}: 100000 points, distance [0, 999.99] m, \
             elevation left [-0.02, 0.079999] m, right [0.005, 0.005] m",
            file.display()
        )
    );
    assert!(
        out.contains("  start 2 m, side left, right_offset 0 m\n"),
        "{out}"
    );
    assert!(out.contains(", exact kinematics, "), "{out}");
}

/// docs/outputs.md names every history column group and every road-holding and travel key.
#[test]
fn outputs_doc_lists_every_column_and_metric() {
    let doc = common::read(&common::root().join("docs/outputs.md"));
    for g in vdyn::output::columns::GROUPS {
        let first = g.names[0];
        let stem = first.trim_end_matches(char::is_numeric);
        let listed = doc.contains(&format!("`{first}`"))
            || doc.contains(&format!("`{first} "))
            || doc.contains(&format!("`{stem}1..4`"));
        assert!(
            listed,
            "docs/outputs.md does not list the history column `{first}`"
        );
    }
    for m in vdyn::metrics::WHEEL_METRICS.iter().map(|m| m.name) {
        assert!(
            doc.contains(&format!("`{m}`")),
            "wheels key `{m}` undocumented"
        );
    }
    for m in vdyn::metrics::TRAVEL_METRICS.iter().map(|m| m.name) {
        assert!(
            doc.contains(&format!("`{m}`")),
            "travel key `{m}` undocumented"
        );
    }
}

/// `vdyn check` gives each seat point's place from the centre of mass: the shipped loaded and
/// unloaded scenarios name one driver's seat (0.613 m behind the front axle, 0.45 m left, 0.8 m
/// above the centre of mass), which is x = a1 - 0.613 ahead of the centre of mass, with
/// a1 = 2.613 m loaded and 1.218 m unloaded (paper Section 3).
#[test]
fn check_prints_each_seat_point_from_the_centre_of_mass() {
    for (name, a1) in [
        ("iso8608_class_c_loaded", 2.613),
        ("iso8608_class_c_unloaded", 1.218),
    ] {
        let out = check(&shipped(&format!("{name}.toml")));
        line_starting(
            &out,
            "comfort points (m; from the centre of mass: x forward, y left, z up)",
        );
        let line = line_starting(&out, "  driver: ");
        let value = |key: &str| -> f64 {
            let at = line
                .find(&format!(" {key} = "))
                .or_else(|| line.find(&format!("({key} = ")))
                .unwrap_or_else(|| panic!("no `{key}` in {line}"));
            let rest = &line[at + key.len() + 4..];
            rest.split([',', ' ', ')']).next().unwrap().parse().unwrap()
        };
        assert!((value("x") - (a1 - 0.613)).abs() < 1e-12, "{name}: {line}");
        assert_eq!((value("y"), value("z")), (0.45, 0.8), "{name}: {line}");
        assert_eq!(value("behind_front_axle"), 0.613, "{name}: {line}");
        assert_eq!(
            (value("left_of_centre"), value("above_cg")),
            (0.45, 0.8),
            "{name}: {line}"
        );
    }
}

/// `point = [a, b]` is `[behind_front_axle, left_of_centre]`: on the loaded truck (a1 = 2.613 m,
/// paper Section 3) the point 0.613 m behind the front axle is 2.0 m ahead of the centre of mass,
/// on the unloaded one (a1 = 1.218 m) 0.605 m; at the height of the centre of mass.
#[test]
fn the_point_shorthand_is_measured_from_the_front_axle() {
    for (preset, a1) in [
        ("light-truck-loaded", 2.613),
        ("light-truck-unloaded", 1.218),
    ] {
        let s = common::scenario(&format!(
            "[vehicle]\npreset = \"{preset}\"\n[run]\nspeed_kmh = 30.0\nduration = 1.0\n\
             [comfort]\npoint = [0.613, -0.3]\n"
        ));
        let x = a1 - 0.613;
        assert!(
            (s.comfort_point[0] - x).abs() < 1e-12,
            "{preset}: {:?}",
            s.comfort_point
        );
        assert_eq!(s.comfort_point[1], -0.3, "{preset}");
        let p = &s.comfort_points[0];
        assert_eq!(p.name, "point");
        assert!(
            (p.x - x).abs() < 1e-12 && p.y == -0.3 && p.z == 0.0,
            "{preset}: {p:?}"
        );
    }
}

/// `vdyn check` says when a preset's inertias were scaled to an overridden sprung mass, and
/// prints the scaled values: 6240 and 20432 kg m^2 (paper Section 3) times 8000 / 9700.
#[test]
fn check_says_when_the_presets_inertias_follow_the_sprung_mass() {
    let tmp = TempDir::new().unwrap();
    let path = tmp.path().join("heavy.toml");
    std::fs::write(
        &path,
        "[vehicle]\npreset = \"light-truck-loaded\"\nsprung_mass = 8000.0\n\
         [run]\nspeed_kmh = 30.0\nduration = 1.0\n",
    )
    .unwrap();
    let out = check(&path);
    let number = |prefix: &str| -> f64 {
        let line = line_starting(&out, prefix);
        line[prefix.len()..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    // Printed with six significant digits: within half a unit of the sixth.
    let ratio = 8000.0 / 9700.0;
    assert!(
        (number("  roll_inertia") / (6240.0 * ratio) - 1.0).abs() < 5e-6,
        "{out}"
    );
    assert!(
        (number("  pitch_inertia") / (20432.0 * ratio) - 1.0).abs() < 5e-6,
        "{out}"
    );
    let note = line_starting(&out, "  (scaled with sprung_mass");
    for part in [
        "roll_inertia 6240",
        "pitch_inertia 20432",
        "8000 / 9700",
        "radii of gyration kept",
    ] {
        assert!(note.contains(part), "`{part}` not in {note}");
    }
    // A shipped scenario keeps its preset's mass: no note.
    let out = check(&shipped("hole_loaded.toml"));
    assert!(!out.contains("scaled with sprung_mass"), "{out}");
}
