//! Chart drawing: line charts written as PNG and SVG with an embedded font (no system fonts).
//!
//! One figure is a column of panels sharing an x axis; each panel has its own y axis and
//! series. Every figure has a title, axis labels with units and a legend.

use crate::error::{Error, Result};
use crate::numtext::{self, fixed, scientific};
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
    /// Legend entry; an empty name has none (a continuation of a named series).
    pub name: String,
    /// Points (x, y). A line breaks at a point that is not finite (or not positive on a
    /// logarithmic axis): the points on either side are not joined.
    pub points: Vec<(f64, f64)>,
    /// How the points are drawn.
    pub style: Style,
    /// Index into [`COLOURS`] (past the 15th the colour repeats, drawn dashed); `None` takes
    /// the series' place in its panel. A quantity drawn in several panels keeps one colour
    /// by giving the same index in each.
    pub colour: Option<usize>,
}

impl Series {
    /// A solid line.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points,
            style: Style::Line,
            colour: None,
        }
    }

    /// A dashed horizontal line at `y` from `x0` to `x1`: a reference level.
    pub fn level(name: impl Into<String>, y: f64, x0: f64, x1: f64) -> Series {
        Series {
            name: name.into(),
            points: vec![(x0, y), (x1, y)],
            style: Style::Reference,
            colour: None,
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
            colour: None,
        }
    }

    /// The same series in colour `k` of [`COLOURS`] whatever its place in its panel.
    pub fn coloured(mut self, k: usize) -> Series {
        self.colour = Some(k);
        self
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
    /// The y axis reaches 0 (linear axes only): a change of a few per cent of a value far
    /// from zero then shows as the small change it is, not as a full-height swing.
    pub include_zero: bool,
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

/// The series colours, in order: the ten of Tableau 10 (matplotlib's default cycle), then five
/// darker ones, so that a panel of up to 15 series repeats none.
pub const COLOURS: [RGBColor; 15] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 0),
    RGBColor(0, 80, 0),
    RGBColor(120, 0, 60),
    RGBColor(0, 40, 120),
    RGBColor(150, 90, 0),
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

/// The smallest span a linear axis shows: a signal that varies less than this (in its unit:
/// 1 nm, 1e-9 rad, 1e-9 N) is constant, its variation rounding noise (the roll of a vehicle on
/// a symmetric road moves by 1e-18 rad).
pub const MIN_SPAN: f64 = 1e-9;

/// The padded range of an axis through `values` (finite ones, positive ones on a logarithmic
/// axis), clamped to [`AXIS_LIMIT`] or [`LOG_AXIS_LIMIT`]. A linear axis through values that
/// are constant to within [`MIN_SPAN`] (or to 1e-9 of their magnitude) is centred on them with
/// a readable span: ±1 about 0 for a signal that is zero, ±5 % of the value otherwise.
pub fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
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
    let magnitude = lo.abs().max(hi.abs());
    if span < MIN_SPAN.max(1e-9 * magnitude) {
        let mid = 0.5 * (lo + hi);
        if mid.abs() < MIN_SPAN {
            return (-1.0, 1.0);
        }
        let pad = 0.05 * mid.abs();
        return (mid - pad, mid + pad);
    }
    let pad = 0.05 * span;
    (lo - pad, hi + pad)
}

/// The padded span `lo..hi` of [`range`] widened to reach 0 (unchanged when it does).
pub fn zero_included(lo: f64, hi: f64) -> (f64, f64) {
    (lo.min(0.0), hi.max(0.0))
}

/// Plain decimals are used on an axis whose ticks all lie in this range of magnitudes;
/// an axis reaching outside it writes every tick in scientific form.
const PLAIN: std::ops::Range<f64> = 1e-3..1e6;

/// The label of tick `v` on an axis from `lo` to `hi` (logarithmic with `log`), in one format
/// for the whole axis, decided by the axis alone:
///
/// - a linear axis whose ends lie within [`PLAIN`] in magnitude writes decimals, as many as
///   its span needs (`0.025`, `-1.5`); otherwise every tick is scientific (`5e-5`, `1.5e-4`,
///   `2e5`). A tick that rounding put a hair off zero (within 1e-6 of the span, far less than
///   the distance between ticks) is `0`.
/// - a logarithmic axis (no zero on it) writes decimals when both ends lie within [`PLAIN`]
///   (`0.01`, `0.1`, `1`, `10`), otherwise every tick as a power of ten (`1e-7`, `1e-6`, or
///   `2e-6` between decades).
pub fn tick(v: f64, lo: f64, hi: f64, log: bool) -> String {
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    if !v.is_finite() {
        return v.to_string();
    }
    if log {
        let plain = PLAIN.contains(&lo) && PLAIN.contains(&hi);
        return if plain {
            numtext::plain(round_significant(v, 6))
        } else {
            scientific(v, 3)
        };
    }
    let span = hi - lo;
    if v == 0.0 || v.abs() < 1e-6 * span.abs() {
        return "0".into();
    }
    let magnitude = lo.abs().max(hi.abs());
    if PLAIN.contains(&magnitude) {
        // The ticks are at least a hundredth of the span apart: enough decimals for that.
        let decimals = (-(span / 100.0).log10()).ceil().clamp(0.0, 12.0) as usize;
        fixed(v, decimals)
    } else {
        scientific(v, 4)
    }
}

