#!/bin/sh
# targeted runs, one at a time
G=${GSPM:-../../target/release/gspm}
r() { d=$1; shift; [ -f runs/$d/summary.json ] || $G run shock-tube "$@" --out runs/$d --quiet; }
r ac_3200   --variant sph+ac --particles 3200
r ac_6400   --variant sph+ac --particles 6400
r ac_12800  --variant sph+ac --particles 12800
r dt5_12800 --variant sph --particles 12800 --dt 0.00003125
r dt5_6400 --variant sph --particles 6400 --dt 0.0000625
r h0.75_6400 --variant sph --particles 6400 --h 0.000703125
r h1.5_6400 --variant sph --particles 6400 --h 0.00140625
r h2_6400 --variant sph --particles 6400 --h 0.001875
r h2_12800 --variant sph --particles 12800 --h 0.0009375
r visoff_6400 --variant sph --particles 6400 --viscosity off
r snap_6400 --variant sph --particles 6400 --snapshots 0.05,0.1,0.15
r switch_6400 --variant sph+switch --particles 6400
r switch_12800 --variant sph+switch --particles 12800
