"""Is the fan's error smooth and isentropic? At each x: the measured errors drho, dp, dv (means of the
particles within 5e-4 of x, as profile.py), the isentropic predictions c^2 drho and -(c/rho) drho from the
exact state, and the particle-to-particle jitter (rms of the rho errors about a straight-line fit in that bin).
usage: python3 fan_checks.py DIR [x ...]"""
import math, sys
import st

XS = (-0.220, -0.205, -0.180, -0.165, -0.150, -0.130, -0.120, -0.100, -0.080)


def bin_errors(d, x, q):
    return [(xx, e) for xx, _, _, e, _ in st.contributions(d, q=q)[0] if abs(xx - x) < 5e-4]


def jitter(pts):
    n = len(pts)
    mx, me = sum(x for x, _ in pts) / n, sum(e for _, e in pts) / n
    slope = sum((x - mx) * (e - me) for x, e in pts) / sum((x - mx) ** 2 for x, _ in pts)
    return math.sqrt(sum((e - me - slope * (x - mx)) ** 2 for x, e in pts) / n)


if __name__ == "__main__":
    d = sys.argv[1]
    xs = [float(a) for a in sys.argv[2:]] or XS
    print("| x | drho | dp | c^2 drho | dv | -(c/rho) drho | jitter (rho) |")
    print("|---|---|---|---|---|---|---|")
    for x in xs:
        rho = bin_errors(d, x, "rho")
        mean = {q: sum(e for _, e in pts) / len(pts) for q, pts in (("rho", rho), ("p", bin_errors(d, x, "p")),
                                                                      ("v", bin_errors(d, x, "v")))}
        r, _, p = st.exact(x)
        c = math.sqrt(st.G * p / r)
        print(f"| {x:+.3f} | {mean['rho']:+.3e} | {mean['p']:+.3e} | {c * c * mean['rho']:+.3e} | {mean['v']:+.3e} | "
              f"{-c / r * mean['rho']:+.3e} | {jitter(rho):.1e} |")
