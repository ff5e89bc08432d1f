#!/usr/bin/env bash
# Measured data (issue 21 part 1) on the command line: `roughness --analyse` of a profile of
# three lines (two sines of known amplitude, one zero line) gives each sine's r.m.s. level in its
# band within 0.2 dB and the energy average of the lines; its spectrum CSV goes straight into
# `random --spectrum FILE` and `emission --rail-roughness FILE`, its CNOSSOS row (--format
# cnossos) into `emission` with the same result; rounded and unit-named series load in
# `random --roughness-file`, a jittered one is refused naming --resample and runs with it;
# `cnossos-rail` and `cnossos:4` address the same table both ways.
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"
python3 - "$T" <<'PY'
import math, sys
d = sys.argv[1]
n, dx = 4000, 0.25e-3
with open(d + '/p.csv', 'w') as f:
    f.write('# three lines of a rail head\nx_mm,left_um,centre_um,right_um\n')
    for i in range(n):
        x = i * dx
        f.write('%.2f,%.6f,%.6f,%.6f\n' % (1e3 * x, 8 * math.sin(2 * math.pi * x / 0.02 + 0.4),
                                             0.0, 4 * math.sin(2 * math.pi * x / 0.005)))
fs, V = 40960.0, 30.0
with open(d + '/x4.csv', 'w') as f:  # x in metres with 4 decimals... at a 0.5 mm step
    f.write('x_m,roughness_um\n')
    for i in range(16384):
        x = i * 0.0005
        f.write('%.4f,%.6f\n' % (x, 10 * math.sin(2 * math.pi * x / 0.04)))
with open(d + '/xmm.csv', 'w') as f:
    f.write('x_mm,roughness_um\n')
    for i in range(16384):
        x = i * 0.0005
        f.write('%.1f,%.6f\n' % (1e3 * x, 10 * math.sin(2 * math.pi * x / 0.04)))
with open(d + '/xj.csv', 'w') as f:
    f.write('x_m,roughness_um\n')
    for i in range(16384):
        x = i * 0.0005 + (0.0001 * math.sin(1.3 * i) if 0 < i < 16383 else 0)
        f.write('%.7f,%.6f\n' % (x, 10 * math.sin(2 * math.pi * x / 0.04)))
