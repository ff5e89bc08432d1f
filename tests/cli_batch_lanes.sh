#!/usr/bin/env bash
# wrsim batch with harmonic rows in group jobs (their runs side by side in SIMD lanes,
# cli/batch_group.c): results.csv byte for byte that of one process per row (--lanes off),
# every number the command's own --json value (rows run by hand), with rows that lose contact,
# a row that fails in the computation, a row that is not one run (2 wheels: computed on its
# own inside the group) and a row with an out file (not grouped); a group killed half-way
# resumes to the same bytes; a bad row in a group is reported as before. The same for a
# table of random rows (their seed runs in wr_random_run_many lanes).
set -u
W="$1"; SRC="$2"
. "$(dirname "$0")/clilib.sh"
cd "$T"

# by_hand CMD CSV PREFIX ROW..: the command's --json of those rows of CSV (PREFIX<row>.json);
# flat.py: a JSON summary flattened to results.csv's column names (a "...bands" array's
# elements by their nominal frequency or wavelength, others numbered from 1)
by_hand() {
  local cmd=$1 csv=$2 pre=$3 i args; shift 3
  for i in "$@"; do
    args=$(python3 -c "
import csv; r=list(csv.DictReader(open('$csv')))[$i-1]
print(' '.join(f'--{k}={v}' for k,v in r.items() if v))")
    OPENBLAS_NUM_THREADS=1 "$W" "$cmd" $args --json >"$pre$i.json" 2>/dev/null || bad "$cmd row $i by hand"
  done
}
cat >flat.py <<'PY'
def flat(o, p=""):
    if isinstance(o, dict):
        for k, v in o.items(): yield from flat(v, p + k + "_")
    elif isinstance(o, list):
        for i, v in enumerate(o):
            if p.endswith("bands_") and isinstance(v, dict) and "f_Hz" in v:
                yield from flat(v, p + "%gHz_" % v["f_Hz"])
            elif p.endswith("bands_") and isinstance(v, dict) and "lambda_mm" in v:
                yield from flat(v, p + "%gmm_" % v["lambda_mm"])
            else:
                yield from flat(v, p + str(i + 1) + "_")
    else: yield p[:-1], o
PY

python3 - <<'PY'
import math
rows = []
for i in range(40):
    f = 250 * math.pow(2000 / 250, i / 39)
    amp, scale = ("60um", "") if i % 7 == 3 else ("", "4") if i % 5 == 1 else ("", "")
    two = i == 22
    rows.append([f"{f:.6g}", ["25kN", "50kN", "10kN", "75000"][i % 4], amp, scale,
                 "0.005" if i == 17 else "", "2" if two else "", "2.5" if two else "",
                 "30" if two else "", "continuous" if two else "", "h.csv" if i == 30 else ""])
open("h40.csv", "w").write("freq,load,amplitude,amp-scale,t-max,wheels,axle-spacing,speed,track,out\n"
                           + "".join(",".join(r) + "\n" for r in rows))
PY
"$W" batch h40.csv --out on --command harmonic --jobs 2 2>err; rc=$?
[ $rc -eq 2 ] && grep -q "1 of 40 cases failed" err && ok || bad "lanes on (exit $rc): $(cat err)"
"$W" batch h40.csv --out off --command harmonic --jobs 2 --lanes off 2>/dev/null
cmp -s on/results.csv off/results.csv && ok || bad "results.csv differs between --lanes on and off"
"$W" batch h40.csv --out on1 --command harmonic --jobs 1 --threads 2 2>/dev/null
cmp -s on/results.csv on1/results.csv && ok || bad "results.csv depends on --jobs/--threads with lanes"
[ -s on/cases/31/h.csv ] && ok || bad "the out file of row 31"
# rows by hand: every summary number equal (same double) to the command's --json. With one
# OpenBLAS thread, as the batch runs its cases: the 2-wheel track fit (row 23) changes in its
# last digits with OpenBLAS's thread count (so does main's one-process-per-row batch).
by_hand harmonic h40.csv hand 2 4 12 23 40
r=$(python3 - <<'PY'
import csv, json
rows = list(csv.DictReader(open("on/results.csv")))
bad = []
from flat import flat
for i in (2, 4, 12, 23, 40):
    h = dict(flat(json.load(open(f"hand{i}.json"))))
    r = rows[i - 1]
    for k, v in h.items():
        col = k if k not in ("freq", "load") else "summary_" + k
        if isinstance(v, bool): v = int(v)
        if isinstance(v, (int, float)) and float(r[col]) != v: bad.append(f"row {i} {k}")
if not float(rows[1]["loss_of_contact_fraction"]) > 0: bad.append("row 2 should lose contact")
if rows[17]["exit_code"] != "1" or "4 periods" not in rows[17]["error"]: bad.append("row 18 failure")
if rows[22]["wheels_2_max_dynamic_force_N"] == "": bad.append("row 23 two wheels")
print("ok" if not bad else "bad " + ",".join(bad[:8]))
PY
)
[ "$r" = ok ] && ok || bad "grouped rows against the command by hand: $r"

# a bad row among grouped rows: reported with its line, nothing runs
printf 'freq,load\n200,25kN\n300,25kg\n400,\n500,-3kN\n' >bad.csv
"$W" batch bad.csv --out nb --command harmonic 2>err; rc=$?
[ $rc -eq 1 ] && grep -q "line 3 (row 2): harmonic: --load 25kg" err && grep -q "line 5 (row 4): harmonic" err &&
  grep -q "2 of 4 rows are bad" err && [ ! -e nb ] && ok || bad "bad rows in a group (exit $rc): $(cat err)"

# kill -9 with groups half done, then --resume: the same bytes
python3 -c "
print('load,freq')
for l in (20e3, 40e3, 60e3, 80e3):
    for k in range(30): print(f'{l:g},{160 * 1.07 ** k:.5g}')" >k.csv
"$W" batch k.csv --out kfull --command harmonic --jobs 2 --lanes off || bad "uninterrupted batch"
"$W" batch k.csv --out kpart --command harmonic --jobs 1 & pid=$!
for _ in $(seq 3000); do
  n=$(grep -c '^@' kpart/journal 2>/dev/null); [ "${n:-0}" -ge 1 ] && break; sleep 0.005
done
kill -9 $pid; wait $pid 2>/dev/null
n=$(grep -c '^@' kpart/journal)
[ "$n" -ge 1 ] && [ "$n" -lt 120 ] && [ ! -e kpart/results.csv ] && ok || bad "kill half-way: $n of 120 committed"
"$W" batch k.csv --out kpart --command harmonic --resume 2>err || bad "resume failed: $(cat err)"
grep -q "resuming: $n of 120 cases committed" err && ok || bad "resume message: $(cat err)"
cmp -s kfull/results.csv kpart/results.csv && ok || bad "resumed results.csv differs from the uninterrupted run"
# random rows in group jobs: the seed's runs of one-wheel, one-load rows side by side through
# wr_random_run_many (rows on the same model together), the rest on their own in the group:
# seeds, loads, spectra, a contact filter, 3 realisations, another track (its own lanes), two
# wheels (computed on its own), a row that loses contact until no steady response (exit 2).
python3 - <<'PY'
specs = ["corrugated", "intermediate", "tread-braked", "extreme", "iso3095"]
rows = []
for i in range(12):
    spec, load = specs[i % 5], ["25kN", "50kN", "75kN", "100kN"][i % 4]
    if i == 9: spec, load = "extreme", "1kN"
    rows.append([spec, str(1 + 3 * i), load, "3" if i == 5 else "",
                 "continuous" if i in (7, 10) else "", "30" if spec == "iso3095" else "",
                 "hertz" if i == 4 else "", "10", "2" if i == 10 else "", "2.5" if i == 10 else ""])
open("r12.csv", "w").write("spectrum,seed,load,realisations,track,speed,contact-filter,df,wheels,"
                           "axle-spacing\n" + "".join(",".join(r) + "\n" for r in rows))
PY
"$W" batch r12.csv --out ron --command random --jobs 2 2>err; rc=$?
[ $rc -eq 2 ] && grep -q "1 of 12 cases failed" err && ok || bad "random lanes on (exit $rc): $(cat err)"
"$W" batch r12.csv --out roff --command random --jobs 2 --lanes off 2>/dev/null
cmp -s ron/results.csv roff/results.csv && ok || bad "random results.csv differs between --lanes on and off"
by_hand random r12.csv rhand 3 6
r=$(python3 - <<'PY'
import csv, json
rows = list(csv.DictReader(open("ron/results.csv")))
bad, n = [], 0
from flat import flat
for i in (3, 6):
    r = rows[i - 1]
    for k, v in flat(json.load(open(f"rhand{i}.json"))):
        col = "summary_" + k if "summary_" + k in r else k
        if isinstance(v, bool): v = int(v)
        if isinstance(v, (int, float)) and col in r:
            n += 1
            if float(r[col]) != v: bad.append(f"row {i} {k}")
if n < 300: bad.append(f"only {n} numbers compared")
if rows[9]["exit_code"] != "2" or "no steady response" not in rows[9]["error"]: bad.append("row 10")
if rows[10]["wheels_2_max_dynamic_force_N"] == "": bad.append("row 11 two wheels")
print("ok" if not bad else "bad " + ",".join(bad[:8]))
PY
)
[ "$r" = ok ] && ok || bad "grouped random rows against the command by hand: $r"
printf 'spectrum,load\ncorrugated,25kN\ncorrugated,25kg\nnosuch,50kN\nextreme,50kN\n' >rbad.csv
"$W" batch rbad.csv --out rnb --command random 2>err; rc=$?
[ $rc -eq 1 ] && grep -q "line 3 (row 2): random: --load 25kg" err && grep -q "line 4 (row 3): random" err &&
  grep -q "2 of 4 rows are bad" err && [ ! -e rnb ] && ok || bad "bad random rows (exit $rc): $(cat err)"

expect_fail 1 "--lanes maybe: give on or off" "$W" batch k.csv --out x --command harmonic --lanes maybe
finish
