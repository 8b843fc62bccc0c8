"""Assess a PySPH-style .npz state with gspm, without PySPH.

PySPH users export a particle array ``pa`` with
``numpy.savez("state.npz", x=pa.x, rho=pa.rho, p=pa.p, u=pa.u, e=pa.e, m=pa.m, h=pa.h)``
(PySPH calls the x-velocity ``u``). This example writes such files itself: the exact Toro-1
solution sampled on 50, 100 and 200 particles per unit, slightly smeared, then reads them
back the way a user would, assesses them as a series (the orders of L1 over N), and ranks
the finest against the built-in variants.
"""

import pathlib
import tempfile

import numpy as np

import gspm


def write_pysph_npz(path, n):
    """A PySPH-like export of a smeared Toro-1 state with n particles per unit on [0, 1]."""
    dx = 1.0 / n
    x = (np.arange(n) + 0.5) * dx
    t, x0 = 0.2, 0.3
    ex = gspm.exact.riemann((1.0, 0.75, 1.0), (0.125, 0.0, 0.1), x0=x0, t=t, x=x)
    kernel = np.array([0.25, 0.5, 0.25])
    smooth = {k: np.convolve(np.pad(ex[k], 1, mode="edge"), kernel, "valid")
              for k in ("rho", "v", "p", "e")}
    np.savez(path, x=x, rho=smooth["rho"], p=smooth["p"], u=smooth["v"], e=smooth["e"],
             m=smooth["rho"] * dx, h=np.full(n, 1.5 * dx))


def main():
    folder = pathlib.Path(tempfile.mkdtemp())
    loaded = []
    for n in (50, 100, 200):
        path = folder / f"toro1_{n}.npz"
        write_pysph_npz(path, n)
        with np.load(path) as f:
            loaded.append({"x": f["x"], "rho": f["rho"], "v": f["u"], "p": f["p"],
                           "e": f["e"], "m": f["m"], "h": f["h"]})
    fields = ("x", "rho", "v", "p", "e", "m", "h")
    series = gspm.assess("riemann", left=(1.0, 0.75, 1.0), right=(0.125, 0.0, 0.1), x0=0.3,
                         t=0.2, **{k: [s[k] for s in loaded] for k in fields})
    for field, order in series.orders.items():
        print(f"order of L1({field}): {order['value']} "
              f"[{order['ci_low']}, {order['ci_high']}] ({order['converges']})")
    finest = gspm.assess("toro-1", label="pysph-like", t=0.2, **loaded[-1])
    print("L1:", finest.l1)
    ranking = finest.ranking
    if ranking is None:
        print("ranking: not ranked")
    else:
        print("ranking:", ranking.get("sentence", ""))
        for row in ranking.get("rows", [])[:5]:
            print("  ", row)


if __name__ == "__main__":
    main()
