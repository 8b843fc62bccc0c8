#!/bin/sh
# dt/2 at N = 6400 and 12800 (default dt = 0.005/k)
G=${GSPM:-../../target/release/gspm}
$G run shock-tube --variant sph --particles 12800 --dt 0.000078125 --out runs/dt2_12800 --quiet
$G run shock-tube --variant sph --particles 6400 --dt 0.00015625 --out runs/dt2_6400 --quiet
