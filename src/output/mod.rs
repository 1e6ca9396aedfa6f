//! Outputs: the history's columns ([`columns`]), the streaming history writer ([`history`]) and
//! its `.npy` encoding ([`npy`]), files written atomically ([`files`]) and numbers in terminal
//! text ([`text`]). Run summaries are in [`crate::metrics`].

pub mod columns;
pub mod files;
pub mod history;
pub mod lock;
pub mod npy;
pub mod text;

pub use columns::{Layout, HISTORY_COLUMNS, NCOLS};
pub use files::{finished, recover, write_atomic, AtomicFile, Finished, OutputSet};
pub use history::{find_history, HistoryFormat, HistoryWriter, PendingHistory};
pub use lock::{OutputLock, LOCK_NAME};
pub use npy::{parse_npy, NpyHistory};
