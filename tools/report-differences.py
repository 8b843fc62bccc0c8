#!/usr/bin/env python3
"""How large the differences between two report folders are, figure by figure, timings aside.

usage: tools/report-differences.py OLD_DIR NEW_DIR [--show N]

For a change that moves results on purpose, where the note must give the size of every change.
A refactor, which must change nothing, is checked byte for byte by tools/compare-reports.py.

For every markdown report present in both folders, the lines are matched by their text outside
the numbers (so a line added or removed does not shift the rest). A line
whose text outside its numbers is the same in both is compared number by number: the largest
relative difference of each report is printed, with the figure (line and column) where it
occurs, and the largest among figures above 1e-12 in size (smaller ones are round-off
measures such as momentum drifts). Table columns whose header names a time (`wall`, `seconds`, `time`, `us`, `ms`) and
prose numbers followed by `s wall` are left out, and so are rows holding durations (`0.1 s`),
whose rankings and ratios come from wall times too: they are measurements of the machine, not
results. Lines whose text differs otherwise are counted as changed and the first `--show` of
them printed. Exit code: 0 when every figure is identical, 1 when some differ, 2 on bad input.
"""

import difflib
import os
import re
import sys

NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")
TIMING_HEADER = re.compile(r"wall|seconds|time / step|pairs / s|ns per pair|repeats|\bus\b|\bms\b", re.I)
TIMING_PROSE = re.compile(r"s wall|wall time|seconds")
# a cell holding a duration, such as "<= 0.1569 s" or "1.97 s"
TIMING_CELL = re.compile(r"\d\s*(s|ms|us)\s*$")


def cells(row):
    """The cells of a table row: split at ' | ', so that a '|' inside a cell ('max |v|') stays."""
    return re.split(r"\s\|\s", row.strip().removeprefix("|").removesuffix("|").strip())


def split_numbers(line):
    """The line's text with each number replaced by '#', and the numbers."""
    return NUMBER.sub("#", line), [m.group(0) for m in NUMBER.finditer(line)]


# figures at or below this magnitude are round-off measures (momentum drifts and the like)
ROUND_OFF = 1e-12


def relative(a, b):
    x, y = float(a), float(b)
    if x == y:
        return 0.0
    scale = max(abs(x), abs(y))
    return abs(x - y) / scale if scale > 0 else 0.0


def timing_columns(header):
    return {k for k, c in enumerate(cells(header)) if TIMING_HEADER.search(c)}


def matched(old_lines, new_lines, changed):
    """The pairs `(line number in old, old line, new line)` to compare: lines are matched by
    their text outside the numbers (difflib), so that a line added or removed (a chart's note)
    does not shift the rest; lines left without a partner go to `changed`."""
    skeleton = lambda lines: [split_numbers(line)[0] for line in lines]
    matcher = difflib.SequenceMatcher(None, skeleton(old_lines), skeleton(new_lines), autojunk=False)
    for tag, i0, i1, j0, j1 in matcher.get_opcodes():
        if tag == "equal" or (tag == "replace" and i1 - i0 == j1 - j0):
            for k in range(i1 - i0):
                yield i0 + k + 1, old_lines[i0 + k], new_lines[j0 + k]
        else:
            for k in range(i0, i1):
                changed.append((k + 1, old_lines[k], "(no partner)"))
            for k in range(j0, j1):
                changed.append((k + 1, "(no partner)", new_lines[k]))


def compare_file(old_lines, new_lines):
    """(largest relative difference, where, the same above round-off, where, changed lines,
    figures compared)."""
    worst, where, changed, compared = 0.0, None, [], 0
    big = [0.0, None]

    def note(x, y, place):
        nonlocal worst, where
        r = relative(x, y)
        if r > worst:
            worst, where = r, f"{place}: {x} -> {y}"
        if max(abs(float(x)), abs(float(y))) > ROUND_OFF and r > big[0]:
            big[0], big[1] = r, f"{place}: {x} -> {y}"
    skip_columns = set()
    for number, a, b in matched(old_lines, new_lines, changed):
        if a.startswith("|") and number < len(old_lines) and old_lines[number].startswith("|---"):
            skip_columns = timing_columns(a)
        elif not a.startswith("|"):
            skip_columns = set()
        if a == b:
            compared += len(NUMBER.findall(a))
            continue
        if a.startswith("|") and b.startswith("|"):
            cells_a, cells_b = cells(a), cells(b)
            if any(TIMING_CELL.search(c.strip()) for c in cells_a):
                # a row of durations (a wall-time table): its rankings and ratios are timings too
                continue
            if len(cells_a) != len(cells_b):
                changed.append((number, a, b))
                continue
            for k, (ca, cb) in enumerate(zip(cells_a, cells_b)):
                if k in skip_columns or ca == cb or TIMING_CELL.search(ca.strip()):
                    continue
                (ta, na), (tb, nb) = split_numbers(ca), split_numbers(cb)
                if ta != tb or len(na) != len(nb):
                    changed.append((number, a, b))
                    break
                for x, y in zip(na, nb):
                    compared += 1
                    note(x, y, f"line {number}, column {k + 1}")
            continue
        (ta, na), (tb, nb) = split_numbers(a), split_numbers(b)
        if ta != tb or len(na) != len(nb):
            changed.append((number, a, b))
            continue
        timing = TIMING_PROSE.search(a) is not None
        for x, y in zip(na, nb):
            if timing:
                continue
            compared += 1
            note(x, y, f"line {number}")
    return worst, where, big[0], big[1], changed, compared


def main(argv):
    args = argv[1:]
    show = 3
    if "--show" in args:
        k = args.index("--show")
        show = int(args[k + 1])
        del args[k : k + 2]
    if len(args) != 2 or not all(os.path.isdir(d) for d in args):
        print(__doc__, file=sys.stderr)
        return 2
    old_dir, new_dir = args
    names = sorted(
        n for n in os.listdir(old_dir) if n.endswith(".md") and os.path.exists(os.path.join(new_dir, n))
    )
    any_difference = False
    for name in names:
        with open(os.path.join(old_dir, name)) as f:
            old = f.read().splitlines()
        with open(os.path.join(new_dir, name)) as f:
            new = f.read().splitlines()
        worst, where, big, big_where, changed, compared = compare_file(old, new)
        state = "identical" if worst == 0.0 and not changed else "differs"
        any_difference |= state == "differs"
        print(f"{name}: {compared} figures compared, largest relative difference {worst:.3e}"
              + (f" ({where})" if where else "")
              + f"; above {ROUND_OFF:g} in size {big:.3e}" + (f" ({big_where})" if big_where else "")
              + f"; {len(changed)} lines changed otherwise: {state}")
        for number, a, b in changed[:show]:
            print(f"    line {number}:\n      - {a[:200]}\n      + {b[:200]}")
    return 1 if any_difference else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
