#!/bin/bash
# Several wheels, wheel modes, suspension and bogie from the CLI (issue 9; docs/multibody.md
# "From the command line"). Usage: cli_multibody.sh WRSIM SRCDIR
W="$1"; S="$2"
. "$S/tests/clilib.sh"
# under ASan (make test-sanitize sets ASAN_OPTIONS) the ring-building blocks are skipped; the
# Release build (make test) runs every block
SAN=${ASAN_OPTIONS:+1}
cmp_json() { # A B KEYS...: relative difference of top-level keys of two JSON files <= 1e-12
  python3 - "$@" <<'PY'
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
for k in sys.argv[3:]:
    x, y = a[k], b[k]
    if abs(x - y) > 1e-12 * max(abs(x), abs(y), 1e-30):
        print(k, x, y); sys.exit(1)
PY
}
# 1. --wheels 1 through the system path equals today's one-wheel path: the Hertz case bit for
#    bit (the driver runs wr_sim's fused kernel), the linear one to rounding (1e-12)
"$W" harmonic --freq 180 --json >"$T/h0.json" 2>/dev/null
"$W" harmonic --freq 180 --json --wheels 1 >"$T/h1.json" 2>/dev/null
if python3 - "$T/h0.json" "$T/h1.json" <<'PY'
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
same = [k for k in a if not k.endswith('_eq1') and 'eq1' not in k]
bad = [k for k in same if a[k] != b[k]]
sys.exit(1 if bad or b['wheels'][0]['max_force_N'] != a['max_force_N'] else 0)
PY
then ok; else bad "--wheels 1 (Hertz) differs from the one-wheel path"; fi
"$W" harmonic --freq 250 --contact linear --json >"$T/l0.json" 2>/dev/null
"$W" harmonic --freq 250 --contact linear --json --wheels 1 >"$T/l1.json" 2>/dev/null
cmp_json "$T/l0.json" "$T/l1.json" max_dynamic_force_N min_force_N deflection_over_roughness \
  wheel_amplitude_m rail_amplitude_m max_force_eq1_N && ok || bad "--wheels 1 (linear) differs"
"$W" random --spectrum corrugated --json >"$T/r0.json" 2>/dev/null
"$W" random --spectrum corrugated --json --wheels 1 >"$T/r1.json" 2>/dev/null
cmp_json "$T/r0.json" "$T/r1.json" mean_abs_diff_dB max_force_N min_force_N rms_dynamic_force_N \
  rms_dynamic_force_lin_N loss_of_contact_percent && ok || bad "random --wheels 1 differs"

# 2. two wheels on the continuous track, 2.5 m apart, independent wheel roughness: the linear
#    time-domain run against the matrix eq. (1) (line sums of the coupled system) in every
#    band of both wheels, within 0.01 dB (measured 9e-5 dB)
"$W" random --spectrum corrugated --track continuous --wheels 2 --axle-spacing 2.5 --json \
  >"$T/r2.json" 2>/dev/null || bad "random 2 wheels failed"
python3 - "$T/r2.json" <<'PY' && ok || bad "2 wheels: linear time domain vs eq. (1)"
import json, sys
d = json.load(open(sys.argv[1]))
assert len(d['wheels']) == 2 and d['track_fit']['passivity']['passive']
e = max(abs(b['level_lin_dB_re_1N'] - b['level_eq1_dB_re_1N']) for w in d['wheels'] for b in w['bands'])
print('max |lin - eq1| =', e, 'dB'); sys.exit(0 if e < 0.01 else 1)
PY
#    --out DIR: bands.csv in long format, every wheel's bands (issue 21), equal to the JSON's
"$W" random --spectrum corrugated --track continuous --wheels 2 --axle-spacing 2.5 --out "$T/r2d" \
  >/dev/null 2>&1 || bad "random 2 wheels --out failed"
python3 - "$T/r2d/bands.csv" "$T/r2.json" <<'PY' && ok || bad "2 wheels: bands.csv long format"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
d = json.load(open(sys.argv[2]))
assert list(rows[0])[:3] == ['wheel', 'f_Hz', 'f_centre_Hz'], list(rows[0])[:3]
for j, w in enumerate(d['wheels']):
    mine = [r for r in rows if r['wheel'] == str(j + 1)]
    assert len(mine) == len(w['bands']) == 21, (j, len(mine))
    for r, b in zip(mine, w['bands']):
        assert abs(float(r['level_nl_dB_re_1N']) - b['level_nl_dB_re_1N']) < 1e-5, (j, r['f_Hz'])
