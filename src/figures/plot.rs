//! Chart drawing: line charts written as PNG and SVG with an embedded font (no system fonts).
//!
//! One figure is a column of panels sharing an x axis; each panel has its own y axis and
//! series. Every figure has a title, axis labels with units and a legend.

use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};
use std::sync::Once;

/// Pixel size of the PNG figures (the SVGs use the same units).
pub const WIDTH: u32 = 1200;
/// Height of one panel, px.
pub const PANEL_HEIGHT: u32 = 340;
const TITLE_HEIGHT: u32 = 50;
/// Radius of a marker, px.
const MARKER_RADIUS: i32 = 5;
/// Dash length and gap of a reference line, px.
const DASH: (u32, u32) = (10, 6);

/// How a series is drawn.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum Style {
    /// A solid line through the points.
    #[default]
    Line,
    /// A thin dashed line: a reference level (a static value, a stop), not data.
    Reference,
    /// A marker at every point, with `labels[k]` written beside point k when it is not empty
    /// (missing labels count as empty).
    Markers { labels: Vec<String> },
}

/// One line, or set of markers, of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// How the points are drawn.
    pub style: Style,
}

impl Series {
    /// A solid line.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points,
            style: Style::Line,
        }
    }

    /// A dashed horizontal line at `y` from `x0` to `x1`: a reference level.
    pub fn level(name: impl Into<String>, y: f64, x0: f64, x1: f64) -> Series {
        Series {
            name: name.into(),
            points: vec![(x0, y), (x1, y)],
            style: Style::Reference,
        }
    }

    /// Markers, labelled by `labels` (see [`Style::Markers`]).
    pub fn markers(
        name: impl Into<String>,
        points: Vec<(f64, f64)>,
        labels: Vec<String>,
    ) -> Series {
        Series {
            name: name.into(),
            points,
            style: Style::Markers { labels },
        }
    }
}

/// One panel of a figure.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Y axis label, with its unit.
    pub y_label: String,
    /// Lines.
    pub series: Vec<Series>,
    /// Logarithmic y axis.
    pub log_y: bool,
}

/// A figure: panels stacked vertically over a shared x axis.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title (names the scenario).
    pub title: String,
    /// X axis label, with its unit.
    pub x_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
}

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        // The embedded DejaVu Sans is a valid font; an error here would be a build defect,
        // and text would then be missing rather than the program failing.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The largest magnitude a linear axis reaches: values beyond are clamped to it, so that the
/// span of an axis and its padding stay finite (the tick search of the plotting library never
/// ends on an infinite span).
const AXIS_LIMIT: f64 = 1e300;
/// The largest value of a logarithmic axis and the inverse of its smallest: the ratio of its
/// ends (what the tick search divides by) stays finite, padding included.
const LOG_AXIS_LIMIT: f64 = 1e150;

/// `v` clamped to what an axis reaches (see [`AXIS_LIMIT`], [`LOG_AXIS_LIMIT`]), so that a
/// point is never so far outside its chart that its pixel position overflows.
fn drawable(v: f64, log: bool) -> f64 {
    if log {
        v.clamp(1.0 / LOG_AXIS_LIMIT, LOG_AXIS_LIMIT)
    } else {
        v.clamp(-AXIS_LIMIT, AXIS_LIMIT)
    }
}

/// The padded range of an axis through `values` (finite ones, positive ones on a logarithmic
/// axis), clamped to [`AXIS_LIMIT`] or [`LOG_AXIS_LIMIT`].
fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .map(|v| drawable(v, log))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return if log { (0.1, 10.0) } else { (-1.0, 1.0) };
    }
    if log {
        let (lo, hi) = if hi <= lo {
            (lo / 2.0, hi * 2.0)
        } else {
            (lo, hi)
        };
        return (lo / 1.2, hi * 1.2);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else {
        0.05 * lo.abs().max(1e-9)
    };
    (lo - pad, hi + pad)
}

/// A readable tick label of an axis spanning `span`: plain decimals for ordinary magnitudes,
/// otherwise scientific; a tick that rounding put a hair off zero (relative 1e-9 of the span)
/// is 0.
fn tick(v: f64, span: f64) -> String {
    let a = v.abs();
    if a == 0.0 || a < 1e-9 * span.abs() {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.2e}")
    }
}

/// Where `v` lies between `lo` and `hi`, 0 to 1 (on a logarithmic scale with `log`).
fn fraction(v: f64, lo: f64, hi: f64, log: bool) -> f64 {
    let (v, lo, hi) = if log {
        (v.ln(), lo.ln(), hi.ln())
    } else {
        (v, lo, hi)
    };
    if hi > lo {
        (v - lo) / (hi - lo)
    } else {
        0.5
    }
}

/// Draw a figure to `<stem>.png` and `<stem>.svg`; returns both paths. Each file is drawn in
/// memory and written atomically: a failure leaves no truncated figure.
pub fn draw(fig: &Figure, stem: &Path) -> Result<Vec<PathBuf>> {
    register_font();
    let height = TITLE_HEIGHT + PANEL_HEIGHT * fig.panels.len().max(1) as u32;
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let fail = |path: &Path, message: String| Error::Figure {
        path: path.to_path_buf(),
        message,
    };
    let mut rgb = vec![0u8; WIDTH as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH, height)).into_drawing_area();
        render(fig, &root).map_err(|e| fail(&png, e))?;
        root.present().map_err(|e| fail(&png, e.to_string()))?;
    }
    let png_bytes = encode_png(&rgb, WIDTH, height).map_err(|e| fail(&png, e.to_string()))?;
    let mut svg_text = String::new();
    {
        let root = SVGBackend::with_string(&mut svg_text, (WIDTH, height)).into_drawing_area();
        render(fig, &root).map_err(|e| fail(&svg, e))?;
        root.present().map_err(|e| fail(&svg, e.to_string()))?;
    }
    crate::output::write_atomic(&png, &png_bytes)?;
    crate::output::write_atomic(&svg, svg_text.as_bytes())?;
    Ok(vec![png, svg])
}

