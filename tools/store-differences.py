#!/usr/bin/env python3
"""How far the run records of two results stores differ, number by number, timings aside.

usage: tools/store-differences.py OLD_STORE NEW_STORE [--show N]

The stores are two `gspm verify --store DIR` folders of the same plan (the same record
files). Every number of every record is compared, and so is every state array: the records
keep particle fields as base64 of little-endian f64, decoded here. Printed: how many records
have a moved number; per field (array indices folded), the largest relative change
|a - b| / max(|a|, |b|) and a record that has it; and every other change (a string, a cause,
a length, a NaN on one side only). The `gspm` provenance block and keys naming a timing are
skipped. For the round-off report of issue 32's rule 1, beside tools/report-differences.py.
Exit codes: 0 compared, 2 bad arguments or a record missing from NEW_STORE.
"""
import base64
import collections
import json
import os
import re
import struct
import sys

TIMING = ("wall", "seconds", "timing", "elapsed", "cpu")


def as_doubles(text):
    """The f64 array a record's base64 field holds, or None if it is not one."""
    try:
        raw = base64.b64decode(text, validate=True)
    except ValueError:
        return None
    if not raw or len(raw) % 8:
        return None
    return struct.unpack("<%dd" % (len(raw) // 8), raw)


def relative(a, b):
    return abs(a - b) / max(abs(a), abs(b))


def compare(a, b, path, record, worst, other):
    """Walk two records side by side; return whether a number moved."""
    moved = False
    if isinstance(a, dict):
        for k, v in a.items():
            if path == "" and k == "gspm" or any(t in k.lower() for t in TIMING):
                continue
            if k not in b:
                other.append((record, path + "/" + k, "missing in the new record"))
                continue
            moved |= compare(v, b[k], path + "/" + k, record, worst, other)
    elif isinstance(a, list):
        if len(a) != len(b):
            other.append((record, path, "length %d -> %d" % (len(a), len(b))))
        for i, (u, v) in enumerate(zip(a, b)):
            moved |= compare(u, v, "%s[%d]" % (path, i), record, worst, other)
    elif isinstance(a, str) and isinstance(b, str) and a != b:
        u, v = as_doubles(a), as_doubles(b)
        if u is None or v is None or len(u) != len(v):
            other.append((record, path, "%r -> %r" % (a[:40], b[:40])))
            return False
        key = re.sub(r"\[\d+\]", "[]", path) + " (array)"
        for x, y in zip(u, v):
            if x == y or (x != x and y != y):
                continue
            if x != x or y != y:
                other.append((record, path, "NaN on one side"))
                continue
            moved = True
            if relative(x, y) > worst[key][0]:
                worst[key] = (relative(x, y), record)
    elif isinstance(a, bool) or not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
        if a != b:
            other.append((record, path, "%r -> %r" % (a, b)))
    elif a != b:
        moved = True
        key = re.sub(r"\[\d+\]", "[]", path)
        if relative(a, b) > worst[key][0]:
            worst[key] = (relative(a, b), record)
    return moved


def main(argv):
    args = [a for a in argv if not a.startswith("--show")]
    show = 25
    if "--show" in argv:
        i = argv.index("--show")
        if i + 1 >= len(argv) or not argv[i + 1].isdigit():
            print(__doc__, file=sys.stderr)
            return 2
        show = int(argv[i + 1])
        args = [a for a in argv if a not in ("--show", argv[i + 1])]
    if len(args) != 2 or not all(os.path.isdir(d) for d in args):
        print(__doc__, file=sys.stderr)
        return 2
    old, new = args
    worst = collections.defaultdict(lambda: (0.0, ""))
    other = []
    records = moved = 0
    for name in sorted(os.listdir(old)):
        if not name.endswith(".json") or name.startswith("."):
            continue
        if not os.path.isfile(os.path.join(new, name)):
            print("record %s is not in %s" % (name, new), file=sys.stderr)
            return 2
        with open(os.path.join(old, name)) as f:
            a = json.load(f)
        with open(os.path.join(new, name)) as f:
            b = json.load(f)
        records += 1
        moved += compare(a, b, "", name[:10], worst, other)
    print("%d records, %d with a moved number" % (records, moved))
    for key, (r, record) in sorted(worst.items(), key=lambda kv: -kv[1][0])[:show]:
        print("%.2e %s (%s)" % (r, key, record))
    print("%d other changes" % len(other))
    for change in other[:show]:
        print("  %s %s: %s" % change)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
