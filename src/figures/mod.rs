//! The figures of vdyn's results: run histories (paper Figs. 4-7) with their tyre loads,
//! suspension travel and seat accelerations, comparisons of runs (Figs. 5-6), sweeps
//! (Figs. 9-10) and their comfort vs road-holding trade-off, suspension curves with their
//! linear fits and scaled versions (Figs. 3 and 8), and Bode plots of the frequency response.
//!
//! [`plot`] draws charts; [`history`] reads a history back and picks its series by column
//! name ([`columns`] says which); one file per kind of figure builds the charts.

pub mod bode;
pub mod columns;
pub mod curves;
pub mod history;
pub mod plot;
pub mod psd;
pub mod road;
pub mod run;
pub mod seat;
pub mod sweep;
pub mod tradeoff;
pub mod wheels;

pub use bode::{bode_chart, bode_figure, frf_figures, output_charts, unwrap_degrees};
pub use curves::curve_figures;
pub use history::History;
pub use run::{compare_figures, owned_figures, run_figure_files, run_figures, wheel_figure};
pub use seat::seat_figures;
pub use sweep::{amplitude_figure, heat_figure, sweep_figure, SweepResults};
pub use tradeoff::{pareto_front, tradeoff_figure, Measure, SweepTable};

use plot::{Figure, Panel, Series};

/// A linear panel.
fn panel(y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        y_label: y_label.to_string(),
        series,
        log_y: false,
        include_zero: false,
    }
}

/// A figure against time.
fn time_figure(title: String, panels: Vec<Panel>) -> Figure {
    Figure {
        title,
        x_label: "time t (s)".into(),
        log_x: false,
        panels,
    }
}
