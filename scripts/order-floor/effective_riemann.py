"""The Riemann problem SPH solves in the limit h -> 0 at fixed h/dx (hypothesis):
Euler equations for the particles' true density rho_t = m / spacing with the effective EOS
    P(rho_t, e) = (gamma - 1) rho_t e psi(r),   psi = F(r) / S(r),   r = h rho_t / m  (= 8 rho_t here)
where S is the summation-density lattice sum and F the lattice sum of the pair force across a cut
(cutsum.py). The particles report rho = rho_t S(r) and p = (gamma - 1) rho e.
Prints the predicted plateau offsets and the fan profile error against the ideal-gas exact solution."""
import math, sys
import st
from kernelsum import S
from cutsum import F

G = 1.4
HM = 8.0          # h / m at the default h (0.015 / 0.001875); --hm to change
if "--hm" in sys.argv:
    HM = float(sys.argv[sys.argv.index("--hm") + 1])
IDEAL = "--ideal" in sys.argv  # sanity check: psi = 1, S = 1 must reproduce the exact solution

def psi(rho):
    if IDEAL: return 1.0
    r = HM * rho
    return F(r) / S(r)

def Sm(rho):
    return 1.0 if IDEAL else S(HM * rho)

def P(rho, e):
    return (G - 1) * rho * e * psi(rho)

def c2(rho, e):
    d = 1e-7 * rho
    dPdrho = (P(rho + d, e) - P(rho - d, e)) / (2 * d)
    dPde = (G - 1) * rho * psi(rho)
    return dPdrho + P(rho, e) / rho**2 * dPde

# left fan: integrate from (1, 2.5, u=0) downwards in rho with RK4 on (e, u)
def fan_curve(rho0=1.0, e0=2.5, rho_min=0.5, n=40000):
    out = []
    rho, e, u = rho0, e0, 0.0
    hstep = (rho_min - rho0) / n
    def f(rho, e):
        return P(rho, e) / rho**2, -math.sqrt(c2(rho, e)) / rho
    for i in range(n + 1):
        out.append((rho, e, u, u - math.sqrt(c2(rho, e)), P(rho, e)))
        if i == n: break
        k1 = f(rho, e); k2 = f(rho + hstep/2, e + hstep/2*k1[0]); k3 = f(rho + hstep/2, e + hstep/2*k2[0]); k4 = f(rho + hstep, e + hstep*k3[0])
        e += hstep * (k1[0] + 2*k2[0] + 2*k3[0] + k4[0]) / 6
        u += hstep * (k1[1] + 2*k2[1] + 2*k3[1] + k4[1]) / 6
        rho += hstep
    return out

def shock(P2, rho1=0.25, e1=1.795):
    """state behind a right-going shock into (rho1, e1, u=0) with pressure P2: (rho2, e2, u2, speed)"""
    P1 = P(rho1, e1)
    def resid(rho2):
        e2 = e1 + 0.5 * (P1 + P2) * (1/rho1 - 1/rho2)
        return P(rho2, e2) - P2
    a, b = rho1 * 1.0000001, rho1 * 5.9
    fa = resid(a)
    for _ in range(200):
        m = 0.5 * (a + b); fm = resid(m)
        if (fm > 0) == (fa > 0): a, fa = m, fm
        else: b = m
    rho2 = 0.5 * (a + b)
    e2 = e1 + 0.5 * (P1 + P2) * (1/rho1 - 1/rho2)
    du = math.sqrt((P2 - P1) * (1/rho1 - 1/rho2))
    j = math.sqrt((P2 - P1) / (1/rho1 - 1/rho2))
    return rho2, e2, du, j / rho1

def solve():
    fan = fan_curve()
    # u along the fan as function of P (P decreasing along the list)
    def u_fan(Pt):
        for k in range(len(fan) - 1):
            if fan[k][4] >= Pt >= fan[k+1][4]:
                w = (fan[k][4] - Pt) / (fan[k][4] - fan[k+1][4])
                return tuple(fan[k][i] + w * (fan[k+1][i] - fan[k][i]) for i in range(5))
        raise ValueError
    a, b = 0.40, 0.46
    for _ in range(100):
        m = 0.5 * (a + b)
        if u_fan(m)[2] - shock(m)[2] > 0: a = m
        else: b = m
    Pst = 0.5 * (a + b)
    L = u_fan(Pst); R = shock(Pst)
    return fan, Pst, L, R

if __name__ == "__main__":
    fan, Pst, L, R = solve()
    rhoL_sph = L[0] * Sm(L[0]); rhoR_sph = R[0] * Sm(R[0])
    pL = (G - 1) * rhoL_sph * L[1]; pR = (G - 1) * rhoR_sph * R[1]
    print(f"P_eff* = {Pst:.8f} (ideal {st.PS:.8f})  u* = {L[2]:.8f} (ideal {st.US:.8f}, diff {L[2]-st.US:+.3e})")
    print(f"plateau L: rho_t {L[0]:.7f}, reported rho {rhoL_sph:.7f} (offset {rhoL_sph - st.RSL:+.3e}), p {pL:.7f} (offset {pL - st.PS:+.3e})")
    print(f"plateau R: rho_t {R[0]:.7f}, reported rho {rhoR_sph:.7f} (offset {rhoR_sph - st.RSR:+.3e}), p {pR:.7f} (offset {pR - st.PS:+.3e})")
    print(f"p_R - p_L = {pR - pL:+.3e};  shock speed {R[3]:.6f} (ideal {st.SS:.6f}) -> shock position shift at t=0.2: {(R[3]-st.SS)*0.2:+.2e}")
    print(f"fan tail s = {L[3]:.6f} (ideal {st.TAIL/0.2:.6f})")
    # fan profile: predicted reported rho minus ideal exact at x
    xs = [float(a) for a in sys.argv[1:] if a.startswith("-0") or a.startswith("0")]
    for x in xs:
        s = x / 0.2
        for k in range(len(fan) - 1):
            if fan[k][3] <= s <= fan[k+1][3]:
                w = (s - fan[k][3]) / (fan[k+1][3] - fan[k][3])
                rt = fan[k][0] + w * (fan[k+1][0] - fan[k][0])
                print(f"x {x:+.4f}: predicted rho error {rt * Sm(rt) - st.exact(x)[0]:+.3e}")
                break
