//! Stopping cleanly on SIGINT and SIGTERM.
//!
//! [`install`] makes the two signals set a flag instead of killing the process; long loops (the
//! integrators, a sweep's cases) poll it with [`check`] and return [`Error::Interrupted`], which
//! unwinds through the ordinary error path: every `Drop` runs, so half-written files are removed
//! and the binary exits 128 + the signal's number (130 for SIGINT, 143 for SIGTERM).
//!
//! The flag is process-wide state, a departure from the library's explicit-argument style: a
//! signal is process-wide too, and threading a token through every run and stepper would put it
//! in every signature for a check that costs one relaxed load. Without [`install`] (the library
//! used from another program) the flag is never set and [`check`] always succeeds.

use crate::error::{Error, Result};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

/// The number of the last signal received, 0 for none.
fn flag() -> &'static Arc<AtomicUsize> {
    static FLAG: OnceLock<Arc<AtomicUsize>> = OnceLock::new();
    FLAG.get_or_init(|| Arc::new(AtomicUsize::new(0)))
}

/// Catch SIGINT and SIGTERM from now on: they set the flag that [`check`] reads. A second
/// SIGINT (Ctrl-C pressed again) takes the default action, ending the process at once, for a
/// user who does not want to wait for the clean stop; repeated SIGTERMs do not, since job
/// runners send several before their SIGKILL (GNU parallel's default `--termseq`). Only for
/// work that polls [`check`]: elsewhere the default action is the right one. Part of the
/// `cli` feature (it needs signal-hook).
#[cfg(feature = "cli")]
pub fn install() -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGINT, SIGTERM};
        static AGAIN: OnceLock<Arc<std::sync::atomic::AtomicBool>> = OnceLock::new();
        let again = AGAIN.get_or_init(|| Arc::new(std::sync::atomic::AtomicBool::new(false)));
        // Registered first, so it sees the flag as it was before this signal.
        signal_hook::flag::register_conditional_default(SIGINT, again.clone())?;
        signal_hook::flag::register(SIGINT, again.clone())?;
        for signal in [SIGINT, SIGTERM] {
            signal_hook::flag::register_usize(signal, flag().clone(), signal as usize)?;
        }
    }
    Ok(())
}

/// Stop the work under way as a signal would (an embedder's cancel button, a Python
/// `KeyboardInterrupt`): the next [`check`] fails with [`Error::Interrupted`] naming `signal`
/// (`libc::SIGINT`, say). Process-wide, like the signals: every run and sweep of the process
/// stops. [`reset`] clears it for the next call.
pub fn request(signal: i32) {
    flag().store(signal.max(1) as usize, Ordering::Relaxed);
}

/// Clear a signal received or a [`request`]: work started after this runs to its end again.
pub fn reset() {
    flag().store(0, Ordering::Relaxed);
}

/// The signal received, if any.
pub fn received() -> Option<i32> {
    match flag().load(Ordering::Relaxed) {
        0 => None,
        s => Some(s as i32),
    }
}

/// [`Error::Interrupted`] once a signal has arrived.
#[inline]
pub fn check() -> Result<()> {
    match received() {
        None => Ok(()),
        Some(signal) => Err(Error::Interrupted { signal }),
    }
}

/// How many steps of an integrator pass between two [`check`]s: a few milliseconds of work.
pub const CHECK_EVERY: u64 = 1 << 12;
