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
mkfifo "$T/fifo"; (timeout 20 cat "$T/fifo" >"$T/fifo.out") & cp=$!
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

# --- the paper's spectra follow --speed: at twice the speed every band moves up one octave
"$W" roughness --spectrum corrugated --bands --out "$T/c140.csv" 2>/dev/null
"$W" roughness --spectrum corrugated --bands --speed 280km/h --out "$T/c280.csv" 2>/dev/null
"$W" roughness --spectrum corrugated --bands --speed 140km/h --out "$T/c140b.csv" 2>/dev/null
python3 - "$T/c140.csv" "$T/c280.csv" <<'PY' && ok || bad "corrugated at 280 km/h is not the 140 km/h spectrum one octave up"
import csv,sys
a=[float(r["level_dB_re_1um"]) for r in csv.DictReader(open(sys.argv[1]))]
b=[float(r["level_dB_re_1um"]) for r in csv.DictReader(open(sys.argv[2]))]
assert len(a)==len(b)==21 and all(abs(b[k]-a[k-3])<1e-9 for k in range(3,21)), (a,b)
PY
cmp -s "$T/c140.csv" "$T/c140b.csv" && ok || bad "corrugated at its own speed (140 km/h) differs from the default"
printf 'f_Hz,level_dB_re_1um\n50,10\n63,10\n' >"$T/fspec.csv"
expect_fail 1 "states no speed: a train speed does not apply" "$W" roughness --spectrum "$T/fspec.csv" --speed 30 --bands
"$W" roughness --help | grep -q "twice the speed every band level moves up one" && ok || bad "roughness --help does not say how --speed maps the paper's spectra"

# --- every CSV starts with its header row (csv.DictReader reads it); provenance in JSON
F="--df 10 --fs 40960"
"$W" roughness --spectrum corrugated $F --out "$T/rs.csv" 2>/dev/null
"$W" random --spectrum corrugated $F --out "$T/rd" >/dev/null 2>&1
"$W" study --spectra corrugated --loads 25kN $F --out "$T/st" >/dev/null 2>&1
"$W" contact --points 5 --out "$T/ct.csv"
python3 - "$T" <<'PY' && ok || bad "a CSV that csv.DictReader cannot read, or missing provenance"
import csv,json,sys,glob,os
T=sys.argv[1]
files=[T+"/rs.csv",T+"/c140.csv",T+"/rd/bands.csv",T+"/rd/history.csv",T+"/st/table.csv",T+"/ct.csv"]+glob.glob(T+"/st/bands_*.csv")
for f in files:
    first=open(f).readline()
    assert not first.startswith("#"), f
    rows=list(csv.DictReader(open(f)))
    assert rows and all(k and k[0].isalpha() for k in rows[0]), (f, list(rows[0]))
m=json.load(open(T+"/rs.meta.json")); assert m["seed"]==1 and m["spectrum"]=="corrugated" and m["reconstructed_tm852_spectrum"]
m=json.load(open(T+"/c140.meta.json")); assert abs(m["rms_250Hz_up_m"]/24.95e-6-1)<1e-3
m=json.load(open(T+"/rd/summary.json")); assert m["seed"]==1 and m["roughness"]=="corrugated"
m=json.load(open(T+"/st/study.json")); assert "RECONSTRUCTED" in m["note"] and m["seed_first"]==1
PY
"$W" roughness --spectrum corrugated --bands --out /dev/stdout >"$T/cs.csv" 2>/dev/null && [ ! -e /dev/stdout.meta.json ] && head -1 "$T/cs.csv" | grep -qx 'f_Hz,level_dB_re_1um' && ok || bad "roughness --bands to stdout"

