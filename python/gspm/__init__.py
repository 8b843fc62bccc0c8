"""gspm: a verification harness for particle methods on shock and detonation problems.

``gspm.exact`` holds the exact references; ``gspm.assess`` measures any code's particle
state (NumPy arrays) exactly as ``gspm assess`` does; ``gspm.run`` runs a scene with a
registered method variant; ``gspm.variants`` and ``gspm.scenes`` list the registry. The
numbers are the command line's, bit for bit.
"""

import json

from . import _gspm, exact
from ._arrays import as_float_array
from ._errors import Error, InvalidInput, RunFailed

__all__ = [
    "Assessment", "Error", "InvalidInput", "RunFailed", "RunResult", "assess", "exact",
    "run", "scenes", "variants",
]
__version__ = _gspm.__version__

_FIELDS = ("x", "rho", "v", "p", "e", "m", "h")


class Assessment:
    """An assessment: ``summary.json``'s content (``to_dict()``), with its parts by name."""

    def __init__(self, summary):
        self._summary = summary

    def to_dict(self):
        """``summary.json``'s content, as ``gspm assess`` writes it."""
        return json.loads(json.dumps(self._summary))

    @property
    def errors(self):
        """``{field: {"l1": ..., "linf": ...}}`` (a series: the finest state's)."""
        return self._last()["errors"]

    @property
    def l1(self):
        """``{field: L1}``."""
        return {k: v["l1"] for k, v in self.errors.items()}

    @property
    def linf(self):
        """``{field: Linf}``."""
        return {k: v["linf"] for k, v in self.errors.items()}

    @property
    def regions(self):
        """Where the L1 error lives: the exact solution's regions (or None)."""
        return self._last().get("regions")

    @property
    def window(self):
        """The region measured in, and its rule."""
        return self._last().get("window")

    @property
    def orders(self):
        """A series' observed orders of L1 over N per field (None for one state)."""
        return self._summary.get("orders")

    @property
    def ranking(self):
        """The state ranked among the built-in variants and the peers (None if not ranked)."""
        return self._summary.get("ranking")

    @property
    def states(self):
        """A series' states' summaries, coarse to fine ([the summary] for one state)."""
        return self._summary.get("states", [self._summary])

    def _last(self):
        return self.states[-1]

    def __repr__(self):
        return f"Assessment({self._summary.get('scene')!r}, l1={self.l1!r})"


def assess(problem, *, x, rho, v, p, e, m, h=None, t=None, window=None, left=None,
           right=None, gamma=None, x0=None, rank=None, label=None):
    """Measure a particle state of ``problem`` (a scene of ``scenes()``, or ``"riemann"``
    with ``left``, ``right`` ((rho, v, p) each), ``gamma`` (default 1.4), ``x0`` and ``t``)
    exactly as ``gspm assess`` measures a file of the same values.

    Each field is a 1-D array of one value per particle; a list of arrays per field is a
    series (one state per N), whose orders are fitted. ``window=(lo, hi)``: a Riemann state's
    window. ``rank``: True ranks the state among the variants and peers (or refuses), False
    does not, None ranks where it can. Returns an ``Assessment``.
    """
    fields = {"x": x, "rho": rho, "v": v, "p": p, "e": e, "m": m}
    if h is not None:
        fields["h"] = h
    series = isinstance(x, (list, tuple)) and len(x) > 0 and all(
        hasattr(a, "__len__") for a in x)
    if series:
        count = len(x)
        for name, values in fields.items():
            if not isinstance(values, (list, tuple)) or len(values) != count:
                raise ValueError(f"{name}: a series needs one array per state ({count})")
        states = [[(n, as_float_array(f"{n}[{k}]", fields[n][k])) for n in fields]
                  for k in range(count)]
    else:
        states = [[(n, as_float_array(n, values)) for n, values in fields.items()]]
    options = {"left": left, "right": right}
    for side, state in options.items():
        if state is not None:
            options[side] = exact._state(side, state)
    text = _gspm.assess(
        str(problem), states, t=_number(t), window=None if window is None else tuple(
            float(w) for w in window), left=options["left"], right=options["right"],
        gamma=_number(gamma), x0=_number(x0), rank=rank, label=label)
    return Assessment(json.loads(text))


class RunResult:
    """A finished run: ``final`` (dict of arrays, ``final.csv``'s values), ``snapshots``
    (``{time as given: dict of arrays}``), ``summary`` (``summary.json``'s content) and
    ``files`` (``{name: text}``, what ``gspm run`` writes)."""

    def __init__(self, out):
        self.final = out["final"]
        self.snapshots = out["snapshots"]
        self.summary = out["summary"]
        self.files = out["files"]

    def __repr__(self):
        return f"RunResult({self.summary['scene']!r}, {self.summary['scheme']!r})"


def run(scene, *, variant, particles, snapshots=(), **settings):
    """Run ``scene`` with the registered ``variant`` at ``particles``, as ``gspm run``
    would: ``settings`` are its other options by name (``t_end=0.1``, ``cfl=0.5``,
    ``viscosity=True``, ...). The GIL is released and Ctrl-C stops the run
    (KeyboardInterrupt). Returns a ``RunResult``; a run that breaks down raises
    ``RunFailed``."""
    args = [str(scene), "--variant", str(variant), "--particles", str(int(particles))]
    if snapshots:
        args += ["--snapshots", ",".join(_text(s) for s in snapshots)]
    for key, value in settings.items():
        args += ["--" + key.replace("_", "-"), _text(value)]
    return RunResult(_gspm.run(args))


def variants(scene=None):
    """The registered method variants (dicts of name, scheme, description, reference);
    only those ``scene`` can run when given."""
    return _gspm.variants(scene)


def scenes():
    """The scenes' names."""
    return _gspm.scenes()


def _number(value):
    return None if value is None else float(value)


def _text(value):
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, float):
        return repr(value)
    return str(value)
