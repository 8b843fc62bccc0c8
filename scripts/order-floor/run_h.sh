#!/bin/sh
# h/dx sweep: h = f * 0.015/k at N = 400 k, i.e. h/m = 8 f
G=${GSPM:-../../target/release/gspm}
for f in 0.875 1.125 1.25 1.5; do
 for N in 3200 6400; do
  k=$((N/400)); h=$(python3 -c "print($f*0.015/$k)")
  [ -f runs/hf${f}_$N/summary.json ] || $G run shock-tube --variant sph --particles $N --h $h --out runs/hf${f}_$N --quiet
 done
done
