"""L1(rho) of each run against the ideal-gas exact solution and against the effective-EOS limit solution
(floor.py's model), same window and volumes as summary.json. usage: python3 l1_vs_model.py DIR..."""
import sys, math, st, floor
rows = []
for d in [a for a in sys.argv[1:] if "/" in a]:
    c, vs, s = st.contributions(d)
    ex = sum(abs(e) * V for _, _, V, e, _ in c) / vs
    mo = sum(abs(r["rho"] - floor.model(x)) * V for x, _, V, e, r in c) / vs
    rows.append((d, s["particles"] if "particles" in s else len(c), ex, mo))
print("| run | L1 vs ideal exact | order | L1 vs effective-EOS limit | order |")
print("|---|---|---|---|---|")
prev = None
for d, n, ex, mo in rows:
    o1 = o2 = ""
    if prev: o1 = f"{math.log(prev[0]/ex, 2):.2f}"; o2 = f"{math.log(prev[1]/mo, 2):.2f}"
    print(f"| {d.split('/')[-1]} | {ex:.3e} | {o1} | {mo:.3e} | {o2} |")
    prev = (ex, mo)