/// `v` rounded to `digits` significant digits.
fn round_significant(v: f64, digits: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let e = v.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits - 1 - e);
    (v * scale).round() / scale
}

/// A corner of a chart, where its legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    /// Top right (the default when every corner is as free).
    UpperRight,
    /// Top left.
    UpperLeft,
    /// Bottom right.
    LowerRight,
    /// Bottom left.
    LowerLeft,
}

/// The corner whose legend box (`width` x `height`, fractions of the chart) covers the fewest
/// points of `series` (points counted along the lines, so that a steep segment through a
/// corner counts too), on the axes `x` and `y` (logarithmic with `log_x`, `log_y`). Ties go to
/// the first of upper right, upper left, lower right, lower left.
pub fn legend_corner(
    series: &[Series],
    x: (f64, f64),
    y: (f64, f64),
    log: (bool, bool),
    width: f64,
    height: f64,
) -> Corner {
    legend_place(series, x, y, log, width, height).0
}

/// [`legend_corner`] with the number of points (counted as there) that its box covers.
pub fn legend_place(
    series: &[Series],
    x: (f64, f64),
    y: (f64, f64),
    log: (bool, bool),
    width: f64,
    height: f64,
) -> (Corner, usize) {
    const CORNERS: [Corner; 4] = [
        Corner::UpperRight,
        Corner::UpperLeft,
        Corner::LowerRight,
        Corner::LowerLeft,
    ];
    let inside = |corner: Corner, (u, v): (f64, f64)| {
        let right = matches!(corner, Corner::UpperRight | Corner::LowerRight);
        let upper = matches!(corner, Corner::UpperRight | Corner::UpperLeft);
        let in_u = if right { u >= 1.0 - width } else { u <= width };
        let in_v = if upper {
            v >= 1.0 - height
        } else {
            v <= height
        };
        in_u && in_v && (0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v)
    };
    let mut covered = [0usize; 4];
    for s in series {
        for run in runs(&s.points, log) {
            let pts: Vec<(f64, f64)> = run
                .iter()
                .map(|&(a, b)| (fraction(a, x.0, x.1, log.0), fraction(b, y.0, y.1, log.1)))
                .collect();
            let mut count = |p: (f64, f64)| {
                for (k, c) in CORNERS.iter().enumerate() {
                    if inside(*c, p) {
                        covered[k] += 1;
                    }
                }
            };
            if matches!(s.style, Style::Markers { .. }) {
                // Markers are not joined: only they count.
                pts.iter().for_each(|p| count(*p));
            } else {
                count_along(&pts, &mut count);
            }
        }
    }
    let best = (0..4).min_by_key(|k| covered[*k]).unwrap_or(0);
    (CORNERS[best], covered[best])
}

