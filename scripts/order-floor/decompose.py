"""L1(rho) per region of the exact solution. usage: python3 decompose.py DIR... [--w 4] [--fixed 0.02]"""
import sys, st

def regions(width):
    H, Tl, C, S = st.HEAD, st.TAIL, st.XC, st.XS
    return [
        ("left end", -9, H - width),
        ("fan head", H - width, H + width),
        ("fan interior", H + width, Tl - width),
        ("fan tail", Tl - width, Tl + width),
        ("plateau L", Tl + width, C - width),
        ("contact", C - width, C + width),
        ("plateau R", C + width, S - width),
        ("shock", S - width, S + width),
        ("right end", S + width, 9),
    ]

def decompose(d, w=4.0, fixed=None, q="rho"):
    c, vs, s = st.contributions(d, q=q)
    h = c[0][1]
    width = fixed if fixed is not None else w * h
    res = []
    for name, a, b in regions(width):
        sel = [x for x in c if a <= x[0] < b]
        abs_ = sum(abs(e) * V for _, _, V, e, _ in sel) / vs
        sgn = sum(e * V for _, _, V, e, _ in sel)
        vol = sum(V for _, _, V, e, _ in sel)
        res.append((name, abs_, sgn / vol if vol > 0 else float("nan"), len(sel), max(0.0, b - a) if b - a > 0 else 0))
    tot = sum(abs(e) * V for _, _, V, e, _ in c) / vs
    return res, tot, s["errors"][q]["l1"], h

if __name__ == "__main__":
    args = sys.argv[1:]
    fixed = None; w = 4.0; q = "rho"
    if "--fixed" in args:
        i = args.index("--fixed"); fixed = float(args[i + 1]); del args[i:i + 2]
    if "--w" in args:
        i = args.index("--w"); w = float(args[i + 1]); del args[i:i + 2]
    if "--q" in args:
        i = args.index("--q"); q = args[i + 1]; del args[i:i + 2]
    table = []
    for d in args:
        res, tot, ref, h = decompose(d, w, fixed, q)
        table.append((d, res, tot, ref, h))
    names = [r[0] for r in table[0][1]]
    print("| region | " + " | ".join(d.split("/")[-1] for d, *_ in table) + " |")
    print("|---|" + "---|" * len(table))
    for k, n in enumerate(names):
        print(f"| {n} | " + " | ".join(f"{t[1][k][1]:.3e}" for t in table) + " |")
    print("| **total (py)** | " + " | ".join(f"{t[2]:.4e}" for t in table) + " |")
    print("| summary.json L1 | " + " | ".join(f"{t[3]:.4e}" for t in table) + " |")
    print()
    print("signed mean error (volume-weighted) per region")
    print("| region | " + " | ".join(d.split("/")[-1] for d, *_ in table) + " |")
    print("|---|" + "---|" * len(table))
    for k, n in enumerate(names):
        print(f"| {n} | " + " | ".join(f"{t[1][k][2]:+.2e} ({t[1][k][3]})" for t in table) + " |")
