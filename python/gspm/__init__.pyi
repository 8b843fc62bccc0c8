from typing import Any, Sequence

import numpy as np
import numpy.typing as npt

from . import exact as exact
from ._errors import Error as Error, InvalidInput as InvalidInput, RunFailed as RunFailed

__version__: str
_Array = npt.ArrayLike
_States = _Array | Sequence[_Array]

class Assessment:
    def to_dict(self) -> dict[str, Any]: ...
    @property
    def errors(self) -> dict[str, dict[str, float]]: ...
    @property
    def l1(self) -> dict[str, float]: ...
    @property
    def linf(self) -> dict[str, float]: ...
    @property
    def regions(self) -> dict[str, Any] | None: ...
    @property
    def window(self) -> dict[str, Any] | None: ...
    @property
    def orders(self) -> dict[str, dict[str, Any]] | None: ...
    @property
    def ranking(self) -> dict[str, Any] | None: ...
    @property
    def states(self) -> list[dict[str, Any]]: ...

class RunResult:
    final: dict[str, np.ndarray]
    snapshots: dict[str, dict[str, np.ndarray]]
    summary: dict[str, Any]
    files: dict[str, str]

def assess(
    problem: str, *, x: _States, rho: _States, v: _States, p: _States, e: _States,
    m: _States, h: _States | None = ..., t: float | None = ...,
    window: tuple[float, float] | None = ..., left: Sequence[float] | None = ...,
    right: Sequence[float] | None = ..., gamma: float | None = ..., x0: float | None = ...,
    rank: bool | None = ..., label: str | None = ...,
) -> Assessment: ...
def run(
    scene: str, *, variant: str, particles: int, snapshots: Sequence[float] = ...,
    **settings: Any,
) -> RunResult: ...
def variants(scene: str | None = ...) -> list[dict[str, str]]: ...
def scenes() -> list[str]: ...
