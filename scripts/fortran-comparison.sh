#!/usr/bin/env bash
# The book's Fortran SPH (Liu & Liu 2003) with its own grid search, timed beside gspm on the
# shock tube at N = 400 k particles, and checked to be the same computation.
# The recipe and its reading: docs/fortran-comparison.md.
#
# The Fortran is fetched into a temporary directory and edited there by the sed commands
# below; nothing of it is kept in the repository.
#
# usage: scripts/fortran-comparison.sh [--gspm BIN] [--source URL|DIR] [--particles N]
#                                      [--repeats R] [--threads T|all] [--count-instructions]
#                                      [--work DIR]
#   --gspm BIN             the gspm binary to time (default target/release/gspm)
#   --source URL|DIR       where to clone the Fortran from: the GitHub repository (default) or a
#                          local clone or mirror of it holding the pinned commit
#   --particles N          N = 400 k (default 12800)
#   --repeats R            timed runs of each program (default 3; the median is reported)
#   --threads T|all        RAYON_NUM_THREADS for gspm (default 1, as the Fortran is serial;
#                          `all` leaves it unset)
#   --count-instructions   also count executed instructions (perf stat -e instructions where
#                          the processor's counters are available, else valgrind's cachegrind)
#   --work DIR             working directory (default: a new one from mktemp -d); kept
# Exit codes: 0 done, 1 a step failed, 2 bad arguments.
set -euo pipefail

REPO_URL=https://github.com/QuantumWarlock/LiuBook_SPH3D
PIN=2df441b569e976fadc1140258fabd7508b122c93   # "Corrected two uninitialized variables", 2020
FCFLAGS="-I. -O3 -w"                           # the repository's Makefile flags, unchanged
GSPM=target/release/gspm
SOURCE=$REPO_URL
N=12800
REPEATS=3
THREADS=1
COUNT=no
WORK=

fail() { echo "fortran-comparison: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
    case $1 in
        --gspm) GSPM=${2:?--gspm needs a value}; shift 2 ;;
        --source) SOURCE=${2:?--source needs a value}; shift 2 ;;
        --particles) N=${2:?--particles needs a value}; shift 2 ;;
        --repeats) REPEATS=${2:?--repeats needs a value}; shift 2 ;;
        --threads) THREADS=${2:?--threads needs a value}; shift 2 ;;
        --count-instructions) COUNT=yes; shift ;;
        --work) WORK=${2:?--work needs a value}; shift 2 ;;
        -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) fail "unknown argument '$1' (see --help)" ;;
    esac
done
[[ $N =~ ^[1-9][0-9]*$ ]] && (( N % 400 == 0 )) \
    || fail "--particles $N: must be a positive multiple of 400 (N = 400 k)"
[[ $REPEATS =~ ^[1-9][0-9]*$ ]] || fail "--repeats $REPEATS: must be a positive integer"
[[ $THREADS == all || $THREADS =~ ^[1-9][0-9]*$ ]] \
    || fail "--threads $THREADS: must be a positive integer or 'all'"
[ -x "$GSPM" ] || fail "--gspm $GSPM: not an executable file"
GSPM=$(cd "$(dirname "$GSPM")" && pwd)/$(basename "$GSPM")
for tool in git gfortran make python3 /usr/bin/time; do
    command -v "$tool" >/dev/null || fail "$tool is needed and not found"
done
K=$((N / 400))
# which gspm: the binary's SHA-256 and time, and the commit of the checkout it was built in
GSPM_ID="sha256 $(sha256sum "$GSPM" | cut -c1-16), built $(date -u -r "$GSPM" '+%F %T UTC')"
if top=$(git -C "$(dirname "$GSPM")" rev-parse --show-toplevel 2>/dev/null); then
    dirty=$(git -C "$top" status --porcelain --untracked-files=no | grep -q . && echo ', tree modified' || true)
    GSPM_ID="$GSPM_ID, checkout $top at $(git -C "$top" log -1 --format='%h, %cd' --date=format:'%F %T')$dirty"
fi
if [ -z "$WORK" ]; then WORK=$(mktemp -d /tmp/fortran-comparison.XXXXXX); fi
mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd)
if [ "$THREADS" = all ]; then unset RAYON_NUM_THREADS; else export RAYON_NUM_THREADS=$THREADS; fi
echo "working directory: $WORK"

# ---- 1. fetch: only Makefile and source/ (the repository's movie gif is not needed) --------
SRC=$WORK/LiuBook_SPH3D
rm -rf "$SRC"
git clone --quiet --no-checkout "$SOURCE" "$SRC" \
    || { echo "fortran-comparison: cannot clone $SOURCE (offline? try --source DIR)" >&2; exit 1; }
