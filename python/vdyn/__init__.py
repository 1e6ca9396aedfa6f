"""vdyn: ride (vertical) dynamics of road vehicles, the 7-DOF full-vehicle model, from Python.

The same model, the same inputs and the same numbers as the ``vdyn`` command, without files or
processes in between::

    import vdyn
    run = vdyn.run("scenarios/hole_loaded.toml", set={"run.speed_kmh": 60})
    run.summary["dofs"]["xp"]["amplitude"]     # summary.json, as a dict
    run.history["xp"]                          # history.csv, as a DataFrame (or NumPy arrays)
    table = vdyn.sweep("scenarios/hole_loaded.toml", set={"run.speed_kmh": [20, 40, 60]})
    vdyn.modes("scenarios/hole_loaded.toml")["modes"][0]["natural_frequency_hz"]

The analyses are here too, each as its command computes it: :func:`check`, :func:`modes`,
:func:`frf`, :func:`spectral`, :func:`road`, :func:`comfort` (of a signal in memory) and
:func:`psd` (Welch PSDs of a file's columns or of columns in memory).

A scenario is a path to a TOML file, a TOML string or a dict of the same tables. Bad input
raises :class:`ScenarioError` (a ``ValueError``) with the message the command prints; a valid
run that fails (diverges) raises :class:`SimulationError`. Ctrl-C stops a run or a sweep and
raises ``KeyboardInterrupt``.
"""

from __future__ import annotations

import io
import json
import os
import sys
from typing import Any, Callable, Dict, List, Mapping, NamedTuple, Optional, Sequence, Union

import numpy as np

from . import _native
from ._native import ScenarioError, SimulationError

__version__: str = _native.__version__
__all__ = [
    "run",
    "sweep",
    "check",
    "modes",
    "frf",
    "spectral",
    "road",
    "comfort",
    "psd",
    "Run",
    "SpectralResult",
    "RoadResult",
    "PsdResult",
    "ScenarioError",
    "SimulationError",
    "__version__",
]

Scenario = Union[str, "os.PathLike[str]", Mapping[str, Any]]

def _source(scenario: Scenario) -> "tuple[str, str, str]":
    """The TOML text of ``scenario``, the name messages give it, and the folder its relative
    paths (curve files) resolve against."""
    if isinstance(scenario, Mapping):
        return _native.toml_of_json(json.dumps(scenario)), "<dict>", os.getcwd()
    if isinstance(scenario, os.PathLike) or (
        isinstance(scenario, str)
        and "\n" not in scenario
        and (scenario.endswith(".toml") or os.path.isfile(scenario))
    ):
        path = os.fspath(scenario)
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise ScenarioError(f"{path}: cannot read the scenario: {e.strerror}") from None
        return text, path, os.path.dirname(os.path.abspath(path))
    if isinstance(scenario, str):
        if "\n" not in scenario and os.sep in scenario and "=" not in scenario:
            raise ScenarioError(f"{scenario}: cannot read the scenario: no such file")
        return scenario, "<string>", os.getcwd()
    raise TypeError(
        f"scenario: expected a path, a TOML string or a dict, got {type(scenario).__name__}"
    )


def _plain(v: Any) -> Any:
    """NumPy scalars as Python numbers, for json."""
    if isinstance(v, np.generic):
        return v.item()
    raise TypeError(f"{type(v).__name__} is not a TOML value")


def _set_json(set: Optional[Mapping[str, Any]], integrator: Optional[str]) -> Optional[str]:
    keys: Dict[str, Any] = dict(set or {})
    if integrator is not None:
        keys["run.integrator"] = integrator
    for key, v in keys.items():
        if isinstance(v, float) and not np.isfinite(v):
            raise ScenarioError(f"set {key}: {v} is not a finite number")
    return json.dumps(keys, default=_plain) if keys else None


def _pandas():
    try:
        import pandas
    except ImportError:
        return None
    return pandas


