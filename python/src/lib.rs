//! `vdyn._native`: the Rust side of the Python module. The Python package (`vdyn/__init__.py`)
//! wraps it: it turns paths, TOML strings and dicts into the text this module takes, and the
//! columns and tables it returns into NumPy arrays and pandas DataFrames.
//!
//! The work runs on a thread of its own while the calling thread, without the GIL, waits for
//! it and looks for Python signals every 50 ms: Ctrl-C stops the run or sweep at its next check
//! (the call's [`vdyn::CancelToken`], cancelled) and raises `KeyboardInterrupt`.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyByteArray;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;
use vdyn::output::HistoryFormat;
use vdyn::scenario::ScenarioSource;
use vdyn::sweep::{parse_range, parse_values, Axis, AxisKind, Param, Shard, Sweep};
use vdyn::{RunOptions, RunOutput, SweepOptions};

create_exception!(
    _native,
    ScenarioError,
    PyValueError,
    "Bad input: the scenario, a key set on it or an argument (the command line exits 2)."
);
create_exception!(
    _native,
    SimulationError,
    PyRuntimeError,
    "A valid input whose run failed: it diverged, or a file could not be written (the command \
     line exits 1)."
);

/// The Python exception of a vdyn error, with the message the command line prints.
fn py_err(e: vdyn::Error) -> PyErr {
    let message = e.to_string();
    if e.is_input() {
        ScenarioError::new_err(message)
    } else {
        SimulationError::new_err(message)
    }
}

/// A JSON value (as Python's `json.dumps` wrote it) as a TOML value; `null` has none.
fn toml_value(key: &str, v: &serde_json::Value) -> Result<toml::Value, String> {
    use serde_json::Value as J;
    Ok(match v {
        J::Null => return Err(format!("{key}: None is not a TOML value")),
        J::Bool(b) => toml::Value::Boolean(*b),
        J::Number(n) => match n.as_i64() {
            Some(i) => toml::Value::Integer(i),
            None => toml::Value::Float(n.as_f64().unwrap_or(f64::NAN)),
        },
        J::String(s) => toml::Value::String(s.clone()),
        J::Array(a) => toml::Value::Array(
            a.iter()
                .enumerate()
                .map(|(i, v)| toml_value(&format!("{key}[{i}]"), v))
                .collect::<Result<_, _>>()?,
        ),
        J::Object(o) => {
            let mut t = toml::Table::new();
            for (k, v) in o {
                let sub = if key.is_empty() {
                    k.clone()
                } else {
                    format!("{key}.{k}")
                };
                t.insert(k.clone(), toml_value(&sub, v)?);
            }
            toml::Value::Table(t)
        }
    })
}

/// A scenario given as a dict (its JSON) as TOML text.
#[pyfunction]
fn toml_of_json(json: &str) -> PyResult<String> {
    let v: serde_json::Value =
        serde_json::from_str(json).map_err(|e| ScenarioError::new_err(e.to_string()))?;
    match toml_value("", &v).map_err(ScenarioError::new_err)? {
        toml::Value::Table(t) => {
            toml::to_string(&t).map_err(|e| ScenarioError::new_err(e.to_string()))
        }
        _ => Err(ScenarioError::new_err(
            "a scenario dict must map section names to tables",
        )),
    }
}

/// The scenario `text` (named `file` in messages, relative paths against `dir`) and the keys
/// of `set` (a JSON object of key to value): values other than numbers set on it, numbers
/// returned to be set as `--set` sets them ([`ScenarioSource::with_numbers`]: the key must be a
/// number in the scenario, an integer value is written as one).
fn source(
    text: &str,
    file: &str,
    dir: &str,
    set: Option<&str>,
) -> PyResult<(ScenarioSource, Vec<(String, f64)>)> {
    let mut source =
        ScenarioSource::new(text.to_string(), Path::new(file), Path::new(dir)).map_err(py_err)?;
    let mut numbers = Vec::new();
    if let Some(set) = set {
        let keys: serde_json::Map<String, serde_json::Value> =
            serde_json::from_str(set).map_err(|e| ScenarioError::new_err(format!("set: {e}")))?;
        for (key, v) in &keys {
            match v.as_f64() {
                Some(x) if v.is_number() => numbers.push((key.clone(), x)),
                _ => {
                    let value = toml_value(key, v).map_err(ScenarioError::new_err)?;
                    source.set(key, value).map_err(py_err)?;
                }
            }
        }
    }
    Ok((source, numbers))
}