git -C "$SRC" checkout --quiet "$PIN" -- Makefile source \
    || { echo "fortran-comparison: $SOURCE has no commit $PIN" >&2; exit 1; }

# ---- 2. edit the fetched copy ------------------------------------------------------------
# edit FILE SED-SCRIPT NEW-TEXT: apply the sed script, then insist that NEW-TEXT is there, so
# a pattern that no longer matches stops the script instead of silently doing nothing.
edit() {
    sed -i "$2" "$SRC/source/$1"
    grep -qF -- "$3" "$SRC/source/$1" || { echo "edit of $1 did not apply: $2" >&2; exit 1; }
}
# param.inc: room for N particles; the book's sorting grid linked list (nnps = 2) instead of
# its all-pairs search (nnps = 1); no per-step movie file, no periodic prints or saves; and
# the refinement factor k used below.
edit param.inc 's/maxn    = 12000 /maxn    = '"$N"' /' "maxn    = $N "
edit param.inc 's/parameter(nnps = 1 )/parameter(nnps = 2 )/' 'parameter(nnps = 2 )'
edit param.inc 's/parameter ( movie = .true. )/parameter ( movie = .false. )/' 'movie = .false.'
edit param.inc 's/print_step = 100,/print_step = 1000000000,/' 'print_step = 1000000000,'
edit param.inc 's/save_step = 500,/save_step = 1000000000,/' 'save_step = 1000000000,'
printf '%s\n' '      integer krefine' "      parameter ( krefine = $K )" >> "$SRC/source/param.inc"
# The grid: the book's advice for a 1D problem (comment in link_list.f and init_grid.f),
# maxngx = maxn, maxngy = maxngz = 1, and one particle per cell on average (nppg = 1, the
# book has 3), so init_grid makes ngridx = min(N/nppg + 1, maxngx) = N cells.
for f in link_list.f init_grid.f; do
    edit $f 's/maxngx  = 100 /maxngx  = maxn/' 'maxngx  = maxn'
    edit $f 's/maxngy  = 100 /maxngy  = 1   /' 'maxngy  = 1   '
done
edit init_grid.f 's/parameter( nppg = 3.e0 )/parameter( nppg = 1.e0 )/' 'nppg = 1.e0'
# (The sources have CRLF line ends: EOL keeps the carriage return of a line it anchors at.)
EOL='\(\r\{0,1\}\)$'
# The shock tube at N = 400 k: 320 k + 80 k particles, spacing, mass, h and dt divided by k
# (the book's single-precision literals kept, divided by the integer k), 40 k steps: t = 0.2.
edit input.f "s/ntotal=400$EOL/ntotal=400*krefine\\1/" 'ntotal=400*krefine'
edit input.f "s|space_x=0.6/80\\. *$EOL|space_x=0.6/80./krefine\\1|" 'space_x=0.6/80./krefine'
edit input.f "s|mass(i)=0.75/400\\.$EOL|mass(i)=0.75/400./krefine\\1|" 'mass(i)=0.75/400./krefine'
edit input.f "s|hsml(i)=0.015$EOL|hsml(i)=0.015/krefine\\1|" 'hsml(i)=0.015/krefine'
edit input.f "s/do i=1,320$EOL/do i=1,320*krefine\\1/" 'do i=1,320*krefine'
edit input.f 's/do i=320+1,ntotal/do i=320*krefine+1,ntotal/' 'do i=320*krefine+1,ntotal'
edit input.f 's/space_x\*(i-320)/space_x*(i-320*krefine)/' 'space_x*(i-320*krefine)'
edit sph.f "s|dt = 0.005$EOL|dt = 0.005/krefine\\1|" 'dt = 0.005/krefine'
edit sph.f "s/maxtimestep = 40$EOL/maxtimestep = 40*krefine\\1/" 'maxtimestep = 40*krefine'
# output.f: the final state with 17 significant digits instead of 8 (as data/peers/ has it).
edit output.f 's/e14\.8/e24.17/g' 'e24.17'
git -C "$SRC" diff --stat
git -C "$SRC" diff > "$WORK/fortran-edits.diff"

# ---- 3. build ----------------------------------------------------------------------------
make -C "$SRC" --no-print-directory FC=gfortran FCFLAGS="$FCFLAGS" > "$WORK/build.log"
echo "built $SRC/sph.x with gfortran $FCFLAGS ($(gfortran -dumpfullversion))"

