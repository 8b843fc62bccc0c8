#!/bin/sh
# baseline refinement: gspm run shock-tube --variant sph --particles N --out runs/sph_N
G=${GSPM:-../../target/release/gspm}
for N in 400 800 1600 3200 6400 12800 25600; do
  [ -f runs/sph_$N/summary.json ] || $G run shock-tube --variant sph --particles $N --out runs/sph_$N --quiet
done
