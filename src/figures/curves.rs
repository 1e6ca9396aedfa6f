//! Suspension curves with their least-squares linear fits and scaled versions (paper Figs. 3
//! and 8).

use super::panel;
use super::plot::{draw, Figure, Series};
use crate::curve::Element;
use crate::error::Result;
use crate::scenario::Scenario;
use std::path::{Path, PathBuf};

/// `"representative curves, "` when every element of `elements` is the preset's shipped
/// curve of its name (`builtin:<name>`, point for point), else nothing: a user's own tables or
/// linear rates are the scenario's, not the representative ones.
fn representative(elements: &[(&Element, &str)]) -> &'static str {
    let shipped = elements.iter().all(|(e, name)| match e {
        Element::Table(c) => matches!(
            crate::scenario::presets::builtin_curve(name),
            Some(Ok(b)) if b.x() == c.x() && b.y() == c.y()
        ),
        Element::Linear(_) => false,
    });
    if shipped {
        "representative curves, "
    } else {
        ""
    }
}

/// Spring and damper curves of a scenario with their least-squares linear fits and the curves
/// scaled by `factors` (paper Figs. 3 and 8).
pub fn curve_figures(s: &Scenario, factors: &[f64], dir: &Path) -> Result<Vec<PathBuf>> {
    let element_panel = |label: &str, e: &Element, unit: &str, span: f64| {
        let xs: Vec<f64> = match e {
            Element::Table(c) => c.x().to_vec(),
            Element::Linear(_) => vec![-span, 0.0, span],
        };
        let mut series = vec![Series::line(
            format!("{label} curve"),
            xs.iter().map(|&x| (x, e.force(x))).collect(),
        )];
        let k = e.equivalent_rate();
        series.push(Series::line(
            format!("linear fit {k:.0} {unit}"),
            vec![(xs[0], k * xs[0]), (xs[xs.len() - 1], k * xs[xs.len() - 1])],
        ));
        for f in factors.iter().filter(|f| (**f - 1.0).abs() > 1e-12) {
            series.push(Series::line(
                format!("x {f}"),
                xs.iter().map(|&x| (x, f * e.force(x))).collect(),
            ));
        }
        panel(&format!("{label} force (N)"), series)
    };
    let v = &s.vehicle;
    let springs = Figure {
        title: format!(
            "{}: springs ({}tension +)",
            s.name,
            representative(&[
                (&v.front.spring, "front_spring"),
                (&v.rear.spring, "rear_spring")
            ])
        ),
        x_label: "deflection (m, extension +)".into(),
        log_x: false,
        panels: vec![
            element_panel("front spring", &v.front.spring, "N/m", 0.3),
            element_panel("rear spring", &v.rear.spring, "N/m", 0.3),
        ],
    };
    let dampers = Figure {
        title: format!(
            "{}: dampers ({}tension +)",
            s.name,
            representative(&[
                (&v.front.damper, "front_damper"),
                (&v.rear.damper, "rear_damper")
            ])
        ),
        x_label: "velocity (m/s, extension +)".into(),
        log_x: false,
        panels: vec![
            element_panel("front damper", &v.front.damper, "N s/m", 1.0),
            element_panel("rear damper", &v.rear.damper, "N s/m", 1.0),
        ],
    };
    let mut out = draw(&springs, &dir.join("springs"))?;
    out.extend(draw(&dampers, &dir.join("dampers"))?);
    Ok(out)
}
