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
# 6. --effective: the rail receptance at wheel 1 with the other wheels present, unexcited
#    (wr_system_effective_receptance). One wheel: the point receptance byte for byte.
for args in "--track continuous" "--track discrete" "--track discrete --position sleeper"; do
  rec $args --freqs $F >"$T/p.csv"
  rec $args --freqs $F --wheels 1 --effective >"$T/e.csv" 2>"$T/err" || bad "$args --effective: $(cat "$T/err")"
  cmp -s "$T/p.csv" "$T/e.csv" && ok || bad "$args: --wheels 1 --effective differs from the point receptance"
done
# Two wheels against the closed form from the CLI's own outputs: alpha_11 - alpha_12^2 /
# (alpha_22 + alpha_W + 1/K), K = 1.5 C_H^(2/3) W^(1/3) (Hertz at 25 kN); wheel 1 at mid-span
# (0.3 m), wheel 2 at 2.8 m (0.4 m into its bay): alpha_22 = point receptance at --position 0.4.
rec --track discrete --freqs $F --wheels 2 --axle-spacing 2.5 --effective >"$T/e.csv"
rec --track discrete --freqs $F >"$T/a11.csv"; rec --track discrete --freqs $F --position 0.4 >"$T/a22.csv"
rec --track discrete --freqs $F --transfer 2.5 >"$T/a12.csv"; rec --wheel --freqs $F >"$T/aw.csv"
python3 - "$T" <<'EOF2' && ok || bad "--effective two wheels: against alpha_11 - alpha_12^2/(alpha_22 + alpha_W + 1/K)"
import sys
T = sys.argv[1]
rd = lambda n: [complex(float(l.split(',')[1]), float(l.split(',')[2])) for l in open(T + '/' + n).read().split('\n')[1:] if l]
e, a11, a22, a12, aw = (rd(n) for n in ('e.csv', 'a11.csv', 'a22.csv', 'a12.csv', 'aw.csv'))
K = 1.5 * 9.37e10 ** (2 / 3) * 25e3 ** (1 / 3)
worst = max(abs(x - (p - q * q / (r + w + 1 / K))) / abs(x) for x, p, q, r, w in zip(e, a11, a12, a22, aw))
print("effective receptance against the closed form: %.2e" % worst)
sys.exit(0 if worst < 1e-6 else 1)
EOF2
# The pinned-pinned peak at wheel 1 (mid-span, Table 1 discrete track; 1058 Hz) drops when a
# second wheel stands 1.8-2.5 m away (Wu & Thompson, JSV 239 (2001)). Peak of |alpha| over
# 800-1300 Hz (201 log points): one wheel 4.489e-9 m/N (1058 Hz); measured with a second
# wheel at 1.8 / 2.2 / 2.5 m: -6.0 / -3.9 / -5.9 dB (the peak splits into two lower ones,
# 907 and 1144 Hz at 1.8 m). Required: at least 3 dB lower.
peak() { python3 -c "import sys; print(max(float(l.split(',')[3]) for l in open(sys.argv[1]).read().split('\n')[1:] if l))" "$1"; }
G="--track discrete --fmin 800 --fmax 1300 --points 201"
rec $G >"$T/p.csv"; p1=$(peak "$T/p.csv")
for L in 1.8 2.2 2.5; do
  rec $G --wheels 2 --axle-spacing $L --effective >"$T/e.csv" 2>"$T/err" || bad "--effective $L: $(cat "$T/err")"
  p2=$(peak "$T/e.csv")
  python3 -c "import math,sys; d=20*math.log10($p1/$p2); print('second wheel at $L m: pinned-pinned peak %.3e -> %.3e m/N (%.1f dB lower)' % ($p1, $p2, d)); sys.exit(0 if d >= 3 else 1)" && ok || bad "second wheel at $L m: pinned-pinned peak not 3 dB lower"
done
# and a wheel 100 m away changes it by < 1 % below 1 kHz (the waves have decayed)
rec --track discrete --freqs 30,100,300,600 >"$T/p.csv"
rec --track discrete --freqs 30,100,300,600 --wheels 2 --axle-spacing 100 --effective >"$T/e.csv"
r=$(relcmp "$T/e.csv" "$T/p.csv" 1e-2) && ok || bad "--effective, wheel 2 100 m away: $r from the point receptance"
# bad input
expect_fail 1 "--effective: --track mdof is a point model" "$W" receptance --track mdof --wheels 2 --axle-spacing 2.5 --effective
expect_fail 1 "give --wheel (the wheel's receptance) or --effective" "$W" receptance --wheel --effective
expect_fail 1 "give --transfer X or --effective, not both" "$W" receptance --track discrete --effective --transfer 1
expect_fail 1 "--wheels places the wheels of --effective" "$W" receptance --track discrete --wheels 2 --axle-spacing 2.5
expect_fail 1 "--load sets the contact stiffness" "$W" receptance --track discrete --load 50kN
expect_fail 1 "--wheels 2: give --axle-spacing L or --wheel-positions" "$W" receptance --track discrete --wheels 2 --effective
expect_fail 1 "--load -1 N: must be positive" "$W" receptance --track discrete --effective --load -1
expect_fail 1 "--hertz-constant 0 N/m^1.5: must be positive" "$W" receptance --track discrete --effective --hertz-constant 0
finish
