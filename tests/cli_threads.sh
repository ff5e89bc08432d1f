#!/usr/bin/env bash
# The same bytes on any thread count (issue 20, section 3): harmonic (a fitted discrete track
# and a 2 x 2 fit, both LAPACK least squares), random, study and a ring run (its Bloch
# eigenproblems, LAPACK zggev) give identical output files with 1 and with 2 threads of
# OpenMP and of OpenBLAS (the command makes its BLAS single-threaded: wr_blas_serial).
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"

F="--df 10 --fs 40960"
run() { # run TAG THREADS: every case with THREADS OpenMP and OpenBLAS threads, into $T/TAG
  local d="$T/$1"; mkdir -p "$d"
  export OMP_NUM_THREADS=$2 OPENBLAS_NUM_THREADS=$2
  "$W" harmonic --freq 250 --track discrete --json >"$d/h1.json" 2>/dev/null || bad "harmonic ($2 threads)"
  "$W" harmonic --freq 250 --track discrete --wheels 2 --axle-spacing 2.5 --excite 1 --json >"$d/h2.json" 2>/dev/null ||
    bad "harmonic, 2 wheels ($2 threads)"
  "$W" random --spectrum corrugated --track discrete --seed 5 $F --json >"$d/r.json" 2>/dev/null || bad "random ($2 threads)"
  "$W" study --spectra corrugated --loads 25kN,50kN --seed 5 $F --out "$d/st" >/dev/null 2>&1 || bad "study ($2 threads)"
  "$W" harmonic --freq 100 --amplitude 0 --track discrete --wheels 2 --axle-spacing 2.5 --moving --speed 20 \
    --load 50kN --json >"$d/ring.json" 2>/dev/null || bad "ring ($2 threads)"
  unset OMP_NUM_THREADS OPENBLAS_NUM_THREADS
}
run one 1
run two 2
for f in h1.json h2.json r.json ring.json; do
  cmp -s "$T/one/$f" "$T/two/$f" && ok || bad "$f differs between 1 and 2 threads"
done
n=0
for f in "$T/one/st"/*; do
  n=$((n + 1))
  cmp -s "$f" "$T/two/st/$(basename "$f")" && ok || bad "study $(basename "$f") differs between 1 and 2 threads"
done
[ "$n" -gt 0 ] && ok || bad "study wrote nothing"
finish
