"""Plateau offsets (fixed width 0.02 from each wave) and the pressure jump across the contact, plus
L1(rho) contributions of fan interior / plateaus / rest. usage: python3 plateaus.py DIR..."""
import sys, st, decompose as dc

def plateau(d):
    c, vs, s = st.contributions(d)
    def mean(a, b, key, idx):
        sel = [x for x in c if a <= x[0] < b]
        return sum(x[4][key] - st.exact(x[0])[idx] for x in sel) / len(sel)
    L = (st.TAIL + 0.02, st.XC - 0.02); R = (st.XC + 0.02, st.XS - 0.02)
    out = {}
    for nm, (a, b) in (("L", L), ("R", R)):
        out[nm] = {q: mean(a, b, q, i) for q, i in (("rho", 0), ("v", 1), ("p", 2))}
    return out

if __name__ == "__main__":
    print("| run | L1 rho | fan int. | plateau L | plateau R | other | drho_L | drho_R | dv_L | dv_R | dp_L | dp_R | p_R - p_L |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for d in sys.argv[1:]:
        res, tot, ref, h = dc.decompose(d, fixed=0.02)
        r = {n: a for n, a, *_ in res}
        pl = plateau(d)
        other = tot - r["fan interior"] - r["plateau L"] - r["plateau R"]
        print(f"| {d.split('/')[-1]} | {ref:.3e} | {r['fan interior']:.2e} | {r['plateau L']:.2e} | {r['plateau R']:.2e} | {other:.2e} | "
              f"{pl['L']['rho']:+.2e} | {pl['R']['rho']:+.2e} | {pl['L']['v']:+.2e} | {pl['R']['v']:+.2e} | {pl['L']['p']:+.2e} | {pl['R']['p']:+.2e} | {pl['R']['p']-pl['L']['p']:+.2e} |")
