#!/usr/bin/env bash
# wrsim receptance --transfer X (issue 9): the transfer receptance between two points X m apart,
# and --wheel (the wheel receptance). Limits and identities that the CLI must honour exactly or
# to a stated tolerance; the closed forms (continuous Timoshenko track, rigid and modal wheel)
# are checked by tests/test_receptance_cli.c.
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"
F=30,100,300,1058,3000,8000 # Hz

# relcmp A.csv B.csv TOL: every complex value (columns 2, 3) of A within TOL relative of B's
relcmp() {
  python3 - "$1" "$2" "$3" <<'EOF'
import sys
a = [l.split(',') for l in open(sys.argv[1]).read().split('\n')[1:] if l]
b = [l.split(',') for l in open(sys.argv[2]).read().split('\n')[1:] if l]
tol = float(sys.argv[3])
if len(a) != len(b) or not a: sys.exit(1)
worst = 0.0
for x, y in zip(a, b):
    if x[0] != y[0]: sys.exit(1)
    za, zb = complex(float(x[1]), float(x[2])), complex(float(y[1]), float(y[2]))
    worst = max(worst, abs(za - zb) / abs(zb))
print("%.2e" % worst)
sys.exit(0 if worst <= tol else 1)
EOF
}
rec() { "$W" receptance "$@"; }

# 1. X = 0 is the point receptance, byte for byte, on every grid and for every model
for args in "--track continuous" "--track discrete" "--track discrete --position sleeper" \
            "--track discrete --position 0.1" "--track finite --n-supports 41" \
            "--track finite --n-supports 41 --position 0.25"; do
  for grid in "--freqs $F" "--points 30" "--grid lin --points 12 --fmin 50 --fmax 2000" "--thirds --fmin 50 --fmax 5000"; do
    rec $args $grid >"$T/p.csv" 2>"$T/err" || bad "$args $grid: $(cat "$T/err")"
    rec $args $grid --transfer 0 >"$T/t.csv" 2>"$T/err" || bad "$args $grid --transfer 0: $(cat "$T/err")"
    cmp -s "$T/p.csv" "$T/t.csv" && ok || bad "$args $grid: --transfer 0 differs from the point receptance"
  done
done

# 2. the continuous track depends on |X| only (closed form): X and -X identical
rec --track continuous --freqs $F --transfer 2.5 >"$T/a.csv" && rec --track continuous --freqs $F --transfer -2.5 >"$T/b.csv"
cmp -s "$T/a.csv" "$T/b.csv" && ok || bad "continuous: X = 2.5 and -2.5 differ"
# and it is a transfer receptance: X = 2.5 m differs from the point one
rec --track continuous --freqs $F >"$T/p.csv"; cmp -s "$T/a.csv" "$T/p.csv" && bad "continuous: X = 2.5 equals the point receptance" || ok

# 3. discrete (method B across bays): symmetric about mid-span and above a sleeper; reciprocal;
#    against method A (201 supports, finite). Quadrature tolerance rel_tol 1e-9 (points agree
#    to ~1e-8); method A's truncation at 60 m from the force: 1e-3 allowed, ~1e-5 seen.
for pos in midspan sleeper; do
  rec --track discrete --position $pos --freqs $F --transfer 2.5 >"$T/a.csv"
  rec --track discrete --position $pos --freqs $F --transfer -2.5 >"$T/b.csv"
  r=$(relcmp "$T/a.csv" "$T/b.csv" 1e-6) && ok || bad "discrete --position $pos: X = +-2.5 m not symmetric ($r)"
done
rec --track discrete --position 0.1 --freqs $F --transfer 2.0 >"$T/a.csv"
rec --track discrete --position 2.1 --freqs $F --transfer -2.0 >"$T/b.csv"
r=$(relcmp "$T/a.csv" "$T/b.csv" 1e-6) && ok || bad "discrete: alpha(2.1 <- 0.1) != alpha(0.1 <- 2.1) ($r)"
for X in 0.6 2.5 -1.8; do
  rec --track discrete --position 0.2 --freqs $F --transfer $X >"$T/a.csv"
  rec --track finite --position 0.2 --freqs $F --transfer $X >"$T/b.csv"
  r=$(relcmp "$T/a.csv" "$T/b.csv" 1e-3) && ok || bad "discrete (B) vs finite (A) at X = $X m: rel $r"
done

# 4. decay along the rail, 20 log10 |alpha(2 m)/alpha(12 m)| / 10 m (Wu & Thompson 2001: waves
#    decay only 1-2 dB/m above the pad resonance; on the Table 1 track 0.6-1.2 dB/m at
#    1-3 kHz, against 10-20 dB/m at 300-500 Hz below the cut-on)
decay() { # TRACK F -> dB/m
  rec --track "$1" --freqs "$2" --transfer 2 | tail -1 | cut -d, -f4 >"$T/d2"
  rec --track "$1" --freqs "$2" --transfer 12 | tail -1 | cut -d, -f4 >"$T/d12"
  python3 -c "import math; print(20*math.log10($(cat "$T/d2")/$(cat "$T/d12"))/10)"
}
for tr in continuous discrete; do
  for f in 2000 3000; do
    d=$(decay $tr $f); python3 -c "import sys; sys.exit(0 if 0.4 <= $d <= 2 else 1)" && ok || bad "$tr $f Hz: decay $d dB/m, expected 0.4-2"
  done
  d=$(decay $tr 300); python3 -c "import sys; sys.exit(0 if $d >= 10 else 1)" && ok || bad "$tr 300 Hz: decay $d dB/m, expected >= 10 (below cut-on)"
done

# 5. bad input: point models refuse it, naming --transfer and the track
"$W" fit --track continuous --points 60 --save "$T/fit.json" >/dev/null 2>&1 || bad "fit --save"
printf 'f_Hz,re_m_N,im_m_N\n100,1e-9,0\n200,1e-9,0\n' >"$T/meas.csv"
expect_fail 1 "--transfer 2.5 m: --track mdof is a point model" "$W" receptance --track mdof --transfer 2.5
expect_fail 1 "--track $T/fit.json is a point model (a fitted" "$W" receptance --track "$T/fit.json" --transfer 2.5
expect_fail 1 "--track $T/meas.csv is a point model (a measured" "$W" receptance --track "$T/meas.csv" --transfer 2.5
expect_fail 1 "--transfer inf m: must be finite" "$W" receptance --track continuous --transfer inf
expect_fail 1 "--transfer nan" "$W" receptance --track discrete --transfer nan
expect_fail 1 "--transfer abc" "$W" receptance --track continuous --transfer abc
expect_fail 1 "--transfer" "$W" receptance --track continuous --transfer
# units: 250cm is 2.5 m
rec --track continuous --freqs $F --transfer 250cm >"$T/b.csv" 2>"$T/err"
rec --track continuous --freqs $F --transfer 2.5 >"$T/a.csv"
cmp -s "$T/a.csv" "$T/b.csv" && ok || bad "--transfer 250cm != 2.5: $(cat "$T/err")"
# --wheel takes no track option; the wheel options need --wheel
expect_fail 1 "--track (a track option) is not used" "$W" receptance --wheel --track discrete
expect_fail 1 "--pad-stiffness (a track option) is not used" "$W" receptance --wheel --pad-stiffness 1e8
expect_fail 1 "--transfer (a track transfer receptance) is not used" "$W" receptance --wheel --transfer 1
expect_fail 1 "give --wheel to print" "$W" receptance --wheel-mass 500
expect_fail 1 "wheel mass M_w = -1 kg" "$W" receptance --wheel --wheel-mass -1
finish