/// The scenario of `source` with `numbers` set, validated together (as `vdyn run --set`).
fn scenario_with(source: &ScenarioSource, numbers: &[(String, f64)]) -> PyResult<vdyn::Scenario> {
    if numbers.is_empty() {
        return source.scenario().map_err(py_err);
    }
    let keys: Vec<(&str, f64)> = numbers.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    source.with_numbers(&keys).map_err(py_err)
}

/// Run `work` on a thread of its own, the GIL released, checking for Python signals meanwhile;
/// `tick` is called on the waiting thread, with the GIL, at each check (a progress line). An
/// exception from `tick` (a `KeyboardInterrupt` raised while it ran Python code) stops the work
/// as a signal does.
fn cancellable<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> vdyn::Result<T> + Send,
    tick: &dyn Fn(Python<'_>) -> PyResult<()>,
) -> PyResult<T> {
    // This call's own stop request: other calls (other Python threads) run on.
    let token = vdyn::CancelToken::new();
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel();
        let work_token = token.clone();
        scope.spawn(move || {
            let _ = tx.send(work_token.run(work));
        });
        // Only this thread receives; the mutex makes the receiver shareable with `detach`.
        let rx = std::sync::Mutex::new(rx);
        let recv = |timeout: Option<Duration>| {
            let rx = rx.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
            match timeout {
                Some(t) => rx.recv_timeout(t),
                None => rx.recv().map_err(|_| mpsc::RecvTimeoutError::Disconnected),
            }
        };
        loop {
            let got = py.detach(|| recv(Some(Duration::from_millis(50))));
            match got {
                Ok(result) => return result.map_err(py_err),
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(SimulationError::new_err(
                        "the run's thread ended without a result",
                    ))
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
            }
            if let Err(e) = tick(py).and_then(|_| py.check_signals()) {
                // Stop the work at its next check and wait for it: nothing runs on after the
                // exception is raised.
                token.cancel();
                let _ = py.detach(|| recv(None));
                return Err(e);
            }
        }
    })
}

/// A run's results, kept in Rust until asked for.
#[pyclass(module = "vdyn._native", frozen)]
struct NativeRun {
    out: RunOutput,
    format: HistoryFormat,
}

#[pymethods]
impl NativeRun {
    /// The summary as `summary.json` holds it.
    fn summary_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.out.summary)
            .map_err(|e| SimulationError::new_err(e.to_string()))
    }

    /// The warnings as `summary.json`'s `warnings` holds them.
    fn warnings_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.out.warnings)
            .map_err(|e| SimulationError::new_err(e.to_string()))
    }

    /// The history's column names, `[]` when the run kept none.
    fn history_names(&self) -> Vec<String> {
        self.out
            .history
            .as_ref()
            .map_or_else(Vec::new, |h| h.names().to_vec())
    }

    /// Column `j` of the history as little-endian f64 bytes, a `bytearray` (NumPy reads it
    /// without a copy per value, as an array the caller may change).
    fn history_column<'py>(&self, py: Python<'py>, j: usize) -> PyResult<Bound<'py, PyByteArray>> {
        let h = self
            .out
            .history
            .as_ref()
            .ok_or_else(|| SimulationError::new_err("this run kept no history"))?;
        let c = h
            .columns()
            .get(j)
            .ok_or_else(|| PyValueError::new_err(format!("no history column {j}")))?;
        let mut bytes = Vec::with_capacity(8 * c.len());
        for v in c {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        Ok(PyByteArray::new(py, &bytes))
    }

    /// Write the files `vdyn run` writes into `dir`, with the history in `history_format`
    /// (`csv` or `npy`; the scenario's by default).
    #[pyo3(signature = (dir, history_format=None))]
    fn to_dir(&self, py: Python<'_>, dir: PathBuf, history_format: Option<&str>) -> PyResult<()> {
        let format = match history_format {
            None => self.format,
            Some(f) => f.parse().map_err(ScenarioError::new_err)?,
        };
        cancellable(py, || self.out.write_dir(&dir, format), &|_| Ok(()))
    }
}