PY
# harmonic, two wheels through the rail (delayed): time domain linear vs eq. (1) per wheel
"$W" harmonic --freq 300 --amplitude 1e-6 --contact linear --track continuous --wheels 2 \
  --axle-spacing 2.5 --speed 30 --json >"$T/h2.json" 2>/dev/null || bad "harmonic 2 wheels failed"
python3 - "$T/h2.json" <<'PY' && ok || bad "harmonic 2 wheels: time domain vs eq. (1)"
import json, sys
d = json.load(open(sys.argv[1]))
for w in d['wheels']:
    r = w['max_dynamic_force_N'] / w['max_force_eq1_N']
    if abs(r - 1) > 2e-3: print(w['index'], r); sys.exit(1)
PY
# excite 1: the second wheel sees no roughness but moves through the rail
"$W" harmonic --freq 300 --amplitude 1e-6 --track continuous --wheels 2 --axle-spacing 2.5 \
  --excite 1 --json >"$T/h3.json" 2>/dev/null || bad "harmonic --excite 1 failed"
python3 -c "
import json,sys; d=json.load(open('$T/h3.json')); w=d['wheels']
sys.exit(0 if w[1]['roughness_amplitude_m']==0 and 0<w[1]['max_dynamic_force_N']<0.5*w[0]['max_dynamic_force_N'] else 1)" \
  && ok || bad "--excite 1: wheel 2 force"

# 3. a wheel mode far above the band changes nothing (< 1e-3), a stiff suspension with a heavy
#    bogie changes the force above 50 Hz by well under 1 dB (< 0.1 dB)
printf 'f_Hz,modal_mass_kg,damping_ratio\n15000,100,0.01\n' >"$T/modes.csv"
"$W" harmonic --freq 180 --json --wheel-modes "$T/modes.csv" >"$T/m1.json" 2>/dev/null || bad "modes run"
python3 -c "
import json,sys; a=json.load(open('$T/h0.json')); b=json.load(open('$T/m1.json'))
r=b['max_dynamic_force_N']/a['max_dynamic_force_N']; print('mode far above:',r)
sys.exit(0 if abs(r-1)<1e-3 and len(b['wheel']['modes'])==1 else 1)" && ok || bad "far mode changed the force"
printf 'f_Hz,modal_mass_kg,damping_ratio\n1000,40,0.01\n' >"$T/modes2.csv"
"$W" harmonic --freq 1000 --amplitude 1e-6 --contact linear --json --wheel-modes "$T/modes2.csv" \
  >"$T/m2.json" 2>/dev/null || bad "mode at 1 kHz run"
python3 -c "
import json,sys; b=json.load(open('$T/m2.json'))
r=b['max_dynamic_force_N']/b['max_force_eq1_N']; print('modal wheel, time domain / eq. (1):',r)
sys.exit(0 if abs(r-1)<2e-3 else 1)" && ok || bad "modal wheel: time domain vs eq. (1)"
"$W" harmonic --freq 180 --json --suspension-stiffness 1e6 --suspension-damping 1e4 \
  --bogie-mass 5000 >"$T/s1.json" 2>/dev/null || bad "suspension run"
python3 -c "
import json,sys,math; a=json.load(open('$T/h0.json')); b=json.load(open('$T/s1.json'))
d=20*math.log10(b['max_dynamic_force_N']/a['max_dynamic_force_N']); print('suspension:',d,'dB')
sys.exit(0 if abs(d)<0.1 and b['mean_force_N']>0.99*25000 else 1)" && ok || bad "suspension changed the force"
# per-wheel history columns with units
"$W" harmonic --freq 300 --track continuous --wheels 2 --axle-spacing 2.5 --speed 30 \
  --out "$T/h.csv" 2>/dev/null >/dev/null
head -1 "$T/h.csv" | grep -q '^t_s,roughness_1_m,wheel_1_m,rail_1_m,deflection_1_m,force_1_N,roughness_2_m' \
  && ok || bad "history header: $(head -1 "$T/h.csv")"

