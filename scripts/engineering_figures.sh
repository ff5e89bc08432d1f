#!/usr/bin/env bash
# Figures of docs/engineering.md ("Engineering results beyond TM 852", issue 9): runs the wrsim
# CLI, writes each figure as data (CSV with unit-bearing headers) + an editable gnuplot script
# <id>.gp, and renders <id>.png and <id>.svg with gnuplot, as `wrsim reproduce` does.
#
#   scripts/engineering_figures.sh [OUT_DIR] [WRSIM]     (default docs/figures, build/wrsim)
#
# eng1  contact-force spectrum (random roughness, 1/3 octaves) of a bogie (2 wheels 2.5 m
#       apart) against one wheel, Table 1 track, continuous and discrete support
# eng2  sleeper-passing force against speed at 50 kN (moving wheel, smooth rail)
# eng3  a wheel radial mode near 1 kHz: the wheel receptance and the contact force (eq. 1 and
#       time domain) against the rigid wheel
# Every command run is printed (prefixed '+') and kept in OUT_DIR/commands.txt.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=${1:-$ROOT/docs/figures}
W=${2:-$ROOT/build/wrsim}
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
: >"$OUT/commands.txt"
export WRSIM_GNUPLOT=none
wr() { echo "+ wrsim $*" | sed "s#$TMP#TMP#g; s#$OUT/##g" | tee -a "$OUT/commands.txt" >&2; "$W" "$@"; }

# gp_head ID TITLE DATA [W H]: the common head of a figure script (formats loop, styles)
gp_head() {
  cat <<GP
# $1.gp: $2
# Written by scripts/engineering_figures.sh. Edit freely, then render it in this directory:
#   gnuplot $1.gp      (reads $3, writes $1.png and $1.svg)
W = ${4:-800}; H = ${5:-520}
png_term = strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png"
do for [fmt in "png svg"] {
if (fmt eq "png") {
  eval sprintf("set terminal %s size %d,%d enhanced font 'DejaVu Sans,10'", png_term, W, H)
} else {
  eval sprintf("set terminal svg size %d,%d enhanced font 'DejaVu Sans,10' background rgb 'white'", W, H)
}
set output '$1.'.fmt
reset
set datafile separator ','
set grid lc rgb '#d0d0d0'
set key box opaque samplen 3
set linetype 1 lc rgb '#0b3d91' lw 2 dt 1
set linetype 2 lc rgb '#c0392b' lw 2 dt 1
set linetype 3 lc rgb '#1e8449' lw 2 dt 1
set linetype 4 lc rgb '#7d3c98' lw 2 dt 2
set linetype 5 lc rgb '#b9770e' lw 2 dt 2
set linetype 6 lc rgb '#555555' lw 1 dt 3
GP
}
# figure ID TITLE DATA BODY: write ID.gp (head + BODY) and render it
figure() {
  { gp_head "$1" "$2" "$3"; printf '%s\nunset output\n}\n' "$4"; } >"$OUT/$1.gp"
  (cd "$OUT" && gnuplot "$1.gp")
}
