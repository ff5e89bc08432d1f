#!/usr/bin/env bash
# CLI tests of the core commands: real outputs checked against numbers, every bad input
# rejected with a message naming the parameter and a non-zero exit, no partial files left.
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"
num() { python3 -c "import json,sys; d=json.load(open('$1')); print(float(d$2))"; }

# harmonic, JSON summary at 180 Hz, 25 kN
"$W" harmonic --load 25000 --freq 180 --json >"$T/h.json" || bad "harmonic --json failed"
r=$(python3 - "$T/h.json" <<'PY'
import json,sys
d=json.load(open(sys.argv[1]))
h=d["harmonics"]; assert len(h)==5 and abs(h[1]["f_Hz"]-360)<1e-9
ratio=h[1]["amplitude_N"]/h[0]["amplitude_N"]
ok = 0.02<ratio<0.10 and d["converged"] and d["min_force_N"]>0 and 0<d["deflection_over_roughness"]<1
lin=d["max_force_eq1_N"]; nl=d["max_dynamic_force_N"]
ok = ok and 1.0 < nl/lin < 1.08
print("ok" if ok else "bad %r"%d)
PY
)
[ "$r" = ok ] && ok || bad "harmonic 180 Hz JSON: $r"

# harmonic time history CSV, with unit suffixes
"$W" harmonic --load 25kN --freq 1kHz --periods 3 --out "$T/h.csv" >/dev/null || bad "harmonic --out failed"
head -1 "$T/h.csv" | grep -qx 't_s,roughness_m,wheel_m,rail_m,deflection_m,force_N' && ok || bad "harmonic CSV header"
n=$(($(wc -l <"$T/h.csv")-1)); [ "$n" -eq 384 ] && ok || bad "harmonic CSV rows $n != 3*128"

# sweep: 21 rows, linear TD = eq.(1) within 0.1 %
"$W" sweep --load 25000 --out "$T/s.csv" || bad "sweep failed"
r=$(python3 - "$T/s.csv" <<'PY'
import csv,sys
rows=list(csv.DictReader(open(sys.argv[1])))
assert len(rows)==21, len(rows)
assert abs(float(rows[0]["f_Hz"])-50.1187)<1e-3 and abs(float(rows[-1]["f_Hz"])-5011.87)<1e-2
worst=max(abs(float(r["max_force_lin_N"])/float(r["max_force_eq1_N"])-1) for r in rows)
big=max(rows,key=lambda r: abs(float(r["ratio_nl_lin"])-1))
print("ok" if worst<1e-3 and 150<float(big["f_Hz"])<260 else "bad worst=%g at %s"%(worst,big["f_Hz"]))
PY
)
[ "$r" = ok ] && ok || bad "sweep table: $r"

# contact curves
"$W" contact --out "$T/c.csv" || bad "contact failed"
head -1 "$T/c.csv" | grep -q 'deflection_m,force_hertz_N,force_lin_25000N_N,ratio_nl_lin_25000N,force_lin_50000N_N' && ok || bad "contact header"

# params and case file
printf '[model]\nload = 50kN\nwheel-mass = 500\n' >"$T/case.ini"
"$W" params --case "$T/case.ini" --json >"$T/p.json" || bad "params --case failed"
[ "$(num "$T/p.json" '["load_N"]')" = "50000.0" ] && ok || bad "case file load"
"$W" params --case "$T/case.ini" --load 10000 --json >"$T/p.json"
[ "$(num "$T/p.json" '["load_N"]')" = "10000.0" ] && ok || bad "option overrides case file"

