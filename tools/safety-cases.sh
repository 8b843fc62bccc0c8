#!/usr/bin/env bash
# usage: tools/safety-cases.sh BIN -- the confinement cases of issue 27 (items 1-2) run with the gspm binary BIN
# in a fresh temporary folder: each prints its exit code and message, and whether a file outside the
# output folder survived. Run it with an old and a new binary to compare them.
B=$(realpath "$1"); T=$(mktemp -d); cd "$T"
show() { echo "  exit $1: $(head -c 300 err | tr '\n' ' ')"; }
craft() { python3 - "$1" "$2" <<'PY'
import json,sys
p,n=sys.argv[1],sys.argv[2]
m=json.load(open(p))
if isinstance(m['files'],list): m['files'].append(n)
else: m['files'][n]={'bytes':9,'sha256':'0'*64}
json.dump(m,open(p,'w'),indent=2)
PY
}
echo "1. run manifest entry ../victim.txt"
$B run discontinuous-function --scheme sph --out o 2>/dev/null; echo precious > victim.txt
craft o/.gspm-run.manifest.json ../victim.txt
$B run discontinuous-function --scheme sph --out o 2>err; show $?; [ -f victim.txt ] && echo "  victim.txt survives" || echo "  victim.txt DELETED"
echo "2. a user's final.csv under an owned name"
rm -rf o; $B run discontinuous-function --scheme sph --out o 2>/dev/null; echo mine > o/final.csv
$B run discontinuous-function --scheme sph --out o 2>err; show $?; [ "$(cat o/final.csv)" = mine ] && echo "  user's final.csv kept" || echo "  user's final.csv OVERWRITTEN"
echo "3. verify --catalog X without --out, in a folder with a default reports/"
mkdir -p cat; cat > cat/ops.toml <<'TOML'
[study]
name = "ops"
kind = "operators"
title = "t"

[parameters]
resolutions = [20, 40]

[[gate]]
metric = "cspm.uniform.linear_fx_linf"
max = 1e-11
reason = "exact for linear fields"
TOML
$B verify --catalog cat 2>err; show $?; ls reports 2>/dev/null | head -3 | sed 's/^/  reports: /'
echo "4. verify manifest entry ../victim.md"
echo precious > victim.md; craft r/.gspm-verify.manifest.json ../victim.md 2>/dev/null || { $B verify --catalog cat --out r 2>/dev/null; craft r/.gspm-verify.manifest.json ../victim.md; }
$B verify --catalog cat --out r 2>err; show $?; [ -f victim.md ] && echo "  victim.md survives" || echo "  victim.md DELETED"
echo "5. study name ../escape"
sed 's/name = "ops"/name = "..\/escape"/' cat/ops.toml > cat2.toml; mkdir -p cat2; mv cat2.toml cat2/ops.toml
$B verify --catalog cat2 --out r2 2>err; show $?; [ -f escape.md ] && echo "  escape.md WRITTEN outside r2" || echo "  nothing outside r2"
rm -rf $T
