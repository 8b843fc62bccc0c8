"""L1(rho) floor predicted by the effective-EOS Riemann problem (effective_riemann.py): the L1 distance,
in the N = 25600 window, between the model's limit solution (reported rho) and the ideal-gas exact one,
split by region. usage: python3 floor.py [--hm 8]"""
import sys, st, effective_riemann as er
fan, Pst, L, R = er.solve()
t = 0.2
head, tail = fan[0][3], L[3]
us, ss = L[2], R[3]
print(f"model head s {head:.6f} (ideal {st.HEAD/t:.6f}); tail {tail:.6f} (ideal {st.TAIL/t:.6f}); contact {us:.6f}; shock {ss:.6f}")
rhoL = L[0] * er.Sm(L[0]); rhoR = R[0] * er.Sm(R[0]); rho_right = 0.25 * er.Sm(0.25); rho_left = er.Sm(1.0)
def model(x):
    s = x / t
    if s <= head: return rho_left
    if s < tail:
        lo, hi = 0, len(fan) - 1
        while hi - lo > 1:
            m = (lo + hi) // 2
            if fan[m][3] <= s: lo = m
            else: hi = m
        w = (s - fan[lo][3]) / (fan[hi][3] - fan[lo][3])
        rt = fan[lo][0] + w * (fan[hi][0] - fan[lo][0])
        return rt * er.Sm(rt)
    if s < us: return rhoL
    if s < ss: return rhoR
    return rho_right
if __name__ == "__main__":
  lo, hi = st.summary("runs/sph_25600")["details"]["window"]
  n = 400000
  dx = (hi - lo) / n
  import decompose as dc
  regs = dc.regions(0.02)
  acc = {r[0]: 0.0 for r in regs}
  for i in range(n):
      x = lo + (i + 0.5) * dx
      e = abs(model(x) - st.exact(x)[0]) * dx / (hi - lo)
      for name, a, b in regs:
          if a <= x < b: acc[name] += e; break
  tot = sum(acc.values())
  for k, v in acc.items(): print(f"| {k} | {v:.3e} |")
  print(f"| total floor | {tot:.3e} |")
