//! Outputs: the history's columns ([`columns`]), the streaming history writer ([`history`]) and
//! its `.npy` encoding ([`npy`]), and files written atomically ([`files`]). Run summaries are
//! in [`crate::metrics`].

pub mod columns;
pub mod files;
pub mod history;
pub mod npy;

pub use columns::{HISTORY_COLUMNS, NCOLS};
pub use files::{write_atomic, AtomicFile};
pub use history::{find_history, HistoryFormat, HistoryWriter, PendingHistory};
pub use npy::{parse_npy, NpyHistory};
// Kept at their former paths for code that has not moved to `crate::metrics` yet.
pub use crate::metrics::{DofStats, Summary, SummaryBuilder, WHEEL_NAMES};