/// An 8-bit RGB image as PNG bytes.
fn encode_png(
    rgb: &[u8],
    width: u32,
    height: u32,
) -> std::result::Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgb)?;
    }
    Ok(out)
}

fn render<DB: DrawingBackend>(
    fig: &Figure,
    root: &DrawingArea<DB, Shift>,
) -> std::result::Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let root = root
        .titled(&fig.title, ("sans-serif", 26).into_font())
        .map_err(e)?;
    let areas = root.split_evenly((fig.panels.len().max(1), 1));
    let (x0, x1) = range(
        fig.panels
            .iter()
            .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0))),
        fig.log_x,
    );
    for (area, panel) in areas.iter().zip(&fig.panels) {
        let (y0, y1) = range(
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|q| q.1)),
            panel.log_y,
        );
        macro_rules! chart {
            ($xr:expr, $yr:expr) => {{
                let mut chart = ChartBuilder::on(area)
                    .margin(12)
                    .x_label_area_size(46)
                    .y_label_area_size(96)
                    .build_cartesian_2d($xr, $yr)
                    .map_err(e)?;
                chart
                    .configure_mesh()
                    .x_desc(fig.x_label.as_str())
                    .y_desc(panel.y_label.as_str())
                    .label_style(("sans-serif", 16))
                    .axis_desc_style(("sans-serif", 18))
                    .y_label_formatter(&|v| tick(*v, y1 - y0))
                    .x_label_formatter(&|v| tick(*v, x1 - x0))
                    .draw()
                    .map_err(e)?;
                for (k, s) in panel.series.iter().enumerate() {
                    let colour = COLOURS[k % COLOURS.len()];
                    let pts = s
                        .points
                        .iter()
                        .copied()
                        .filter(|(x, y)| {
                            x.is_finite()
                                && y.is_finite()
                                && (!panel.log_y || *y > 0.0)
                                && (!fig.log_x || *x > 0.0)
                        })
                        .map(|(x, y)| (drawable(x, fig.log_x), drawable(y, panel.log_y)));
                    match &s.style {
                        Style::Line => {
                            chart
                                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                                .map_err(e)?
                                .label(s.name.as_str())
                                .legend(move |(x, y)| {
                                    PathElement::new(
                                        vec![(x, y), (x + 24, y)],
                                        colour.stroke_width(3),
                                    )
                                });
                        }
                        Style::Reference => {
                            let pts: Vec<_> = pts.collect();
                            chart
                                .draw_series(DashedLineSeries::new(
                                    pts,
                                    DASH.0,
                                    DASH.1,
                                    colour.stroke_width(1),
                                ))
                                .map_err(e)?
                                .label(s.name.as_str())
                                .legend(move |(x, y)| {
                                    EmptyElement::at((x, y))
                                        + PathElement::new(
                                            vec![(0, 0), (10, 0)],
                                            colour.stroke_width(1),
                                        )
                                        + PathElement::new(
                                            vec![(14, 0), (24, 0)],
                                            colour.stroke_width(1),
                                        )
                                });
                        }
                        Style::Markers { labels } => {
                            let label_of = |k: usize| labels.get(k).cloned().unwrap_or_default();
                            let marks = s
                                .points
                                .iter()
                                .copied()
                                .enumerate()
                                .filter(|(_, (x, y))| {
                                    x.is_finite()
                                        && y.is_finite()
                                        && (!panel.log_y || *y > 0.0)
                                        && (!fig.log_x || *x > 0.0)
                                })
                                .map(|(k, (x, y))| {
                                    let p = (drawable(x, fig.log_x), drawable(y, panel.log_y));
                                    // Labels go up and right of their marker, or up and
                                    // left in the right quarter, where they would leave
                                    // the chart.
                                    let right = fraction(p.0, x0, x1, fig.log_x) > 0.75;
                                    let (dx, h) = if right {
                                        (-MARKER_RADIUS - 3, HPos::Right)
                                    } else {
                                        (MARKER_RADIUS + 3, HPos::Left)
                                    };
                                    let style = TextStyle::from(("sans-serif", 15).into_font())
                                        .pos(Pos::new(h, VPos::Bottom));
                                    EmptyElement::at(p)
                                        + Circle::new((0, 0), MARKER_RADIUS, colour.filled())
                                        + Text::new(label_of(k), (dx, -MARKER_RADIUS - 2), style)
                                });
                            chart
                                .draw_series(marks)
                                .map_err(e)?
                                .label(s.name.as_str())
                                .legend(move |(x, y)| {
                                    Circle::new((x + 12, y), MARKER_RADIUS, colour.filled())
                                });
                        }
                    }
                }
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 16))
                    .position(SeriesLabelPosition::UpperRight)
                    .draw()
                    .map_err(e)?;
            }};
        }
        match (fig.log_x, panel.log_y) {
            (false, false) => chart!(x0..x1, y0..y1),
            (true, false) => chart!((x0..x1).log_scale(), y0..y1),
            (false, true) => chart!(x0..x1, (y0..y1).log_scale()),
            (true, true) => chart!((x0..x1).log_scale(), (y0..y1).log_scale()),
        }
    }
    Ok(())
}