# ---- 4. time both programs, alternately ---------------------------------------------------
seconds() { # wall clock "h:mm:ss" or "m:ss.ss" of /usr/bin/time -v -> seconds
    awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, a, ":"); s = 0;
        for (i = 1; i <= n; i++) s = s * 60 + a[i]; print s}' "$1"
}
cpu() { awk -F': ' '/User time/ {u = $2} /System time/ {s = $2} END {print u + s}' "$1"; }
json() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."): d=d[k]
print(d)' "$1" "$2"; }
ratio() { python3 -c "import sys; a, b = map(float, sys.argv[1:]); print(f'{a / b:.3f}' if b > 0 else 'n/a (too short to time)')" "$1" "$2"; }
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

gspm_args() { # the matching gspm run, writing into $1
    printf '%s\n' "$GSPM" run shock-tube --variant sph+book-c --particles "$N" --out "$1" --quiet
}
F_CPU=(); F_WALL=(); G_CPU=(); G_WALL=(); G_OWN=()
for r in $(seq 1 "$REPEATS"); do
    echo "repeat $r: load $(cut -d' ' -f1-3 /proc/loadavg)"
    (cd "$SRC" && rm -f data/f_*.dat && /usr/bin/time -v -o "$WORK/fortran-$r.time" ./sph.x \
        > "$WORK/fortran-$r.log")
    F_CPU+=("$(cpu "$WORK/fortran-$r.time")"); F_WALL+=("$(seconds "$WORK/fortran-$r.time")")
    rm -rf "$WORK/gspm-$r"; mapfile -t run < <(gspm_args "$WORK/gspm-$r")
    /usr/bin/time -v -o "$WORK/gspm-$r.time" "${run[@]}" > "$WORK/gspm-$r.log" 2>&1
    G_CPU+=("$(cpu "$WORK/gspm-$r.time")"); G_WALL+=("$(seconds "$WORK/gspm-$r.time")")
    G_OWN+=("$(json "$WORK/gspm-$r/summary.json" wall_seconds)")
    echo "  fortran cpu ${F_CPU[-1]} s wall ${F_WALL[-1]} s;" \
         "gspm cpu ${G_CPU[-1]} s wall ${G_WALL[-1]} s (summary.json wall_seconds ${G_OWN[-1]})"
done
echo "load after the repeats: $(cut -d' ' -f1-3 /proc/loadavg)"
FC_MED=$(median "${F_CPU[@]}"); GC_MED=$(median "${G_CPU[@]}")
FW_MED=$(median "${F_WALL[@]}"); GW_MED=$(median "${G_WALL[@]}"); GO_MED=$(median "${G_OWN[@]}")

# ---- 5. instruction counts (independent of the load) --------------------------------------
count() { # count NAME COMMAND...: executed user-space instructions of COMMAND
    local name=$1; shift
    if perf stat -x, -e instructions:u -o "$WORK/$name.perf" "$@" > /dev/null 2>&1 \
        && ! grep -q 'not supported' "$WORK/$name.perf"; then
        awk -F, '/instructions/ {print $1 " (perf stat -e instructions:u)"}' "$WORK/$name.perf"
    elif command -v valgrind > /dev/null; then
        valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null \
            --log-file="$WORK/$name.cachegrind" "$@" > /dev/null 2>&1
        echo "$(awk '/I *refs:/ {gsub(",", "", $4); print $4}' "$WORK/$name.cachegrind")" \
            "(valgrind --tool=cachegrind, I refs; perf stat: instructions not supported here)"
    else
        echo "not counted (no perf counters, no valgrind)"
    fi
}
if [ $COUNT = yes ]; then
    F_INS=$(cd "$SRC" && count fortran ./sph.x)
    mapfile -t run < <(gspm_args "$WORK/gspm-counted")
    G_INS=$(count gspm "${run[@]}")
fi

# ---- 6. the same computation? -------------------------------------------------------------
# The book's files read by gspm's own reader (gspm assess, the columns of
# src/assess/peer.rs's LIU_BOOK_FORTRAN) and measured as gspm run measures its own state.
D=$SRC/data
"$GSPM" assess shock-tube --input "$D/f_xv.dat,$D/f_state.dat,$D/f_other.dat" \
    --columns index=1,x=f_xv.dat:2,v=f_xv.dat:3,m=f_state.dat:2,rho=f_state.dat:3,p=f_state.dat:4,e=f_state.dat:5,h=f_other.dat:3 \
    --t 0.2 --label liu-book-fortran --out "$WORK/assess-fortran" > "$WORK/assess.log" 2>&1