/// Call `count` with each point of the polyline `pts` (fractions of the chart) and with points
/// every 1 % of the chart along each segment between them (at most 100 a segment), so that a
/// steep segment through a corner counts too.
fn count_along(pts: &[(f64, f64)], count: &mut dyn FnMut((f64, f64))) {
    for (k, p) in pts.iter().enumerate() {
        count(*p);
        if let Some(q) = pts.get(k + 1) {
            let n = ((q.0 - p.0).abs().max((q.1 - p.1).abs()) / 0.01).ceil() as usize;
            for j in 1..n.min(100) {
                let f = j as f64 / n as f64;
                count((p.0 + f * (q.0 - p.0), p.1 + f * (q.1 - p.1)));
            }
        }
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

/// Abandon a drawing once a signal has arrived; [`write_figure`] reports the interruption.
fn stop() -> std::result::Result<(), String> {
    match crate::interrupt::received() {
        None => Ok(()),
        Some(_) => Err("interrupted".into()),
    }
}

/// Draw a figure to `<stem>.png` and `<stem>.svg`; returns both paths.
pub fn draw(fig: &Figure, stem: &Path) -> Result<Vec<PathBuf>> {
    write_figure(stem, fig.panels.len(), &|r| render(fig, r), &|r| {
        render(fig, r)
    })
}

/// A drawing function for the PNG backend, and one for the SVG backend (over any buffer).
pub(crate) type PngRenderer<'f> =
    &'f dyn for<'b> Fn(&DrawingArea<BitMapBackend<'b>, Shift>) -> std::result::Result<(), String>;
pub(crate) type SvgRenderer<'f> =
    &'f dyn for<'b> Fn(&DrawingArea<SVGBackend<'b>, Shift>) -> std::result::Result<(), String>;

/// Draw `panels` panels with `png` and `svg` (the same drawing for each backend) to
/// `<stem>.png` and `<stem>.svg`. Each file is drawn in memory and written atomically: a
/// failure leaves no truncated figure.
pub(crate) fn write_figure(
    stem: &Path,
    panels: usize,
    png: PngRenderer<'_>,
    svg: SvgRenderer<'_>,
) -> Result<Vec<PathBuf>> {
    register_font();
    let height = TITLE_HEIGHT + PANEL_HEIGHT * panels.max(1) as u32;
    let png_path = stem.with_extension("png");
    let svg_path = stem.with_extension("svg");
    let fail = |path: &Path, message: String| Error::Figure {
        path: path.to_path_buf(),
        message,
    };
    // A signal stops the drawing between two series (see `stop`) and again here, as the
    // interruption, not as a failed figure.
    crate::interrupt::check()?;
    let mut rgb = vec![0u8; WIDTH as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH, height)).into_drawing_area();
        let drawn = png(&root);
        crate::interrupt::check()?;
        drawn.map_err(|e| fail(&png_path, e))?;
        root.present().map_err(|e| fail(&png_path, e.to_string()))?;
    }
    let png_bytes = encode_png(&rgb, WIDTH, height).map_err(|e| fail(&png_path, e.to_string()))?;
    let mut svg_text = String::new();
    {
        let root = SVGBackend::with_string(&mut svg_text, (WIDTH, height)).into_drawing_area();
        let drawn = svg(&root);
        crate::interrupt::check()?;
        drawn.map_err(|e| fail(&svg_path, e))?;
        root.present().map_err(|e| fail(&svg_path, e.to_string()))?;
    }
    // The pair replaces the previous pair together.
    let mut set = crate::output::OutputSet::new();
    set.add(crate::output::finished(&png_path, &png_bytes)?);
    set.add(crate::output::finished(&svg_path, svg_text.as_bytes())?);
    set.commit()?;
    Ok(vec![png_path, svg_path])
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

/// Fill `root` white, title it and split what is left into `n` panels, one above the other.
/// A title wider than the figure (less [`TITLE_MARGIN`] on each side) takes the largest of
/// [`TITLE_FONTS`] at which it fits (the smallest when none does), in the place the
/// [`TITLE_FONT`] title would take: the panels are where they would be.
pub(crate) fn titled_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    n: usize,
) -> std::result::Result<Vec<DrawingArea<DB, Shift>>, String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let size = |font: u32| {
        root.estimate_text_size(title, &TextStyle::from(("sans-serif", font).into_font()))
            .map_err(e)
    };
    let (width, height) = size(TITLE_FONT)?;
    let room = root.dim_in_pixel().0.saturating_sub(2 * TITLE_MARGIN);
    if width <= room {
        let root = root
            .titled(title, ("sans-serif", TITLE_FONT).into_font())
            .map_err(e)?;
        return Ok(root.split_evenly((n.max(1), 1)));
    }
    let mut font = TITLE_FONTS[TITLE_FONTS.len() - 1];
    for f in TITLE_FONTS {
        if size(f)?.0 <= room {
            font = f;
            break;
        }
    }
    // As `titled` places a title: 5 px above and below the text (half its height when less).
    let padding = (height / 2).min(5);
    let small = size(font)?.1;
    let style =
        TextStyle::from(("sans-serif", font).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
    let centre = i32::try_from(root.dim_in_pixel().0 / 2).unwrap_or(0);
    let top = i32::try_from(padding + height.saturating_sub(small) / 2).unwrap_or(0);
    root.draw_text(title, &style, (centre, top)).map_err(e)?;
    let (_, rest) = root.split_vertically(2 * padding + height);
    Ok(rest.split_evenly((n.max(1), 1)))
}

/// The space kept free at each side of a title, px.
const TITLE_MARGIN: u32 = 10;
/// The font sizes of a title too wide for [`TITLE_FONT`], largest first (even, as
/// [`FONT_SIZES`]).
pub const TITLE_FONTS: [u32; 5] = [24, 22, 20, 18, 16];

/// The font sizes of the figures, px. Every one is even: the plotting library's rasteriser
/// places each glyph at half the font size plus its top, truncated to whole pixels, and at an
/// odd size that half is a half pixel, which truncation moves up for the glyphs that sit low
/// (a full stop: `20.0` drawn as `20·0`) and down for the tall ones.
pub const FONT_SIZES: [u32; 6] = [
    TITLE_FONT,
    TICK_FONT,
    AXIS_FONT,
    MARKER_FONT,
    BAR_TICK_FONT,
    BAR_AXIS_FONT,
];
const TITLE_FONT: u32 = 26;
const TICK_FONT: u32 = 16;
const AXIS_FONT: u32 = 18;
const MARKER_FONT: u32 = 14;
const BAR_TICK_FONT: u32 = 14;
const BAR_AXIS_FONT: u32 = 16;
/// The legend's font sizes, largest first: a legend of many entries takes the largest at
/// which they fit in the panel's height.
pub const LEGEND_FONTS: [u32; 4] = [16, 14, 12, 10];

/// The size of the plotting area of a panel, px (the panel less its margins and the areas of
/// the tick labels), less the strip of a legend beside the charts.
const PLOT_AREA: (f64, f64) = (
    WIDTH as f64 - 2.0 * 12.0 - 96.0,
    PANEL_HEIGHT as f64 - 2.0 * 12.0 - 46.0,
);

/// A panel's legend: its entries (series index, name), font size and size in px.
struct Legend {
    entries: Vec<usize>,
    font: u32,
    width: f64,
    height: f64,
}

impl Legend {
    fn row(font: u32) -> f64 {
        f64::from(font) + 6.0
    }

    /// The legend of `panel`'s named series, in the largest of [`LEGEND_FONTS`] whose rows fit
    /// in `room` px of height; `measure` gives the width of a text in px at a font size.
    fn of(panel: &Panel, room: f64, measure: &dyn Fn(&str, u32) -> f64) -> Option<Legend> {
        let entries: Vec<usize> = (0..panel.series.len())
            .filter(|k| !panel.series[*k].name.is_empty())
            .collect();
        // A single series needs no legend: the axis title names it.
        if panel.series.len() <= 1 || entries.is_empty() {
            return None;
        }
        let n = entries.len();
        let height = |f: u32| 12.0 + Legend::row(f) * n as f64;
        let font = LEGEND_FONTS
            .iter()
            .copied()
            .find(|f| height(*f) <= room)
            .unwrap_or(LEGEND_FONTS[LEGEND_FONTS.len() - 1]);
        let text = entries
            .iter()
            .map(|k| measure(&panel.series[*k].name, font))
            .fold(0.0, f64::max);
        Some(Legend {
            entries,
            font,
            width: 12.0 + 24.0 + 8.0 + text + 8.0,
            height: height(font),
        })
    }
}

/// The colour of series `k` of a panel and whether its line is dashed (past the 15th colour).
fn colour_of(s: &Series, k: usize) -> (RGBColor, bool) {
    let c = s.colour.unwrap_or(k);
    (
        COLOURS[c % COLOURS.len()],
        c >= COLOURS.len() && s.style == Style::Line,
    )
}

/// The runs of consecutive drawable points of `points` (finite, positive on a logarithmic
/// axis), clamped to what the axes reach: a line is drawn through each run on its own.
fn runs(points: &[(f64, f64)], log: (bool, bool)) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() && (!log.0 || x > 0.0) && (!log.1 || y > 0.0) {
            if let Some(last) = out.last_mut() {
                last.push((drawable(x, log.0), drawable(y, log.1)));
            }
        } else if out.last().is_some_and(|r| !r.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// Draw `legend` of `panel` on `area` (pixel coordinates) with its top left corner at `at`:
/// a white box with a black frame, and per entry the series' sample and name.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    legend: &Legend,
    at: (i32, i32),
) -> std::result::Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let (x0, y0) = at;
    let corner = (x0 + legend.width as i32, y0 + legend.height as i32);
    area.draw(&Rectangle::new([at, corner], WHITE.filled()))
        .map_err(e)?;
    area.draw(&Rectangle::new([at, corner], BLACK.stroke_width(1)))
        .map_err(e)?;
    let row = Legend::row(legend.font);
    for (i, &k) in legend.entries.iter().enumerate() {
        let s = &panel.series[k];
        let (colour, dashed) = colour_of(s, k);
        let y = y0 + (6.0 + row * (i as f64 + 0.5)) as i32;
        let x = x0 + 12;
        match &s.style {
            Style::Line if !dashed => {
                area.draw(&PathElement::new(
                    vec![(x, y), (x + 24, y)],
                    colour.stroke_width(3),
                ))
                .map_err(e)?;
            }
            Style::Line | Style::Reference => {
                let w = if dashed { 3 } else { 1 };
                for (a, b) in [(0, 10), (14, 24)] {
                    area.draw(&PathElement::new(
                        vec![(x + a, y), (x + b, y)],
                        colour.stroke_width(w),
                    ))
                    .map_err(e)?;
                }
            }
            Style::Markers { .. } => {
                area.draw(&Circle::new((x + 12, y), MARKER_RADIUS, colour.filled()))
                    .map_err(e)?;
            }
        }
        let style = TextStyle::from(("sans-serif", legend.font).into_font())
            .pos(Pos::new(HPos::Left, VPos::Center));
        area.draw(&Text::new(s.name.clone(), (x + 32, y), style))
            .map_err(e)?;
    }
    Ok(())
}

/// Where each panel's legend goes: in the corner of its chart that covers no point of its
/// data, or, where no corner is free (or the entries do not fit), in a strip to the right of
/// the charts. The strip, when any panel needs it, is as wide as its widest legend and every
/// panel leaves it, so that the panels keep one x axis. Returns the strip's width (0 for
/// none) and per panel its legend and its corner (`None`: in the strip).
#[allow(clippy::type_complexity)]
fn place_legends(
    fig: &Figure,
    x: (f64, f64),
    ys: &[(f64, f64)],
    measure: &dyn Fn(&str, u32) -> f64,
) -> (f64, Vec<Option<(Legend, Option<Corner>)>>) {
    let mut strip = 0.0_f64;
    // Up to three passes: the strip narrows every chart, which can take a free corner away.
    for _ in 0..3 {
        let (w, h) = (PLOT_AREA.0 - strip, PLOT_AREA.1);
        let mut need = 0.0_f64;
        let mut out = Vec::new();
        for (panel, y) in fig.panels.iter().zip(ys) {
            let Some(legend) = Legend::of(panel, h, measure) else {
                out.push(None);
                continue;
            };
            let (corner, covered) = legend_place(
                &panel.series,
                x,
                *y,
                (fig.log_x, panel.log_y),
                (legend.width + 8.0) / w,
                (legend.height + 8.0) / h,
            );
            let inside = covered == 0 && legend.height <= h && legend.width <= w;
            if !inside {
                need = need.max(legend.width + 12.0);
            }
            out.push(Some((legend, inside.then_some(corner))));
        }
        if need <= strip {
            return (strip, out);
        }
        strip = need;
    }
    // Past the passes, every legend goes to the strip.
    let h = PLOT_AREA.1;
    let out: Vec<_> = fig
        .panels
        .iter()
        .map(|p| Legend::of(p, h, measure).map(|l| (l, None)))
        .collect();
    let widest = out
        .iter()
        .flatten()
        .map(|(l, _)| l.width + 12.0)
        .fold(0.0, f64::max);
    (widest, out)
}

fn render<DB: DrawingBackend>(
    fig: &Figure,
    root: &DrawingArea<DB, Shift>,
) -> std::result::Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let measure = |text: &str, font: u32| {
        root.estimate_text_size(text, &TextStyle::from(("sans-serif", font).into_font()))
            .map(|(w, _)| f64::from(w))
            .unwrap_or(0.6 * f64::from(font) * text.chars().count() as f64)
    };
    let areas = titled_panels(root, &fig.title, fig.panels.len())?;
    let (x0, x1) = range(
        fig.panels
            .iter()
            .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0))),
        fig.log_x,
    );
    let ys: Vec<(f64, f64)> = fig
        .panels
        .iter()
        .map(|panel| {
            let (y0, y1) = range(
                panel
                    .series
                    .iter()
                    .flat_map(|s| s.points.iter().map(|q| q.1)),
                panel.log_y,
            );
            if panel.include_zero && !panel.log_y {
                zero_included(y0, y1)
            } else {
                (y0, y1)
            }
        })
        .collect();
    let (strip, legends) = place_legends(fig, (x0, x1), &ys, &measure);
    for (((area, panel), &(y0, y1)), legend) in areas.iter().zip(&fig.panels).zip(&ys).zip(legends)
    {
        let (area, side) = if strip > 0.0 {
            let (a, b) = area.split_horizontally(WIDTH - strip.ceil() as u32);
            (a, Some(b))
        } else {
            (area.clone(), None)
        };
        macro_rules! chart {
            ($xr:expr, $yr:expr) => {{
                let mut chart = ChartBuilder::on(&area)
                    .margin(12)
                    .x_label_area_size(46)
                    .y_label_area_size(96)
                    .build_cartesian_2d($xr, $yr)
                    .map_err(e)?;
                chart
                    .configure_mesh()
                    .x_desc(fig.x_label.as_str())
                    .y_desc(panel.y_label.as_str())
                    .label_style(("sans-serif", TICK_FONT))
                    .axis_desc_style(("sans-serif", AXIS_FONT))
                    .y_label_formatter(&|v| tick(*v, y0, y1, panel.log_y))
                    .x_label_formatter(&|v| tick(*v, x0, x1, fig.log_x))
                    .draw()
                    .map_err(e)?;
                for (k, s) in panel.series.iter().enumerate() {
                    stop()?;
                    let (colour, dashed) = colour_of(s, k);
                    match &s.style {
                        Style::Line | Style::Reference => {
                            let width = if s.style == Style::Line { 2 } else { 1 };
                            for run in runs(&s.points, (fig.log_x, panel.log_y)) {
                                if s.style == Style::Reference || dashed {
                                    chart
                                        .draw_series(DashedLineSeries::new(
                                            run,
                                            DASH.0,
                                            DASH.1,
                                            colour.stroke_width(width),
                                        ))
                                        .map_err(e)?;
                                } else {
                                    chart
                                        .draw_series(LineSeries::new(
                                            run,
                                            colour.stroke_width(width),
                                        ))
                                        .map_err(e)?;
                                }
                            }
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
                                    let style =
                                        TextStyle::from(("sans-serif", MARKER_FONT).into_font())
                                            .pos(Pos::new(h, VPos::Bottom));
                                    EmptyElement::at(p)
                                        + Circle::new((0, 0), MARKER_RADIUS, colour.filled())
                                        + Text::new(label_of(k), (dx, -MARKER_RADIUS - 2), style)
                                });
                            chart.draw_series(marks).map_err(e)?;
                        }
                    }
                }
                if let Some((legend, place)) = &legend {
                    match place {
                        Some(corner) => {
                            let plot = chart.plotting_area().strip_coord_spec();
                            let (w, h) = plot.dim_in_pixel();
                            let (lw, lh) = (legend.width as i32, legend.height as i32);
                            let (w, h) = (w as i32, h as i32);
                            let at = match corner {
                                Corner::UpperRight => (w - lw - 8, 8),
                                Corner::UpperLeft => (8, 8),
                                Corner::LowerRight => (w - lw - 8, h - lh - 8),
                                Corner::LowerLeft => (8, h - lh - 8),
                            };
                            draw_legend(&plot, panel, legend, at)?;
                        }
                        None => {
                            if let Some(side) = &side {
                                draw_legend(side, panel, legend, (0, 12))?;
                            }
                        }
                    }
                }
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

/// One heat map: a value per cell of a grid of x and y values.
#[derive(Debug, Clone)]
pub struct HeatPanel {
    /// What the colours show, with its unit (the colour bar's label).
    pub label: String,
    /// The x values of the columns (any order).
    pub x: Vec<f64>,
    /// The y values of the rows (any order).
    pub y: Vec<f64>,
    /// `z[j * x.len() + i]` at `(x[i], y[j])`; `None` (a failed case) is drawn grey.
    pub z: Vec<Option<f64>>,
}

/// Heat maps over one grid, stacked vertically.
#[derive(Debug, Clone)]
pub struct HeatFigure {
    /// Title (names the scenario).
    pub title: String,
    /// X axis label, with its unit.
    pub x_label: String,
    /// Y axis label, with its unit.
    pub y_label: String,
    /// Panels, top to bottom.
    pub panels: Vec<HeatPanel>,
}

/// The cell boundaries of a column (or row) of cells centred on `values`: midway between
/// neighbours after sorting, the outer cells as wide as their neighbour's half-gap on the
/// inside (a lone value gets a cell of ±5 % of itself, or ±0.5 about 0). Returns the sorted
/// values and their `n + 1` boundaries.
pub fn cell_edges(values: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    let n = v.len();
    if n == 0 {
        return (v, vec![0.0, 1.0]);
    }
    if n == 1 {
        let h = if v[0] == 0.0 { 0.5 } else { 0.05 * v[0].abs() };
        return (v.clone(), vec![v[0] - h, v[0] + h]);
    }
    let mut edges = Vec::with_capacity(n + 1);
    edges.push(v[0] - 0.5 * (v[1] - v[0]));
    for k in 1..n {
        edges.push(0.5 * (v[k - 1] + v[k]));
    }
    edges.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
    (v, edges)
}

/// A linear axis whose ticks are the given values (a heat map's swept values).
struct Ticked {
    axis: plotters::coord::types::RangedCoordf64,
    ticks: Vec<f64>,
}

impl Ticked {
    fn new(range: std::ops::Range<f64>, ticks: Vec<f64>) -> Ticked {
        Ticked {
            axis: range.into(),
            ticks,
        }
    }
}

impl plotters::coord::ranged1d::Ranged for Ticked {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.axis.map(value, limit)
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        // The light mesh lines are disabled: only the values' own ticks.
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.axis.range()
    }
}

/// The most ticks a heat map's axis carries: one per swept value up to this many.
pub const HEAT_TICKS: usize = 12;

/// The values of a heat map's axis that carry a tick: all of `sorted` up to [`HEAT_TICKS`],
/// otherwise every k-th from the first, k the smallest step that keeps at most that many.
pub fn tick_subset(sorted: &[f64]) -> Vec<f64> {
    let step = sorted.len().div_ceil(HEAT_TICKS).max(1);
    sorted.iter().copied().step_by(step).collect()
}

/// The colour of `t` (0 to 1, clamped) on the viridis scale (dark blue, teal, green, yellow):
/// perceptually uniform and readable in grey.
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 5] = [
        (68, 1, 84),
        (59, 82, 139),
        (33, 145, 140),
        (94, 201, 98),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Draw heat maps to `<stem>.png` and `<stem>.svg`; returns both paths.
pub fn draw_heat(fig: &HeatFigure, stem: &Path) -> Result<Vec<PathBuf>> {
    write_figure(stem, fig.panels.len(), &|r| render_heat(fig, r), &|r| {
        render_heat(fig, r)
    })
}

fn render_heat<DB: DrawingBackend>(
    fig: &HeatFigure,
    root: &DrawingArea<DB, Shift>,
) -> std::result::Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let areas = titled_panels(root, &fig.title, fig.panels.len())?;
    for (area, panel) in areas.iter().zip(&fig.panels) {
        stop()?;
        let (map_area, bar_area) = area.split_horizontally(WIDTH - 190);
        let (xs, xe) = cell_edges(&panel.x);
        let (ys, ye) = cell_edges(&panel.y);
        let (z0, z1) = {
            let (lo, hi) = panel
                .z
                .iter()
                .flatten()
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            if !lo.is_finite() {
                (0.0, 1.0)
            } else if hi > lo {
                (lo, hi)
            } else {
                (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0))
            }
        };
        let (x0, x1) = (xe[0], xe[xe.len() - 1]);
        let (y0, y1) = (ye[0], ye[ye.len() - 1]);
        // Ticks at the swept values, at the centres of their cells (every k-th of a long
        // grid, at most HEAT_TICKS of them).
        let (xt, yt) = (tick_subset(&xs), tick_subset(&ys));
        let mut chart = ChartBuilder::on(&map_area)
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(96)
            .build_cartesian_2d(Ticked::new(x0..x1, xt), Ticked::new(y0..y1, yt))
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(fig.x_label.as_str())
            .y_desc(fig.y_label.as_str())
            .label_style(("sans-serif", TICK_FONT))
            .axis_desc_style(("sans-serif", AXIS_FONT))
            .y_label_formatter(&|v| tick(*v, y0, y1, false))
            .x_label_formatter(&|v| tick(*v, x0, x1, false))
            .draw()
            .map_err(e)?;
        let nx = panel.x.len();
        let mut cells = Vec::new();
        for (j, yv) in panel.y.iter().enumerate() {
            for (i, xv) in panel.x.iter().enumerate() {
                let (Some(a), Some(b)) = (
                    xs.iter().position(|v| v == xv),
                    ys.iter().position(|v| v == yv),
                ) else {
                    continue;
                };
                let colour = match panel.z.get(j * nx + i).copied().flatten() {
                    Some(z) if z.is_finite() => viridis((z - z0) / (z1 - z0)),
                    _ => RGBColor(200, 200, 200),
                };
                cells.push(Rectangle::new(
                    [(xe[a], ye[b]), (xe[a + 1], ye[b + 1])],
                    colour.filled(),
                ));
            }
        }
        chart.draw_series(cells).map_err(e)?;
        // The colour bar: the scale from z0 to z1, labelled with the panel's quantity.
        let mut bar = ChartBuilder::on(&bar_area)
            .margin(12)
            .margin_left(4)
            .x_label_area_size(46)
            .y_label_area_size(0)
            .right_y_label_area_size(96)
            .build_cartesian_2d(0.0..1.0, z0..z1)
            .map_err(e)?
            .set_secondary_coord(0.0..1.0, z0..z1);
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .disable_y_axis()
            .draw()
            .map_err(e)?;
        bar.configure_secondary_axes()
            .y_desc(panel.label.as_str())
            .label_style(("sans-serif", BAR_TICK_FONT))
            .axis_desc_style(("sans-serif", BAR_AXIS_FONT))
            .y_label_formatter(&|v| tick(*v, z0, z1, false))
            .draw()
            .map_err(e)?;
        const STEPS: usize = 64;
        bar.draw_series((0..STEPS).map(|k| {
            let a = z0 + (z1 - z0) * k as f64 / STEPS as f64;
            let b = z0 + (z1 - z0) * (k + 1) as f64 / STEPS as f64;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                viridis((k as f64 + 0.5) / STEPS as f64).filled(),
            )
        }))
        .map_err(e)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heat_map_cells_are_centred_on_the_values() {
        let (v, e) = cell_edges(&[1.5, 0.5, 1.0]);
        assert_eq!(v, vec![0.5, 1.0, 1.5]);
        assert_eq!(e, vec![0.25, 0.75, 1.25, 1.75]);
        // Uneven grid: boundaries midway.
        let (_, e) = cell_edges(&[0.0, 1.0, 3.0]);
        assert_eq!(e, vec![-0.5, 0.5, 2.0, 4.0]);
        let (_, e) = cell_edges(&[2.0]);
        assert_eq!(e, vec![1.9, 2.1]);
    }

    #[test]
    fn the_colour_scale_runs_dark_to_light() {
        let lum = |c: RGBColor| {
            0.2126 * f64::from(c.0) + 0.7152 * f64::from(c.1) + 0.0722 * f64::from(c.2)
        };
        let l: Vec<f64> = (0..=20).map(|k| lum(viridis(k as f64 / 20.0))).collect();
        assert!(l.windows(2).all(|w| w[1] > w[0]), "{l:?}");
        assert_eq!(viridis(-1.0), viridis(0.0));
        assert_eq!(viridis(2.0), viridis(1.0));
    }

    #[test]
    fn ticks_a_hair_off_zero_read_0() {
        // The tick search lands on lo + k * step, which is 0 only to rounding.
        assert_eq!(tick(-2.22e-16, -5e-10, 5e-10, false), "0");
        assert_eq!(tick(1.73e-18, -5e-10, 5e-10, false), "0");
        assert_eq!(tick(3.47e-18, -0.045, 0.045, false), "0");
        assert_eq!(tick(-1e-7, -0.5, 0.5, false), "0");
        // Real ticks keep their value.
        assert_eq!(tick(0.01, -0.045, 0.045, false), "0.01");
        assert_eq!(tick(-0.025, -0.045, 0.045, false), "-0.025");
        assert_eq!(tick(2e-10, -5e-10, 5e-10, false), "2e-10");
    }

    #[test]
    fn a_linear_axis_writes_every_tick_in_one_format_with_the_digits_its_span_needs() {
        // 0 .. 2e-3 in steps of 2.5e-4: decimals to the 1e-5 (a hundredth of the span).
        assert_eq!(tick(0.00125, 0.0, 0.002, false), "0.00125");
        assert_eq!(tick(0.00025, 0.0, 0.002, false), "0.00025");
        assert_eq!(tick(0.001, 0.0, 0.002, false), "0.001");
        // An axis reaching only 2e-4 is scientific throughout: 5e-5 and 1.5e-4, not a mix.
        assert_eq!(tick(5e-5, 0.0, 2e-4, false), "5e-5");
        assert_eq!(tick(1.5e-4, 0.0, 2e-4, false), "1.5e-4");
        assert_eq!(tick(0.0, 0.0, 2e-4, false), "0");
        // Forces to 1e6 N are plain, beyond scientific, both ends alike.
        assert_eq!(tick(-150000.0, -1.6e5, 0.0, false), "-150000");
        assert_eq!(tick(1.5e6, 0.0, 2e6, false), "1.5e6");
        assert_eq!(tick(-1.5, -2.0, 2.0, false), "-1.5");
        assert_eq!(tick(40000.0, 30000.0, 60000.0, false), "40000");
    }

    #[test]
    fn a_log_axis_writes_every_decade_as_its_value_in_one_format() {
        // A PSD axis from 3e-9 to 0.2: each decade a power of ten, none 0, the decades past
        // 1e-3 alike (the tick search multiplies by 10, so 1e-7 arrives as 9.999...e-8).
        let (lo, hi) = (3e-9, 0.2);
        assert_eq!(tick(1e-8, lo, hi, true), "1e-8");
        let near = 1e-7 * (1.0 - 4.0 * f64::EPSILON);
        assert_ne!(near, 1e-7);
        assert_eq!(tick(near, lo, hi, true), "1e-7");
        assert_eq!(tick(1e-6, lo, hi, true), "1e-6");
        assert_eq!(tick(0.001, lo, hi, true), "1e-3");
        assert_eq!(tick(0.1, lo, hi, true), "1e-1");
        assert_eq!(tick(2e-6, lo, hi, true), "2e-6");
        assert_eq!(tick(1e5, 2e4, 3e7, true), "1e5");
        assert_eq!(tick(1e5, 2e4, 3e5, true), "100000");
        // A frequency axis from 0.008 to 12 Hz: plain decimals, rounding noise removed.
        assert_eq!(tick(0.01, 0.008, 12.0, true), "0.01");
        assert_eq!(tick(0.1 * 3.0, 0.008, 12.0, true), "0.3");
        assert_eq!(
            tick(10.0 * (1.0 + 2.0 * f64::EPSILON), 0.008, 12.0, true),
            "10"
        );
    }

    /// The lowest row of `text` drawn at `size` px with the figures' font: where ink of at
    /// least half coverage ends.
    fn lowest_row(text: &str, size: u32) -> Option<usize> {
        register_font();
        let (w, h) = (80usize, 80usize);
        let mut buf = vec![255u8; w * h * 3];
        {
            let root =
                BitMapBackend::with_buffer(&mut buf, (w as u32, h as u32)).into_drawing_area();
            let style = TextStyle::from(("sans-serif", size).into_font());
            root.draw(&Text::new(text.to_string(), (10, 10), style))
                .unwrap();
            root.present().unwrap();
        }
        (0..h)
            .rev()
            .find(|y| (0..w).any(|x| buf[(y * w + x) * 3] < 128))
    }

    #[test]
    fn a_full_stop_sits_on_the_baseline_at_every_font_size_of_the_figures() {
        // `1` and `.` both stand on the baseline: their ink ends on the same row.
        for size in FONT_SIZES.iter().chain(&LEGEND_FONTS).chain(&TITLE_FONTS) {
            assert_eq!(size % 2, 0, "font size {size}");
            let (one, stop) = (lowest_row("1", *size), lowest_row(".", *size));
            assert!(one.is_some(), "nothing drawn at {size} px");
            assert_eq!(one, stop, "at {size} px");
        }
        // The defect this avoids: at an odd size the full stop is drawn above the baseline.
        assert_ne!(lowest_row("1", 15), lowest_row(".", 15));
    }

    #[test]
    fn a_heat_map_axis_ticks_its_values_or_an_even_subset() {
        assert_eq!(tick_subset(&[0.8, 1.2]), vec![0.8, 1.2]);
        let many: Vec<f64> = (0..30).map(f64::from).collect();
        let t = tick_subset(&many);
        assert!(t.len() <= HEAT_TICKS);
        assert_eq!(t[..3], [0.0, 3.0, 6.0]);
    }

    #[test]
    fn a_line_breaks_at_a_point_that_is_not_drawable() {
        let r = runs(
            &[
                (1.0, 1.0),
                (2.0, f64::NAN),
                (3.0, 3.0),
                (4.0, 4.0),
                (5.0, -1.0),
            ],
            (false, true),
        );
        assert_eq!(r, vec![vec![(1.0, 1.0)], vec![(3.0, 3.0), (4.0, 4.0)]]);
    }

    #[test]
    fn a_zero_signal_of_rounding_noise_gets_a_readable_span() {
        // Roll on a symmetric bump: zero, apart from 1e-18 rad of rounding.
        let noise = [0.0, 7.3e-19, -1.48e-18, 4.07e-18];
        assert_eq!(range(noise.into_iter(), false), (-1.0, 1.0));
        assert_eq!(range([0.0, 0.0].into_iter(), false), (-1.0, 1.0));
        // A constant away from zero, with noise in its last bits: ±5 % about it.
        let (lo, hi) = range([0.01, 0.01 + 1e-17].into_iter(), false);
        assert!((lo - 0.0095).abs() < 1e-12 && (hi - 0.0105).abs() < 1e-12);
        // A small but real signal keeps its own span (5 % padding).
        let (lo, hi) = range([-1e-6, 1e-6].into_iter(), false);
        assert!((lo + 1.1e-6).abs() < 1e-18 && (hi - 1.1e-6).abs() < 1e-18);
    }

    #[test]
    fn the_palette_has_fifteen_distinct_colours() {
        assert!(COLOURS.len() >= 10);
        for (i, a) in COLOURS.iter().enumerate() {
            for b in &COLOURS[i + 1..] {
                // Euclidean distance in RGB: far enough to tell the lines apart.
                let d = [(a.0, b.0), (a.1, b.1), (a.2, b.2)]
                    .iter()
                    .map(|(p, q)| (f64::from(*p) - f64::from(*q)).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(d > 60.0, "{a:?} and {b:?} are {d:.0} apart");
            }
        }
    }

    #[test]
    fn the_legend_goes_to_the_corner_the_data_leave_free() {
        let chart = ((0.0, 10.0), (0.0, 1.0));
        let at = |points: Vec<(f64, f64)>| {
            legend_corner(
                &[Series::line("s", points)],
                chart.0,
                chart.1,
                (false, false),
                0.2,
                0.2,
            )
        };
        // Rising to the top right: the top left is free.
        assert_eq!(
            at((0..=100)
                .map(|k| (k as f64 / 10.0, k as f64 / 100.0))
                .collect()),
            Corner::UpperLeft
        );
        // High on the right and left (a U), low in the middle: an upper corner is taken,
        // so is the other; the lower right is free first.
        assert_eq!(
            at(vec![(0.0, 1.0), (5.0, 0.0), (10.0, 1.0)]),
            Corner::LowerRight
        );
        // Flat through the middle: every corner free, the default.
        assert_eq!(at(vec![(0.0, 0.5), (10.0, 0.5)]), Corner::UpperRight);
        // Only two points, but the segment between them crosses the top right corner.
        assert_eq!(at(vec![(7.0, 1.0), (10.0, 0.7)]), Corner::UpperLeft);
    }
}