/// Run scenario `text` in memory (see the Python `vdyn.run`).
#[pyfunction]
#[pyo3(signature = (text, file, dir, set=None, history=true))]
fn run(
    py: Python<'_>,
    text: &str,
    file: &str,
    dir: &str,
    set: Option<&str>,
    history: bool,
) -> PyResult<NativeRun> {
    let (source, numbers) = source(text, file, dir, set)?;
    let scenario = scenario_with(&source, &numbers)?;
    let format = scenario.run.history_format;
    let out = cancellable(
        py,
        || {
            vdyn::run(
                &scenario,
                &RunOptions {
                    history,
                    ..RunOptions::default()
                },
            )
        },
        &|_| Ok(()),
    )?;
    Ok(NativeRun { out, format })
}

/// The `sweep.csv` text of a sweep of scenario `text` over `axes`, a JSON list of `[name,
/// values]` pairs: a scenario key or a factor (`stiffness`, `damping`, `front_stiffness`, ...)
/// and a list of numbers or a range text (`"0.7..1.3"`, step `step`). `method` is `time` or
/// `spectral` (`vdyn sweep --method`), `points` the spectral method's grid (`--points`).
#[pyfunction]
#[pyo3(signature = (text, file, dir, axes, set=None, jobs=None, step=0.1, progress=None, method="time", points=None))]
#[allow(clippy::too_many_arguments)]
fn sweep(
    py: Python<'_>,
    text: &str,
    file: &str,
    dir: &str,
    axes: &str,
    set: Option<&str>,
    jobs: Option<usize>,
    step: f64,
    progress: Option<Py<PyAny>>,
    method: &str,
    points: Option<i64>,
) -> PyResult<String> {
    let method: vdyn::sweep::SweepMethod = method
        .parse()
        .map_err(|e: String| ScenarioError::new_err(e))?;
    let spectral = method == vdyn::sweep::SweepMethod::Spectral;
    if points.is_some() && !spectral {
        return Err(ScenarioError::new_err(
            "points: the grid of the spectral method, for method=\"spectral\"",
        ));
    }
    let points = match points {
        Some(p) => points_arg(p)?,
        None => vdyn::analysis::spectral::DEFAULT_POINTS,
    };
    if spectral {
        vdyn::SpectralOptions { points }.check().map_err(py_err)?;
    }
    let (mut source, numbers) = source(text, file, dir, set)?;
    // Keys set on every case: written into the base, each checked as `--set` checks it.
    for (key, v) in &numbers {
        source.with_numbers(&[(key.as_str(), *v)]).map_err(py_err)?;
        let value = if v.fract() == 0.0 && v.abs() <= vdyn::sweep::MAX_EXACT_INTEGER {
            toml::Value::Integer(*v as i64)
        } else {
            toml::Value::Float(*v)
        };
        source.set(key, value).map_err(py_err)?;
    }
    let base = source.scenario().map_err(py_err)?;
    // A broken base fails every case: refused before any runs, as `vdyn sweep` refuses it (a
    // spectral sweep's base must take the spectral method: an ISO 8608 road).
    if spectral {
        vdyn::Simulation::prepare_at_rest(base.clone())
            .and_then(|sim| sim.spectral(points))
            .map_err(py_err)?;
    } else {
        vdyn::Simulation::prepare(base.clone()).map_err(py_err)?;
    }
    let given: Vec<(String, serde_json::Value)> =
        serde_json::from_str(axes).map_err(|e| ScenarioError::new_err(e.to_string()))?;
    let mut keys = Vec::new();
    let mut factors = Vec::new();
    for (name, values) in given {
        let kind = AxisKind::ALL.into_iter().find(|k| k.name() == name);
        let values = match &values {
            // Factors as `--stiffness` takes them (each > 0), key values as `--set` does.
            serde_json::Value::String(range) if kind.is_some() => parse_range(range, step)
                .map_err(|e| ScenarioError::new_err(format!("{name}: {e}")))?,
            serde_json::Value::String(range) => parse_values(range, step)
                .map_err(|e| ScenarioError::new_err(format!("{name}: {e}")))?,
            serde_json::Value::Array(a) => a
                .iter()
                .map(|v| {
                    v.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
                        ScenarioError::new_err(format!("{name}: {v} is not a finite number"))
                    })
                })
                .collect::<PyResult<Vec<f64>>>()?,
            serde_json::Value::Number(n) => vec![n.as_f64().unwrap_or(f64::NAN)],
            other => {
                return Err(ScenarioError::new_err(format!(
                    "{name}: expected a number, a list of numbers or a range text such as \
                     \"0.7..1.3\", got {other}"
                )))
            }
        };
        match kind {
            Some(kind) => {
                if let Some(v) = values.iter().find(|v| **v <= 0.0) {
                    return Err(ScenarioError::new_err(format!(
                        "{name}: factor {v}: a factor must be > 0"
                    )));
                }
                factors.push(Axis::factor(kind, values))
            }
            None if name.contains('.') => keys.push(Axis::key(name, values)),
            None => {
                let names: Vec<&str> = AxisKind::ALL.iter().map(|k| k.name()).collect();
                return Err(ScenarioError::new_err(format!(
                    "{name}: not a sweep axis: expected a scenario key (`run.speed_kmh`) or one \
                     of {}",
                    names.join(", ")
                )));
            }
        }
    }
    // Key axes first, then the factors in their fixed order, as `vdyn sweep` orders them.
    factors.sort_by_key(|a| match a.param {
        Param::Factor(kind) => AxisKind::ALL.iter().position(|k| *k == kind),
        Param::Key(_) => None,
    });
    keys.extend(factors);
    if keys.is_empty() {
        return Err(ScenarioError::new_err(
            "no sweep axis given: set a key to a list of values, or give stiffness, damping, ...",
        ));
    }
    let total = vdyn::sweep::case_count(&keys).map_err(|e| ScenarioError::new_err(e.0))?;
    let plan = Sweep {
        base,
        source: Some(std::sync::Arc::new(source)),
        axes: keys,
        shard: Shard::ALL,
        histories: None,
        method,
        points,
    };
    let options = SweepOptions {
        keep_cases: false,
        jobs: match jobs {
            Some(0) => return Err(ScenarioError::new_err("jobs must be at least 1")),
            Some(n) if n > vdyn::sweep::MAX_JOBS => {
                return Err(ScenarioError::new_err(format!(
                    "jobs = {n}: at most {} threads",
                    vdyn::sweep::MAX_JOBS
                )))
            }
            Some(n) => n,
            None => SweepOptions::default().jobs,
        },
        // The call's own token, set by `cancellable`.
        cancel: None,
    };
    let done = AtomicUsize::new(0);
    let out = cancellable(
        py,
        || {
            vdyn::sweep_with_progress(&plan, &options, &|| {
                done.fetch_add(1, Ordering::Relaxed);
            })
        },
        &|py| {
            // The last line is the final call's, below.
            let n = done.load(Ordering::Relaxed);
            match &progress {
                Some(p) if n < total => p.call1(py, (n, total)).map(|_| ()),
                _ => Ok(()),
            }
        },
    )?;
    if let Some(p) = &progress {
        p.call1(py, (out.outcome.done, total))?;
    }
    Ok(out.csv)
}

