"""Type stubs of the Rust side of vdyn (the Python package wraps it; use `vdyn.run`,
`vdyn.sweep`, `vdyn.check`, `vdyn.modes`, `vdyn.frf`, `vdyn.spectral`, `vdyn.road`,
`vdyn.comfort` and `vdyn.psd`)."""

from typing import Callable, List, Optional, Sequence, Tuple

__version__: str

class ScenarioError(ValueError): ...
class SimulationError(RuntimeError): ...

class NativeRun:
    def summary_json(self) -> str: ...
    def warnings_json(self) -> str: ...
    def history_names(self) -> List[str]: ...
    def history_column(self, j: int) -> bytearray: ...
    def to_dir(self, dir: str, history_format: Optional[str] = None) -> None: ...

def run(
    text: str, file: str, dir: str, set: Optional[str] = None, history: bool = True
) -> NativeRun: ...
def sweep(
    text: str,
    file: str,
    dir: str,
    axes: str,
    set: Optional[str] = None,
    jobs: Optional[int] = None,
    step: float = 0.1,
    progress: Optional[Callable[[int, int], None]] = None,
    method: str = "time",
    points: Optional[int] = None,
) -> str: ...
def toml_of_json(json: str) -> str: ...
def check(text: str, file: str, dir: str, set: Optional[str] = None) -> str: ...
def modes(text: str, file: str, dir: str, set: Optional[str] = None) -> str: ...
def frf(
    text: str,
    file: str,
    dir: str,
    set: Optional[str] = None,
    fmin: float = 0.1,
    fmax: float = 50.0,
    points: int = 400,
    input: str = "road",
    no_delay: bool = False,
) -> str: ...
def spectral(
    text: str, file: str, dir: str, set: Optional[str] = None, points: int = 2000
) -> Tuple[str, str]: ...
def road(text: str, file: str, dir: str) -> Tuple[str, str]: ...
def comfort(signal: bytes, rate: float, axis: str) -> str: ...
def psd(
    path: str,
    columns: List[str],
    time_column: str,
    segment: float,
    speed_kmh: Optional[float] = None,
) -> Tuple[str, str]: ...
def psd_samples(
    source: str,
    names: List[str],
    values: Sequence[Optional[bytes]],
    columns: List[str],
    time_column: str,
    segment: float,
    rate: Optional[float] = None,
    speed_kmh: Optional[float] = None,
) -> Tuple[str, str]: ...