PY
"$W" roughness --analyse "$T/p.csv" --json >"$T/a.json" 2>"$T/a.err" || bad "analyse failed: $(cat "$T/a.err")"
r=$(python3 - "$T/a.json" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
bad = []
b = {x['lambda_mm']: x for x in d['bands']}
want20, want5 = 20 * math.log10(8 / math.sqrt(2)), 20 * math.log10(4 / math.sqrt(2))
l20, l5 = b[20]['lines_dB_re_1um'][0], b[5]['lines_dB_re_1um'][2]
if abs(l20 - want20) > 0.2: bad.append('20 mm line: %.3f vs %.3f dB' % (l20, want20))
if abs(l5 - want5) > 0.2: bad.append('5 mm line: %.3f vs %.3f dB' % (l5, want5))
avg = 10 * math.log10(sum(10 ** (v / 10) for v in b[20]['lines_dB_re_1um'] if v is not None) / 3)
if abs(b[20]['level_dB_re_1um'] - avg) > 1e-9: bad.append('energy average %r vs %r' % (b[20]['level_dB_re_1um'], avg))
if d['lines'] != 3 or d['line_names'] != ['left', 'centre', 'right']: bad.append('lines %r' % d['line_names'])
if d['bands'][0]['lambda_mm'] != 100 or d['bands'][-1]['lambda_mm'] != 0.8: bad.append('range')
print('; '.join(bad) if bad else 'ok %.3f %.3f' % (l20, l5))
PY
)
case "$r" in ok*) ok ;; *) bad "analyse: $r" ;; esac
"$W" roughness --analyse "$T/p.csv" --out "$T/spec.csv" 2>/dev/null || bad "analyse --out failed"
head -4 "$T/spec.csv" | grep -q '^wavelength_m,level_dB_re_1um$' && ok || bad "spectrum CSV header"
"$W" roughness --analyse "$T/p.csv" --format cnossos --out "$T/row.csv" 2>/dev/null || bad "analyse --format cnossos failed"
head -1 "$T/row.csv" | grep -q '^id,Description,Reference,lambda_2000mm' && ok || bad "CNOSSOS row header: $(head -1 "$T/row.csv")"
# the measured rail into random, and into emission both ways
"$W" random --spectrum "$T/spec.csv" --speed 30 --duration 0.2 --json >"$T/r.json" 2>"$T/r.err" && ok || bad "random --spectrum measured: $(cat "$T/r.err")"
e1=$("$W" emission --speed 100km/h --rail-roughness "$T/spec.csv" --json | python3 -c "import json,sys; print(json.load(sys.stdin)['lw_rolling_dBA_re_1pW'])")
e2=$("$W" emission --speed 100km/h --rail-roughness "$T/row.csv" --json | python3 -c "import json,sys; print(json.load(sys.stdin)['lw_rolling_dBA_re_1pW'])")
# the row is written with 2 decimals: 0.01 dB per band at most
near "$e1" "$e2" 0.01 && ok || bad "emission: spectrum $e1 vs its CNOSSOS row $e2 dB(A)"
e3=$("$W" emission --speed 100km/h --rail-roughness cnossos-rail --json | python3 -c "import json,sys; print(json.load(sys.stdin)['lw_rolling_dBA_re_1pW'])")
e4=$("$W" emission --speed 100km/h --rail-roughness cnossos:4 --json | python3 -c "import json,sys; print(json.load(sys.stdin)['lw_rolling_dBA_re_1pW'])")
[ "$e3" = "$e4" ] && ok || bad "emission cnossos-rail $e3 vs cnossos:4 $e4"
b3=$("$W" roughness --spectrum cnossos-rail:4 --speed 30 --bands 2>/dev/null | md5sum)
b4=$("$W" roughness --spectrum cnossos-rail --speed 30 --bands 2>/dev/null | md5sum)
[ "$b3" = "$b4" ] && ok || bad "roughness --spectrum cnossos-rail:4 differs from cnossos-rail"
# series: rounded and unit-named records load and agree; a jittered one needs --resample
R="--transient 0.05 --welch-segment 0.1 --json"
"$W" random --roughness-file "$T/x4.csv" --speed 30 $R >"$T/x4.json" 2>"$T/x4.err" && ok || bad "4-decimal x: $(cat "$T/x4.err")"
"$W" random --roughness-file "$T/xmm.csv" --speed 30 $R >"$T/xmm.json" 2>"$T/xmm.err" && ok || bad "x_mm: $(cat "$T/xmm.err")"
cmp -s <(python3 -c "import json; d=json.load(open('$T/x4.json')); d.pop('roughness'); print(d)") \
       <(python3 -c "import json; d=json.load(open('$T/xmm.json')); d.pop('roughness'); print(d)") \
  && ok || bad "x_m (4 decimals) and x_mm give different results"
expect_fail 1 "non-uniform sampling" "$W" random --roughness-file "$T/xj.csv" --speed 30 $R
grep -q -- "--resample" "$T/err" && ok || bad "the refusal does not name --resample"
"$W" random --roughness-file "$T/xj.csv" --speed 30 --resample $R >"$T/xj.json" 2>"$T/xj.err" && ok || bad "--resample failed"
grep -q "resampled onto the mean interval" "$T/xj.err" && ok || bad "no resampling note: $(cat "$T/xj.err")"
python3 -c "import json,sys; d=json.load(open('$T/xj.json')); sys.exit(0 if d['roughness_resampled'] is True else 1)" && ok || bad "JSON lacks roughness_resampled"
# refusals
expect_fail 1 "does not apply to --analyse" "$W" roughness --analyse "$T/p.csv" --spectrum iso3095
expect_fail 1 "applies to --analyse" "$W" roughness --spectrum iso3095 --speed 30 --average level
expect_fail 1 "x_m or x_mm" "$W" roughness --analyse "$T/spec.csv"
expect_fail 1 "unknown (energy or level)" "$W" roughness --analyse "$T/p.csv" --average rms
# a line of zeros has no level: refused for the spectrum (the JSON gives null); stdout twice
python3 -c "
open('$T/z.csv', 'w').write('x_mm,a_um\n' + ''.join('%.2f,0\n' % (0.25 * i) for i in range(4000)))"
expect_fail 1 "has no level" "$W" roughness --analyse "$T/z.csv" --out "$T/z_spec.csv"
[ ! -e "$T/z_spec.csv" ] && ok || bad "a spectrum without levels was written"
expect_fail 1 "both write to stdout" "$W" roughness --analyse "$T/p.csv" --json --out -
# a gap is named as a gap, with or without --resample
python3 -c "
xs = [0.5 * i for i in range(200) if not 100 <= i < 104]
open('$T/g.csv', 'w').write('x_mm,a_um\n' + ''.join('%.1f,1\n' % x for x in xs))"
expect_fail 1 "a gap of 2.5 mm" "$W" roughness --analyse "$T/g.csv"
finish
