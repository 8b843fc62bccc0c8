"""Lattice bias of the summation density: S(r) = (1/r) sum_j W(j/r, 1), r = h/dx (cubic spline, support 2h)."""
import sys
def w(q):
    q = abs(q)
    if q < 1: return 2/3 - q*q + 0.5*q**3
    if q < 2: return (2-q)**3/6
    return 0.0
def S(r):
    n = int(2*r) + 2
    return sum(w(j/r) for j in range(-n, n+1)) / r
if __name__ == "__main__":
    for a in sys.argv[1:]:
        r = float(a); print(f"h/dx={r:.4f}  S-1={S(r)-1:+.3e}")
