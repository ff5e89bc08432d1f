#!/usr/bin/env bash
# Figures of docs/engineering.md ("Engineering results beyond TM 852", issue 9): runs the wrsim
# CLI, writes each figure as data (CSV with unit-bearing headers) + an editable gnuplot script
# <id>.gp, and renders <id>.png and <id>.svg with gnuplot, as `wrsim reproduce` does.
#
#   scripts/engineering_figures.sh [OUT_DIR] [WRSIM]     (default docs/figures, build/wrsim)
#
# eng1r contact-force spectrum (random rail roughness, 1/3 octaves) of a bogie (2 wheels 2.5 m
#       apart, the rail profile delayed between them) against one wheel, Table 1 track,
#       continuous and discrete support; 4 realisations
# eng1  its deterministic core: the harmonic force per unit roughness at wheel 1 (roughness
#       under wheel 1 only), bogie against one wheel
# eng2  sleeper-passing force against speed at 50 kN (no roughness, moving contact, discrete
#       track), its first three harmonics, the three residue splits
# eng3  a wheel radial mode near 1 kHz: the wheel receptance and the contact force (eq. 1 and
#       time domain) against the rigid wheel
# Every command run is printed (prefixed '+') and kept in OUT_DIR/commands.txt.
# ENG_FIGS="eng1r eng2" (environment) makes only those figures (default all).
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