# --- several loads: a row (or JSON object) per load with load_N; each as the single-load run
"$W" harmonic --freq 180 --load 25kN,50kN --json >"$T/hl2.json"
"$W" harmonic --freq 180 --load 50kN --json >"$T/hl1.json"
python3 - "$T/hl2.json" "$T/hl1.json" <<'PY' && ok || bad "harmonic --load 25kN,50kN"
import json,sys
a=json.load(open(sys.argv[1])); b=json.load(open(sys.argv[2]))
assert [x["load_N"] for x in a]==[25000,50000] and a[1]==b, (a,b)
PY
"$W" sweep --fmin 200 --fmax 250 --load 25kN,50kN --out "$T/sw2.csv"
"$W" sweep --fmin 200 --fmax 250 --load 50kN --out "$T/sw1.csv"
python3 - "$T/sw2.csv" "$T/sw1.csv" <<'PY' && ok || bad "sweep --load 25kN,50kN"
import csv,sys
a=list(csv.DictReader(open(sys.argv[1]))); b=list(csv.DictReader(open(sys.argv[2])))
assert len(a)==4 and [r["load_N"] for r in a]==["25000","25000","50000","50000"]
for r,q in zip(a[2:],b):
    del r["load_N"]; assert r==q, (r,q)
PY
"$W" random --spectrum corrugated $F --load 25kN,50kN --json >"$T/rl2.json" 2>/dev/null
"$W" random --spectrum corrugated $F --load 50kN --json >"$T/rl1.json" 2>/dev/null
python3 - "$T/rl2.json" "$T/rl1.json" <<'PY' && ok || bad "random --load 25kN,50kN"
import json,sys
a=json.load(open(sys.argv[1])); b=json.load(open(sys.argv[2]))
assert [x["load_N"] for x in a]==[25000,50000] and a[1]==b
PY
expect_fail 1 "given twice" "$W" harmonic --freq 180 --load 25kN,25kN

# --- random: results validated, errors name the option given, contradictions refused
expect_fail 2 "--load 100 N: no steady response" "$W" random --spectrum extreme --load 100N $F
# the whole messages: the CLI puts the option, the load and the realisation into the library's
# reason (wr_random_result_check), so a change of the library's wording shows here
expect_fail 2 "^wrsim random: error: --load 100 N: no steady response to report (realisation 1: mean force [0-9.]* N, loss of contact [0-9.]* % of the time[^)]*): the roughness is too large for this load (rms [0-9.]* um = [0-9.]* u0)$" \
  "$W" random --spectrum extreme --load 100N $F --realisations 2 --seed 7
"$W" roughness --spectrum corrugated $F --out "$T/rsw.csv" 2>/dev/null
expect_fail 2 "^wrsim random: error: a band level is not finite: a 1/3-octave band holds no line of the Welch spectrum (its resolution is 1/--welch-segment: lengthen it)$" \
  "$W" random --roughness-file "$T/rsw.csv" --transient 0.02 --welch-segment 0.02
# provenance: a TM 852 spectrum by name or file name is flagged reconstructed, a file whose name
# merely contains one is not (wr_random_spectrum_tm852; before 2026-12-23 a substring counted)
cp "$SRC/data/roughness/extreme.csv" "$T/extreme.csv"
cp "$SRC/data/roughness/extreme.csv" "$T/my-extreme_site.csv"
for sp in extreme:True "$T/extreme.csv:True" corrugated+iso3095:True iso3095:False "$T/my-extreme_site.csv:False"; do
  "$W" random --spectrum "${sp%:*}" --speed 30 $F --json >"$T/prov.json" 2>/dev/null
  [ "$(jget "$T/prov.json" '["reconstructed_tm852_spectrum"]')" = "${sp##*:}" ] && ok ||
    bad "${sp%:*}: reconstructed_tm852_spectrum is not ${sp##*:}"
