#!/usr/bin/env bash
# wrsim threshold against independent answers: with the linear contact law, loss of contact
# begins where eq. (1)'s force amplitude equals W (R* = W R / |F|); the non-linear onset is
# checked against a sweep of direct harmonic runs and the bracket ends; random roughness over
# load against direct random runs at the bracket ends.
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"
cd "$T"
j() { python3 -c "import json,sys; d=json.load(open('$1')); print(d$2)"; }

# linear law, 200 Hz, 25 kN: eq. (1) gives |F|/R, so R* = W / (|F|/R)
"$W" harmonic --freq 200 --load 25kN --json >h.json
"$W" threshold --quantity loss-of-contact --over amplitude --freq 200 --load 25kN --contact linear \
  --from 30e-6 --to 60e-6 --scan-points 4 --tol 1e-4 --json >tl.json || bad "threshold linear failed"
r=$(python3 - <<'PY'
import json
h, t = json.load(open("h.json")), json.load(open("tl.json"))
Rstar = 25000 * h["roughness_amplitude_m"] / h["max_force_eq1_N"]
lo, hi = t["bracket_lo"], t["bracket_hi"]
# the time-domain linear model matches eq. (1) to ~1e-6 (docs/theory.md); bracket 1e-4 wide
ok = t["found"] and t["holds_above"] and (hi - lo) <= 1e-4 * hi and lo * (1 - 2e-5) <= Rstar <= hi * (1 + 2e-5)
ok = ok and t["runs"] == t["simulations"] and t["runs"] < 30
print("ok" if ok else "bad R*=%g bracket [%g, %g] runs %d" % (Rstar, lo, hi, t["runs"]))
PY
)
[ "$r" = ok ] && ok || bad "linear loss-of-contact onset against eq. (1): $r"

# Hertz law: the bracket ends checked by direct runs, and a sweep of direct runs agrees
"$W" threshold --quantity loss-of-contact --over amplitude --freq 200 --load 25kN --from 30e-6 --to 60e-6 \
  --scan-points 4 --json >tn.json || bad "threshold NL failed"
lo=$(j tn.json '["bracket_lo"]'); hi=$(j tn.json '["bracket_hi"]')
"$W" harmonic --freq 200 --load 25kN --amplitude "$lo" --json >lo.json
"$W" harmonic --freq 200 --load 25kN --amplitude "$hi" --json >hi.json
python3 -c "
import json; h=json.load(open('hi.json')); l=json.load(open('lo.json'))
assert h['loss_of_contact_fraction'] > 0 and l['loss_of_contact_fraction'] == 0 and l['min_force_N'] > 0" && ok || bad "NL bracket ends: lo $lo hi $hi"
first=""
for a in 45 46 47 48; do
  "$W" harmonic --freq 200 --load 25kN --amplitude ${a}um --json >s.json
  if [ -z "$first" ] && python3 -c "import json,sys; sys.exit(0 if json.load(open('s.json'))['loss_of_contact_fraction']>0 else 1)"; then first=$a; fi
done
python3 -c "import sys; lo,hi,f=$lo,$hi,${first:-0}; sys.exit(0 if (f-1)*1e-6 < lo and hi <= f*1e-6 else 1)" && ok ||
  bad "NL onset [$lo, $hi] against the 1 um sweep (first loss at ${first:-none} um)"

# random roughness over load: loss of contact below the threshold, none above (direct runs)
"$W" threshold --quantity loss-of-contact --over load --spectrum corrugated --df 10 --from 20e3 --to 80e3 \
  --scan-points 4 --tol 3e-2 --json >tr.json 2>/dev/null || bad "threshold random failed"
lo=$(j tr.json '["bracket_lo"]'); hi=$(j tr.json '["bracket_hi"]')
"$W" random --spectrum corrugated --df 10 --load "$lo" --json >rlo.json 2>/dev/null
"$W" random --spectrum corrugated --df 10 --load "$hi" --json >rhi.json 2>/dev/null
python3 -c "
import json; a=json.load(open('rlo.json')); b=json.load(open('rhi.json')); t=json.load(open('tr.json'))
assert t['found'] and not t['holds_above'] and t['bracket_hi'] - t['bracket_lo'] <= 3e-2 * t['bracket_hi']
assert a['loss_of_contact_percent'] > 0 and b['loss_of_contact_percent'] == 0 and 25e3 < t['value'] < 100e3" && ok ||
  bad "random loss-of-contact threshold over load [$lo, $hi]"

# no crossing in range: found = false, exit 0
"$W" threshold --quantity loss-of-contact --over amplitude --freq 200 --from 1e-6 --to 1e-5 --json >nf.json &&
  [ "$(j nf.json '["found"]')" = "False" ] && ok || bad "no crossing"
# usage errors
expect_fail 1 "unknown" "$W" threshold --quantity loss --over amplitude --freq 200
expect_fail 1 "give one roughness" "$W" threshold --quantity loss-of-contact --over amplitude --freq 200 --spectrum corrugated
expect_fail 1 "needs --wavelength" "$W" threshold --quantity loss-of-contact --over speed --freq 200
expect_fail 1 "what --over amplitude varies" "$W" threshold --quantity loss-of-contact --over amplitude --freq 200 --amplitude 1e-5
expect_fail 1 "nl-difference compares" "$W" threshold --quantity nl-difference --over load --freq 200 --contact linear
# a frequency-domain spectrum stating no speed: a speed sweep is refused (the paper's spectra
# are mapped with --speed, so they do change with it)
printf 'f_Hz,level_dB_re_1um\n100,-5\n200,-8\n400,-12\n' >fq.csv
expect_fail 1 "states no speed" "$W" threshold --quantity nl-difference --over speed --spectrum fq.csv
# a batch of thresholds (one row per frequency)
printf 'quantity,over,freq,load,from,to,scan-points\nloss-of-contact,amplitude,200,25kN,30e-6,60e-6,4\n' >th.csv
"$W" batch th.csv --out tb --command threshold 2>err && python3 -c "
import csv,json; r=list(csv.DictReader(open('tb/results.csv'))); t=json.load(open('tn.json'))
assert float(r[0]['bracket_lo']) == t['bracket_lo'] and r[0]['found'] == '1'" && ok || bad "batch of thresholds: $(cat err)"
finish
