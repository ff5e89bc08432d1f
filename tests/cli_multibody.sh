#!/bin/bash
# Several wheels, wheel modes, suspension and bogie from the CLI (issue 9; docs/multibody.md
# "From the command line"). Usage: cli_multibody.sh WRSIM SRCDIR
W="$1"; S="$2"
. "$S/tests/clilib.sh"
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
e = max(abs(b['level_lin_dB'] - b['level_eq1_dB']) for w in d['wheels'] for b in w['bands'])
print('max |lin - eq1| =', e, 'dB'); sys.exit(0 if e < 0.01 else 1)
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
finish
