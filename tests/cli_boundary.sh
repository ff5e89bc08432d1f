#!/usr/bin/env bash
# CLI tests of wrsim's boundary (issue 8): case files mean what the command line means, every
# output target is written safely, every write failure is an error, exit codes are 1 for usage
# and 2 for computation or I/O failures. Each block reproduces one defect of the issue.
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"
jget() { python3 -c "import json,sys; d=json.load(open('$1')); v=d$2; print(float(v) if isinstance(v,(int,float)) and not isinstance(v,bool) else v)"; }

# --- case files: text values kept, sections per command, right line numbers, bounded input
printf 'track = continuous\ncontact = linear\n' >"$T/text.ini"
"$W" params --case "$T/text.ini" --json >"$T/p1.json" 2>/dev/null || bad "text-valued case keys: params failed"
"$W" params --track continuous --contact linear --json >"$T/p2.json" 2>/dev/null
cmp -s "$T/p1.json" "$T/p2.json" && ok || bad "case file 'track = continuous' differs from --track continuous"
[ "$(jget "$T/p1.json" '["contact"]')" = linear ] && ok || bad "case contact = linear lost"
printf 'bogus1 = 1\nload = 3\nbogus3 = 3\n' >"$T/b.ini"
expect_fail 1 "b.ini:1: unknown parameter 'bogus1'" "$W" params --case "$T/b.ini"
printf 'load = 30kN\n\nwheel-mass = x\nbogus = 3\n' >"$T/b2.ini"
expect_fail 1 "b2.ini:3: wheel-mass = x" "$W" params --case "$T/b2.ini"
printf '[harmonic]\nload = 50kN\n[sweep]\nload = 10kN\n' >"$T/sec.ini"
"$W" harmonic --freq 180 --case "$T/sec.ini" --json >"$T/h.json" && [ "$(jget "$T/h.json" '["load_N"]')" = 50000.0 ] \
  && ok || bad "[harmonic] section not applied to harmonic (or [sweep] applied)"
printf '[harmnoic]\nload = 50kN\n' >"$T/sec2.ini"
expect_fail 1 "sec2.ini:2: unknown section \[harmnoic\]" "$W" harmonic --freq 180 --case "$T/sec2.ini"
expect_fail 2 "is a directory" "$W" params --case "$T"
expect_fail 1 "longer than 1048576 bytes" timeout 10 "$W" params --case /dev/zero
python3 -c "print('load = 25kN\n\n; ' + 'x'*5000 + '\n')" >"$T/long.ini"
expect_fail 1 "long.ini:3: line longer than 4096 characters" "$W" params --case "$T/long.ini"
python3 -c "print('; comment\ntrack-b = ' + ','.join(['3.28e-6','1.87e-2','23.6','3.97e4']) + ' '*300)" >"$T/long2.ini"
"$W" params --case "$T/long2.ini" >/dev/null && ok || bad "a 330-character case line refused"
printf 'load = 25kN\n\0\n' >"$T/nul.ini"
expect_fail 1 "nul.ini:2: a NUL byte" "$W" params --case "$T/nul.ini"
expect_fail 1 "did you mean '--load'" "$W" params --lod 3
printf 'wheel-mas = 3\n' >"$T/dym.ini"
expect_fail 1 "did you mean '--wheel-mass'" "$W" params --case "$T/dym.ini"

# --- output targets: - and /dev/stdout are stdout; FIFOs and symlinks written through
"$W" contact --points 3 --out - >"$T/dash.csv" && [ "$(wc -l <"$T/dash.csv")" -eq 4 ] && ok || bad "--out - is not stdout"
"$W" contact --points 3 --out /dev/stdout >"$T/ds.csv" && [ "$(wc -l <"$T/ds.csv")" -eq 4 ] && ok || bad "--out /dev/stdout"
mkfifo "$T/fifo"; (cat "$T/fifo" >"$T/fifo.out") & cp=$!
"$W" contact --points 3 --out "$T/fifo"; wait $cp
[ -p "$T/fifo" ] && [ "$(wc -l <"$T/fifo.out")" -eq 4 ] && ok || bad "a FIFO target was replaced or not written"
echo old >"$T/target.csv"; ln -s target.csv "$T/link.csv"
"$W" contact --points 3 --out "$T/link.csv"
[ -L "$T/link.csv" ] && [ "$(wc -l <"$T/target.csv")" -eq 4 ] && ok || bad "a symlink target was replaced"
expect_fail 2 "cannot write '/dev/full': No space left" "$W" contact --out /dev/full
expect_fail 2 "it is a directory" "$W" contact --out "$T"
# a stale temporary of a killed run (dead pid, old) is removed; a live or young one is kept
touch "$T/o.csv.tmp.999999999.abcdef" "$T/o.csv.tmp.$$.abcdef" "$T/o.csv.tmp.999999998.ghijkl"
touch -d '2 hours ago' "$T/o.csv.tmp.999999999.abcdef" "$T/o.csv.tmp.$$.abcdef"
"$W" contact --points 3 --out "$T/o.csv" 2>"$T/err"
[ ! -e "$T/o.csv.tmp.999999999.abcdef" ] && [ -e "$T/o.csv.tmp.$$.abcdef" ] && [ -e "$T/o.csv.tmp.999999998.ghijkl" ] \
  && grep -q "removed the stale temporary" "$T/err" && ok || bad "stale temporary cleanup: $(ls "$T" | grep o.csv)"

# --- a write that fails is an error (exit 2, message), on stdout as in files
for c in "params" "params --json" "harmonic --freq 180" "harmonic --freq 180 --json" "contact --points 5" \
         "sweep --fmin 200 --fmax 200" "flat --speed 20" "flat --speed 20 --json" "fit --json" "fit" \
         "receptance --points 20" "roughness --spectrum corrugated" "--help" "params --help"; do
  "$W" $c >/dev/full 2>"$T/err"; rc=$?
  [ "$rc" -eq 2 ] && grep -q "No space left" "$T/err" && ok || bad "$c >/dev/full -> exit $rc: $(cat "$T/err")"
done

# --- harmonic steady state at round-off: 1, 5, 8 Hz and 1 kN at 180 Hz converge; linear = eq. (1)
for f in 1 5 8; do
  "$W" harmonic --freq $f --contact linear --amplitude 1e-6 --json >"$T/hl.json" 2>"$T/err" || { bad "harmonic --freq $f: $(cat "$T/err")"; continue; }
  python3 - "$T/hl.json" <<'PY' && ok || bad "harmonic --freq $f linear differs from eq. (1)"
import json,sys
d=json.load(open(sys.argv[1]))
assert d["converged"] and abs(d["max_dynamic_force_N"]/d["max_force_eq1_N"]-1) < 1e-6, d
PY
  "$W" harmonic --freq $f >/dev/null 2>"$T/err" && ok || bad "harmonic --freq $f (hertz): $(cat "$T/err")"
done
"$W" harmonic --load 1kN --freq 180 >/dev/null 2>"$T/err" && ok || bad "harmonic --load 1kN --freq 180: $(cat "$T/err")"
expect_fail 1 "maximum simulated time = 1e+18 s" "$W" harmonic --freq 180 --t-max 1e18

finish