/// The scenario `text` (see [`source`]) with the keys of `set` set, validated.
fn scenario_of(text: &str, file: &str, dir: &str, set: Option<&str>) -> PyResult<vdyn::Scenario> {
    let (source, numbers) = source(text, file, dir, set)?;
    scenario_with(&source, &numbers)
}

/// What `vdyn check` shows of scenario `text`, as JSON (see the Python `vdyn.check`).
#[pyfunction]
#[pyo3(signature = (text, file, dir, set=None))]
fn check(py: Python<'_>, text: &str, file: &str, dir: &str, set: Option<&str>) -> PyResult<String> {
    let scenario = scenario_of(text, file, dir, set)?;
    cancellable(py, || vdyn::check(&scenario).map(|o| o.json), &|_| Ok(()))
}

/// The modes JSON of `vdyn modes --json` for scenario `text` (see the Python `vdyn.modes`).
#[pyfunction]
#[pyo3(signature = (text, file, dir, set=None))]
fn modes(py: Python<'_>, text: &str, file: &str, dir: &str, set: Option<&str>) -> PyResult<String> {
    let scenario = scenario_of(text, file, dir, set)?;
    cancellable(py, || vdyn::modes(&scenario).map(|o| o.json), &|_| Ok(()))
}

/// A `points=` argument: a negative one is refused as the command refuses a count out of range
/// (a Python int would otherwise raise `OverflowError`).
fn points_arg(points: i64) -> PyResult<usize> {
    usize::try_from(points).map_err(|_| {
        ScenarioError::new_err(format!(
            "--points {points}: expected 2 .. {}",
            vdyn::api::MAX_ANALYSIS_POINTS
        ))
    })
}

