#!/usr/bin/env bash
# wrsim batch on 2 MPI ranks (mpirun, oversubscribed as this machine may have fewer cores):
# results.csv equals the single-process result byte for byte, including per-case files.
set -u
W="$1"; SRC="$2"; MPIEXEC="$3"
. "$(dirname "$0")/clilib.sh"
cd "$T"
python3 -c "
print('command,load,freq,spectrum,seed,out')
for l in (20e3, 40e3):
    for f in (200, 315): print(f'harmonic,{l:g},{f},,,')
print('random,25kN,,corrugated,2,r')" >m.csv
"$W" batch m.csv --out one --jobs 1 2>err || bad "single process: $(cat err)"
root=""; [ "$(id -u)" -eq 0 ] && root="--allow-run-as-root"
"$MPIEXEC" $root --oversubscribe -np 2 "$W" batch m.csv --out two --jobs 1 2>err || bad "mpirun -np 2: $(cat err)"
cmp -s one/results.csv two/results.csv && ok || bad "2-rank results.csv differs from one process"
cmp -s one/cases/5/r/bands.csv two/cases/5/r/bands.csv && ok || bad "2-rank case files differ"
[ "$(grep -c '^@' two/journal)" -eq 5 ] && ok || bad "journal of the 2-rank run"
# a bad row is refused on every rank, nothing is created
printf 'load,freq\n25kN,\n' >bad.csv
"$MPIEXEC" $root --oversubscribe -np 2 "$W" batch bad.csv --out nb --command harmonic 2>err; rc=$?
[ $rc -eq 1 ] && grep -q "line 2 (row 1): harmonic: --freq is required" err && [ ! -e nb ] && ok ||
  bad "2-rank bad row (exit $rc): $(cat err)"
finish