# 5. a wheel moving over the sleepers (--moving, docs/multibody.md "Moving wheel")
# 5a. the continuous track has no parametric excitation: moving at 30 m/s equals moving at
#     1 m/s (the same fitted bay model, every residue alike over the bay) within 1e-9, the
#     fixed one-wheel run within 0.5 dB (a different fit of the same receptance), no
#     sleeper passing (null, []), and with --amplitude 0 no dynamic force at all (< 1e-6 N)
"$W" harmonic --freq 300 --track continuous --moving --speed 30 --json >"$T/mc30.json" 2>/dev/null
"$W" harmonic --freq 300 --track continuous --moving --speed 1 --json >"$T/mc1.json" 2>/dev/null
"$W" harmonic --freq 300 --track continuous --json >"$T/fc.json" 2>/dev/null
"$W" harmonic --freq 300 --track continuous --moving --speed 30 --amplitude 0 --json \
  >"$T/mc0.json" 2>/dev/null
python3 -c "
import json,sys,math; a,b,c,z=[json.load(open('$T/'+n)) for n in ('mc30.json','mc1.json','fc.json','mc0.json')]
d=abs(a['max_dynamic_force_N']/b['max_dynamic_force_N']-1); e=20*math.log10(a['max_dynamic_force_N']/c['max_dynamic_force_N'])
print('continuous moving vs slow:',d,' vs fixed:',e,'dB  no roughness:',z['max_dynamic_force_N'],'N')
sys.exit(0 if d<1e-9 and abs(e)<0.5 and a['sleeper_passing_Hz'] is None and a['sleeper_passing_harmonics']==[] and a['moving'] and abs(z['max_dynamic_force_N'])<1e-6 else 1)" \
  && ok || bad "moving on the continuous track differs from the fixed one"
if [ -z "$SAN" ]; then # the sanitizer build skips this block: each run builds a ring (~20 s under ASan)
# 5b. the sleeper-passing force at 50 kN with no roughness grows with speed (first harmonic
#     at V/d; on the ring track, auto's choice since issue 17, measured 56.6, 276.1, 1673.4 N
#     at 10, 20, 40 m/s; the fitted moving track, before, 42, 197, 1160 N; the periodic solver
#     59.5, 280.1, 1167.8 N) and is reported at V/d = V/0.6 m
for V in 10 20 40; do
  "$W" harmonic --freq 400 --amplitude 0 --track discrete --moving --speed $V --load 50kN --json \
    >"$T/sp$V.json" 2>/dev/null
done
python3 -c "
import json,sys; r=[json.load(open('$T/sp%d.json'%V)) for V in (10,20,40)]
a=[x['sleeper_passing_harmonics'][0]['amplitude_N'] for x in r]; f=[x['sleeper_passing_Hz'] for x in r]
print('sleeper passing at 10, 20, 40 m/s:',a,'N at',f,'Hz')
sys.exit(0 if a[0]<a[1]<a[2] and a[0]>1 and all(abs(fi-V/0.6)<1e-9 for fi,V in zip(f,(10,20,40))) and all(len(x['wheels'][0]['sleeper_passing_harmonics'])==3 for x in r) else 1)" \
  && ok || bad "the sleeper-passing force does not grow with speed"
# 5c. random with no roughness: the same steady sleeper passing (within 2 %), every summary
#     carries it; flat and sweep report it too
"$W" random --spectrum none --track discrete --moving --speed 40 --load 50kN --json \
  >"$T/rn.json" 2>/dev/null
python3 -c "
import json,sys; a=json.load(open('$T/rn.json')); b=json.load(open('$T/sp40.json'))
x=a['sleeper_passing_harmonics'][0]['amplitude_N']; y=b['sleeper_passing_harmonics'][0]['amplitude_N']
print('random none vs harmonic amplitude 0:',x,y); sys.exit(0 if abs(x/y-1)<0.02 and a['rms_roughness_m']==0 else 1)" \
  && ok || bad "random --spectrum none: sleeper passing differs from the harmonic run"
"$W" flat --speed 20 --track discrete --moving --json >"$T/fm.json" 2>/dev/null
python3 -c "
import json,sys; a=json.load(open('$T/fm.json')); sys.exit(0 if a['sleeper_passing_Hz']>33 and a['max_force_N']>25000 else 1)" \
  && ok || bad "flat --moving: no sleeper passing"
