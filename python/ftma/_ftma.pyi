"""Type stubs of ftma's extension module (python/src): what editors and type checkers see.
The docstrings of the classes themselves (`help(ftma.Fleet)`) say what each call does."""

import os
from typing import Any, Mapping, final

from typing_extensions import Self

import numpy as np
import numpy.typing as npt

__all__ = ["Fleet", "Maneuver", "Policy", "__version__", "INSTANCE_LIMIT"]
__version__: str
INSTANCE_LIMIT: int

@final
class Fleet:
    def __new__(cls, aircraft: str | os.PathLike[str], n: int, jsbsim_root: str | os.PathLike[str] | None = None,
                 backend: str = "cpu") -> Self: ...
    def trim(self, altitude_ft: float = 8000.0, mach: float | None = None, vc_kts: float | None = None,
             gamma_deg: float = 0.0, mode: str = "full", init_props: Mapping[str, float] | None = None) -> dict[str, Any]: ...
    def get(self, prop: str) -> npt.NDArray[np.float64]: ...
    def set(self, prop: str, values: float | npt.NDArray[np.float32] | npt.NDArray[np.float64]) -> None: ...
    def step(self, frames: int = 1) -> None: ...
    def snapshot(self) -> npt.NDArray[np.float32]: ...
    def restore(self, snapshot: npt.NDArray[np.float32], mask: npt.NDArray[np.bool_] | None = None) -> None: ...
    def diverged(self) -> list[int]: ...
    def properties(self) -> list[str]: ...
    @property
    def n(self) -> int: ...
    @property
    def dt(self) -> float: ...
    def __len__(self) -> int: ...

@final
class Maneuver:
    def __new__(cls, n: int, config: str | os.PathLike[str] | None = None, config_toml: str | None = None,
                 set: list[str] | None = None, starts: str = "nominal", action: str = "discrete") -> Self: ...
    def observe(self) -> npt.NDArray[np.float32]: ...
    def raw(self) -> npt.NDArray[np.float32]: ...
    def get(self, prop: str) -> npt.NDArray[np.float64]: ...
    def target_errors(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def restart(self, i: int, start: int, instance: int) -> None: ...
    def step(self, actions: npt.NDArray[Any], restart_starts: npt.NDArray[np.integer[Any]],
             restart_instances: npt.NDArray[np.integer[Any]]) -> tuple[
                 npt.NDArray[np.float32], npt.NDArray[np.float64], npt.NDArray[np.bool_], npt.NDArray[np.bool_],
                 npt.NDArray[np.float64], npt.NDArray[np.int8], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    n_envs: int
    end_names: list[str]
    noop: int | None
    obs_dim: int
    inputs: list[str]
    tableau: list[tuple[float, float, float, float]]
    action: str
    start_conditions: list[tuple[float, float, float]]
    targets: tuple[float, float]
    capture_tolerances: tuple[float, float]
    steps_per_trial: int
    decision_dt: float
    reward_scale: float
    terminal_value: float
    gamma: float
    aircraft: str
    config_toml: str
    def __len__(self) -> int: ...

@final
class Policy:
    @staticmethod
    def load(checkpoint: str | os.PathLike[str]) -> "Policy": ...
    def q(self, obs: npt.NDArray[np.float32] | npt.NDArray[np.float64]) -> npt.NDArray[np.float32]: ...
    def act(self, obs: npt.NDArray[np.float32] | npt.NDArray[np.float64]) -> npt.NDArray[np.int64]: ...
    config_toml: str
    aircraft: str
    n_actions: int
    hidden: int
    agent: int
    trials: int
    inputs: list[str]
