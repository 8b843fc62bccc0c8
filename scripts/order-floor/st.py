"""Exact solution of the paper's shock tube and L1 decomposition helpers (pure python)."""
import csv, json, math, os

G = 1.4
RL, UL, PL = 1.0, 0.0, 1.0
RR, UR, PR = 0.25, 0.0, 0.1795
T = 0.2
# star values from `gspm exact riemann --left 1,0,1 --right 0.25,0,0.1795 --gamma 1.4 --x0 0 --t 0.2`
PS = 0.42934611966281505
US = 0.6731027320542999
RSL = 0.5466629907200471
RSR = 0.4573279477418024
CL = math.sqrt(G * PL / RL)
CR = math.sqrt(G * PR / RR)
CSL = math.sqrt(G * PS / RSL)
HEAD = -CL * T                 # fan head
TAIL = (US - CSL) * T          # fan tail
XC = US * T                    # contact
SS = UR + CR * math.sqrt((G + 1) / (2 * G) * PS / PR + (G - 1) / (2 * G))
XS = SS * T                    # shock


def exact(x):
    """(rho, u, p) at x, t = T."""
    if x <= HEAD:
        return RL, UL, PL
    if x < TAIL:
        s = x / T
        rho = RL * (2 / (G + 1) + (G - 1) / ((G + 1) * CL) * (UL - s)) ** (2 / (G - 1))
        u = 2 / (G + 1) * (CL + (G - 1) / 2 * UL + s)
        p = PL * (2 / (G + 1) + (G - 1) / ((G + 1) * CL) * (UL - s)) ** (2 * G / (G - 1))
        return rho, u, p
    if x < XC:
        return RSL, US, PS
    if x < XS:
        return RSR, US, PS
    return RR, UR, PR


def load(d, name="final.csv"):
    rows = []
    with open(os.path.join(d, name)) as f:
        for r in csv.DictReader(f):
            rows.append({k: float(v) for k, v in r.items()})
    rows.sort(key=lambda r: r["x"])
    return rows


def summary(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def contributions(d, name="final.csv", q="rho"):
    """Per-particle (x, h, V, err) inside the window, and sum V."""
    s = summary(d)
    lo, hi = s["details"]["window"]
    rows = load(d, name)
    out = []
    for r in rows:
        if lo <= r["x"] <= hi:
            V = abs(r["m"] / r["rho"])
            ex = exact(r["x"])
            exq = {"rho": ex[0], "v": ex[1], "p": ex[2]}[q]
            out.append((r["x"], r["h"], V, r[q] - exq, r))
    return out, sum(c[2] for c in out), s


def l1(d, q="rho"):
    c, vs, s = contributions(d, q=q)
    return sum(abs(e) * V for _, _, V, e, _ in c) / vs, s["errors"][q]["l1"]