"$W" sweep --fmin 200 --fmax 200 --track discrete --moving --speed 30 2>/dev/null >"$T/sw.csv"
head -1 "$T/sw.csv" | grep -q ',sleeper_passing_Hz,sleeper_passing_1_N$' && ok || bad "sweep --moving columns"
fi
# 5d. a saved or MDOF track has no position along the rail
"$W" fit --track continuous --save "$T/fit.json" >/dev/null 2>&1
expect_fail 1 "has no position along the rail" "$W" harmonic --freq 300 --moving --speed 30 --track "$T/fit.json"

# 6. two wheels 100 m apart behave as two single wheels: the transfer is negligible
#    (decoupled_max_ratio < 1e-2), the track is fitted as two blocks; wheel 2 excited alone
#    equals wheel 1 excited alone (the same block fit; discrete: 99.6 m, 166 bays, so that both
#    stand at midspan) to 1e-12 (discrete 1e-6: the bay position 99.9 mod 0.6 m is 0.3 m only to
#    rounding, which the quadrature of method B sees; measured 5e-9), the unexcited wheel has no
#    dynamic force (< 1e-6 N), and wheel 1 is within 0.5 dB of the one-wheel run (a different
#    fit of the same point receptance; measured -0.36 dB continuous, +0.06 dB discrete)
for t in continuous discrete; do
  X=100; [ $t = discrete ] && X=99.6
  "$W" harmonic --freq 300 --track $t --wheels 2 --wheel-positions 0,$X --excite 1 --json \
    >"$T/f1$t.json" 2>/dev/null
  "$W" harmonic --freq 300 --track $t --wheels 2 --wheel-positions 0,$X --excite 2 --json \
    >"$T/f2$t.json" 2>/dev/null
  "$W" harmonic --freq 300 --track $t --json >"$T/f0$t.json" 2>/dev/null
  python3 -c "
import json,sys,math; a,b,c=[json.load(open('$T/f%s$t.json'%k)) for k in '120']
w1,w2=a['wheels'][0]['max_dynamic_force_N'],b['wheels'][1]['max_dynamic_force_N']
e=20*math.log10(w1/c['max_dynamic_force_N']); tf=a['track_fit']
print('$t, 100 m: blocks',tf['n_blocks'],'ratio',tf['decoupled_max_ratio'],'wheel 2 vs 1',abs(w2/w1-1),'vs one wheel',e,'dB')
ok=tf['n_blocks']==2 and tf['decoupled_max_ratio']<1e-2 and abs(w2/w1-1)<(1e-12 if '$t'=='continuous' else 1e-6) and abs(a['wheels'][1]['max_dynamic_force_N'])<1e-6 and abs(e)<0.5
sys.exit(0 if ok else 1)" && ok || bad "$t: two wheels 100 m apart do not behave as two single wheels"
done

# 7. the other commands: flat, sweep (--wheels 1 = today's, bit for bit), study, params,
#    random --realisations with several wheels
"$W" flat --speed 20 --json >"$T/fl0.json" 2>/dev/null
"$W" flat --speed 20 --wheels 1 --json >"$T/fl1.json" 2>/dev/null
cmp_json "$T/fl0.json" "$T/fl1.json" max_force_N min_force_N loss_of_contact_s t_max_force_s \
  && ok || bad "flat --wheels 1 differs"
"$W" flat --speed 20 --track continuous --wheels 2 --axle-spacing 2.5 --json >"$T/fl2.json" 2>/dev/null
python3 -c "
import json,sys; a=json.load(open('$T/fl2.json')); w=a['wheels']
sys.exit(0 if len(w)==2 and w[0]['max_force_N']==a['max_force_N'] and 25000<w[1]['max_force_N']<w[0]['max_force_N'] else 1)" \
  && ok || bad "flat with two wheels"
cmp <("$W" sweep --fmin 100 --fmax 200 2>/dev/null) <("$W" sweep --fmin 100 --fmax 200 --wheels 1 2>/dev/null) \
  && ok || bad "sweep --wheels 1 differs from today's sweep"
"$W" sweep --fmin 250 --fmax 250 --track continuous --wheels 2 --axle-spacing 2.5 --excite 1 \
  2>/dev/null >"$T/sw2.csv"