done
expect_fail 1 "--duration 10000 s: 50000 periods" "$W" random --spectrum corrugated --duration 1e4
expect_fail 1 "seeds would pass 4294967295" "$W" random --spectrum corrugated --seed 4294967295 --realisations 2
expect_fail 1 "--fs 204800 Hz / --df 0.001 Hz" "$W" roughness --spectrum corrugated --df 1e-3
expect_fail 1 "--fs 1e+09 Hz / --df 5 Hz" "$W" roughness --spectrum corrugated --fs 1e9
printf 'f_Hz,level_dB_re_1um\n50,1e300\n5000,1e300\n' >"$T/huge.csv"
expect_fail 1 "outside +-200 dB" "$W" roughness --spectrum "$T/huge.csv" --bands
expect_fail 2 "cannot open" "$W" random --spectrum "$T/missing.csv"
expect_fail 2 "cannot open" "$W" random --roughness-file "$T/missing.csv"
"$W" roughness --spectrum corrugated $F --out "$T/rs.csv" 2>/dev/null
"$W" random --roughness-file "$T/rs.csv" --period 0.1 --json >"$T/rf.json" 2>/dev/null
[ "$(jget "$T/rf.json" '["seed"]')" = None ] && ok || bad "a measured file reports a seed"
"$W" random --roughness-file "$T/rs.csv" --period 0.1 2>/dev/null | head -1 | grep -q seed && bad "text output names a seed for a file" || ok
expect_fail 1 "applies to a synthesised --spectrum" "$W" random --roughness-file "$T/rs.csv" --seed 3
expect_fail 1 "not both" "$W" harmonic --freq 180 --amplitude 1e-5 --amp-scale 3
expect_fail 1 "--fit-den -3: must be" "$W" harmonic --freq 180 --track continuous --fit-den -3
# a one-pole fit of one wheel is refused for a run (issue 17: no fit beyond the limits is used
# silently), and reported by fit, which shows the fit whatever its quality
expect_fail 1 "not accurate enough: rms" "$W" harmonic --freq 200 --track continuous --fit-den 1 --fit-num 0
"$W" fit --track continuous --den 1 --num 0 >/dev/null 2>&1 && ok || bad "fit --den 1 refused"
expect_fail 1 "needs dt <=" "$W" harmonic --freq 180 --load 1e300

# --- non-finite or impossible results refused, naming the option given
expect_fail 1 "--umax 1e+300 m: the Hertz force" "$W" contact --umax 1e300
expect_fail 1 "not both" "$W" contact --load 25kN --loads 25kN,50kN
expect_fail 1 "--speeds 1e+300 m/s: the flat" "$W" flat --speeds 1e300
expect_fail 1 "--tail 10000 s: .* more than 1e8" "$W" flat --speed 20 --tail 1e4
expect_fail 1 "wheel radius R = 1e+300 m: a railway wheel's rolling radius is 0.15..1 m" "$W" flat --speed 20 --wheel-radius 1e300
expect_fail 1 "--realisations -1: must be 1..1000" "$W" reproduce --realisations -1 --out "$T/rp"
python3 -c "print(','.join(['25kN']*70))" >"$T/list"
expect_fail 1 "more than 64 values" "$W" contact --loads "$(cat "$T/list")"
python3 -c "print(','.join(['%.70f' % (1000+i) for i in range(60)]))" >"$T/list"  # over 4096 characters
"$W" contact --points 2 --loads "$(cat "$T/list")" >"$T/l60.csv" && [ "$(head -1 "$T/l60.csv" | tr ',' '\n' | wc -l)" -eq 122 ] \
  && ok || bad "a list option of $(wc -c <"$T/list") characters lost values"
# JSON strings escaped: a file name with a quote and a backslash
"$W" fit --track continuous --save "$T/q\"b\\s.json" >/dev/null
"$W" params --track "$T/q\"b\\s.json" --json | python3 -c "import json,sys; assert json.load(sys.stdin)['track'].endswith('q\"b\\\\s.json')" && ok || bad "params JSON string not escaped"

# --- a failed model build frees its state space (under LeakSanitizer a leak exits 86, not 1)
expect_fail 1 "H(0) = -1.01018e-08 m/N must be positive" "$W" params --track-b 3.28e-6,1.87e-2,23.6,-3.97e4
expect_fail 1 "must be positive" "$W" harmonic --freq 180 --track-b 3.28e-6,1.87e-2,23.6,-3.97e4

finish
