//! Typed errors of the library.
//!
//! Every error says where it comes from (the file, the TOML key path, the CSV row, the simulation
//! time) and which class it belongs to: [`Error::is_input`] separates bad input (exit code 2 in the
//! binary) from failures of a well-formed run (I/O, divergence: exit code 1).

use std::path::PathBuf;

/// Result alias of the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in vdyn's library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scenario file is not valid TOML or does not match the schema. The message from the
    /// TOML parser carries the line, the column and the key path.
    #[error("{}: {}{message}", file.display(), key.as_ref().map(|k| format!("in `{k}`: ")).unwrap_or_default())]
    Toml {
        file: PathBuf,
        key: Option<String>,
        message: String,
    },

    /// A file named at `key` of scenario `file` is unreadable or malformed.
    #[error("{}: `{key}`: {inner}", file.display())]
    Referenced {
        file: PathBuf,
        key: String,
        inner: Box<Error>,
    },

    /// A value is present and well typed but out of its valid range, missing, or inconsistent.
    #[error("{}: `{key}`: {message}", file.display())]
    Invalid {
        file: PathBuf,
        key: String,
        message: String,
    },

    /// A curve or profile table is malformed. `row` is the 1-based line number in the file
    /// (the header is line 1), when the problem belongs to a row.
    #[error("{}{}: {message}", source_name, row.map(|r| format!(", line {r}")).unwrap_or_default())]
    Table {
        source_name: String,
        row: Option<usize>,
        message: String,
    },

    /// A file named by the input could not be read.
    #[error("{}: cannot read: {error}", path.display())]
    Read {
        path: PathBuf,
        error: std::io::Error,
    },

    /// The requested step is outside RK4's stability region for a mode of the linearised model.
    #[error(
        "{}: `run.step` = {} s is past the RK4 stability limit of this model \
         ({} s: with a larger step, |R(step lambda)| > 1 for a mode lambda of the model \
         linearised at rest, whose largest |lambda| is {lambda_max:.1} 1/s); use a step of at \
         most {} s",
        file.display(),
        significant(*step, 4),
        significant(*limit, 4),
        significant_down(*limit, 4)
    )]
    Unstable {
        file: PathBuf,
        step: f64,
        limit: f64,
        lambda_max: f64,
    },

    /// Shard files that do not make up one whole sweep.
    #[error("{message}")]
    Merge { message: String },

    /// Newton's method found no static equilibrium.
    #[error("{}: no static equilibrium found: {message}", file.display())]
    NoEquilibrium { file: PathBuf, message: String },

    /// The model linearised at its static equilibrium cannot be analysed: its Jacobian is not
    /// finite (a parameter beyond double precision's range) or an eigen-solver did not converge.
    #[error("{}: the model linearised at its static equilibrium is unusable: {message}", file.display())]
    Linearisation { file: PathBuf, message: String },

    /// The state became non-finite or absurdly large (beyond 1e6) during a run.
    #[error(
        "the simulation diverged at t = {time} s (the state is no longer finite or has passed \
         1e6 m or rad); a smaller run.step or smoother curves may help"
    )]
    Diverged { time: f64 },

    /// The adaptive method needed a step shorter than it can take.
    #[error(
        "the adaptive integration needed a step of {step:.3e} s at t = {time} s, below the \
         1e-12 s it can take; the equations are too stiff or discontinuous there (larger \
         tolerances or integrator = \"rk4\" may help)"
    )]
    StepTooSmall { time: f64, step: f64 },

    /// The adaptive method took more steps than its limit.
    #[error(
        "the adaptive integration passed {limit} steps at t = {time} s; the solution is too \
         rough for the tolerances (larger run.rtol and run.atol, or integrator = \"rk4\")"
    )]
    TooManySteps { time: f64, limit: u64 },

    /// Writing an output failed.
    #[error("{}: cannot write: {error}", path.display())]
    Write {
        path: PathBuf,
        error: std::io::Error,
    },

    /// Writing a CSV output failed (the CSV writer's own error, which may carry an I/O error).
    #[error("{}: cannot write: {error}", path.display())]
    Csv { path: PathBuf, error: csv::Error },

    /// Serialising an output as JSON failed.
    #[error("{}: cannot write: {error}", path.display())]
    Json {
        path: PathBuf,
        error: serde_json::Error,
    },

    /// The pool of worker threads could not start; usually more threads than the system
    /// allows, so it is counted as bad input.
    #[error("cannot start {threads} threads: {error}")]
    ThreadPool {
        threads: usize,
        error: rayon::ThreadPoolBuildError,
    },

    /// A history lacks a column that a figure draws. `path` is the history file.
    #[error("{}: no column `{column}` (a figure draws it)", path.display())]
    MissingColumn { path: PathBuf, column: String },

    /// The plotting library failed to draw or write the figure at `path`.
    #[error("{}: cannot draw the figure: {message}", path.display())]
    Figure { path: PathBuf, message: String },

    /// A signal file (`vdyn comfort`) lacks a column; `available` lists the columns it has.
    #[error("{}: no column `{column}`; the columns are: {}", path.display(), available.join(", "))]
    SignalColumn {
        path: PathBuf,
        column: String,
        available: Vec<String>,
    },

    /// A signal file is malformed: a cell that is not a finite number, a `t` column that does
    /// not increase uniformly, too little data. `line` is the 1-based line in the file (the
    /// header is line 1), when the problem belongs to a line.
    #[error("{}{}: {message}", path.display(), line.map(|l| format!(", line {l}")).unwrap_or_default())]
    Signal {
        path: PathBuf,
        line: Option<usize>,
        message: String,
    },

    /// A sample rate the ISO 2631-1 weighting filters cannot run at: not finite, below what
    /// they are made for, or (for a file) past what a bounded evaluation allows; `message`
    /// says which.
    #[error("a sample rate of {rate_hz} Hz {message}")]
    SampleRate { rate_hz: f64, message: String },

    /// The spectral method needs a generated random road (`road.kind = "iso8608"`, whose PSD
    /// it integrates); `road` describes the scenario's road.
    #[error(
        "{}: the spectral method needs an ISO 8608 random road (`road.kind = \"iso8608\"`), \
         and this scenario's road is {road}",
        file.display()
    )]
    SpectralRoad { file: PathBuf, road: String },

    /// The spectral method maps road wavenumber to frequency by the speed, which is 0.
    #[error(
        "{}: `run.speed_kmh` is 0: the spectral method maps the road's spatial frequencies to \
         time frequencies by the speed (f = v n), so it needs a speed above 0",
        file.display()
    )]
    SpectralStandstill { file: PathBuf },

    /// Another process holds the lock of these outputs ([`crate::output::OutputLock`]): it is
    /// writing them now.
    #[error(
        "{}: another vdyn is writing {} there (it holds the lock {}); let it finish, or write to \
         another directory",
        dir.display(),
        if what.is_empty() { "its outputs" } else { what },
        lock.display()
    )]
    Locked {
        dir: PathBuf,
        lock: PathBuf,
        what: String,
    },

    /// SIGINT or SIGTERM arrived ([`crate::interrupt`]); the work stopped and what it had
    /// half-written was removed.
    #[error("interrupted by {} (signal {signal})", signal_name(*signal))]
    Interrupted { signal: i32 },

    /// An option of an analysis is out of its range (`--points 1`, `--fmin` above `--fmax`);
    /// `message` names the option and what it takes.
    #[error("{message}")]
    Option { message: String },

    /// An analysis of a valid scenario gave a value that is not finite (the frequency
    /// response of a linearised model singular at a frequency asked for).
    #[error("{}: {message}", file.display())]
    NotFinite { file: PathBuf, message: String },
}

