#!/usr/bin/env bash
# Every track option has an effect or is refused (issue 8), table-driven, then each new
# option's physics checked against a number: analytic limits, identities between two ways
# of stating the same track, and a second method.
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"
F=1,50,300,1058,3000 # Hz: quasi-static, both resonances, pinned-pinned, high

# rec TRACK ARGS...: receptance at $F on stdout (exit code kept)
rec() { local tr="$1"; shift; "$W" receptance --track "$tr" --freqs "$F" "$@"; }

# ---- the table: option (with a non-default value) x --track -> changes | refused:PATTERN ----
for tr in continuous discrete finite mdof; do rec "$tr" >"$T/base_$tr.csv" 2>/dev/null || bad "base $tr"; done
row() { # TRACK EXPECT OPTION...
  local tr="$1" want="$2"; shift 2
  rec "$tr" "$@" >"$T/row.csv" 2>"$T/row.err"; local rc=$?
  case "$want" in
    changes)
      if [ $rc -ne 0 ]; then bad "--track $tr $*: exit $rc: $(cat "$T/row.err")"
      elif cmp -s "$T/row.csv" "$T/base_$tr.csv"; then bad "--track $tr $*: output unchanged"
      else ok; fi ;;
    refused:*)
      local pat="${want#refused:}"
      if [ $rc -ne 1 ]; then bad "--track $tr $*: exit $rc, expected 1 (refused)"
      elif ! grep -q -- "$pat" "$T/row.err"; then bad "--track $tr $*: stderr lacks '$pat': $(cat "$T/row.err")"
      else ok; fi ;;
  esac
}
RAIL_OPTS=("--rail UIC60" "--rail 60E1" "--rail UIC54" "--rail 54E1" "--beam euler" "--rail-E 2.0e11"
  "--rail-G 0.7e11" "--rail-density 7800" "--rail-area 7e-3" "--rail-I 3e-5"
  "--rail-shear-coefficient 0.34" "--rail-mass 65" "--rail-loss-factor 0.05" "--rail-damping 1e4")
FDN_OPTS=("--supports 1" "--pad-stiffness 4e8" "--pad-loss-factor 0.3" "--pad-damping 1e4"
  "--sleeper-mass 300" "--ballast-stiffness 1e8" "--ballast-loss-factor 0.5" "--ballast-damping 1e4"
  "--support-damping causal")
SUP_OPTS=("--pad-stiffness-per-support 2e8" "--pad-damping-per-support 6e3"
  "--sleeper-mass-per-support 150" "--ballast-stiffness-per-support 6e7"
  "--ballast-damping-per-support 6e3" "--sleeper-spacing 0.65" "--position sleeper" "--position 0.1")
for o in "${RAIL_OPTS[@]}" "${FDN_OPTS[@]}"; do
  for tr in continuous discrete; do row $tr changes $o; done
  row mdof "refused:--track mdof does not use it" $o
done
for o in "${FDN_OPTS[@]}" "--rail 60E1" "--rail-mass 65" "--beam euler"; do row finite changes $o; done # the rail shares the discrete path
for o in "${SUP_OPTS[@]}"; do
  row discrete changes $o; row finite changes $o
  row continuous "refused:parameter of --track discrete or finite; --track continuous does not use it" $o
  row mdof "refused:--track mdof does not use it" $o
done
row finite changes --n-supports 51
for tr in continuous discrete mdof; do row $tr "refused:--n-supports is a parameter of --track finite" --n-supports 51; done
row mdof changes --track-a 1800,1.26e7,7.87e9,3.93e12 --track-b 3.28e-6,1.87e-2,23.6,3.97e4
for tr in continuous discrete finite; do
  row $tr "refused:--track-a is a parameter of --track mdof" --track-a 1800,1.26e7,7.87e9,3.93e12 --track-b 3.28e-6,1.87e-2,23.6,3.97e4