class Run:
    """The results of :func:`run`.

    Attributes:
        summary: the content of ``summary.json`` (a dict).
        warnings: the run's warnings, as in ``summary.json`` (a list of dicts with ``kind``
            and ``message``, and ``wheel``, ``element``, ``value``, ``limit`` where they apply).
        history: the columns of ``history.csv``: a pandas DataFrame when pandas is installed,
            else a dict of NumPy arrays; ``None`` when the run was made with ``history=False``.
    """

    def __init__(self, native: Any) -> None:
        self._native = native
        self.summary: Dict[str, Any] = json.loads(native.summary_json())
        self.warnings: List[Dict[str, Any]] = json.loads(native.warnings_json())
        self._history: Any = None

    @property
    def history(self) -> Any:
        names = self._native.history_names()
        if not names:
            return None
        if self._history is None:
            columns = {
                name: np.frombuffer(self._native.history_column(j), dtype="<f8")  # writable
                for j, name in enumerate(names)
            }
            pd = _pandas()
            self._history = pd.DataFrame(columns, copy=False) if pd is not None else columns
        return self._history

    def to_dir(self, path: Union[str, "os.PathLike[str]"], history_format: Optional[str] = None) -> None:
        """Write the files ``vdyn run`` writes (summary.json, summary.csv, the history,
        road.csv for a generated road) into the folder ``path``, replacing an earlier run's
        there together. ``history_format``: ``"csv"`` or ``"npy"`` (the scenario's by default).
        """
        self._native.to_dir(os.fspath(path), history_format)

    def __repr__(self) -> str:
        return f"<vdyn.Run {self.summary.get('scenario', '?')}: {len(self.warnings)} warning(s)>"


def run(
    scenario: Scenario,
    *,
    set: Optional[Mapping[str, Any]] = None,
    integrator: Optional[str] = None,
    history: bool = True,
) -> Run:
    """Run one scenario, as ``vdyn run`` does, and keep the results in memory.

    Args:
        scenario: a path to a scenario file, a TOML string, or a dict of the same tables
            (``{"vehicle": {"preset": "light-truck-loaded"}, "road": {...}, "run": {...}}``).
            Relative paths in a string or dict resolve against the current folder.
        set: keys to set on the scenario, e.g. ``{"run.speed_kmh": 80}`` (as ``--set``).
        integrator: ``"rk4"`` or ``"dopri5"`` (the scenario's ``run.integrator`` by default).
        history: keep the time history (``Run.history``); ``False`` computes the summary only.

    Returns:
        A :class:`Run` with ``summary``, ``history`` and ``warnings``.

    Raises:
        ScenarioError: bad input, with the message ``vdyn run`` prints (it would exit 2).
        SimulationError: a valid run that failed (it would exit 1).
        KeyboardInterrupt: Ctrl-C; the run stops.
    """
    text, file, folder = _source(scenario)
    return Run(_native.run(text, file, folder, _set_json(set, integrator), history))


def _progress_printer() -> Callable[[int, int], None]:
    def show(done: int, total: int) -> None:
        sys.stderr.write(f"\r{done}/{total} cases")
        if done == total:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show