# figure ID TITLE DATA BODY [HEIGHT]: write ID.gp (the head of scripts/noise_figures.py: formats loop,
# terminals, styles; then BODY) and render it in OUT
figure() {
  python3 - "$ROOT/scripts" "$1" "$2" "$3" "${5:-520}" <<'PY' >"$OUT/$1.gp"
import sys
sys.path.insert(0, sys.argv[1])
import noise_figures as n
sys.stdout.write(n.GP_HEAD.format(id=sys.argv[2], title=sys.argv[3], data=sys.argv[4], w=800, h=int(sys.argv[5]))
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
FIGS=" ${ENG_FIGS:-eng1r eng1 eng2 eng3} "
want() { [[ "$FIGS" == *" $1 "* ]]; }
# bands: from a random --json summary on stdin, print one CSV row per 1/3-octave band of
# wheel 1: f_Hz, level_nl_dB_re_1N (seed's realisation), min and max over the realisations,
# level_eq1_dB_re_1N, roughness_level_dB_re_1um
bands() {
  python3 -c '
import json, sys
d = json.load(sys.stdin)
for b in d["bands"]:
    s = b.get("level_nl_dB_re_1N_spread", {"min": b["level_nl_dB_re_1N"], "max": b["level_nl_dB_re_1N"]})
    print("%g,%.4f,%.4f,%.4f,%.4f,%.4f" % (b["f_Hz"], b["level_nl_dB_re_1N"], s["min"], s["max"],
                                        b["level_eq1_dB_re_1N"], b["roughness_level_dB_re_1um"]))'
}
# sleeper: the sleeper-passing frequency and its three harmonic amplitudes of a --json summary
sleeper() {
  python3 -c '
import json, sys
d = json.load(sys.stdin)
h = d["sleeper_passing_harmonics"]
print(",".join(["%.6g" % d["sleeper_passing_Hz"]] + ["%.6g" % x["amplitude_N"] for x in h]))'
}

# ---- eng1r: the contact-force spectrum under random rail roughness, bogie against one wheel ----
# Corrugated rail (TM 852 Fig. 11, RECONSTRUCTED: model.md 5.4) at 100 km/h; the bogie's 2 x 2
# track is fitted with 30 common poles (the default 20 leave 1.4 / 2.0 dB rms), vf for the
# continuous track's SISO fit too (invfreqs is ill-conditioned at 30 poles; the bogie does not
# use it).
if want eng1r; then
  RS="--speed 100km/h --realisations 4"
  for tr in continuous discrete; do
    extra=""; [ $tr = continuous ] && extra="--fit-method vf"
    wr random --track $tr --spectrum corrugated $RS --json 2>/dev/null | bands >"$TMP/r_${tr}_1"
    wr random --track $tr --wheels 2 --axle-spacing 2.5 --rail-spectrum corrugated $RS \
      --fit-den 30 $extra --json 2>/dev/null | bands >"$TMP/r_${tr}_2"
  done
  {
    echo "f_Hz,cont_1wheel_dB,cont_1wheel_min_dB,cont_1wheel_max_dB,cont_1wheel_eq1_dB,cont_bogie_dB,cont_bogie_min_dB,cont_bogie_max_dB,cont_bogie_eq1_dB,disc_1wheel_dB,disc_1wheel_min_dB,disc_1wheel_max_dB,disc_1wheel_eq1_dB,disc_bogie_dB,disc_bogie_min_dB,disc_bogie_max_dB,disc_bogie_eq1_dB,roughness_dB_re_1um"
    paste -d, "$TMP/r_continuous_1" "$TMP/r_continuous_2" "$TMP/r_discrete_1" "$TMP/r_discrete_2" |
      awk -F, '{print $1","$2","$3","$4","$5","$8","$9","$10","$11","$14","$15","$16","$17","$20","$21","$22","$23","$6}'
  } >"$OUT/eng1r.csv"
  figure eng1r "Contact-force spectrum under corrugated rail roughness at 100 km/h: a bogie against one wheel" eng1r.csv "
set multiplot layout 2,1
set logscale x
set xrange [45:5500]
set xlabel 'frequency (Hz)'
set ylabel 'L_F at wheel 1 (dB re 1 N, 1/3 oct)'
set title \"Table 1 track, 600 kg rigid wheels, 25 kN, Hertz; corrugated rail (TM 852 Fig. 11, reconstructed), 100 km/h\\nbogie: 2 wheels 2.5 m apart, the rail profile reaching wheel 2 0.09 s later (seed 1 of 4; min, max in eng1r.csv)\"
set yrange [44:76]
set key left bottom
plot 'eng1r.csv' skip 1 u 1:2 w l lt 1 t 'continuous, one wheel', \\
     '' skip 1 u 1:6 w l lt 2 t 'continuous, bogie', \\
     '' skip 1 u 1:10 w l lt 3 t 'discrete (mid-span), one wheel', \\
     '' skip 1 u 1:14 w l lt 4 t 'discrete (mid-span), bogie'
set ylabel 'bogie - one wheel (dB)'
set title 'bogie - one wheel at wheel 1 (fit rms errors: one wheel 0.57 / 0.46 dB, bogie 0.48 / 0.77 dB)'
set key left top
set yrange [-6:6]
plot 'eng1r.csv' skip 1 u 1:(\$6-\$2) w lp lt 1 pt 7 ps 0.5 t 'continuous', \\
     '' skip 1 u 1:(\$14-\$10) w lp lt 3 pt 7 ps 0.5 t 'discrete (mid-span)', \\
     0 w l lt 6 notitle
unset multiplot" 700
fi

# ---- eng1: a bogie against one wheel, force per unit roughness at wheel 1 (harmonic) ----
if want eng1; then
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
fi

# ---- eng2: the sleeper-passing force against speed at 50 kN (no roughness, moving contact) ----
# The contact rolls from mid-span over the Table 1 discrete track (d = 0.6 m) at V; the force
# varies at V/d only through the supports. Three residue splits (B, the default; C; SQRT):
# their spread is the error of the LTV method (docs/multibody.md "The split choice").
if want eng2; then
  {
    echo "V_m_s,sleeper_passing_Hz,B_h1_N,B_h2_N,B_h3_N,C_h1_N,C_h2_N,C_h3_N,SQRT_h1_N,SQRT_h2_N,SQRT_h3_N"
    for V in 5 7.5 10 12.5 15 17.5 20 22.5 25 27.5 30 32.5 35 37.5 40 42.5 45 47.5 50 52.5 55 57.5 60; do
      row="$V"; fsp=""
      for sp in B C SQRT; do
        v=$(wr harmonic --track discrete --moving --moving-split $sp --speed $V --load 50kN --freq 100 \
              --amplitude 0 --json 2>/dev/null | sleeper)
        fsp=${v%%,*}; row="$row,${v#*,}"
      done
      echo "${row%%,*},$fsp,${row#*,}"
    done
  } >"$OUT/eng2.csv"
  figure eng2 "Sleeper-passing force against speed at 50 kN" eng2.csv "
set xrange [0:62]
set xlabel 'speed V (m/s)'
set ylabel 'force amplitude at h V/d (N)'
set title \"Table 1 discrete track (d = 0.6 m), rigid 600 kg wheel, 50 kN, Hertz, no roughness; thick: split B,\\nthin: splits C, SQRT (the method's error); grey: h V/d = 65 Hz (h = 3, 2, 1) and 230 Hz (h = 3)\"
set key left top
do for [v in '13 19.6 39.2 46'] { set arrow from v+0,graph 0 to v+0,graph 1 nohead lt 6 }
plot 'eng2.csv' skip 1 u 1:3 w lp lt 1 pt 7 ps 0.6 t 'h = 1 (V/d)', \\
     '' skip 1 u 1:4 w lp lt 2 pt 7 ps 0.6 t 'h = 2', \\
     '' skip 1 u 1:5 w lp lt 3 pt 7 ps 0.6 t 'h = 3', \\
     '' skip 1 u 1:6 w l lt 1 lw 1 dt 2 t 'h = 1, split C', \\
     '' skip 1 u 1:9 w l lt 1 lw 1 dt 3 t 'h = 1, split SQRT', \\
     '' skip 1 u 1:7 w l lt 2 lw 1 dt 2 notitle, \\
     '' skip 1 u 1:10 w l lt 2 lw 1 dt 3 notitle"
fi

# ---- eng3: a radial wheel mode at 1 kHz (100 kg modal mass, damping ratio 0.01) ----
if want eng3; then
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
fi
echo "figures in $OUT:$FIGS" >&2