head -1 "$T/sw2.csv" | grep -q ',max_force_nl_2_N,max_force_lin_2_N,max_force_eq1_2_N$' && ok || bad "sweep wheel columns"
"$W" study --loads 50kN --spectra corrugated --track continuous --wheels 2 --axle-spacing 2.5 \
  --out "$T/st" >/dev/null 2>&1
[ "$(wc -l <"$T/st/wheels.csv")" = 3 ] && ok || bad "study wheels.csv"
# several loads on a model rebuilt per load (the N x N fit): each load's wheels printed from the
# model of the command (a stale model per load was a use-after-free, caught under ASan)
"$W" random --spectrum corrugated --wheels 2 --axle-spacing 2.5 --speed 20 --track continuous \
  --load 25kN,50kN --fs 20480 --df 5 --duration 0.2 --json 2>/dev/null >"$T/r2l.json" &&
  python3 -c 'import json, sys; a = json.load(open(sys.argv[1]))
assert len(a) == 2 and all(len(x["wheels"]) == 2 for x in a)
assert [x["wheels"][1]["load_N"] for x in a] == [25000, 50000]' "$T/r2l.json" \
  && ok || bad "random: wheels at two loads"
"$W" params --track continuous --wheels 2 --axle-spacing 2.5 --loads 50kN,60kN --bogie-mass 5000 \
  --suspension-stiffness 1e6 | grep -q 'wheel 2  at        2.5 m   load 60000 N' && ok || bad "params wheels"
"$W" random --spectrum corrugated --track continuous --wheels 2 --axle-spacing 2.5 \
  --realisations 2 --json >"$T/rr.json" 2>/dev/null
python3 -c "
import json,sys; a=json.load(open('$T/rr.json')); w=a['wheels']
sys.exit(0 if a['realisations']==2 and 'mean_abs_diff_dB_spread' in a and all('max_force_over_load_spread' in x for x in w) else 1)" \
  && ok || bad "random --realisations with two wheels"
# The pinned-pinned peak of the effective receptance at wheel 1 dropping with a second wheel
# 1.8-2.5 m away is not printed by the CLI: tests/test_system.c covers it.

# 4. bad combinations
expect_fail 1 "not both" "$W" harmonic --freq 180 --wheels 2 --axle-spacing 2 --wheel-positions 0,2
expect_fail 1 "one per wheel" "$W" harmonic --freq 180 --wheels 2 --axle-spacing 2 --loads 1e4
expect_fail 1 "transfer receptances" "$W" harmonic --freq 180 --wheels 2 --axle-spacing 2 --speed 20
expect_fail 1 "give --speed" "$W" harmonic --freq 180 --wheels 2 --axle-spacing 2 --track continuous
expect_fail 1 "together" "$W" harmonic --freq 180 --bogie-mass 5000
expect_fail 2 "wheel-modes" "$W" harmonic --freq 180 --wheel-modes "$T/none.csv"
printf 'f_Hz,modal_mass_kg\n1000,40\n' >"$T/badmodes.csv"
expect_fail 1 "header" "$W" harmonic --freq 180 --wheel-modes "$T/badmodes.csv"
expect_fail 1 "not both" "$W" random --spectrum corrugated --rail-spectrum corrugated --wheels 2 --axle-spacing 2 --track continuous --speed 20
# --method periodic (the periodic solver, wrsim/periodic.h): one wheel at 50 kN against the
# independent reference of issue 17 (an infinite periodic Timoshenko track by Floquet cells,
# cross-checked by a Newmark FE run): about 60 N at 10 m/s and 280 N at 20 m/s, within 2 %
for v in 10:60 20:280; do
  "$W" harmonic --method periodic --moving --speed ${v%%:*} --amplitude 0 --track discrete \
    --load 50kN --json >"$T/per.json" 2>"$T/per.err" || bad "--method periodic ${v%%:*} m/s: $(cat "$T/per.err")"
  python3 -c "import json,sys; d=json.load(open('$T/per.json')); a=d['wheels'][0]['sleeper_passing_harmonics'][0]['amplitude_N']; sys.exit(0 if abs(a/${v##*:}-1)<0.02 else 1)" \
    && ok || bad "--method periodic at ${v%%:*} m/s: h1 not within 2 % of ${v##*:} N"
