#!/usr/bin/env bash
# Figures of docs/engineering.md ("Engineering results beyond TM 852", issue 9): runs the wrsim
# CLI, writes each figure as data (CSV with unit-bearing headers) + an editable gnuplot script
# <id>.gp, and renders <id>.png and <id>.svg with gnuplot, as `wrsim reproduce` does.
#
#   scripts/engineering_figures.sh [OUT_DIR] [WRSIM]     (default docs/figures, build/wrsim)
#
# eng1  contact-force spectrum (random roughness, 1/3 octaves) of a bogie (2 wheels 2.5 m
#       apart) against one wheel, Table 1 track, continuous and discrete support
# eng2  sleeper-passing force against speed at 50 kN: PENDING (needs --moving in the CLI)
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

# figure ID TITLE DATA BODY: write ID.gp (the head of scripts/noise_figures.py: formats loop,
# terminals, styles; then BODY) and render it in OUT
figure() {
  python3 - "$ROOT/scripts" "$1" "$2" "$3" <<'PY' >"$OUT/$1.gp"
import sys
sys.path.insert(0, sys.argv[1])
import noise_figures as n
sys.stdout.write(n.GP_HEAD.format(id=sys.argv[2], title=sys.argv[3], data=sys.argv[4], w=800, h=520)
                 .replace("scripts/noise_figures.py", "scripts/engineering_figures.sh"))
PY
  printf '%s\nunset output\n}\n' "$4" >>"$OUT/$1.gp"
  (cd "$OUT" && gnuplot "$1.gp")
}
# js KEY1 KEY2 ...: from a --json summary on stdin, print wheel 1's KEYs comma-separated
# (harmonics_1 = the time-domain amplitude at the roughness frequency)
js() {
  python3 -c '
import json, sys
d = json.load(sys.stdin)
d = d[0] if isinstance(d, list) else d
w = d["wheels"][0] if "wheels" in d else d
out = []
for k in sys.argv[1:]:
    out.append(w["harmonics"][0]["amplitude_N"] if k == "harmonics_1" else w[k])
print(",".join("%.6g" % v for v in out))' "$@"
}
THIRDS="50 63 80 100 125 160 200 250 315 400 500 630 800 1000 1250 1600 2000 2500 3150 4000 5000"
R=1um # linear regime: the force per unit roughness

# ---- eng1: a bogie against one wheel, force per unit roughness at wheel 1 (harmonic) ----
{
  echo "f_Hz,cont_1wheel_N_per_um,cont_bogie_N_per_um,disc_1wheel_N_per_um,disc_bogie_N_per_um,cont_1wheel_eq1_N_per_um,cont_bogie_eq1_N_per_um,disc_1wheel_eq1_N_per_um,disc_bogie_eq1_N_per_um"
  for f in $THIRDS; do
    row="$f"; eq=""
    for tr in continuous discrete; do
      for bg in "" "--wheels 2 --axle-spacing 2.5 --excite 1"; do
        v=$(wr harmonic --track $tr $bg --freq $f --amplitude $R --json 2>/dev/null | js harmonics_1 max_force_eq1_N)
        row="$row,${v%%,*}"; eq="$eq,${v##*,}"
      done
    done
    echo "$row$eq"
  done
} >"$OUT/eng1.csv"
figure eng1 "Contact force per unit roughness at wheel 1: a bogie (2 wheels, 2.5 m) against one wheel" eng1.csv "
set logscale x
set xrange [45:5500]
set xlabel 'frequency (Hz)'
set ylabel '|F_1| / R (dB re 1 N/um)'
set title \"Table 1 track, 600 kg rigid wheels at 25 kN, Hertz contact, roughness 1 um under wheel 1 only\\nlines: time domain (fitted tracks); points: eq. (1) of the same fitted system\"
set key left top
plot 'eng1.csv' skip 1 u 1:(20*log10(\$2)) w l lt 1 t 'continuous, one wheel', \\
     '' skip 1 u 1:(20*log10(\$3)) w l lt 2 t 'continuous, bogie', \\
     '' skip 1 u 1:(20*log10(\$4)) w l lt 3 t 'discrete (mid-span), one wheel', \\
     '' skip 1 u 1:(20*log10(\$5)) w l lt 4 t 'discrete (mid-span), bogie', \\
     '' skip 1 u 1:(20*log10(\$6)) w p lt 1 pt 7 ps 0.5 notitle, \\
     '' skip 1 u 1:(20*log10(\$7)) w p lt 2 pt 7 ps 0.5 notitle, \\
     '' skip 1 u 1:(20*log10(\$8)) w p lt 3 pt 7 ps 0.5 notitle, \\
     '' skip 1 u 1:(20*log10(\$9)) w p lt 4 pt 7 ps 0.5 notitle"