# The book writes x at t = 0.2 but rho summed at the positions one step earlier (output.f
# after time_integration.f's last drift). gspm's final rho is summed at its final positions,
# so a gspm run ending one step earlier has the book's density level.
DT=$(python3 -c "print(0.005 / $K)")
T_RHO=$(python3 -c "print(0.2 - 0.005 / $K)")
mapfile -t run < <(gspm_args "$WORK/gspm-rho-level")
rm -rf "$WORK/gspm-rho-level"; "${run[@]}" --t-end "$T_RHO" > "$WORK/gspm-rho-level.log" 2>&1
python3 - "$D" "$WORK/gspm-1" "$WORK/gspm-rho-level" "$WORK/assess-fortran" > "$WORK/same.txt" <<'EOF'
import csv, json, sys
d, run, rho_level, assessed = sys.argv[1:]
def fortran(name, col):
    return [float(l.split()[col - 1]) for l in open(f"{d}/{name}") if l.strip()]
def gspm(folder, col):
    return [float(r[col]) for r in csv.DictReader(open(f"{folder}/final.csv"))]
def worst(a, b, rel):
    assert len(a) == len(b), (len(a), len(b))
    k = max(range(len(a)), key=lambda i: abs(a[i] - b[i]) / (abs(b[i]) if rel else 1.0))
    return abs(a[k] - b[k]) / (abs(b[k]) if rel else 1.0), k + 1
s_run, s_rho = (json.load(open(f"{f}/summary.json")) for f in (run, rho_level))
s_book = json.load(open(f"{assessed}/summary.json"))
print(f"gspm run to t = {s_run['outcome']['time']} ({s_run['steps']} steps, "
      f"{s_run['outcome']['status']}); to t = {s_rho['outcome']['time']} "
      f"({s_rho['steps']} steps, {s_rho['outcome']['status']})")
dx, ix = worst(fortran("f_xv.dat", 2), gspm(run, "x"), False)
print(f"x at t = 0.2, book against gspm, particle by particle: max |dx| = {dx:.3e} "
      f"(particle {ix}), in h: {dx / s_run['details']['h']:.3e}")
dr, ir = worst(fortran("f_state.dat", 3), gspm(rho_level, "rho"), True)
print(f"rho at the book's level (summed at the positions one step before t = 0.2), book "
      f"against gspm: max |drho|/rho = {dr:.3e} (particle {ir})")
dm, _ = worst(fortran("f_state.dat", 2), gspm(run, "m"), True)
dh, _ = worst(fortran("f_other.dat", 3), gspm(run, "h"), True)
print(f"the book's single-precision constants against gspm's: |dm|/m = {dm:.3e}, "
      f"|dh|/h = {dh:.3e}")
print("measured in the window as gspm run measures (book files read by gspm assess):")
print("  quantity  book L1     gspm L1     book/gspm")
for q in ("rho", "v", "p", "e"):
    b, g = s_book["errors"][q]["l1"], s_run["errors"][q]["l1"]
    print(f"  {q:8s}  {b:.4e}  {g:.4e}  {b / g:.4f}")
EOF

# ---- 7. report ----------------------------------------------------------------------------
{
    echo "N = $N (k = $K, dt = $DT, $((40 * K)) steps to t = 0.2), $REPEATS repeats, medians"
    echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores"
    echo "fortran: $PIN, gfortran $(gfortran -dumpfullversion) $FCFLAGS, nnps = 2, maxngx = maxn = $N, nppg = 1"
    echo "gspm:    $GSPM ($("$GSPM" --version 2>/dev/null || echo version unknown)), RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-unset}"
    echo "         $GSPM_ID"
    echo "fortran CPU (user+sys) s: ${F_CPU[*]} -> median $FC_MED; wall s: ${F_WALL[*]} -> median $FW_MED"
    echo "gspm    CPU (user+sys) s: ${G_CPU[*]} -> median $GC_MED; wall s: ${G_WALL[*]} -> median $GW_MED"
    echo "gspm    summary.json wall_seconds: ${G_OWN[*]} -> median $GO_MED"
    echo "CPU ratio fortran / gspm: $(ratio "$FC_MED" "$GC_MED")"
    echo "wall ratio fortran / gspm: $(ratio "$FW_MED" "$GW_MED")"
    if [ $COUNT = yes ]; then
        echo "fortran instructions: $F_INS"
        echo "gspm    instructions: $G_INS"
    fi
    cat "$WORK/same.txt"
} | tee "$WORK/results.txt"
echo "results: $WORK/results.txt"
