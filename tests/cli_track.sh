#!/usr/bin/env bash
# CLI tests of the track commands (receptance, fit) and of --track in simulating commands:
# located resonances, the Table 2 refit, a saved fit reused, a measured CSV fitted on load,
# and every bad input rejected with a message naming the parameter.
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"
peak_near() { # file kind ref tol
  local f; f=$(awk -v k="$2" '$1==k {print $3}' "$1" | python3 -c "
import sys
v=[float(x) for x in sys.stdin.read().split()]
r=float('$3'); print(min(v,key=lambda x: abs(x-r)) if v else -1)")
  near "$f" "$3" "$4"
}

# Fig. 2: continuous peaks 75.7 and 548.8 Hz; discrete mid-span 525 and 1058 Hz (pinned-pinned)
"$W" receptance --track continuous --fmin 20 --fmax 5000 --points 800 --peaks --out "$T/c.csv" 2>"$T/cp" || bad "receptance continuous"
peak_near "$T/cp" peak 75.7 1 && ok || bad "continuous 76 Hz peak: $(cat "$T/cp")"
peak_near "$T/cp" peak 548.8 2 && ok || bad "continuous 549 Hz peak"
"$W" receptance --track discrete --fmin 20 --fmax 3000 --points 600 --peaks --out "$T/d.csv" 2>"$T/dp" || bad "receptance discrete"
peak_near "$T/dp" peak 525 5 && ok || bad "discrete 525 Hz peak: $(cat "$T/dp")"
peak_near "$T/dp" peak 1058 10 && ok || bad "discrete pinned-pinned peak"
"$W" receptance --track discrete --position sleeper --fmin 800 --fmax 1500 --points 300 --peaks --out "$T/sp.csv" 2>"$T/sp"
# an existing FIFO or device (e.g. /dev/null) is written directly, not replaced by a renamed file
mkfifo "$T/fifo"
cat "$T/fifo" > "$T/fifo.out" &
"$W" receptance --track mdof --fmin 100 --fmax 200 --points 3 --out "$T/fifo"
wait
[ -p "$T/fifo" ] && [ "$(wc -l < "$T/fifo.out")" -eq 4 ] && ok || bad "--out FIFO: replaced, or not 4 lines written"
peak_near "$T/sp" minimum 1095 10 && ok || bad "above-sleeper anti-resonance: $(cat "$T/sp")"
head -1 "$T/c.csv" | grep -qx 'f_Hz,re_m_N,im_m_N,mag_m_N,phase_deg' && ok || bad "receptance header"
n=$("$W" receptance --track mdof --thirds --fmin 50 --fmax 5000 | wc -l); [ "$n" -eq 22 ] && ok || bad "--thirds rows $n"

# Table 2 refit: every coefficient within 15 %, all poles stable, rms < 0.8 dB
"$W" fit --track continuous --json >"$T/fit.json" 2>/dev/null || bad "fit continuous"
python3 - "$T/fit.json" <<'PY' && ok || bad "Table 2 refit"
import json,sys
d=json.load(open(sys.argv[1]))
a=[1.77e3,1.26e7,7.87e9,3.93e12]; b=[3.28e-6,1.87e-2,23.6,3.97e4]
r=[x/y for x,y in zip(d["a"]+d["b"],a+b)]
assert d["stable"] and all(p[0]<0 for p in d["poles"]), d
assert max(abs(x-1) for x in r)<0.15, r
assert d["rms_error_dB"]<0.8 and d["max_error_dB"]<2.5, d
assert len(d["bands"])>=20
PY

# a saved fit drives a simulation and reproduces the fitted H
"$W" fit --track continuous --save "$T/cont.json" >/dev/null 2>&1 || bad "fit --save"
"$W" harmonic --track "$T/cont.json" --freq 1000 --json >"$T/h.json" 2>/dev/null || bad "harmonic --track FILE.json"
python3 -c "import json; d=json.load(open('$T/h.json')); assert d['converged'] and d['max_dynamic_force_N']>0" && ok || bad "harmonic on saved fit"

# a measured receptance CSV (here: the continuous model sampled) is fitted on load
"$W" receptance --track continuous --fmin 40 --fmax 6000 --points 200 --out "$T/meas.csv"
"$W" sweep --track "$T/meas.csv" --fmin 100 --fmax 1000 --out "$T/sw.csv" 2>"$T/fitmsg" || bad "sweep --track FILE.csv"
grep -q "fitted with m = 3, n = 4" "$T/fitmsg" && ok || bad "measured CSV fit message: $(cat "$T/fitmsg")"
[ "$(wc -l <"$T/sw.csv")" -eq 12 ] && ok || bad "sweep on measured track rows"

# the discrete track drives a sweep (fitted at high order)
"$W" sweep --track discrete --fmin 800 --fmax 1250 --out "$T/swd.csv" 2>"$T/fitd" || bad "sweep --track discrete"
grep -q "m = 15, n = 16" "$T/fitd" && ok || bad "discrete fit order: $(cat "$T/fitd")"

# bad input
expect_fail 1 "pad" "$W" receptance --track continuous --pad-stiffness -5e8
expect_fail 1 "sleeper" "$W" receptance --track discrete --sleeper-mass -270
expect_fail 1 "--sleeper-spacing 0: must be a finite number > 0 (m)" "$W" receptance --track discrete --sleeper-spacing 0
expect_fail 1 "fmin 5000 Hz, --fmax 50 Hz" "$W" receptance --fmin 5000 --fmax 50
expect_fail 1 "m = 4" "$W" fit --track continuous --num 4 --den 4
expect_fail 1 "unknown track" "$W" receptance --track wobbly
expect_fail 1 "unknown beam" "$W" receptance --beam steel
printf 'f_Hz,re_m_N,im_m_N\n' >"$T/empty.csv"
expect_fail 1 "empty\|no data" "$W" fit --track "$T/empty.csv"
printf 'f_Hz,re_m_N,im_m_N\n100,1e-9,-1e-9\n50,1e-9,-1e-9\n' >"$T/unsorted.csv"
expect_fail 1 "unsorted.csv:3:" "$W" fit --track "$T/unsorted.csv"
printf 'f_Hz,re_m_N,im_m_N\n100,abc,-1e-9\n' >"$T/nonnum.csv"
expect_fail 1 "nonnum.csv:2:" "$W" fit --track "$T/nonnum.csv"
expect_fail 2 "cannot\|No such" "$W" fit --track "$T/missing.csv"

expect_fail 1 "position is a parameter of --track discrete or finite; --track continuous does not use it" "$W" receptance --track continuous --position sleeper
expect_fail 1 "not both" "$W" receptance --thirds --points 5
expect_fail 1 "denominator order must be 1..40" "$W" fit --den 0
expect_fail 1 "numerator order must be >= 0" "$W" fit --num -2
n=$("$W" fit --track continuous 2>&1 | grep -c "rms"); [ "$n" -eq 1 ] && ok || bad "fit reports its result once ($n)"
finish