# ---- eng3: a radial wheel mode at 1 kHz (100 kg modal mass, damping ratio 0.01) ----
printf 'f_Hz,modal_mass_kg,damping_ratio\n1000,100,0.01\n' >"$OUT/eng3_modes.csv"
wr receptance --wheel --fmin 100 --fmax 5000 --points 300 --out "$OUT/eng3_rigid_receptance.csv"
wr receptance --wheel --wheel-modes "$OUT/eng3_modes.csv" --fmin 100 --fmax 5000 --points 300 --out "$OUT/eng3_modal_receptance.csv"
wr receptance --track continuous --fmin 100 --fmax 5000 --points 300 --out "$OUT/eng3_track_receptance.csv"
{
  echo "f_Hz,rigid_N_per_um,modal_N_per_um,rigid_eq1_N_per_um,modal_eq1_N_per_um"
  for i in $(seq 0 40); do
    f=$(python3 -c "print('%.2f' % (500 * 4 ** ($i / 40)))")
    a=$(wr harmonic --track continuous --freq $f --amplitude $R --json 2>/dev/null | js harmonics_1 max_force_eq1_N)
    b=$(wr harmonic --track continuous --wheel-modes "$OUT/eng3_modes.csv" --freq $f --amplitude $R --json 2>/dev/null | js harmonics_1 max_force_eq1_N)
    echo "$f,${a%%,*},${b%%,*},${a##*,},${b##*,}"
  done
} >"$OUT/eng3.csv"
figure eng3 "A radial wheel mode at 1 kHz: wheel receptance and contact force" "eng3.csv, eng3_*_receptance.csv" "
set multiplot layout 2,1
set logscale x
set xrange [100:5000]
set xlabel 'frequency (Hz)'
set ylabel '|alpha| (dB re 1 m/N)'
set title 'receptances: rigid wheel (600 kg), the wheel with a 1 kHz mode (m_n = 100 kg, zeta = 0.01), continuous track'
set key right top
plot 'eng3_rigid_receptance.csv' skip 1 u 1:(20*log10(\$4)) w l lt 1 t 'rigid wheel', \\
     'eng3_modal_receptance.csv' skip 1 u 1:(20*log10(\$4)) w l lt 2 t 'wheel with mode', \\
     'eng3_track_receptance.csv' skip 1 u 1:(20*log10(\$4)) w l lt 3 t 'rail (continuous)'
set xrange [500:2000]
set ylabel '|F| / R (dB re 1 N/um)'
set title 'contact force per unit roughness (25 kN, Hertz): lines time domain, points eq. (1)'
plot 'eng3.csv' skip 1 u 1:(20*log10(\$2)) w l lt 1 t 'rigid wheel', \\
     '' skip 1 u 1:(20*log10(\$3)) w l lt 2 t 'wheel with 1 kHz mode', \\
     '' skip 1 u 1:(20*log10(\$4)) w p lt 1 pt 7 ps 0.5 notitle, \\
     '' skip 1 u 1:(20*log10(\$5)) w p lt 2 pt 7 ps 0.5 notitle
unset multiplot"
echo "figures in $OUT: eng1 eng3 (eng2, the sleeper-passing force, waits for --moving in the CLI)" >&2
