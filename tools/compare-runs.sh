#!/usr/bin/env bash
# Run the same `gspm run` commands with two binaries and compare every file they write
# (summary.json without wall_seconds). Usage: tools/compare-runs.sh OLD_BIN NEW_BIN (from the repository root)
set -u
old=$1; new=$2; bad=0
cases=(
  "discontinuous-function --scheme sph"
  "discontinuous-function --scheme cspm --particles 80 --h-ratio 2"
  "shock-tube --scheme gspm --snapshots 0.1,0.2"
  "shock-tube --scheme sph --viscosity-sound-speed book"
  "shock-tube --scheme gspm --gspm-form conservative --reconstruction linear --density summation --particles 800"
  "shock-tube --scheme cspm"
  "shock-tube --scheme sph --viscosity off --density continuity --snapshots 0.01"
  "toro-3 --scheme sph --particles 100"
  "toro-1 --scheme gspm --gspm-form conservative --density summation --viscosity on --neighbors all-pairs"
  "tnt-slab --scheme gspm --particles 200 --snapshots 4e-6,12e-6"
  "tnt-slab --scheme sph --particles 100 --detonation-point 0.05 --burn-cells 3"
  "tnt-slab --scheme gspm --gspm-form conservative --particles 100 --t-end 2e-6"
  "shock-tube --config verification/scenes/shock-tube.toml"
  "tnt-slab --config verification/scenes/tnt-slab.toml --particles 100"
)
for c in "${cases[@]}"; do
  rm -rf /tmp/cmp-old /tmp/cmp-new
  $old run $c --out /tmp/cmp-old --quiet >/dev/null 2>&1; eo=$?
  $new run $c --out /tmp/cmp-new --quiet >/dev/null 2>&1; en=$?
  if [ $eo != $en ]; then echo "DIFF exit $eo vs $en: $c"; bad=1; continue; fi
  for f in $(ls /tmp/cmp-old); do
    if [ "$f" = summary.json ]; then
      diff <(grep -v wall_seconds /tmp/cmp-old/$f) <(grep -v wall_seconds /tmp/cmp-new/$f) >/dev/null || { echo "DIFF $f: $c"; bad=1; }
    else
      cmp -s /tmp/cmp-old/$f /tmp/cmp-new/$f || { echo "DIFF $f: $c"; bad=1; }
    fi
  done
  [ "$(ls /tmp/cmp-old)" = "$(ls /tmp/cmp-new)" ] || { echo "DIFF file list: $c"; bad=1; }
done
[ $bad = 0 ] && echo "all run outputs identical (wall_seconds aside)"
exit $bad