def sweep(
    scenario: Scenario,
    *,
    set: Optional[Mapping[str, Union[float, Sequence[float], str]]] = None,
    stiffness: Union[None, float, Sequence[float], str] = None,
    damping: Union[None, float, Sequence[float], str] = None,
    factors: Optional[Mapping[str, Union[float, Sequence[float], str]]] = None,
    integrator: Optional[str] = None,
    jobs: Optional[int] = None,
    step: float = 0.1,
    progress: bool = True,
    method: str = "time",
    points: Optional[int] = None,
) -> Any:
    """Run a sweep, as ``vdyn sweep`` does, and return its ``sweep.csv`` table.

    Args:
        scenario: the base scenario (a path, a TOML string or a dict, as for :func:`run`).
        set: the key axes: each key to a list of values, or a range text as ``--set`` takes
            (``"10..80:5"``); a single value sets the key on every case.
        stiffness, damping: factor axes (lists of factors, or range texts ``"0.7..1.3"``).
        factors: the other factor axes by name (``front_stiffness``, ``rear_damping``, ...).
        integrator: ``"rk4"`` or ``"dopri5"`` for every case (time domain only).
        jobs: worker threads (one per core by default). The results do not depend on it.
        step: the step of range texts without one (``--step``).
        progress: print ``done/total cases`` on stderr as the sweep runs.
        method: ``"time"`` (a run per case) or ``"spectral"`` (each case by the spectral
            method on the scenario's ISO 8608 road, as :func:`spectral` and ``vdyn sweep
            --method spectral``: the columns are ``spectral.json``'s numbers, ``rms.x1``,
            ``comfort.driver.av``, ``dynamic_load_coefficient.1``, ...).
        points: with ``method="spectral"``, the spectral method's grid (``--points``;
            default 2000).

    Returns:
        The table of ``sweep.csv`` (a row per case, in case order): a pandas DataFrame, or a
        dict of column lists when pandas is not installed.

    Raises:
        ScenarioError: bad input (an unknown key, a value out of range, no axis; for
            ``method="spectral"`` a scenario without an ISO 8608 road, or ``integrator``).
        KeyboardInterrupt: Ctrl-C; the cases under way end and the sweep stops.
    """
    if method == "spectral" and integrator is not None:
        raise ScenarioError("integrator: a spectral sweep (method=\"spectral\") runs no time-domain case")
    text, file, folder = _source(scenario)
    fixed: Dict[str, Any] = {}
    axes: List[Any] = []
    for key, values in (set or {}).items():
        if isinstance(values, str) and (".." in values or "," in values):
            axes.append([key, values])  # a range or list text, as --set takes it
        elif isinstance(values, (list, tuple, np.ndarray)):
            axes.append([key, [float(v) for v in values]])
        else:
            fixed[key] = values
    named = dict(factors or {})
    if stiffness is not None:
        named["stiffness"] = stiffness
    if damping is not None:
        named["damping"] = damping
    for name, values in named.items():
        if isinstance(values, (int, float)):
            values = [values]
        axes.append([name, values if isinstance(values, str) else [float(v) for v in values]])
    csv = _native.sweep(
        text,
        file,
        folder,
        json.dumps(axes, default=float),
        _set_json(fixed, integrator),
        jobs,
        step,
        _progress_printer() if progress else None,
        method,
        points,
    )
    pd = _pandas()
    if pd is not None:
        # copy(): one block per dtype; read_csv's one block per column made every later
        # `assign` on the table warn that the frame is fragmented.
        return pd.read_csv(io.StringIO(csv)).copy()
    import csv as csv_module

    rows = list(csv_module.reader(io.StringIO(csv)))
    return {name: [r[j] for r in rows[1:]] for j, name in enumerate(rows[0])}


def _table(csv: str) -> Any:
    """A CSV text of numbers as a pandas DataFrame, or without pandas as a dict of NumPy arrays
    by column; every value the double the text writes (its shortest round-trip decimal)."""
    pd = _pandas()
    if pd is not None:
        # pandas 3 reads every decimal to the nearest double; before it, only on request.
        exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
        return pd.read_csv(io.StringIO(csv), **exact)
    lines = csv.rstrip("\n").split("\n")
    names = lines[0].split(",")
    values = np.array(
        [float(c) for line in lines[1:] for c in line.split(",")], dtype="<f8"
    ).reshape(len(lines) - 1, len(names))
    return {name: np.ascontiguousarray(values[:, j]) for j, name in enumerate(names)}


