#!/usr/bin/env bash
# Replay every regression input (fuzz/regress/<target>/) and seed (fuzz/corpus/<target>/)
# through its target's replay binary. Usage: replay.sh FUZZ_DIR BIN_DIR TARGET...
set -euo pipefail
src=$1 bin=$2
shift 2
fail=0
for t in "$@"; do
  dirs=()
  for d in "$src/regress/$t" "$src/corpus/$t"; do [ -d "$d" ] && dirs+=("$d"); done
  if [ ${#dirs[@]} -eq 0 ]; then echo "fuzz_regress: $t: no inputs" >&2; fail=1; continue; fi
  printf '%-16s ' "$t"
  if ! "$bin/fuzz_replay_$t" "${dirs[@]}" 2>"$bin/replay_$t.err"; then
    echo "FAILED"; cat "$bin/replay_$t.err" >&2; fail=1
  fi
done
exit $fail
