#!/usr/bin/env bash
# Distance-sampled roughness files (issue 8): `random --roughness-file X.csv --speed V` with
# header x_m,roughness_um gives the same result as the time series t = x/V (t_s,roughness_m):
# every number of the JSON summary agrees within 1e-9 relative, levels within 1e-6 dB (t = x/V
# and um -> m differ from the time file by rounding only), and the summary says which kind was
# read; at another speed the result changes.
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"
python3 - "$T" <<'PY'
import math, sys
d = sys.argv[1]; n, fs, V = 16384, 40960.0, 27.5
r = [18e-6*math.sin(2*math.pi*212*i/fs) + 4e-6*math.sin(2*math.pi*1330*i/fs + 0.3) for i in range(n)]
with open(d + '/t.csv', 'w') as f:
    f.write('t_s,roughness_m\n'); f.writelines('%.17g,%.17g\n' % (0.125 + i/fs, r[i]) for i in range(n))
with open(d + '/x.csv', 'w') as f:
    f.write('x_m,roughness_um\n'); f.writelines('%.17g,%.17g\n' % ((0.125 + i/fs)*V, 1e6*r[i]) for i in range(n))
PY
A="--transient 0.1 --welch-segment 0.1 --json"  # 10 Hz lines: every band from 50 Hz has one
"$W" random --roughness-file "$T/t.csv" $A >"$T/t.json" || bad "time-sampled file failed"
"$W" random --roughness-file "$T/x.csv" --speed 27.5 $A >"$T/x.json" || bad "distance-sampled file failed"
"$W" random --roughness-file "$T/x.csv" --speed 120km/h $A >"$T/x99.json" || bad "distance-sampled file at 120 km/h failed"
r=$(python3 - "$T" <<'PY'
import json, sys
d = sys.argv[1]
t, x, x99 = (json.load(open(d + f)) for f in ('/t.json', '/x.json', '/x99.json'))
bad = []
def cmp(a, b, path):
    if isinstance(a, dict):
        for k in a:
            if k not in ('roughness', 'roughness_sampled', 'speed_m_s'): cmp(a[k], b[k], path + '.' + k)
    elif isinstance(a, list):
        for i, (u, v) in enumerate(zip(a, b)): cmp(u, v, '%s[%d]' % (path, i))
    elif isinstance(a, float) and b is not None:
        # levels in dB: 1e-6 dB (a band without roughness holds only rounding noise, whose
        # level moves by ~1e-9 dB); everything else 1e-9 relative
        tol = 1e-6 if path.endswith('_dB') else 1e-9 * max(abs(a), abs(b), 1e-300) + 1e-12
        if abs(a - b) > tol: bad.append('%s: %r vs %r' % (path, a, b))
    elif a != b: bad.append('%s: %r vs %r' % (path, a, b))
cmp(t, x, '')
if x['roughness_sampled'] != 'distance' or x['speed_m_s'] != 27.5: bad.append('x.json kind/speed')
if t['roughness_sampled'] != 'time' or t['speed_m_s'] is not None: bad.append('t.json kind/speed')
# another speed is another excitation (the 212 Hz line moves to 257 Hz): the result must differ
if abs(x99['max_force_N'] - x['max_force_N']) < 1e-6 * x['max_force_N']: bad.append('speed ignored')
print('ok' if not bad else '; '.join(bad[:5]))
PY
)
[ "$r" = ok ] && ok || bad "x-sampled vs t-sampled: $r"
finish