/// `SIGINT`, `SIGTERM` or `signal N`, for messages.
fn signal_name(signal: i32) -> &'static str {
    match signal {
        libc::SIGINT => "SIGINT",
        libc::SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

/// Read a whole text file, with the path in the error.
pub fn read_text(path: &std::path::Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|error| Error::Read {
        path: path.to_path_buf(),
        error,
    })
}

impl Error {
    /// The signal that stopped the work, if this error is [`Error::Interrupted`] (the binary
    /// exits 128 + it).
    pub fn signal(&self) -> Option<i32> {
        match self {
            Error::Interrupted { signal } => Some(*signal),
            Error::Referenced { inner, .. } => inner.signal(),
            _ => None,
        }
    }

    /// True when the error is the input's fault (the binary exits with code 2), false for
    /// failures of a valid run (code 1).
    pub fn is_input(&self) -> bool {
        match self {
            Error::Referenced { inner, .. } => inner.is_input(),
            Error::Toml { .. }
            | Error::Invalid { .. }
            | Error::Table { .. }
            | Error::Read { .. }
            | Error::Unstable { .. }
            | Error::NoEquilibrium { .. }
            | Error::Linearisation { .. }
            | Error::Merge { .. }
            | Error::ThreadPool { .. }
            | Error::MissingColumn { .. }
            | Error::SignalColumn { .. }
            | Error::Signal { .. }
            | Error::SampleRate { .. }
            | Error::SpectralRoad { .. }
            | Error::SpectralStandstill { .. }
            | Error::Option { .. } => true,
            Error::Diverged { .. }
            | Error::StepTooSmall { .. }
            | Error::TooManySteps { .. }
            | Error::Write { .. }
            | Error::Csv { .. }
            | Error::Json { .. }
            | Error::Figure { .. }
            | Error::Locked { .. }
            | Error::NotFinite { .. }
            | Error::Interrupted { .. } => false,
        }
    }
}

