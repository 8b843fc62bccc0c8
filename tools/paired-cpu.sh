#!/usr/bin/env bash
# Paired user-CPU rounds of one gspm command under two binaries, on one thread.
#
# usage: tools/paired-cpu.sh ROUNDS BASE_BIN NEW_BIN -- GSPM_ARGS...
#   e.g. tools/paired-cpu.sh 9 old/gspm target/release/gspm -- run tnt-slab --scheme gspm
#
# Each round runs the command once with each binary, the first of the pair alternating, and
# takes the user CPU of each (`/usr/bin/time -f %U`, RAYON_NUM_THREADS=1, --out a temporary
# folder, --quiet). Printed: each round's two times, then the median of the per-round ratios
# new / base and their range (for 9 rounds the range brackets the median with 99.6 %).
# The whole process is timed, set-up and measurement included, where tools/compare-speed.sh
# reads the time loop's own wall time. Exit codes: 0 done, 1 a run failed, 2 bad arguments.
set -euo pipefail
if [ $# -lt 5 ] || ! [[ $1 =~ ^[0-9]+$ ]] || [ "$4" != "--" ]; then
    sed -n '2,12p' "$0" >&2
    exit 2
fi
rounds=$1; base=$2; new=$3; shift 4
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
ratios=()
for r in $(seq 1 "$rounds"); do
    if [ $((r % 2)) = 1 ]; then order="base new"; else order="new base"; fi
    for which in $order; do
        bin=$base; [ "$which" = new ] && bin=$new
        RAYON_NUM_THREADS=1 /usr/bin/time -o "$work/t" -f "%U" "$bin" "$@" --out "$work/$which" --quiet >/dev/null 2>&1 \
            || { echo "run failed: $bin $*" >&2; exit 1; }
        declare "t_$which=$(tail -1 "$work/t")"
    done
    ratios+=("$(python3 -c "print($t_new / $t_base)")")
    echo "round $r base $t_base s new $t_new s"
done
python3 -c '
import statistics, sys
r = sorted(map(float, sys.argv[1:]))
print("new / base: median %.3f, range [%.3f, %.3f]" % (statistics.median(r), r[0], r[-1]))' "${ratios[@]}"
