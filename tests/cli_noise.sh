#!/usr/bin/env bash
# CLI tests of wrsim emission and wrsim impact (docs/noise.md): the CNOSSOS reference case, the
# band table, per-metre levels, an impact row written by 'impact' and read by 'emission', the
# non-linear correction's verdict, and the usage/I-O errors.
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"

# NoiseModelling's reference case (SNCF-BB66400, 80 km/h; see tests/test_noise.c): 98.6704 dB at 50 Hz
"$W" emission --speed 80km/h --axles 4 --wheel-roughness cnossos:3 --contact-filter cnossos:6 \
  --vehicle-transfer cnossos:6 --track-transfer cnossos:7 --rail-roughness cnossos:3 --impact cnossos:1 \
  --json >"$T/e.json" 2>"$T/err" || bad "emission --json: $(cat "$T/err")"
python3 - "$T/e.json" <<'PY' && ok || bad "emission JSON"
import json,sys
d=json.load(open(sys.argv[1])); b=d["bands"]
assert len(b)==24 and b[0]["f_Hz"]==50 and b[-1]["f_Hz"]==10000
assert abs(b[0]["lw_rolling_dB_re_1pW"]-98.6704)<1e-3, b[0]
assert "lw_superstructure_dB_re_1pW" not in b[0] and "lw_bridge_dB_re_1pW" not in b[0] and "lw_per_metre_dB_re_1pW_m" not in b[0]
assert d["impact"]["source"]=="cnossos:1" and "lw_rolling_dBA_re_1pW" in d
PY
"$W" emission --speed 100km/h --flow 12 --superstructure-transfer cnossos:3 --bridge cnossos:4 --json >"$T/f.json" && ok || bad "emission --flow"
python3 - "$T/f.json" <<'PY' && ok || bad "per-metre levels"
import json,sys,math
d=json.load(open(sys.argv[1])); b=d["bands"][10]
tot=10*math.log10(10**(b["lw_rolling_dB_re_1pW"]/10)+10**(b["lw_bridge_dB_re_1pW"]/10))
assert abs(b["lw_per_metre_dB_re_1pW_m"]-(tot+10*math.log10(12/(1000*100))))<1e-9
assert "lw_superstructure_dBA_re_1pW" in d and "lw_per_metre_dBA_re_1pW_m" in d
PY
"$W" emission --speed 80km/h --out "$T/e.csv" >/dev/null && ok || bad "emission --out"
head -1 "$T/e.csv" | grep -qx 'f_Hz,f_centre_Hz,roughness_total_dB_re_1um,lw_track_dB_re_1pW,lw_vehicle_dB_re_1pW,lw_rolling_dB_re_1pW,lw_track_dBA_re_1pW,lw_vehicle_dBA_re_1pW,lw_rolling_dBA_re_1pW' && ok || bad "emission CSV header: $(head -1 "$T/e.csv")"
[ "$(wc -l <"$T/e.csv")" -eq 26 ] && ok || bad "emission CSV rows"
# the A-weighted bands are L + A(f), and the "total" row holds the JSON's A-weighted totals
"$W" emission --speed 80km/h --json >"$T/e80.json"
python3 - "$T/e.csv" "$T/e80.json" <<'PY' && ok || bad "emission CSV A-weighting or totals"
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
d = json.load(open(sys.argv[2]))
A = {50: -30.2, 1000: 0.0, 10000: -2.5}  # IEC 61672-1 1/3-octave A-weights
for r in rows[:-1]:
    f = float(r['f_Hz'])
    if f in A: assert abs(float(r['lw_rolling_dBA_re_1pW']) - float(r['lw_rolling_dB_re_1pW']) - A[f]) < 1e-3, r
tot = rows[-1]
assert tot['f_Hz'] == 'total' and tot['lw_rolling_dB_re_1pW'] == ''
for k in ('lw_track', 'lw_vehicle', 'lw_rolling'):
    assert abs(float(tot[k + '_dBA_re_1pW']) - d[k + '_dBA_re_1pW']) < 1e-4, k
    e = 10 * math.log10(sum(10 ** (float(r[k + '_dBA_re_1pW']) / 10) for r in rows[:-1]))
    assert abs(e - d[k + '_dBA_re_1pW']) < 1e-3, (k, e)
