"""Residuals of the effective-EOS model (effective_riemann.py): for each quantity it predicts, the model's
value, each run's measured value and the residual (measured - model) / |model|, with whether the signs agree.
usage: python3 residuals.py [--hm H] [--extrapolate] DIR...
--extrapolate adds the first-order extrapolation 2 q(last) - q(second last) of the last two DIRS, which must be
a refinement pair (N and 2N, same dt/dx): it removes the O(h) smearing that the limit model does not have.
Measured values: plateau means as plateaus.py, the shock offset from summary.json, the contact as the midpoint
of the interface pair (particles 0.8N - 1 and 0.8N, file order) minus u* t (it includes the layout's O(dx)
start offset: the pair starts at -dx and +4dx), fan errors as profile.py (particles within 5e-4 of x)."""
import csv, os, sys
import st, plateaus, floor, effective_riemann as er
from cutsum import peff

FAN_X = (-0.220, -0.205, -0.180, -0.165, -0.150, -0.130, -0.120, -0.100, -0.080)


def model_values():
    """The model's prediction of every quantity (offsets from the ideal-gas exact solution)."""
    fan, pst, L, R = er.solve()
    rho_l, rho_r = L[0] * er.Sm(L[0]), R[0] * er.Sm(R[0])
    p_l, p_r = (er.G - 1) * rho_l * L[1], (er.G - 1) * rho_r * R[1]
    q = {"drho_L": rho_l - st.RSL, "drho_R": rho_r - st.RSR, "dv_L": L[2] - st.US, "dv_R": L[2] - st.US,
         "dp_L": p_l - st.PS, "dp_R": p_r - st.PS, "p_R - p_L": p_r - p_l,
         "shock position": (R[3] - st.SS) * st.T, "contact position": (L[2] - st.US) * st.T}
    for x in FAN_X:
        q[f"fan rho err x={x:+.3f}"] = floor.model(x) - st.exact(x)[0]
    return q


def interface_midpoint(d, n):
    with open(os.path.join(d, "final.csv")) as f:
        xs = [float(r["x"]) for r in csv.DictReader(f)]
    k = int(0.8 * n)
    return 0.5 * (xs[k - 1] + xs[k])


def measured_values(d):
    c, _, s = st.contributions(d)
    pl = plateaus.plateau(d)
    q = {"drho_L": pl["L"]["rho"], "drho_R": pl["R"]["rho"], "dv_L": pl["L"]["v"], "dv_R": pl["R"]["v"],
         "dp_L": pl["L"]["p"], "dp_R": pl["R"]["p"], "p_R - p_L": pl["R"]["p"] - pl["L"]["p"],
         "shock position": s["details"]["metrics"]["shock_position_error"],
         "contact position": interface_midpoint(d, s["particles"]) - st.XC}
    for x in FAN_X:
        sel = [e for xx, _, _, e, _ in c if abs(xx - x) < 5e-4]
        q[f"fan rho err x={x:+.3f}"] = sum(sel) / len(sel)
    return q


def cell(value, model):
    res = 100 * (value - model) / abs(model)
    sign = "" if (value > 0) == (model > 0) else " **sign**"
    return f"{value:+.3e} ({res:+.1f} %{sign})"


if __name__ == "__main__":
    dirs = [a for a in sys.argv[1:] if "/" in a]
    model = model_values()
    _, _, L, R = er.solve()
    p_l = (er.G - 1) * L[0] * er.Sm(L[0]) * L[1]
    jump = p_l * (peff(er.HM * L[0]) / peff(er.HM * R[0]) - 1)
    print(f"static lattice equilibrium p_L F/S^2(r_L) = p_R F/S^2(r_R), r = {er.HM:g} rho_t: p_R - p_L = {jump:+.3e}")
    runs = [(d.rstrip("/").split("/")[-1], measured_values(d)) for d in dirs]
    if "--extrapolate" in sys.argv:
        (a, qa), (b, qb) = runs[-2], runs[-1]
        runs.append((f"2 {b} - {a}", {k: 2 * qb[k] - qa[k] for k in qb}))
    print("| quantity | model | " + " | ".join(n for n, _ in runs) + " |")
    print("|---|---|" + "---|" * len(runs))
    for k, m in model.items():
        print(f"| {k} | {m:+.3e} | " + " | ".join(cell(q[k], m) for _, q in runs) + " |")