done
# The ring track (issue 17, docs/multibody.md "The ring track"): a bogie rolling over the
# sleepers, 2 wheels at 2.5 m, 20 m/s, 50 kN, no roughness; each wheel's sleeper-passing
# harmonics against the periodic solver with two contacts (--method periodic, Hertz
# linearised). Hysteretic Table 1 track: h1 within 5 % (measured 263.7 / 263.9 N with Hertz
# against 268.3 / 272.5 N). Causal support damping (the ring exact to the track model):
# h1-h3 within 2.5 % (measured within 0.6 %).
BOGIE=(--amplitude 0 --track discrete --wheels 2 --axle-spacing 2.5 --moving --speed 20 --load 50kN)
for dmp in hysteretic:0.05:1 causal:0.025:3; do
  IFS=: read -r kind tol nh <<<"$dmp"
  "$W" harmonic --freq 100 "${BOGIE[@]}" --support-damping $kind --time-track ring --json >"$T/ring.json" 2>"$T/ring.err"
  "$W" harmonic --method periodic "${BOGIE[@]}" --support-damping $kind --json >"$T/per.json" 2>>"$T/ring.err"
  if python3 - "$T/ring.json" "$T/per.json" $tol $nh <<'PY'
import json, sys
d, p = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
tol, nh = float(sys.argv[3]), int(sys.argv[4])
assert d["track_time_domain"]["kind"] == "ring" and d["n_wheels"] == 2 and p["method"] == "periodic"
for w, q in zip(d["wheels"], p["wheels"]):
    for h in range(nh):
        a, r = w["sleeper_passing_harmonics"][h]["amplitude_N"], q["sleeper_passing_harmonics"][h]["amplitude_N"]
        assert abs(a / r - 1) < tol, (h + 1, a, r)
PY
  then ok; else bad "--time-track ring bogie against --method periodic ($kind): $(cat "$T/ring.err")"; fi
done
expect_fail 1 "needs the exact discrete track" "$W" harmonic --method periodic --moving --speed 20 --amplitude 0 --track continuous
expect_fail 1 "give --amplitude 0" "$W" harmonic --method periodic --moving --speed 20 --track discrete
expect_fail 1 "give --moving --speed V" "$W" harmonic --method periodic --amplitude 0 --track discrete
expect_fail 1 "--method periodic has none" "$W" harmonic --method periodic --moving --speed 20 --amplitude 0 --track discrete --time-track ring
expect_fail 1 "rigid wheels" "$W" harmonic --method periodic --moving --speed 20 --amplitude 0 --track discrete --suspension-stiffness 1e6 --bogie-mass 5000
# a fit far from the exact matrix is refused, naming the ring (3 wheels at 2.5 m: rms 5.6 dB)
expect_fail 1 "not accurate enough" "$W" harmonic --freq 500 --track continuous --wheels 3 --axle-spacing 2.5 --excite 1 --contact linear --load 50kN --time-track fit
expect_fail 1 "the fitted moving track carries one wheel" "$W" harmonic --freq 100 --track discrete --wheels 2 --axle-spacing 2.5 --moving --speed 20 --time-track fit
# --time-track auto (the default) puts them on the exact ring instead, saying why
"$W" harmonic --freq 500 --track continuous --wheels 3 --axle-spacing 2.5 --excite 1 --contact linear --load 50kN --json >"$T/auto3.json" 2>"$T/auto3.err"
if grep -q "using the exact ring track: the 3 x 3 track fit is not accurate enough" "$T/auto3.err" &&
   python3 -c '
import json, sys
d = json.load(open(sys.argv[1])); d = d[0] if isinstance(d, list) else d
t = d["track_time_domain"]
assert t["kind"] == "ring" and "3 x 3 track fit is not accurate enough" in t["chosen_because"], t
assert d["n_wheels"] == 3 and d["converged"]' "$T/auto3.json"
then ok; else bad "auto: 3 fixed wheels on the ring: $(cat "$T/auto3.err")"; fi
if [ -z "$SAN" ]; then # the sanitizer build skips this block: each run builds a ring (~20 s under ASan)
# a stiff track (UIC60 on 500 MN/m pads) at 30 m/s (issues 17, 18): the track's fits had a
# pole far above their band (61 kHz one wheel, |lambda| = 6.0e5 1/s moving) that the default
# step could not integrate. The fits now hold their poles within 4 x the band's top, and
# --time-track fit runs at the default step; auto takes the ring, as for every wheel rolling
# over the sleepers (the fitted moving track's sleeper-passing force is 20-57 % off)
"$W" harmonic --freq 500 --track discrete --rail UIC60 --pad-stiffness 8.333e8 --moving --speed 30 --json >"$T/stiff.json" 2>"$T/stiff.err"
if grep -q "using the exact ring track: a wheel rolling over the sleepers" "$T/stiff.err" &&
   python3 -c '