/// The `frf.csv` text of `vdyn frf` for scenario `text` (see the Python `vdyn.frf`).
#[pyfunction]
#[pyo3(signature = (text, file, dir, set=None, fmin=0.1, fmax=50.0, points=400, input="road", no_delay=false))]
#[allow(clippy::too_many_arguments)] // the options of `vdyn frf`, by keyword from Python
fn frf(
    py: Python<'_>,
    text: &str,
    file: &str,
    dir: &str,
    set: Option<&str>,
    fmin: f64,
    fmax: f64,
    points: i64,
    input: &str,
    no_delay: bool,
) -> PyResult<String> {
    let scenario = scenario_of(text, file, dir, set)?;
    let options = vdyn::FrfOptions {
        fmin,
        fmax,
        points: points_arg(points)?,
        input: input.to_string(),
        no_delay,
    };
    cancellable(
        py,
        || vdyn::frf(&scenario, &options).map(|o| o.csv),
        &|_| Ok(()),
    )
}

/// `spectral.json` and `spectral_psd.csv` of `vdyn spectral` for scenario `text` (see the
/// Python `vdyn.spectral`).
#[pyfunction]
#[pyo3(signature = (text, file, dir, set=None, points=vdyn::analysis::spectral::DEFAULT_POINTS as i64))]
fn spectral(
    py: Python<'_>,
    text: &str,
    file: &str,
    dir: &str,
    set: Option<&str>,
    points: i64,
) -> PyResult<(String, String)> {
    let options = vdyn::SpectralOptions {
        points: points_arg(points)?,
    };
    options.check().map_err(py_err)?;
    let scenario = scenario_of(text, file, dir, set)?;
    cancellable(
        py,
        || vdyn::spectral(&scenario, &options).map(|o| (o.json, o.csv)),
        &|_| Ok(()),
    )
}

/// `road.json` and `road.csv` of `vdyn road` for scenario `text` (see the Python `vdyn.road`).
#[pyfunction]
fn road(py: Python<'_>, text: &str, file: &str, dir: &str) -> PyResult<(String, String)> {
    let scenario = scenario_of(text, file, dir, None)?;
    cancellable(
        py,
        || vdyn::road(&scenario).map(|o| (o.json, o.csv)),
        &|_| Ok(()),
    )
}

