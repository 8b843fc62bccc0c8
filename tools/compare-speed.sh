#!/usr/bin/env bash
# Time two (or more) gspm binaries on the same runs, interleaved, on one thread.
#
# usage: tools/compare-speed.sh ROUNDS BIN...
#
# Each round runs every configuration below once with every binary in turn, so that a change
# in the machine's load falls on all binaries alike (this machine is shared; a binary timed
# after another in a separate batch can differ by tens of per cent for no reason of its own).
# The time is the run's own `wall=` (the harness's timing of the time loop, RAYON_NUM_THREADS=1).
# Printed per configuration and binary: the minimum and the median over the rounds, and the
# time per step and per pair interaction of the minimum (from the run's summary).
# Exit codes: 0 done, 1 a run failed, 2 bad arguments.
set -euo pipefail

if [ $# -lt 2 ] || ! [[ $1 =~ ^[0-9]+$ ]]; then
    sed -n '2,12p' "$0" >&2
    exit 2
fi
ROUNDS=$1
shift
for bin in "$@"; do
    [ -x "$bin" ] || { echo "not an executable: $bin" >&2; exit 2; }
done

CONFIGS=(
    "shock-tube --scheme sph --particles 6400"
    "shock-tube --scheme gspm --particles 6400"
    "shock-tube --scheme sph --particles 1000000 --t-end 1e-5"
    "shock-tube --scheme gspm --particles 1000000 --t-end 1e-5"
    "tnt-slab --scheme sph --particles 1000"
    "tnt-slab --scheme gspm --particles 1000"
)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

for round in $(seq "$ROUNDS"); do
    for c in "${!CONFIGS[@]}"; do
        k=0
        for bin in "$@"; do
            # shellcheck disable=SC2086
            line=$(RAYON_NUM_THREADS=1 "$bin" run ${CONFIGS[$c]} --out "$WORK/out" 2>&1 | tail -1)
            wall=$(grep -o 'wall=[0-9.]*' <<<"$line" | cut -d= -f2) || { echo "failed: $bin ${CONFIGS[$c]}: $line" >&2; exit 1; }
            steps=$(grep -o 'steps=[0-9]*' <<<"$line" | cut -d= -f2)
            pairs=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d.get('details',{}).get('pair_interactions') or d.get('pair_interactions') or 0)" "$WORK/out/summary.json")
            echo "$c $k $wall $steps $pairs" >> "$WORK/times"
            k=$((k + 1))
        done
    done
done

python3 - "$WORK/times" "${CONFIGS[@]}" -- "$@" <<'EOF'
import sys
from collections import defaultdict
args = sys.argv[2:]
split = args.index("--")
configs, bins = args[:split], args[split + 1:]
runs = defaultdict(list)
for line in open(sys.argv[1]):
    c, k, wall, steps, pairs = line.split()
    runs[(int(c), int(k))].append((float(wall), int(steps), int(float(pairs))))
print("| run | binary | min wall s | median wall s | per step | ns per pair |")
print("|---|---|---|---|---|---|")
for c, config in enumerate(configs):
    for k, b in enumerate(bins):
        r = sorted(runs[(c, k)])
        best, median = r[0], r[len(r) // 2]
        per_step = best[0] / best[1]
        per_pair = best[0] / best[2] * 1e9 if best[2] else float("nan")
        print(f"| `{config}` | `{b}` | {best[0]:.3f} | {median[0]:.3f} | {per_step * 1e6:.1f} us | {per_pair:.2f} |")
EOF