import json, sys
d = json.load(open(sys.argv[1])); d = d[0] if isinstance(d, list) else d
assert d["track_time_domain"]["kind"] == "ring" and abs(d["dt_s"] - 0.002 / 205) < 1e-12, d["dt_s"]
assert d["max_dynamic_force_N"] > 0' "$T/stiff.json"
then ok; else bad "auto: the stiff moving track at the default step: $(cat "$T/stiff.err")"; fi
"$W" harmonic --freq 500 --track discrete --rail UIC60 --pad-stiffness 8.333e8 --moving --speed 30 --time-track fit --json >"$T/stifff.json" 2>"$T/stifff.err"
# (the moving track's fit holds its poles too: "track fitted: ...; poles held"; the track's
# own one-wheel fit, which the moving run does not integrate, is in the JSON only)
if grep -q "track fitted: .*; poles held at 4 x the band's top" "$T/stifff.err" && python3 -c '
import json, sys
d = json.load(open(sys.argv[1])); f = d["track_model"]["fit"]
assert f["poles_held"] == 1 and f["pole_max_Hz"] == 20000, f
assert abs(d["dt_s"] - 0.002 / 205) < 1e-12 and d["converged"] and d["max_dynamic_force_N"] > 0, d' "$T/stifff.json"
then ok; else bad "fit: the stiff moving track at the default step: $(cat "$T/stifff.err")"; fi
fi
# one wheel rolling on the default discrete track: auto is the ring (issue 17), a split names
# the fitted track
"$W" harmonic --amplitude 0 --track discrete --moving --speed 20 --load 50kN --json 2>"$T/mv1.err" >"$T/mv1.json"
grep -q "using the exact ring track: a wheel rolling over the sleepers" "$T/mv1.err" && ok || bad "auto moving: $(cat "$T/mv1.err")"
"$W" harmonic --amplitude 0 --track discrete --moving --speed 20 --load 50kN --moving-split C --json 2>"$T/mv2.err" >"$T/mv2.json"
python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["moving_split"] == "C" and d["track_fit"]["kind"] == "moving-bay" and "track_time_domain" not in d, d' "$T/mv2.json" && ok || bad "--moving-split C with auto: $(cat "$T/mv2.err")"
# two fixed wheels 2.5 m apart on the discrete track: the passive 2 x 2 fit made the coupled
# system unstable (issue 17: "no periodic steady state ... mean force -3.5e20 N"); fit now
# refuses it, auto runs the ring
expect_fail 1 "makes the coupled wheel/track system unstable" "$W" harmonic --freq 500 --track discrete --wheels 2 --axle-spacing 2.5 --excite 1 --load 50kN --time-track fit
"$W" harmonic --freq 500 --track discrete --wheels 2 --axle-spacing 2.5 --excite 1 --load 50kN --json >"$T/unst.json" 2>"$T/unst.err"
if grep -q "using the exact ring track: the fitted 2 x 2 track makes the coupled wheel/track system unstable" "$T/unst.err" &&
   python3 -c '
import json, sys
d = json.load(open(sys.argv[1])); d = d[0] if isinstance(d, list) else d
assert d["converged"] and d["track_time_domain"]["kind"] == "ring"
assert 3000 < d["wheels"][0]["max_dynamic_force_N"] < 4000' "$T/unst.json"
then ok; else bad "auto: the unstable 2 x 2 fit not replaced by the ring: $(cat "$T/unst.err")"; fi
# several rolling wheels: the ring, the same numbers as --time-track ring asks
for tt in auto ring; do
  "$W" harmonic --freq 100 --amplitude 0 --track discrete --wheels 2 --axle-spacing 2.5 --moving --speed 20 --load 50kN --time-track $tt --json >"$T/roll_$tt.json" 2>"$T/roll_$tt.err"
