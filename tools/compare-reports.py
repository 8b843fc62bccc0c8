#!/usr/bin/env python3
"""Compare two report folders byte for byte, timings aside.

Timing cells are those in table columns whose header names wall time, seconds, repeats or a
per-pair rate, the rows of the 'by wall time' table, and the 'Whole run' line; the wall-time
SVG charts (`*-wall.svg`) are skipped, and so is the caption under one (which series overlap
on it). Provenance aside too: `Provenance:` lines, the `gspm`
block of a JSON file, the ` --out DIR` flag of the command a report names, and the folders'
own dot files (manifests). Everything else must match exactly. Exit 1 on any other
difference."""
import os, re, sys

a, b = sys.argv[1], sys.argv[2]
# optional: a JSON list of [old, new] text substitutions applied to the first folder's text
import json
SUBS = json.load(open(sys.argv[3])) if len(sys.argv) > 3 else []
SKIP = {"work-precision-shock-tube-wall.svg", "performance.md", "performance.json", "performance-steps.svg"}
TIMING_HEADER = re.compile(r"wall|seconds|repeats|ns per pair", re.I)
bad = 0

def cells(line):
    line = line.replace("|v|", "ABSV")
    return [c.strip() for c in line.strip().strip("|").split("|")]

OUT_FLAG = re.compile(r" --(out|study) [^` ]+")

def without_provenance(lines):
    out, skip_blank, after_wall_chart = [], False, 0
    for l in lines:
        # a wall-time chart's caption (which series overlap) follows the chart's timings
        if l.startswith("![") and l.endswith("-wall.svg)"):
            after_wall_chart = 3
        elif after_wall_chart:
            after_wall_chart -= 1
            if l.startswith("*") and l.endswith("*"):
                skip_blank = True  # and the blank line that ends it
                continue
        if l.startswith("Provenance: gspm"):
            skip_blank = True  # the line and the blank line that ends its paragraph
            continue
        if skip_blank and l == "":
            skip_blank = False
            continue
        skip_blank = False
        out.append(OUT_FLAG.sub("", l))
    return out

def json_without_provenance(data):
    value = json.loads(data)
    if isinstance(value, dict):
        value.pop("gspm", None)
    return value

def compare(name, la, lb):
    global bad
    la, lb = without_provenance(la), without_provenance(lb)
    if len(la) != len(lb):
        print(f"{name}: {len(la)} vs {len(lb)} lines"); bad += 1
    header = None; wall_table = False
    for i, (x, y) in enumerate(zip(la, lb)):
        if x.startswith("### "):
            wall_table = "by wall time" in x
        if x.startswith("|") and i + 1 < len(la) and la[i + 1].startswith("|---"):
            header = cells(x)
        elif not x.startswith("|"):
            header = None if x.strip() == "" and not x.startswith("|") else header
        if x == y:
            continue
        if x.startswith("Whole run:") and y.startswith("Whole run:"):
            continue
        if x.startswith("|") and y.startswith("|") and header:
            cx, cy = cells(x), cells(y)
            if len(cx) == len(cy) == len(header):
                diffs = [k for k in range(len(cx)) if cx[k] != cy[k]]
                if wall_table or all(TIMING_HEADER.search(header[k]) for k in diffs):
                    continue
        print(f"{name}:{i+1}\n  - {x}\n  + {y}"); bad += 1

names = sorted(set(os.listdir(a)) | set(os.listdir(b)))
for n in names:
    if n in SKIP or n.endswith("-wall.svg") or n.startswith("."): continue
    if os.path.isdir(os.path.join(a, n)) or os.path.isdir(os.path.join(b, n)): continue
    pa, pb = os.path.join(a, n), os.path.join(b, n)
    if not (os.path.exists(pa) and os.path.exists(pb)):
        print(f"only in one: {n}"); bad += 1; continue
    da, db = open(pa, "rb").read(), open(pb, "rb").read()
    if n.endswith(".md") and SUBS:
        t = da.decode()
        for old, new in SUBS:
            t = t.replace(old, new)
        da = t.encode()
    if da == db: continue
    if n.endswith(".md"):
        compare(n, da.decode().split("\n"), db.decode().split("\n"))
    elif n.endswith(".json") and json_without_provenance(da) == json_without_provenance(db):
        continue
    else:
        print(f"{n}: differs"); bad += 1
print("identical (timings aside)" if bad == 0 else f"{bad} difference(s)")
sys.exit(1 if bad else 0)
