"""rho error (particle value minus exact) averaged in bins of fixed width at given x, per run.
usage: python3 profile.py q x0 x1 nbins dirs..."""
import sys, st
q = sys.argv[1]; x0, x1, nb = float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
dirs = sys.argv[5:]
data = {d: st.contributions(d, q=q)[0] for d in dirs}
print("x       " + " ".join(f"{d.split('/')[-1]:>12}" for d in dirs))
w = (x1 - x0) / nb
for k in range(nb + 1):
    x = x0 + k * w
    row = []
    for d in dirs:
        sel = [c[3] for c in data[d] if abs(c[0] - x) < w * 0.1]
        row.append(sum(sel) / len(sel) if sel else float("nan"))
    print(f"{x:+.4f} " + " ".join(f"{v:+12.3e}" for v in row))
