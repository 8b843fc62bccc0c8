from typing import Any

import numpy as np

class Error(Exception): ...
class InvalidInput(Error, ValueError): ...
class RunFailed(Error):
    cause: str | None
    time: float
    last_good: dict[str, np.ndarray]
    summary: dict[str, Any]
    files: dict[str, str]
    def __init__(self, message: str, *, cause: str | None, time: float,
                 last_good: dict[str, np.ndarray], summary: dict[str, Any],
                 files: dict[str, str]) -> None: ...
