# Type stubs of the continuum package (docs/python.md).
from os import PathLike
from typing import Any, Iterator, Mapping, Sequence

import numpy as np
import numpy.typing as npt

Overrides = Mapping[str, Any] | Sequence[str] | str | None

source_dir: str
def bin_dir() -> str: ...
def config_dir() -> str: ...
def config(name: str) -> str: ...

class ContinuumError(Exception):
    message: str
class ConfigError(ContinuumError, ValueError):
    file: str | None
    line: int | None
    column: int | None
class GenerateError(ContinuumError, ValueError):
    agent: int
class UnfitError(GenerateError): ...
class NoSafePlanError(ContinuumError):
    report: dict[str, Any] | None
class LaunchError(ContinuumError, RuntimeError):
    exit_status: int
    outcome: str | None
    agents: list[int]
    result: dict[str, Any] | None
    output: str

class CheckResult:
    text: str
    applicable: bool
    D_s: float | None
    D_b: float | None
    D_l: float | None
    delta_max: float | None
    lambda_min: float | None
    sigma_min: float | None
    sigma_min_time: float | None
    satisfied: bool
    theorem1_satisfied: bool | None
    weights: dict[int, dict[int, float]]
    local_comm_amplification: float | None
    local_comm_bound: float | None
    plan_duration_s: float
    leaders: list[int]
    followers: list[int]
    def to_dict(self) -> dict[str, Any]: ...

class Constraint:
    name: str
    applicable: bool
    held: bool
    worst_margin: float | None
    time: float | None
    agent: int | None
    raw: dict[str, Any]

class Log:
    path: str
    times: npt.NDArray[np.float64]
    agents: npt.NDArray[np.int64]
    positions: npt.NDArray[np.float64]
    estimated: npt.NDArray[np.float64]
    desired: npt.NDArray[np.float64]
    local_desired: npt.NDArray[np.float64]
    columns: dict[str, npt.NDArray[np.float64]]
    phase: npt.NDArray[np.object_]
    mode_name: npt.NDArray[np.object_]

class McapLog:
    path: str
    topics: dict[str, list[tuple[int, str]]]
    times: npt.NDArray[np.float64]
    margins: dict[str, npt.NDArray[np.float64]]
    agents: npt.NDArray[np.int64]
    positions: npt.NDArray[np.float64]
    columns: dict[str, npt.NDArray[np.float64]]
    events: list[tuple[float, str]]

def read_log(path: str | PathLike[str]) -> Log | McapLog: ...

class Flight:
    held: bool | None
    exit_status: int
    outcome: str
    sim_time_s: float | None
    wall_time_s: float | None
    real_time_factor: float | None
    domain: int
    min_singular_value: dict[str, Any] | None
    constraints: dict[str, Constraint]
    deviations: dict[int, dict[str, dict[str, float | int | None]]]
    log_path: str
    @property
    def log(self) -> Log: ...
    @property
    def times(self) -> npt.NDArray[np.float64]: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def desired(self) -> npt.NDArray[np.float64]: ...
    @property
    def agents(self) -> npt.NDArray[np.int64]: ...
    def worst_margins(self) -> dict[str, float | None]: ...
    def to_dict(self) -> dict[str, Any]: ...

class Sample:
    time: float
    plan_time: float
    phase: str
    agents: npt.NDArray[np.int64]
    modes: list[str]
    positions: npt.NDArray[np.float64]
    desired: npt.NDArray[np.float64]
    local_desired: npt.NDArray[np.float64]
    margins: dict[str, float | None]

class LiveRun:
    flight: Flight | None
    def __enter__(self) -> LiveRun: ...
    def __exit__(self, *exc: Any) -> bool: ...
    def __iter__(self) -> Iterator[Sample]: ...
    def stop(self) -> Flight | None: ...

class Team:
    file: str
    overrides: list[str]
    design: dict[str, Any]
    @staticmethod
    def load(path: str | PathLike[str], overrides: Overrides = None) -> Team: ...
    @staticmethod
    def generate(*, agents: int, dimension: int = 2, layout: str = "hex", seed: int = 1,
                 spacing: float | None = None, epsilon: float = 0.28, delta: float = 0.40,
                 follower_mode: str = "global", comm_radius: float | None = None,
                 min_weight: float = 0.05, plan: str = "contract", altitude: float = 1.5,
                 min_height: float = 0.5, path: str = "") -> Team: ...
    def with_overrides(self, overrides: Overrides) -> Team: ...
    def save(self, path: str | PathLike[str]) -> None: ...
    def check(self) -> CheckResult: ...
    def fly(self, interface: str | None = None, realtime: bool = False, seed: int | None = None,
            record: str | PathLike[str] | None = None, timeout: float | None = None,
            log: str | PathLike[str] | None = None, domain: int | None = None,
            startup_timeout: float | None = None, overrides: Overrides = None,
            verbose: bool = False) -> Flight: ...
    def launch(self, interface: str | None = None, realtime: bool = False,
               seed: int | None = None, record: str | PathLike[str] | None = None,
               timeout: float | None = None, log: str | PathLike[str] | None = None,
               domain: int | None = None, startup_timeout: float | None = None,
               overrides: Overrides = None, verbose: bool = False,
               poll_s: float = 0.05) -> LiveRun: ...
    @property
    def yaml(self) -> str: ...
    @property
    def fingerprint(self) -> str: ...
    @property
    def dimension(self) -> int: ...
    @property
    def epsilon(self) -> float: ...
    @property
    def delta(self) -> float: ...
    @property
    def follower_mode(self) -> str: ...
    @property
    def interface(self) -> str: ...
    @property
    def agents(self) -> npt.NDArray[np.int64]: ...
    @property
    def roles(self) -> list[str]: ...
    @property
    def leaders(self) -> npt.NDArray[np.int64]: ...
    @property
    def followers(self) -> npt.NDArray[np.int64]: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def in_neighbours(self) -> dict[int, npt.NDArray[np.int64]]: ...
    @property
    def adjacency(self) -> npt.NDArray[np.bool_]: ...
    @property
    def weights(self) -> npt.NDArray[np.float64]: ...
    @property
    def waypoints(self) -> npt.NDArray[np.float64]: ...
    @property
    def waypoint_times(self) -> npt.NDArray[np.float64]: ...

def design(mission: str | PathLike[str] | Mapping[str, Any], overrides: Overrides = None,
           output: str | None = None, max_margin: bool = False) -> Team: ...
