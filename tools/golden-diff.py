"""Key-by-key difference of the golden snapshots (golden/*.snap) between a commit and HEAD: keys
added, removed and changed, with the largest relative change of changed numbers. usage: python3 tools/golden-diff.py BASE"""
import json, subprocess, sys
base = sys.argv[1]
def load(rev, path):
    r = subprocess.run(["git", "show", f"{rev}:{path}"], capture_output=True, text=True)
    if r.returncode: return None
    text = r.stdout.split("---", 2)[-1] if r.stdout.startswith("---") else r.stdout
    return json.loads(text)
def flat(x, p=""):
    if isinstance(x, dict):
        for k, v in x.items(): yield from flat(v, f"{p}/{k}")
    elif isinstance(x, list) and x and all(isinstance(v, (int, float)) or v is None for v in x):
        yield p, x
    elif isinstance(x, list):
        for i, v in enumerate(x): yield from flat(v, f"{p}[{i}]")
    else:
        yield p, x
files = subprocess.run(["git", "diff", "--name-only", base, "HEAD", "--", "golden"], capture_output=True, text=True).stdout.split()
for f in files:
    a, b = load(base, f), load("HEAD", f)
    fa = dict(flat(a)) if a is not None else {}
    fb = dict(flat(b)) if b is not None else {}
    added = sorted(set(fb) - set(fa)); removed = sorted(set(fa) - set(fb))
    changed = [k for k in set(fa) & set(fb) if fa[k] != fb[k]]
    print(f"## {f}: {'new file, ' if a is None else ''}{len(added)} keys added, {len(removed)} removed, {len(changed)} changed (of {len(fa)} before)")
    for k in sorted(changed):
        va, vb = fa[k], fb[k]
        def num(v): return isinstance(v, (int, float)) and not isinstance(v, bool)
        if num(va) and num(vb):
            rel = abs(vb - va) / max(abs(va), 1e-300)
            print(f"  changed {k}: {va} -> {vb} (relative {rel:.3g})")
        elif isinstance(va, list) and isinstance(vb, list) and len(va) == len(vb) and all(num(x) for x in va + vb):
            rel = max(abs(y - x) / max(abs(x), 1e-300) for x, y in zip(va, vb))
            print(f"  changed {k}: {va} -> {vb} (largest relative {rel:.3g})")
        else:
            print(f"  changed {k}: {json.dumps(va)[:120]} -> {json.dumps(vb)[:120]}")
    for k in removed[:40]: print(f"  removed {k}: {json.dumps(fa[k])[:100]}")
    if len(removed) > 40: print(f"  ... {len(removed)-40} more removed")
    grouped = {}
    for k in added: grouped.setdefault(k.split("/")[1] if "/" in k[1:] else k, []).append(k)
    print(f"  added under: {', '.join(f'{g} ({len(v)})' for g, v in sorted(grouped.items()))[:1500]}")