# bad input: clear message, exit 1, no output file left behind
expect_fail 1 "static load W = -5 N" "$W" harmonic --freq 100 --load -5
expect_fail 1 "must be a finite\|NaN" "$W" harmonic --freq 100 --load nan
expect_fail 1 "wheel mass M_w = -600 kg" "$W" harmonic --freq 100 --wheel-mass -600
expect_fail 1 "C_H = -1 N/m^1.5" "$W" harmonic --freq 100 --hertz-constant -1
expect_fail 1 "time step dt = -1e-05 s" "$W" harmonic --freq 100 --dt -1e-5
expect_fail 1 "RK4 is unstable for this model (largest eigenvalue" "$W" harmonic --freq 100 --dt 5e-4 --steps-per-period 8
# params reports RK4's stable step (issue 18), from the system layer's eigenvalues; the
# one-wheel run checks its own (src/sim): 5 % above the reported limit it refuses, 5 % below it
# runs. On the Table 2 track and on a stiff UIC60 track (500 MN/m pads, its fit's fast pole
# held at 20 kHz)
for tr in "" "--track discrete --rail UIC60 --pad-stiffness-per-support 5e8 --load 50kN"; do
  # shellcheck disable=SC2086
  dtm=$("$W" params $tr --json 2>/dev/null | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["rk4_stable"] and d["dt_from"].startswith("the paper"); print(d["rk4_dt_max_s"])')
  if [ -z "$dtm" ]; then bad "params $tr: no rk4_dt_max_s"; continue; fi
  hi=$(python3 -c "print($dtm*1.05)"); lo=$(python3 -c "print($dtm*0.95)")
  # shellcheck disable=SC2086
  expect_fail 1 "RK4 is unstable for this model" "$W" harmonic --freq 20 $tr --dt "$hi" --steps-per-period 8 --t-max 2
  # shellcheck disable=SC2086
  if "$W" harmonic --freq 20 $tr --dt "$lo" --steps-per-period 8 --t-max 2 >/dev/null 2>"$T/lo.err" ||
     ! grep -q "unstable" "$T/lo.err"; then ok
  else bad "params $tr: dt $lo below the reported limit $dtm refused: $(cat "$T/lo.err")"; fi
done
expect_fail 1 "unstable" "$W" harmonic --freq 100 --track-a=-1770,1.26e7,7.87e9,3.93e12
expect_fail 1 "m = 4.*n = 4" "$W" harmonic --freq 100 --track-b 1,3.28e-6,1.87e-2,23.6,3.97e4
expect_fail 1 "unknown option '--bogus'" "$W" sweep --bogus 3
expect_fail 1 "unknown unit 'kHz' (expected N)\|not a unit of N" "$W" sweep --load 25kHz
expect_fail 1 "fmin = 5000 Hz must be below fmax = 50 Hz" "$W" sweep --fmin 5000 --fmax 50
expect_fail 1 "--freq is required" "$W" harmonic
expect_fail 1 "unknown command" "$W" frobnicate
printf 'load = 25000\nbogus-key = 3\n' >"$T/bad.ini"
expect_fail 1 "bad.ini:2: unknown parameter 'bogus-key'" "$W" params --case "$T/bad.ini"
expect_fail 1 "--load abc: 'abc' is not a decimal number (expected N)" "$W" params --load abc
# a failed run leaves no file
"$W" sweep --load -1 --out "$T/none.csv" 2>/dev/null
[ ! -e "$T/none.csv" ] && [ -z "$(ls "$T" | grep tmp)" ] && ok || bad "failed run left a file"
# --help of every command mentions every option it accepts
for c in harmonic sweep contact params; do "$W" $c --help | grep -q -- "--case FILE" && ok || bad "$c --help"; done
"$W" --version | grep -q '^wrsim ' && ok || bad "--version"

# review findings: impossible or ignored inputs are refused, never silently reported
expect_fail 2 "no periodic steady state" "$W" harmonic --freq 180 --amplitude 1e-2 --t-max 0.5
expect_fail 1 "lowest frequency" "$W" harmonic --freq 1e-3
expect_fail 1 "at least 4 periods" "$W" harmonic --freq 180 --t-max 1e-4
expect_fail 1 "must be positive" "$W" harmonic --freq 180 --amp-scale 0
expect_fail 1 "at least 1 period" "$W" harmonic --freq 180 --periods 0 --out "$T/p0.csv"
[ ! -e "$T/p0.csv" ] && ok || bad "--periods 0 wrote a file"
expect_fail 1 "not a decimal number" "$W" params --load 0x10
expect_fail 1 "empty item" "$W" contact --loads 25000,,50000
expect_fail 1 "given twice" "$W" contact --loads 25000,25000
expect_fail 1 "unknown option '--contact'" "$W" sweep --contact linear
expect_fail 2 "cannot open case file" "$W" params --case "$T/missing.ini"
[ "$("$W" sweep --fmin 200 --fmax 200 | wc -l)" -eq 2 ] && ok || bad "single-band sweep"

finish
