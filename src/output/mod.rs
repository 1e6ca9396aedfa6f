//! Outputs: the history's columns ([`columns`]), the streaming history writer ([`history`]) and
//! its `.npy` encoding ([`npy`]) and files written atomically ([`files`]). Run summaries are in
//! [`crate::metrics`], numbers as text in [`crate::numtext`].

pub mod columns;
pub mod files;
pub mod history;
pub mod lock;
pub mod npy;

pub use columns::{Layout, HISTORY_COLUMNS, NCOLS};
pub use files::{finished, recover, write_atomic, AtomicFile, Finished, OutputSet};
pub use history::{find_history, HistoryFormat, HistoryWriter, PendingHistory};
pub use lock::{OutputLock, LOCK_NAME};
pub use npy::{parse_npy, NpyHistory};
