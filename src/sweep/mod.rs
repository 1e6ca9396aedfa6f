//! Parameter sweeps: factor axes, their Cartesian product of cases, and deterministic parallel
//! execution. No UI here: progress is reported through a callback.
//!
//! Each case is the base scenario with its suspension factors multiplied by the case's factor
//! axis values and the keys of its key axes set in the base TOML (validated as a file with
//! those values written in), prepared and run exactly as `vdyn run` would, or with
//! [`SweepMethod::Spectral`] evaluated by the spectral method exactly as `vdyn spectral` would.
//! Cases are independent, so results are bit-identical whatever the number of threads; they
//! are returned in case order.
//!
//! - what to run: the axes ([`Axis`]: a factor [`AxisKind`] or a key, [`Param`]), the range syntax of their values
//!   ([`parse_range`], [`parse_values`]), the product of cases ([`case_count`], [`case`]) and shards ([`Shard`]);
//! - how each case is evaluated ([`SweepMethod`]) and the columns of a spectral sweep
//!   ([`spectral_columns`], [`spectral_values`]);
//! - running it in parallel: [`Sweep`], [`CaseResult`];
//! - the files: [`SweepWriter`], [`SweepFile`], [`CaseReader`], [`csv_header`] and the file
//!   names ([`CSV_NAME`], [`JSON_NAME`], [`shard_file_name`]);
//! - [`merge`] of shard files into one sweep;
//! - the cases' warnings counted per kind ([`WarningTally`]) and their `sweep.csv` column
//!   ([`kinds_column`]).

mod case;
mod file;
mod merge;
mod plan;
mod run;
mod spectral;
mod tally;

pub use case::{CaseResult, CaseStatus};
pub use file::{
    corner_columns, csv_header, shard_file_name, shard_file_pattern, shard_of_file_name,
    CaseReader, Completion, CsvTable, InputFile, SweepFile, SweepHeader, SweepWriter, CSV_NAME,
    JSON_NAME, VERSION, WARNINGS_COLUMN, WARNING_KINDS_COLUMN,
};
pub use merge::{merge, Merged};
pub use plan::{
    case, case_count, parse_range, parse_values, Axis, AxisKind, Case, Param, RangeError, Shard,
    SweepMethod, MAX_CASES, MAX_EXACT_INTEGER,
};
pub use run::{Outcome, Previous, Sweep, MAX_JOBS};
pub use spectral::{spectral_columns, spectral_columns_of, spectral_values};
pub use tally::{kinds_column, FirstCase, KindCount, WarningTally};
