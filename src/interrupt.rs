//! Stopping cleanly: on SIGINT and SIGTERM, and when a library caller cancels its call.
//!
//! [`install`] makes the two signals set a process-wide flag instead of killing the process;
//! long loops (the integrators, a sweep's cases) poll [`check`] and return
//! [`Error::Interrupted`], which unwinds through the ordinary error path: every `Drop` runs, so
//! half-written files are removed and the binary exits 128 + the signal's number (130 for
//! SIGINT, 143 for SIGTERM).
//!
//! A library caller (an embedder's cancel button, the Python module's `KeyboardInterrupt`)
//! stops one call, not the process: it makes a [`CancelToken`], runs the call under it
//! ([`CancelToken::run`], or the `cancel` field of [`crate::RunOptions`] and
//! [`crate::SweepOptions`]) and calls [`CancelToken::cancel`] from another thread; other calls
//! of the same process run on. [`check`] sees the token of the call running on its thread; a
//! sweep hands its token to its worker threads.
//!
//! Neither the flag nor the token is an argument of the steppers, a departure from the
//! library's explicit-argument style: threading a token through every run and stepper would
//! put it in every signature for a check that costs one relaxed load and a thread-local read
//! every few thousand steps. Without [`install`] and without a token, [`check`] always
//! succeeds.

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

/// A stop request for the calls run under it: [`CancelToken::cancel`] makes their next
/// [`check`] fail with [`Error::Interrupted`]. Clones share one flag, so a clone can be kept by
/// the thread that cancels.
#[derive(Debug, Clone, Default)]
pub struct CancelToken(Arc<AtomicUsize>);

impl CancelToken {
    /// A token not cancelled.
    pub fn new() -> Self {
        Self::default()
    }

    /// Stop the calls under this token as SIGINT (Ctrl-C) would: their error names SIGINT.
    pub fn cancel(&self) {
        self.cancel_as(libc::SIGINT);
    }

    /// Stop the calls under this token, the error naming `signal` (a number below 1 is
    /// taken as 1: the token's state 0 means "not cancelled").
    pub fn cancel_as(&self, signal: i32) {
        self.0.store(signal.max(1) as usize, Ordering::Relaxed);
    }

    /// Make the token usable again: calls started after this run to their end.
    pub fn reset(&self) {
        self.0.store(0, Ordering::Relaxed);
    }

    /// The signal it was cancelled as, if it was.
    pub fn cancelled(&self) -> Option<i32> {
        match self.0.load(Ordering::Relaxed) {
            0 => None,
            s => Some(s as i32),
        }
    }

    /// Run `work` on this thread under this token: every [`check`] within it, and within the
    /// threads a sweep starts for it, fails once the token is cancelled. Tokens nest: work
    /// under an inner token stops when either token is cancelled.
    pub fn run<R>(&self, work: impl FnOnce() -> R) -> R {
        within(Some(self), work)
    }
}

thread_local! {
    /// The tokens of the calls running on this thread, outermost first.
    static CURRENT: std::cell::RefCell<Vec<CancelToken>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The tokens the work on this thread runs under, to hand to the threads it starts
/// ([`Within::set`]).
#[derive(Debug, Clone, Default)]
pub(crate) struct Tokens(Vec<CancelToken>);

/// The tokens of the call running on this thread.
pub(crate) fn current() -> Tokens {
    Tokens(CURRENT.with(|c| c.borrow().clone()))
}

/// Run `work` under `token` as well as the tokens already in force on this thread (none: under
/// those only), restoring the thread's tokens afterwards, whether `work` returns or unwinds.
pub(crate) fn within<R>(token: Option<&CancelToken>, work: impl FnOnce() -> R) -> R {
    let _within = Within::add(token);
    work()
}

/// While it lives, this thread's tokens are changed; dropping it restores them. Crate-private:
/// guards must be dropped in the reverse order of their making, which scoped use ensures.
#[must_use = "the tokens hold only while the guard lives"]
pub(crate) struct Within(Vec<CancelToken>);

impl Within {
    fn replace(tokens: Vec<CancelToken>) -> Self {
        Within(CURRENT.with(|c| c.replace(tokens)))
    }

    /// `token` too, besides the tokens in force (`None`: no change).
    pub(crate) fn add(token: Option<&CancelToken>) -> Self {
        let mut tokens = CURRENT.with(|c| c.borrow().clone());
        tokens.extend(token.cloned());
        Self::replace(tokens)
    }

    /// Exactly `tokens` (a sweep's worker thread, taking its caller's).
    pub(crate) fn set(tokens: &Tokens) -> Self {
        Self::replace(tokens.0.clone())
    }

    /// No token: for a thread that waits for workers and meanwhile may run other work of its
    /// own thread pool (a rayon worker calling a sweep), which is not under this call's tokens.
    pub(crate) fn clear() -> Self {
        Self::replace(Vec::new())
    }
}

impl Drop for Within {
    fn drop(&mut self) {
        let previous = std::mem::take(&mut self.0);
        CURRENT.with(|c| *c.borrow_mut() = previous);
    }
}

/// The signal received, or the signal a token in force on this thread was cancelled as, if any.
pub fn received() -> Option<i32> {
    match flag().load(Ordering::Relaxed) {
        0 => CURRENT.with(|c| c.borrow().iter().find_map(CancelToken::cancelled)),
        s => Some(s as i32),
    }
}

/// [`Error::Interrupted`] once a signal has arrived or a token in force on this thread is
/// cancelled.
#[inline]
pub fn check() -> Result<()> {
    match received() {
        None => Ok(()),
        Some(signal) => Err(Error::Interrupted { signal }),
    }
}

/// How many steps of an integrator pass between two [`check`]s: a few milliseconds of work.
pub const CHECK_EVERY: u64 = 1 << 12;