/// The JSON of `vdyn comfort --json` for `signal`, little-endian f64 samples at `rate` Hz on
/// `axis` (see the Python `vdyn.comfort`).
#[pyfunction]
fn comfort(py: Python<'_>, signal: &[u8], rate: f64, axis: &str) -> PyResult<String> {
    let axis: vdyn::comfort::Axis = axis
        .parse()
        .map_err(|e: String| ScenarioError::new_err(format!("axis: {e}")))?;
    let samples: Vec<f64> = signal
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
        .collect();
    cancellable(
        py,
        || vdyn::comfort(&samples, rate, axis).map(|o| o.json),
        &|_| Ok(()),
    )
}

/// The Rust side of `vdyn`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("__version__", vdyn::sweep::VERSION)?;
    m.add_class::<NativeRun>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(toml_of_json, m)?)?;
    for f in [
        wrap_pyfunction!(check, m)?,
        wrap_pyfunction!(modes, m)?,
        wrap_pyfunction!(frf, m)?,
        wrap_pyfunction!(spectral, m)?,
        wrap_pyfunction!(road, m)?,
        wrap_pyfunction!(comfort, m)?,
        wrap_pyfunction!(psd, m)?,
        wrap_pyfunction!(psd_samples, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}

/// The request of `vdyn psd` for the columns `columns` of `path` (a file, or the name of samples
/// in memory in messages).
fn psd_request(
    path: PathBuf,
    columns: Vec<String>,
    time_column: String,
    segment: f64,
    speed_kmh: Option<f64>,
) -> vdyn::spectrum::PsdRequest {
    vdyn::spectrum::PsdRequest {
        path,
        columns,
        time_column,
        segment_s: segment,
        speed_kmh,
    }
}

/// `psd.json` and `psd.csv` of `vdyn psd` for the columns of the file `path` (see the Python
/// `vdyn.psd`).
#[pyfunction]
#[pyo3(signature = (path, columns, time_column, segment, speed_kmh=None))]
fn psd(
    py: Python<'_>,
    path: PathBuf,
    columns: Vec<String>,
    time_column: String,
    segment: f64,
    speed_kmh: Option<f64>,
) -> PyResult<(String, String)> {
    let request = psd_request(path, columns, time_column, segment, speed_kmh);
    cancellable(
        py,
        || vdyn::spectrum::psd_file(&request).map(|o| (o.to_json(), o.to_csv())),
        &|_| Ok(()),
    )
}

/// `psd.json` and `psd.csv` of `vdyn psd` for columns in memory: `names` every column's name,
/// `values` the little-endian f64 samples of each (`None` for one not given), timed by
/// `time_column` or, when given, by `rate` Hz; `source` names them in messages (see the Python
/// `vdyn.psd`).
#[pyfunction]
#[pyo3(signature = (source, names, values, columns, time_column, segment, rate=None, speed_kmh=None))]
#[allow(clippy::too_many_arguments)] // the options of `vdyn psd`, by keyword from Python
fn psd_samples(
    py: Python<'_>,
    source: PathBuf,
    names: Vec<String>,
    values: Vec<Option<Bound<'_, pyo3::types::PyBytes>>>,
    columns: Vec<String>,
    time_column: String,
    segment: f64,
    rate: Option<f64>,
    speed_kmh: Option<f64>,
) -> PyResult<(String, String)> {
    use pyo3::types::PyBytesMethods;
    let samples = vdyn::spectrum::Samples {
        names,
        values: values
            .iter()
            .map(|v| {
                v.as_ref().map(|b| {
                    b.as_bytes()
                        .chunks_exact(8)
                        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
                        .collect()
                })
            })
            .collect(),
        rate_hz: rate,
    };
    let request = psd_request(source, columns, time_column, segment, speed_kmh);
    cancellable(
        py,
        || vdyn::spectrum::psd_samples(&request, &samples).map(|o| (o.to_json(), o.to_csv())),
        &|_| Ok(()),
    )
}