done
if grep -q "using the exact ring track: 2 wheels rolling" "$T/roll_auto.err" &&
   python3 -c '
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
a = a[0] if isinstance(a, list) else a; b = b[0] if isinstance(b, list) else b
assert a["wheels"] == b["wheels"] and a["track_time_domain"]["kind"] == "ring"
assert "chosen_because" not in b["track_time_domain"]' "$T/roll_auto.json" "$T/roll_ring.json"
then ok; else bad "auto: 2 rolling wheels not the ring's answer: $(cat "$T/roll_auto.err")"; fi
if [ -z "$SAN" ]; then # the sanitizer build skips this block: each run builds a ring (~20 s under ASan)
# a load loop gives each load's own numbers, bit for bit those of a run at that load alone:
# the wheels[] entries (load_N, u0, K_t, max_dynamic_force_N = max - W) and the sleeper passing
# are each load's (before, every load showed the last load's), and on the ring the model is
# kept and only its loads change (wr_model_set_load: the ring is built once)
for cmdl in "harmonic --amplitude 0 --track discrete --moving --speed 20" \
            "random --spectrum corrugated --speed 40 --seed 1 --track continuous --wheels 2 --axle-spacing 2.5"; do
  # shellcheck disable=SC2086
  "$W" $cmdl --load 25kN,50kN --json >"$T/ll.json" 2>"$T/ll.err"
  # shellcheck disable=SC2086
  "$W" $cmdl --load 25kN --json >"$T/l1.json" 2>/dev/null
  # shellcheck disable=SC2086
  "$W" $cmdl --load 50kN --json >"$T/l2.json" 2>/dev/null
  if python3 -c '
import json, sys
two = json.load(open(sys.argv[1])); one = [json.load(open(f)) for f in sys.argv[2:]]
assert len(two) == 2 and all(a == b for a, b in zip(two, one)), [k for k in two[0] if two[0][k] != one[0].get(k)]
assert [w["load_N"] for w in two[0]["wheels"]][0] == 25000' "$T/ll.json" "$T/l1.json" "$T/l2.json" &&
     { [ "${cmdl%% *}" != harmonic ] || [ "$(grep -c 'building the ring track' "$T/ll.err")" = 1 ]; }
  then ok; else bad "a load loop (${cmdl%% *}) differs from the runs at each load: $(tail -2 "$T/ll.err")"; fi
done
fi
# the ring needs the exact continuous, discrete or (regular) finite track: never ignored on another
expect_fail 1 "needs the exact continuous, discrete or finite track" "$W" harmonic --freq 100 --time-track ring
if [ -z "$SAN" ]; then # the sanitizer build skips this block: each run builds a ring (~20 s under ASan)
# the finite track on the ring: as its infinite discrete track, within the truncation it reports
# (201 supports: 3.5e-4 dB at the wheels, tests/test_ring.c); 41 supports rolling 10 m toward an
# end differ by more than 0.1 dB and are refused naming --n-supports; the fit refuses rolling
"$W" harmonic --freq 300 --track finite --wheels 2 --axle-spacing 2.5 --excite 1 --time-track ring --json >"$T/fin.json" 2>"$T/fin.err"
if grep -q "the ring carries the finite track as the infinite discrete track" "$T/fin.err" && python3 -c '
import json, sys
d = json.load(open(sys.argv[1])); t = d["track_time_domain"]
assert t["kind"] == "ring" and 0 < t["finite_truncation_dB"] < 0.01, t
assert d["converged"] and d["wheels"][1]["max_dynamic_force_N"] > 0' "$T/fin.json"
then ok; else bad "finite track on the ring: $(cat "$T/fin.err")"; fi
expect_fail 1 "give more supports (--n-supports)" "$W" harmonic --amplitude 0 --track finite --n-supports 41 --moving --speed 20 --load 50kN
expect_fail 1 "the fitted moving track needs the discrete track" "$W" harmonic --amplitude 0 --track finite --moving --speed 20 --time-track fit
fi
expect_fail 1 "must be auto, fit or ring" "$W" harmonic --freq 100 --track discrete --time-track modal
expect_fail 1 "not to the ring track" "$W" harmonic --freq 100 --track discrete --moving --speed 20 --time-track ring --moving-split C
expect_fail 1 "not to the ring track" "$W" harmonic --freq 100 --track discrete --wheels 2 --axle-spacing 2.5 --moving --speed 20 --moving-split C
finish
