#!/usr/bin/env bash
# Progress on stderr when no terminal is attached (issue 21): wrsim batch ends with its summary
# line and keeps progress out of its cases' messages; a multi-wheel sweep reports its rows and
# receptance --effective its frequencies, in order, with a final summary, and the results do
# not change (WRSIM_PROGRESS=every reports every step; =0 silences everything).
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"
cd "$T" || exit 1
printf 'freq\n180\n250\n300\n' > c.csv
"$W" batch c.csv --out b1 --command harmonic 2>b1.err || bad "batch failed: $(cat b1.err)"
grep -q '^wrsim batch: 3/3 cases in [0-9.]* s$' b1.err && ok || bad "no batch summary line: $(cat b1.err)"
WRSIM_PROGRESS=0 "$W" batch c.csv --out b2 --command harmonic 2>b2.err || bad "batch (silent) failed"
[ ! -s b2.err ] && ok || bad "WRSIM_PROGRESS=0 batch printed: $(cat b2.err)"
cmp -s b1/results.csv b2/results.csv && ok || bad "progress changed results.csv"
# a failing case: its error cell holds the message, not progress lines
printf 'freq,t-max\n200,\n200,0.05\n' > f.csv  # row 2: no steady state within 0.05 s
WRSIM_PROGRESS=every "$W" batch f.csv --out b3 --command harmonic 2>/dev/null
python3 - b3/results.csv <<'PY' && ok || bad "error cell: $(cut -c1-300 b3/results.csv)"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
e = rows[1]['error']
sys.exit(0 if e and 'steady' in e and '%)' not in e and 'cases in' not in e else 1)
PY
# a 2-wheel sweep: every row reported in order, then the summary; results unchanged
S="sweep --wheels 2 --axle-spacing 2.5 --excite 1 --track continuous --fmin 200 --fmax 400"
WRSIM_PROGRESS=every "$W" $S >s1.out 2>s1.err || bad "sweep failed: $(cat s1.err)"
WRSIM_PROGRESS=0 "$W" $S >s0.out 2>s0.err || bad "sweep (silent) failed"
cmp -s s1.out s0.out && ok || bad "progress changed the sweep's output"
grep -q '^wrsim sweep: 0/4 rows (0 %)' s1.err && grep -q '^wrsim sweep: 3/4 rows (75 %)' s1.err &&
  grep -q '^wrsim sweep: 4/4 rows in' s1.err && ok || bad "sweep progress: $(grep 'wrsim sweep' s1.err)"
grep -q 'wrsim sweep: [0-9]*/' s0.err && bad "WRSIM_PROGRESS=0 sweep printed progress" || ok
# receptance --effective: the frequencies in chunks, the same numbers
R="receptance --track continuous --wheels 2 --axle-spacing 2.5 --effective --points 40"
WRSIM_PROGRESS=every "$W" $R >r1.out 2>r1.err || bad "receptance failed: $(cat r1.err)"
WRSIM_PROGRESS=0 "$W" $R >r0.out 2>/dev/null || bad "receptance (silent) failed"
cmp -s r1.out r0.out && ok || bad "progress changed the receptance"
[ "$(grep -c '^wrsim receptance: [0-9]*/40 frequencies (' r1.err)" -eq 20 ] &&
  grep -q '^wrsim receptance: 40/40 frequencies in' r1.err && ok || bad "receptance progress: $(cat r1.err)"
# short runs stay quiet without WRSIM_PROGRESS (lines start after 2 s)
t0=$(date +%s.%N); "$W" $S >/dev/null 2>s2.err; t1=$(date +%s.%N)
if python3 -c "import sys; sys.exit(0 if $t1 - $t0 < 1.5 else 1)"; then
  grep -q 'wrsim sweep: [0-9]' s2.err && bad "a short sweep printed progress" || ok
fi  # (a slow machine or the sanitizers: the run is not short, its lines are right)
finish