PY

# impact -> CNOSSOS impact-roughness row -> emission
"$W" impact --flat 50mm --speed 80km/h --load 50kN --out "$T/flat.csv" >"$T/imp.txt" 2>"$T/err" || bad "impact --flat: $(cat "$T/err")"
grep -q "peak force" "$T/imp.txt" && ok || bad "impact summary"
[ "$(head -1 "$T/flat.csv")" = "$(head -1 "$SRC/data/cnossos-eu/impact_roughness.csv" | tr -d "\r")" ] && ok || bad "impact CSV header differs from the CNOSSOS table's"
"$W" emission --speed 80km/h --impact "$T/flat.csv" --json >"$T/fi.json" 2>"$T/err" || bad "emission --impact FILE: $(cat "$T/err")"
python3 - "$T/fi.json" "$T/e.json" <<'PY' && ok || bad "flat impact raises the emission"
import json,sys
d=json.load(open(sys.argv[1])); e=json.load(open(sys.argv[2]))
assert abs(d["impact_joint_density_per_100m"]-100/(2*3.141592653589793*0.46))<1e-3
assert d["lw_rolling_dBA_re_1pW"]>e["lw_rolling_dBA_re_1pW"]+1
PY
"$W" impact --joint step:-1mm:8mm --speed 100km/h --joint-density 2 --json >"$T/j.json" 2>"$T/err" && ok || bad "impact --joint: $(cat "$T/err")"
python3 -c "
import json; d=json.load(open('$T/j.json'))
assert d['impacts_per_100m']==2 and d['max_force_over_load']>1.2
assert len(d['wavelength_bands'])==35 and any(w['computed'] for w in d['wavelength_bands'])" && ok || bad "joint JSON"
"$W" impact --dip 1mm:0.6m --speed 100km/h --out "$T/dip.csv" >/dev/null 2>&1 && ok || bad "impact --dip"

# the non-linear correction: smooth roughness at 50 kN is linear; bands above 5 kHz uncorrected
"$W" emission --speed 100km/h --nonlinear --load 50kN --realisations 2 --json >"$T/nl.json" 2>"$T/err" || bad "emission --nonlinear: $(cat "$T/err")"
python3 - "$T/nl.json" <<'PY' && ok || bad "non-linear JSON"
import json,sys
d=json.load(open(sys.argv[1])); n=d["nonlinear"]
assert n["linear_adequate"] is True and n["rms_criterion_linear"] is True and n["wheels_per_rail"]==1
b=d["bands"]; assert b[20]["delta_LF_dB"] is not None and b[21]["delta_LF_dB"] is None
assert abs(b[5]["lw_rolling_dB_re_1pW"]-b[5]["lw_rolling_linear_dB_re_1pW"]-b[5]["delta_LF_dB"])<1e-9
PY
"$W" emission --speed 100km/h --nonlinear --load 50kN --realisations 2 | grep -q "verdict: the linear method is ADEQUATE" && ok || bad "verdict line"

expect_fail 1 "--speed is required" "$W" emission
expect_fail 1 "no row with id 42" "$W" emission --speed 80 --track-transfer cnossos:42
expect_fail 1 "expected cnossos:<id>" "$W" emission --speed 80 --wheel-roughness cnossos:abc
expect_fail 2 "cannot open" "$W" emission --speed 80 --impact "$T/none.csv"
expect_fail 1 "incomplete row" "$W" emission --speed 80 --impact cnossos:0
expect_fail 1 "--joint-density applies" "$W" emission --speed 80 --joint-density 2
expect_fail 1 "--interp cubic" "$W" emission --speed 80 --interp cubic
expect_fail 1 "speed v = -3 m/s" "$W" emission --speed -3
expect_fail 1 "give one of --flat, --joint or --dip" "$W" impact --speed 20
expect_fail 1 "give one of --flat, --joint or --dip" "$W" impact --speed 20 --flat 50mm --joint step:1mm
expect_fail 1 "expected step:H" "$W" impact --speed 20 --joint 2mm
expect_fail 1 "could not follow" "$W" impact --speed 20 --dip 5mm:0.2m
expect_fail 1 "--speed is required" "$W" impact --flat 50mm
finish
