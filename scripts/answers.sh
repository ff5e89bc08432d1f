#!/usr/bin/env bash
# Regenerate the answer files of tests/answers (issue 18 section 4) from a built wrsim:
#   scripts/answers.sh [path/to/wrsim]      (default build/wrsim)
# Each line "NAME: ARGS" of tests/answers/cases.txt is run as `wrsim ARGS` and its stdout
# written to tests/answers/NAME.out. Read `git diff tests/answers` before committing: every
# changed number is a changed result, to be listed with its reason in the commit message.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
wrsim=${1:-$root/build/wrsim}
cd "$root/tests/answers"
while IFS= read -r line; do
    case "$line" in '#'*|'') continue ;; esac
    name=${line%%:*}
    read -r -a args <<<"${line#*: }"
    "$wrsim" "${args[@]}" >"$name.out.tmp" 2>/dev/null || {
        echo "answers.sh: $name failed: wrsim ${line#*: }" >&2
        rm -f "$name.out.tmp"
        exit 1
    }
    mv "$name.out.tmp" "$name.out"
done <cases.txt
# answer files whose case is gone
for f in *.out; do
    grep -q "^${f%.out}:" cases.txt || { echo "answers.sh: removing $f (no case)"; rm -f "$f"; }
done