def check(scenario: Scenario, *, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
    """Validate and prepare a scenario without running it, as ``vdyn check`` does.

    Args:
        scenario: a path, a TOML string or a dict (as for :func:`run`).
        set: keys to set on the scenario (as ``--set``).

    Returns:
        A dict of what ``vdyn check`` computes: ``scenario`` (its name), ``dofs`` and
        ``equilibrium`` (the static equilibrium, m and rad), ``wheels`` (per wheel at rest:
        ``wheel``, ``load_n``, ``deflection_m``, ``to_bump_m``, ``to_rebound_m`` (``None``
        without a stop), ``spring_rate_n_per_m``), ``rk4_steps`` or ``road_breakpoints`` (the
        adaptive method's), ``stability`` (``lambda_max_per_s``, ``step_limit_s``,
        ``step_percent_of_limit``; ``None`` for the adaptive method) and ``warnings`` (as in
        ``summary.json``).

    Raises:
        ScenarioError: bad input, with the message ``vdyn check`` prints (it would exit 2).
    """
    text, file, folder = _source(scenario)
    return json.loads(_native.check(text, file, folder, _set_json(set, None)))


def modes(scenario: Scenario, *, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
    """Natural frequencies, damping ratios and mode shapes of the model linearised at its
    static equilibrium, as ``vdyn modes`` computes them.

    Args:
        scenario: a path, a TOML string or a dict (as for :func:`run`).
        set: keys to set on the scenario (as ``--set``).

    Returns:
        The content of ``vdyn modes --json``: ``scenario``, ``dofs``, ``equilibrium``,
        ``modes`` (by natural frequency: ``name``, ``natural_frequency_hz``,
        ``damped_frequency_hz``, ``damping_ratio``, ``damping_source``, ``shape``,
        ``energy_share``) and ``state_eigenvalues`` (``[re, im]`` pairs, 1/s).

    Raises:
        ScenarioError: bad input (it would exit 2), with the command's message.
    """
    text, file, folder = _source(scenario)
    return json.loads(_native.modes(text, file, folder, _set_json(set, None)))


def frf(
    scenario: Scenario,
    *,
    set: Optional[Mapping[str, Any]] = None,
    fmin: float = 0.1,
    fmax: float = 50.0,
    points: int = 400,
    input: str = "road",
    no_delay: bool = False,
) -> Any:
    """The frequency response of the model linearised at its static equilibrium to road
    input, as ``vdyn frf`` computes it.

    Args:
        scenario: a path, a TOML string or a dict (as for :func:`run`).
        set: keys to set on the scenario (as ``--set``).
        fmin, fmax: the band, Hz (``--fmin``, ``--fmax``).
        points: the number of log-spaced frequencies (``--points``).
        input: ``"road"`` (both tracks in phase, the rear delayed by wheelbase / speed) or
            ``"wheel1"`` .. ``"wheel4"`` (``--input``).
        no_delay: with ``"road"``, all four wheels in phase (``--no-delay``).

    Returns:
        The table of ``frf.csv``: ``f_hz``, then ``<output>_mag`` and ``<output>_phase_deg`` of
        every output, per metre of road input; a pandas DataFrame, or a dict of NumPy arrays
        without pandas.

    Raises:
        ScenarioError: bad input or an option out of range, with the command's message.
        SimulationError: a response that is not finite (it would exit 1).
    """
    text, file, folder = _source(scenario)
    csv = _native.frf(
        text, file, folder, _set_json(set, None), float(fmin), float(fmax), int(points), input,
        bool(no_delay)
    )
    return _table(csv)


class SpectralResult(NamedTuple):
    """The results of :func:`spectral`: ``report``, the content of ``spectral.json`` (a dict),
    and ``psd``, the table of ``spectral_psd.csv`` (a DataFrame, or a dict of NumPy arrays
    without pandas)."""

    report: Dict[str, Any]
    psd: Any


def spectral(
    scenario: Scenario,
    *,
    set: Optional[Mapping[str, Any]] = None,
    points: int = 2000,
) -> SpectralResult:
    """The r.m.s. responses to an ISO 8608 random road (``road.kind = "iso8608"``) by the
    spectral method, without a run, as ``vdyn spectral`` computes them.

    Args:
        scenario: a path, a TOML string or a dict (as for :func:`run`).
        set: keys to set on the scenario (as ``--set``).
        points: log-spaced spatial frequencies over the road's band (``--points``).

    Returns:
        A :class:`SpectralResult` ``(report, psd)``: ``report`` holds ``rms`` per quantity,
        ``comfort`` per point (weighted r.m.s. per axis, ``av``, ``label``),
        ``static_load_n`` and ``dynamic_load_coefficient`` per wheel; ``psd`` the PSD of every
        quantity over ``n_cycles_per_m`` and ``f_hz``.

    Raises:
        ScenarioError: bad input (a road that is not ``iso8608``, a speed of 0, ``points`` out
            of range), with the command's message.
        KeyboardInterrupt: Ctrl-C; the method stops.
    """
    text, file, folder = _source(scenario)
    report, csv = _native.spectral(text, file, folder, _set_json(set, None), int(points))
    return SpectralResult(json.loads(report), _table(csv))


class RoadResult(NamedTuple):
    """The results of :func:`road`: ``report``, the content of ``road.json`` (a dict), and
    ``profile``, the table of ``road.csv`` (``distance_m``, ``left_m``, ``right_m``: a
    DataFrame, or a dict of NumPy arrays without pandas)."""

    report: Dict[str, Any]
    profile: Any


def road(scenario: Scenario) -> RoadResult:
    """The road a scenario drives, sampled, with the r.m.s., ISO 8608 class and IRI of each
    track, as ``vdyn road`` computes it.

    Args:
        scenario: a path, a TOML string or a dict (as for :func:`run`).

    Returns:
        A :class:`RoadResult` ``(report, profile)``.

    Raises:
        ScenarioError: bad input, with the command's message.
    """
    text, file, folder = _source(scenario)
    report, csv = _native.road(text, file, folder)
    return RoadResult(json.loads(report), _table(csv))


def comfort(signal: Any, rate: float, axis: str) -> Dict[str, Any]:
    """The ISO 2631-1 evaluation of one acceleration signal, as ``vdyn comfort`` evaluates a
    column of a file.

    Args:
        signal: the accelerations, m/s² (rad/s² for roll and pitch), sampled uniformly: a
            sequence of numbers, a NumPy array or a pandas Series.
        rate: the sample rate, Hz; a rate below 1000 Hz is raised to it by linear
            interpolation, as the command does with a file.
        axis: ``"z"`` (weighting Wk), ``"x"`` or ``"y"`` (Wd), ``"roll"`` or ``"pitch"`` (We).

    Returns:
        The content of ``vdyn comfort --json``: ``aw`` (weighted r.m.s.), ``vdv``, ``mtvv``,
        ``crest``, ``peak`` and ``duration_s``.

    Raises:
        ScenarioError: bad input (a sample that is not finite, less than 1 s of signal, a rate
            or an axis out of range).
    """
    samples = np.ascontiguousarray(np.asarray(signal, dtype=float), dtype="<f8")
    if samples.ndim != 1:
        raise ScenarioError(f"signal: expected one dimension of samples, got shape {samples.shape}")
    return json.loads(_native.comfort(samples.tobytes(), float(rate), str(axis)))


class PsdResult(NamedTuple):
    """The results of :func:`psd`: ``report``, the content of ``psd.json`` (a dict), and
    ``psd``, the table of ``psd.csv`` (a DataFrame, or a dict of NumPy arrays without
    pandas)."""

    report: Dict[str, Any]
    psd: Any


def _psd_columns(data: Any) -> "tuple[List[str], Any]":
    """The column names of ``data`` (a mapping of name to samples, or a DataFrame) and a
    function giving a column's samples as little-endian f64 bytes."""
    names = [str(n) for n in data.keys()]
    by_name = {str(n): n for n in data.keys()}

    def samples(name: str) -> bytes:
        try:
            values = np.asarray(data[by_name[name]], dtype=float)
        except (TypeError, ValueError) as e:
            raise ScenarioError(f"data: column `{name}`: not numbers ({e})") from None
        if values.ndim != 1:
            raise ScenarioError(
                f"data: column `{name}`: expected one dimension of samples, got shape "
                f"{values.shape}"
            )
        return np.ascontiguousarray(values, dtype="<f8").tobytes()

    return names, samples


def psd(
    data: Any,
    column: Union[str, Sequence[str]],
    *,
    time_column: Optional[str] = None,
    rate: Optional[float] = None,
    segment: float = 4.0,
    speed_kmh: Optional[float] = None,
) -> PsdResult:
    """Welch power spectral densities of columns, as ``vdyn psd FILE --column ...`` estimates
    them (Hann window, 50 % overlap, segment mean removed, one-sided, (unit)²/Hz).

    Args:
        data: a path (``str`` or ``pathlib.Path``) to a history (``history.csv``, or
            ``history.npy`` by its extension) or a CSV file with a header line and a time
            column, as the command reads it; or columns in memory: a pandas DataFrame, or a
            dict of column name to samples (sequences, NumPy arrays), each as long as the
            others. Messages name columns in memory ``data``.
        column: the column to estimate, or a list of them (``--column``, one PSD each, in
            order).
        time_column: the time column, s, whose steps must agree with the first to 1 %
            (``--time-column``; ``"t"`` by default). Columns in memory may give ``rate``
            instead.
        rate: for columns in memory, their sample rate, Hz, instead of a time column.
        segment: the segment length, s, rounded to whole samples (``--segment``); the
            frequency resolution is 1 / segment.
        speed_kmh: the speed the road columns ``z1`` .. ``z4`` were recorded at
            (``--speed-kmh``): gives them a spatial PSD in m²/(cycles/m).

    Returns:
        A :class:`PsdResult` ``(report, psd)``: ``report`` holds ``columns``, ``rate_hz``,
        ``samples``, ``segment_samples``, ``segment_s``, ``segments``, ``overlap``, ``window``,
        ``detrend``, ``df_hz``, ``speed_m_s`` and ``dn_cycles_per_m``; ``psd`` the table of
        ``f_hz`` and ``<column>_psd`` (with a speed and a road column also ``n_cycles_per_m``
        and ``<column>_psd_spatial``).

    Raises:
        ScenarioError: bad input, with the command's message: a missing column (the columns
            there are listed), a value that is not finite, a time column that does not increase
            uniformly, fewer samples than one segment, a segment, speed or rate out of range, a
            column given twice, a rate given with a file or with a time column.
    """
    columns = [column] if isinstance(column, str) else [str(c) for c in column]
    segment_s = float(segment)
    speed = None if speed_kmh is None else float(speed_kmh)
    if isinstance(data, (str, os.PathLike)):
        if rate is not None:
            raise ScenarioError(
                "rate: a file is timed by its time column; rate is for columns in memory"
            )
        report, csv = _native.psd(
            os.fspath(data), columns, time_column or "t", segment_s, speed
        )
        return PsdResult(json.loads(report), _table(csv))
    if not hasattr(data, "keys"):
        raise TypeError(
            f"data: expected a path, a dict of columns or a DataFrame, got {type(data).__name__}"
        )
    if rate is not None and time_column is not None:
        raise ScenarioError("give a time column or a rate, not both")
    time = time_column or "t"
    names, samples = _psd_columns(data)
    wanted = set(columns) | (set() if rate is not None else {time})
    values = [samples(n) if n in wanted else None for n in names]
    report, csv = _native.psd_samples(
        "data",
        names,
        values,
        columns,
        time,
        segment_s,
        None if rate is None else float(rate),
        speed,
    )
    return PsdResult(json.loads(report), _table(csv))