/// `x` to `digits` significant digits (`digits` >= 1), trailing zeros dropped: plain decimals
/// from 1e-4 up to 1e6 (`0.02416`, `431.1`), exponent form beyond (`2.416e-5`).
pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let digits = digits.max(1);
    // `{:.Ne}` rounds to N + 1 significant digits; its exponent is that of the rounded value.
    let e = format!("{:.*e}", digits - 1, x);
    let (mantissa, exp) = e.split_once('e').unwrap_or((&e, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-4..6).contains(&exp) {
        let decimals = (digits as i32 - 1 - exp).max(0) as usize;
        trim_zeros(&format!("{x:.decimals$}"))
    } else {
        format!("{}e{exp}", trim_zeros(mantissa))
    }
}

/// Like [`significant`], but rounded towards zero: a limit shown this way is never past the
/// true one ("use a step of at most ...").
pub fn significant_down(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let digits = digits.max(1) as i32;
    let scale = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    let down = (x * scale).trunc() / scale;
    // `down` may be a hair below its decimal (0.006461 as 0.0064609999..): shown to `digits`
    // digits it is the truncated value itself.
    significant(down, digits as usize)
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(significant(2.4164228127596905e-2, 4), "0.02416");
        assert_eq!(significant(6.461e-3, 4), "0.006461");
        assert_eq!(significant(0.05, 4), "0.05");
        assert_eq!(significant(1e-4, 4), "0.0001");
        assert_eq!(significant(2.4168e-5, 4), "2.417e-5");
        assert_eq!(significant(431.06, 4), "431.1");
        assert_eq!(significant(9.99996e-3, 4), "0.01");
        assert_eq!(significant(-1.23456e7, 4), "-1.235e7");
        assert_eq!(significant_down(6.4619e-3, 4), "0.006461");
        assert_eq!(significant_down(2.4164228127596905e-2, 4), "0.02416");
        assert_eq!(significant_down(0.05, 4), "0.05");
    }

    #[test]
    fn the_stability_message_has_four_significant_digits() {
        let e = Error::Unstable {
            file: PathBuf::from("s.toml"),
            step: 2.4164228127596905e-2,
            limit: 6.4619e-3,
            lambda_max: 431.1,
        };
        let text = e.to_string();
        assert!(text.contains("`run.step` = 0.02416 s"), "{text}");
        assert!(text.contains("(0.006462 s:"), "{text}");
        assert!(text.contains("at most 0.006461 s"), "{text}");
        assert!(!text.contains("2.4164228"), "{text}");
    }
}
