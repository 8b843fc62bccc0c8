"""Lattice errors of SPH on a uniform lattice of spacing D, r = h/D (cubic spline, support 2h):
S(r)  = D sum_j W(jD)                     (summation density / true density)
F(r)  = 2 sum_{n>=1} n D^2 |W'(nD)|       (momentum flux SPH transmits across a cut / p (m/rho)^2/D^2 normalisation)
Peff/p = F/S^2: the momentum flux the p/rho^2 pair force carries across any cut in units of the particle pressure.
psi = F/S: the factor of the effective EOS in the true density (effective_riemann.py)."""
import sys
from kernelsum import S
def dw(q):
    q = abs(q)
    if q < 1: return -2*q + 1.5*q*q
    if q < 2: return -0.5*(2-q)**2
    return 0.0
def F(r):
    return 2 * sum(n * abs(dw(n / r)) for n in range(1, int(2 * r) + 2)) / r**2
def peff(r):
    return F(r) / S(r)**2
if __name__ == "__main__":
    for a in sys.argv[1:]:
        r = float(a); print(f"r={r:.4f} S-1={S(r)-1:+.3e} F-1={F(r)-1:+.3e} F/S-1={F(r)/S(r)-1:+.3e} F/S^2-1={peff(r)-1:+.4e}")