done
# contradictions and options that another option makes meaningless
for pair in "pad-stiffness 4e8:pad-stiffness-per-support 2.4e8" "pad-damping 1e4:pad-damping-per-support 6e3" \
            "sleeper-mass 270:sleeper-mass-per-support 162" "ballast-stiffness 1e8:ballast-stiffness-per-support 6e7" \
            "ballast-damping 1e4:ballast-damping-per-support 6e3"; do
  row discrete "refused:the same quantity given twice" --${pair%%:*} --${pair##*:}
done
for o in "--sleeper-mass 300" "--ballast-stiffness 1e8" "--ballast-loss-factor 0.5" "--ballast-damping 1e4" "--sleeper-mass-per-support 150"; do
  row discrete "refused:--supports 1 (pad on a rigid base) has no sleeper or ballast" --supports 1 $o
done
row continuous "refused:hysteretic or causal" --support-damping viscous
row discrete "refused:eta_ballast = 3" --support-damping causal --ballast-loss-factor 3
row continuous "refused:--rail-G is a parameter of --beam timoshenko" --beam euler --rail-G 0.7e11
row continuous "refused:--rail-shear-coefficient is a parameter of --beam timoshenko" --beam euler --rail-shear-coefficient 0.3
expect_fail 1 "--freqs gives the frequencies: --points" "$W" receptance --freqs 100,200 --points 5
expect_fail 1 "--freqs gives the frequencies: --fmin" "$W" receptance --freqs 100,200 --fmin 5
expect_fail 1 "--freqs gives the frequencies: --thirds" "$W" receptance --freqs 100,200 --thirds
expect_fail 1 "not both" "$W" receptance --thirds --grid lin
expect_fail 1 "not both" "$W" receptance --thirds --points 400
expect_fail 1 "unknown (log or lin)" "$W" receptance --grid cubic
expect_fail 1 "strictly increasing" "$W" receptance --freqs 200,100
expect_fail 1 "item 2" "$W" receptance --freqs 100,abc
expect_fail 1 "item 1 = 0 Hz" "$W" receptance --freqs 0
printf 'x,y\n1,2\n' >"$T/nocol.csv"
expect_fail 1 "nocol.csv:1: the header has no column f_Hz" "$W" receptance --freqs "$T/nocol.csv"
printf 'f_Hz\n100\nabc\n' >"$T/badrow.csv"
expect_fail 1 "badrow.csv:3:" "$W" receptance --freqs "$T/badrow.csv"
expect_fail 2 "cannot open" "$W" receptance --freqs "$T/missing.csv"
expect_fail 1 "NUL byte" "$W" receptance --freqs /dev/zero
yes "" | head -c 12000000 >"$T/blank.csv"; sed -i "1i f_Hz" "$T/blank.csv"
expect_fail 1 "more than 10000000 lines" "$W" receptance --freqs "$T/blank.csv"
expect_fail 2 "cannot read" "$W" receptance --freqs "$T/"
expect_fail 1 "--n-supports 2002: must be 1..2001" "$W" receptance --track finite --n-supports 2002
expect_fail 1 "--n-supports 0: must be 1..2001" "$W" receptance --track finite --n-supports 0
# each value is checked where it is given, naming the option (command line and case file)
expect_fail 1 "--rail-mass -5: must be a finite number > 0 (kg/m)" "$W" receptance --rail-mass -5
expect_fail 1 "--rail-E 0: must be a finite number > 0" "$W" receptance --rail-E 0
expect_fail 1 "--rail-loss-factor -0.1: must be a finite number >= 0" "$W" receptance --rail-loss-factor -0.1
expect_fail 1 "--pad-stiffness-per-support inf: must be a finite number > 0 (N/m)" "$W" receptance --track discrete --pad-stiffness-per-support inf
expect_fail 1 "--supports 3: must be 1..2" "$W" receptance --supports 3
expect_fail 1 "--fit-den 41: must be 1..40" "$W" params --track continuous --fit-den 41
expect_fail 1 "--fit-num -3: must be 0..39" "$W" params --track continuous --fit-num -3
expect_fail 1 "x --sleeper-spacing 1e+300 m" "$W" receptance --track discrete --sleeper-spacing 1e300
printf 'ballast-damping = -1\n' >"$T/neg.ini"
expect_fail 1 "ballast-damping = -1: must be a finite number >= 0" "$W" receptance --case "$T/neg.ini"

# simulating commands: the defect as reported, fit options, and what JSON records
expect_fail 1 "--rail is a parameter of --track continuous, discrete or finite; --track mdof does not use it" \
  "$W" harmonic --freq 180 --rail UIC60 --pad-stiffness 1.67e8 --json
expect_fail 1 "--pad-stiffness is a parameter" "$W" harmonic --freq 180 --pad-stiffness 1.67e8
expect_fail 1 "--fit-den is a parameter of --track continuous, discrete, finite or FILE.csv; --track mdof" "$W" params --fit-den 6
"$W" receptance --track continuous --fmin 40 --fmax 6000 --points 100 --out "$T/meas.csv"
expect_fail 1 "--fit-points is a parameter" "$W" params --track "$T/meas.csv" --fit-points 100
expect_fail 1 "--pad-stiffness is a parameter" "$W" params --track "$T/meas.csv" --pad-stiffness 4e8
expect_fail 1 "--track-b is a parameter of --track mdof; --track continuous" "$W" params --track continuous --track-b 1,2
b41=$(python3 -c "print(','.join(['1e-9']*41))"); b64=$(python3 -c "print(','.join(['1e-9']*64))")
expect_fail 1 "--track-b: 41 coefficients, at most 40" "$W" params --track-b "$b41"
expect_fail 1 "--track-b: 64 coefficients, at most 40" "$W" params --track-b "$b64"
expect_fail 1 "at most 40 each" "$W" receptance --track mdof --track-a 1,2 --track-b "$b41"
expect_fail 1 "static receptance H(0)" "$W" params --track-b 3.28e-6,1.87e-2,23.6,-3.97e4 # leaked its state space (LeakSanitizer)
"$W" params --track continuous --json >"$T/p0.json" 2>/dev/null || bad "params continuous"
for o in "--fit-method vf" "--fit-num 2" "--fit-den 5" "--fit-fmin 40" "--fit-fmax 4000" "--fit-points 200"; do
  "$W" params --track continuous $o --json >"$T/p1.json" 2>/dev/null || { bad "params $o"; continue; }
  python3 - "$T/p0.json" "$T/p1.json" <<'PY' && ok || bad "params $o: track_a unchanged"
import json,sys
a,b=(json.load(open(p)) for p in sys.argv[1:3])
assert a["track_a"]!=b["track_a"] and a["track_model"]["fit"]!=b["track_model"]["fit"]
PY
done
"$W" params --track discrete --rail 60E1 --pad-stiffness-per-support 2.4e8 --rail-damping 50 --json >"$T/pd.json" 2>/dev/null || bad "params discrete"
python3 - "$T/pd.json" <<'PY' && ok || bad "params JSON does not record the track used"
import json,sys
t=json.load(open(sys.argv[1]))["track_model"]
assert t["kind"]=="discrete" and t["rail"]["section"]=="60E1" and t["rail"]["area_m2"]==76.70e-4, t
assert t["rail"]["I_m4"]==3038.3e-8 and t["rail"]["damping_N_s_m2"]==50, t
s=t["support"]; assert s["pad_stiffness_N_m"]==2.4e8 and abs(s["sleeper_mass_kg"]-162)<1e-9, s
assert t["sleeper_spacing_m"]==0.6 and t["force_position_m"]==0.3, t
assert t["fit"]["method"]=="vf" and t["fit"]["n"]==16 and len(t["a"])==16, t
PY
"$W" params --track discrete --rail UIC60 --rail-mass 65 >"$T/pt.txt" 2>/dev/null
grep -q "rail section            UIC60 with --rail-\* values" "$T/pt.txt" && grep -q "mass 65 kg/m (given)" "$T/pt.txt" && ok || bad "params text: $(cat "$T/pt.txt")"
"$W" harmonic --freq 180 --track continuous --pad-stiffness 1.67e8 --json >"$T/h1.json" 2>/dev/null || bad "harmonic continuous soft pads"
"$W" harmonic --freq 180 --track continuous --json >"$T/h0.json" 2>/dev/null || bad "harmonic continuous"
python3 - "$T/h0.json" "$T/h1.json" <<'PY' && ok || bad "harmonic: soft pads not honoured or not recorded"
import json,sys
a,b=(json.load(open(p)) for p in sys.argv[1:3])
assert b["track_model"]["foundation_per_metre"]["pad_stiffness_N_m2"]==1.67e8
assert abs(b["max_dynamic_force_N"]/a["max_dynamic_force_N"]-1)>0.01, (a["max_dynamic_force_N"],b["max_dynamic_force_N"])
PY

expect_fail 1 "--method cubic: unknown" "$W" fit --track continuous --method cubic
expect_fail 1 "--fit-method cubic: unknown fit method" "$W" params --track continuous --fit-method cubic
# a case file means what the same options mean on the command line
printf 'rail = UIC60\npad-stiffness-per-support = 2.4e8\nposition = sleeper\nrail-mass = 65\n' >"$T/c.ini"
"$W" receptance --track discrete --case "$T/c.ini" --freqs "$F" >"$T/c1.csv" 2>&1
"$W" receptance --track discrete --rail UIC60 --pad-stiffness-per-support 2.4e8 --position sleeper --rail-mass 65 --freqs "$F" >"$T/c2.csv" 2>&1
cmp -s "$T/c1.csv" "$T/c2.csv" && ! cmp -s "$T/c1.csv" "$T/base_discrete.csv" && ok || bad "case file track options: $(cat "$T/c1.csv")"

# ---- physics against numbers ----
# --rail-mass: Euler-Bernoulli rail on pads alone (continuous, one layer) peaks at the cut-on
# f0 = sqrt(k_p/m')/2pi: 494.60 Hz for m' = rho A = 60.37 kg/m, 349.74 Hz (1/sqrt 2) for 2 rho A.
# --rail-area x 2 and --rail-density x 2 give the same for this beam (rho A doubles).
EB1=(--track continuous --beam euler --supports 1 --pad-loss-factor 0.02)
for o in "" "--rail-mass 120.733" "--rail-area 15.38e-3" "--rail-density 15700"; do
  "$W" receptance "${EB1[@]}" $o --fmin 200 --fmax 800 --points 3000 --peaks --out "$T/pk.csv" 2>"$T/pk" || bad "peaks $o"
  f=$(awk '$1=="peak" {print $3; exit}' "$T/pk")
  if [ -z "$o" ]; then near "$f" 494.60 0.2 && ok || bad "cut-on $f Hz, expected 494.60"
  else near "$f" 349.74 0.2 && ok || bad "$o: cut-on $f Hz, expected 349.74 (1/sqrt 2)"; fi
done
# --rail-E, --rail-I: the static receptance 1/(8 EI beta^3), beta^4 = k/(4 EI), scales as EI^-1/4:
# 16 x EI halves it (1 Hz is quasi-static to 1e-5).
mag1() { "$W" receptance "$@" --freqs 1 | awk -F, 'NR==2 {print $4}'; }
m0=$(mag1 "${EB1[@]}"); mE=$(mag1 "${EB1[@]}" --rail-E 3.36e12); mI=$(mag1 "${EB1[@]}" --rail-I 488.8e-6)
near "$(python3 -c "print($mE/$m0)")" 0.5 1e-4 && ok || bad "--rail-E x16: ratio $mE/$m0"
near "$(python3 -c "print($mI/$m0)")" 0.5 1e-4 && ok || bad "--rail-I x16: ratio $mI/$m0"
# identities: only kappa G enters (kappa x 2 = G x 2); rail viscous damping is a viscous term of
# the foundation (= pad damping on one layer); rail area x 2 = rail mass x 2 for Euler-Bernoulli.
same() { # label, then two argument lists separated by --vs
  local lab="$1"; shift; local a=() b=() side=0
  for x in "$@"; do if [ "$x" = "--vs" ]; then side=1; elif [ $side = 0 ]; then a+=("$x"); else b+=("$x"); fi; done
  "$W" receptance "${a[@]}" --freqs "$F" >"$T/sa.csv" 2>&1; "$W" receptance "${b[@]}" --freqs "$F" >"$T/sb.csv" 2>&1
  cmp -s "$T/sa.csv" "$T/sb.csv" && head -1 "$T/sa.csv" | grep -q f_Hz && ok || bad "$lab: $(paste -d'|' "$T/sa.csv" "$T/sb.csv")"
}
same "kappa G" --track continuous --rail-shear-coefficient 0.8 --vs --track continuous --rail-G 1.54e11
same "rail damping = pad damping" --track continuous --supports 1 --rail-damping 5e4 --vs --track continuous --supports 1 --pad-damping 5e4
same "EB area = mass" "${EB1[@]}" --rail-area 15.38e-3 --vs "${EB1[@]}" --rail-mass 120.733
# per support = per metre x spacing (d = 0.6 m), discrete and finite
for tr in discrete finite; do
  same "$tr pad stiffness" --track $tr --pad-stiffness 4e8 --vs --track $tr --pad-stiffness-per-support 2.4e8
  same "$tr pad damping" --track $tr --pad-damping 1e4 --vs --track $tr --pad-damping-per-support 6e3
  same "$tr sleeper mass" --track $tr --sleeper-mass 300 --vs --track $tr --sleeper-mass-per-support 180
  same "$tr ballast stiffness" --track $tr --ballast-stiffness 1e8 --vs --track $tr --ballast-stiffness-per-support 6e7
  same "$tr ballast damping" --track $tr --ballast-damping 1e4 --vs --track $tr --ballast-damping-per-support 6e3
done
# finite track (method A, 201 supports) against the periodic one (method B), force at mid-span,
# above a sleeper and at 0.1 m (0.7 m is the same point of the next bay): 1.1e-5 to 1.7e-5 measured
rec discrete --position sleeper >"$T/ds.csv"; rec finite --position sleeper >"$T/fs.csv"
rec discrete --position 0.1 >"$T/d1.csv"; rec finite --position 0.7 >"$T/f7.csv"
for pair in "base_discrete base_finite" "ds fs" "d1 f7"; do
  set -- $pair
  python3 - "$T/$1.csv" "$T/$2.csv" <<'PY' && ok || bad "finite (201) vs discrete: $pair"
import csv,sys
a,b=(list(csv.DictReader(open(p))) for p in sys.argv[1:3])
w=max(abs(complex(float(x["re_m_N"]),float(x["im_m_N"]))-complex(float(y["re_m_N"]),float(y["im_m_N"])))/float(x["mag_m_N"]) for x,y in zip(a,b))
assert len(a)==5 and w<2e-4, w
PY
done
# lossless rail on damped supports converges (it failed "quadrature not converged")
rec discrete --rail-loss-factor 0 >"$T/l0.csv" 2>"$T/l0.err" && [ "$(wc -l <"$T/l0.csv")" -eq 6 ] && ok || bad "lossless discrete: $(cat "$T/l0.err")"
# --freqs gives the default grid's own values at its points; a CSV list gives the same
"$W" receptance --track discrete --out "$T/grid.csv" || bad "default grid"
python3 - "$T/grid.csv" >"$T/pick" <<'PY'
import math,sys
n,fmin,fmax=400,10.0,10000.0
idx=[0,57,123,250,399]
f=[fmax if i==n-1 else fmin*math.exp(math.log(fmax/fmin)*i/(n-1)) for i in idx]
print(",".join(repr(x) for x in f)); print(" ".join(str(i+2) for i in idx))
PY
list=$(sed -n 1p "$T/pick"); rows=$(sed -n 2p "$T/pick")
"$W" receptance --track discrete --freqs "$list" >"$T/fl.csv" || bad "--freqs list"
for r in $rows; do sed -n "${r}p" "$T/grid.csv"; done >"$T/want"
tail -n +2 "$T/fl.csv" | cmp -s - "$T/want" && ok || bad "--freqs rows differ from the grid's: $(paste -d'|' "$T/fl.csv" "$T/want")"
{ printf '\xef\xbb\xbfre_m_N,f_Hz\r\n'; echo "$list" | tr ',' '\n' | sed 's/^/0,/; s/$/\r/'; } >"$T/fl_in.csv"
"$W" receptance --track discrete --freqs "$T/fl_in.csv" | cmp -s - "$T/fl.csv" && ok || bad "--freqs FILE.csv (BOM, CRLF, f_Hz 2nd column) differs from the list"
# --grid lin: equal steps, ends included; the same values through --freqs give the same rows
"$W" receptance --track continuous --grid lin --fmin 100 --fmax 1000 --points 10 >"$T/lin.csv" || bad "--grid lin"
[ "$(awk -F, 'NR>1 {printf "%s ", $1}' "$T/lin.csv")" = "100.000000 200.000000 300.000000 400.000000 500.000000 600.000000 700.000000 800.000000 900.000000 1000.000000 " ] && ok || bad "lin grid: $(cut -d, -f1 "$T/lin.csv" | tr '\n' ' ')"
"$W" receptance --track continuous --freqs 100,200,300,400,500,600,700,800,900,1000 | cmp -s - "$T/lin.csv" && ok || bad "--grid lin vs --freqs"
"$W" receptance --track continuous --grid log --fmin 100 --fmax 1000 --points 10 | cmp -s - <("$W" receptance --track continuous --fmin 100 --fmax 1000 --points 10) && ok || bad "--grid log is the default"
# 60E1 and UIC60 are different sections
rec continuous --rail 60E1 >"$T/e1.csv"; rec continuous --rail UIC60 >"$T/u60.csv"
cmp -s "$T/e1.csv" "$T/u60.csv" && bad "60E1 = UIC60" || ok
"$W" receptance --help | grep -q "UIC60, 60E1, UIC54 or 54E1" && ! "$W" receptance --help | grep -q "UIC60/60E1" && ok || bad "--help rail sections"
finish
