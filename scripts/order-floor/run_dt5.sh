#!/bin/sh
# dt/5 and finer-N runs for the model-residual table (residuals.py): the model's limit is dt -> 0 at
# fixed h/dx, so each quantity is compared at the default step and at dt/5 (default dt = 0.005/k).
G=${GSPM:-../../target/release/gspm}
r() { d=$1; shift; [ -f runs/$d/summary.json ] || $G run shock-tube "$@" --out runs/$d --quiet; }
r dt5_25600 --variant sph --particles 25600 --dt 0.000015625
r hf1.125_12800 --variant sph --particles 12800 --h 0.00052734375
r hf1.125dt5_6400 --variant sph --particles 6400 --h 0.0010546875 --dt 0.0000625
r hf1.125dt5_12800 --variant sph --particles 12800 --h 0.00052734375 --dt 0.00003125
