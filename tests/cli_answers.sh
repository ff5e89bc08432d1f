#!/usr/bin/env bash
# The answer files (issue 18 section 4): every case of tests/answers/cases.txt is run and its
# stdout compared with tests/answers/NAME.out by tests/answers_compare.py (numbers within
# 1e-6 relative plus 1e-9 of the largest number under the same key or column; text exactly).
# A change of any command's result fails here unless the answer file changes with it
# (scripts/answers.sh regenerates them). The comparison itself is checked first: a number
# moved by 1e-5 of itself must fail, one moved by 1e-8 must pass.
W="$1"; ROOT="$2"
. "$ROOT/tests/clilib.sh"
A="$ROOT/tests/answers"; CMP="python3 $ROOT/tests/answers_compare.py"

# the comparer: a moved number, a changed string, a lost key, CSV columns.
# cmp_case pass|fail ANSWER NEW WHAT: the answer and the new text (printf formats) must compare so
cmp_case() {
    printf "$2" >"$T/a"; printf "$3" >"$T/b"
    if $CMP "$T/a" "$T/b" >/dev/null; then r=pass; else r=fail; fi
    [ "$r" = "$1" ] && ok || bad "answers_compare: $4 must $1"
}
J='{"a": %s, "h": [{"f_Hz": 500, "amp_N": 4321.5}, {"f_Hz": 1000, "amp_N": %s}], "s": "%s"}\n'
cmp_case pass "$(printf "$J" 1.0 0.001 x)" "$(printf "$J" 1.000000001 0.0010000001 x)" "1e-9 moves"
cmp_case fail "$(printf "$J" 1.0 0.001 x)" "$(printf "$J" 1.00001 0.001 x)" "a 1e-5 move"
cmp_case fail "$(printf "$J" 1.0 0.001 x)" "$(printf "$J" 1.0 0.001 y)" "a changed string"
cmp_case fail "$(printf "$J" 1.0 0.001 x)" '{"a": 1.0, "h": [{"f_Hz": 500, "amp_N": 4321.5}], "s": "x"}\n' "a lost element"
cmp_case pass '{"steady_state_residual": 1.1e-9}\n' '{"steady_state_residual": 1.1001e-9}\n' "a residual moved by 1e-4"
cmp_case fail '{"steady_state_residual": 1.1e-9}\n' '{"steady_state_residual": 1.2e-9}\n' "a residual moved by 9 %"
C='f_Hz,F_N\n100,1.5e3\n200,%s\n'
cmp_case pass "$(printf "$C" 2.0e-3)" "$(printf "$C" 2.0000001e-3)" "CSV within tolerance"
cmp_case fail "$(printf "$C" 2.0e-3)" "$(printf "$C" 2.1e-3)" "a moved CSV number"
cmp_case fail "$(printf "$C" 2.0e-3)" 'f_Hz,F_N\n100,1.5e3\n' "a lost CSV row"

# every case has its answer file, every answer file its case
n=0
while IFS= read -r line; do
    case "$line" in '#'*|'') continue ;; esac
    name=${line%%:*}
    read -r -a args <<<"${line#*: }"
    n=$((n+1))
    if [ ! -f "$A/$name.out" ]; then bad "$name: no answer file (scripts/answers.sh)"; continue; fi
    if ! "$W" "${args[@]}" >"$T/$name.out" 2>"$T/$name.err"; then
        bad "$name: wrsim ${line#*: } failed: $(tail -1 "$T/$name.err")"; continue
    fi
    if $CMP "$A/$name.out" "$T/$name.out" >"$T/$name.cmp"; then ok
    else bad "$name: wrsim ${line#*: } differs from tests/answers/$name.out:"; head -20 "$T/$name.cmp"; fi
done <"$A/cases.txt"
for f in "$A"/*.out; do
    b=$(basename "$f" .out)
    grep -q "^$b:" "$A/cases.txt" && ok || bad "tests/answers/$b.out has no case in cases.txt"
done
# one answer file per command of `wrsim --help` (batch and reproduce: their own byte tests)
for c in $("$W" --help | awk '/^commands:/{f=1;next} f&&/^  [a-z]/{print $1} f&&/^$/{exit}'); do
    case "$c" in batch|reproduce) continue ;; esac
    grep -q "^$c-" "$A/cases.txt" && ok || bad "command $c has no answer case in tests/answers/cases.txt"
done
[ "$n" -ge 20 ] && ok || bad "only $n answer cases"
finish
