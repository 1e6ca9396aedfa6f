"""vdyn: ride (vertical) dynamics of road vehicles, the 7-DOF full-vehicle model, from Python.

The same model, the same inputs and the same numbers as the ``vdyn`` command, without files or
processes in between::

    import vdyn
    run = vdyn.run("scenarios/hole_loaded.toml", set={"run.speed_kmh": 60})
    run.summary["dofs"]["xp"]["amplitude"]     # summary.json, as a dict
    run.history["xp"]                          # history.csv, as a DataFrame (or NumPy arrays)
    table = vdyn.sweep("scenarios/hole_loaded.toml", set={"run.speed_kmh": [20, 40, 60]})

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
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _native
from ._native import ScenarioError, SimulationError

__version__: str = _native.__version__
__all__ = ["run", "sweep", "Run", "ScenarioError", "SimulationError", "__version__"]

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
) -> Any:
    """Run a sweep, as ``vdyn sweep`` does, and return its ``sweep.csv`` table.

    Args:
        scenario: the base scenario (a path, a TOML string or a dict, as for :func:`run`).
        set: the key axes: each key to a list of values, or a range text as ``--set`` takes
            (``"10..80:5"``); a single value sets the key on every case.
        stiffness, damping: factor axes (lists of factors, or range texts ``"0.7..1.3"``).
        factors: the other factor axes by name (``front_stiffness``, ``rear_damping``, ...).
        integrator: ``"rk4"`` or ``"dopri5"`` for every case.
        jobs: worker threads (one per core by default). The results do not depend on it.
        step: the step of range texts without one (``--step``).
        progress: print ``done/total cases`` on stderr as the sweep runs.

    Returns:
        The table of ``sweep.csv`` (a row per case, in case order): a pandas DataFrame, or a
        dict of column lists when pandas is not installed.

    Raises:
        ScenarioError: bad input (an unknown key, a value out of range, no axis).
        KeyboardInterrupt: Ctrl-C; the cases under way end and the sweep stops.
    """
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
    )
    pd = _pandas()
    if pd is not None:
        return pd.read_csv(io.StringIO(csv))
    import csv as csv_module

    rows = list(csv_module.reader(io.StringIO(csv)))
    return {name: [r[j] for r in rows[1:]] for j, name in enumerate(rows[0])}
