from typing import Any, Sequence

import numpy.typing as npt

def riemann(
    left: Sequence[float], right: Sequence[float], *, gamma: float = ..., x0: float,
    t: float, x: npt.ArrayLike,
) -> dict[str, Any]: ...
def detonation(x: npt.ArrayLike, t: float) -> dict[str, Any]: ...
