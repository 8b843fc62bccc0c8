"""Checks st.py's exact solution: against `gspm exact riemann` at 11 points (fan, plateaus, both ends), and
its p* against an independent bisection of the ideal-gas pressure function (Toro, eqs 4.5-4.7).
usage: GSPM=/path/to/gspm python3 check_exact.py"""
import json, math, os, subprocess
import st

XS = (-0.5, -0.3, -0.2, -0.15, -0.1, -0.08, 0.0, 0.1, 0.2, 0.3, 0.5)


def pressure_function(p, rho, pk):
    """Toro's f_K(p): velocity change across the left or right wave."""
    a = math.sqrt(st.G * pk / rho)
    if p > pk:
        A, B = 2 / ((st.G + 1) * rho), (st.G - 1) / (st.G + 1) * pk
        return (p - pk) * math.sqrt(A / (p + B))
    return 2 * a / (st.G - 1) * ((p / pk) ** ((st.G - 1) / (2 * st.G)) - 1)


def p_star_bisection():
    lo, hi = 1e-6, 10.0
    for _ in range(200):
        m = 0.5 * (lo + hi)
        g = pressure_function(m, st.RL, st.PL) + pressure_function(m, st.RR, st.PR) + st.UR - st.UL
        lo, hi = (m, hi) if g < 0 else (lo, m)
    return 0.5 * (lo + hi)


if __name__ == "__main__":
    g = os.environ.get("GSPM", "../../target/release/gspm")
    out = subprocess.run([g, "exact", "riemann", "--left", "1,0,1", "--right", "0.25,0,0.1795", "--gamma", "1.4",
                          "--x0", "0", "--t", "0.2", "--x=" + ",".join(str(x) for x in XS)],
                         check=True, capture_output=True, text=True).stdout
    diff = max(abs(a - b) for smp in json.loads(out)["samples"]
               for a, b in zip(st.exact(smp["x"]), (smp["rho"], smp["u"], smp["p"])))
    print(f"max |st.exact - gspm exact riemann| over {len(XS)} points and rho, u, p: {diff:.1e}")
    ps = p_star_bisection()
    print(f"p* bisection {ps:.15f}, st.PS {st.PS:.15f}, difference {abs(ps - st.PS):.0e}")
