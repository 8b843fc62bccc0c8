"""Exact references: the Riemann problem of an ideal gas and the TNT slab's detonation."""

from . import _gspm
from ._arrays import as_float_array


def riemann(left, right, *, gamma=1.4, x0, t, x):
    """The exact solution (Toro, chapter 4) of the Riemann problem ``left | right``
    (each ``(rho, v, p)``) of one ideal gas of ``gamma``, the jump at ``x0``, at time
    ``t > 0`` at positions ``x``.

    Returns a dict of arrays ``rho``, ``v``, ``p``, ``e`` (specific internal energy) and
    ``star``, the star state (``p_star``, ``u_star``, ``rho_star_left``, ``rho_star_right``).
    """
    return _gspm.riemann(
        _state("left", left), _state("right", right), float(gamma), float(x0), float(t),
        as_float_array("x", x),
    )


def detonation(x, t):
    """The TNT slab's exact detonation (the paper's section 5.3, SI units) at time ``t`` (s)
    at positions ``x`` (m): the C-J state, the Taylor wave, the plateau and the fronts, with
    ``rho``, ``v``, ``p``, ``e`` as arrays and ``region`` a list of region names."""
    return _gspm.detonation(as_float_array("x", x), float(t))


def _state(name, state):
    values = tuple(float(v) for v in state)
    if len(values) != 3:
        raise ValueError(f"{name}: (rho, v, p), three numbers; got {len(values)}")
    return values
