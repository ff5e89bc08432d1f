#!/usr/bin/env bash
# Module boundaries (issue 10, part 3). cmake/modules.cmake declares, per src/<module>/, the
# modules whose internal headers (src/<dep>/*.h, included as "<dep>/<name>.h") it may include;
# the build makes an undeclared one fail to compile. This test checks the same graph from the
# sources, so a boundary cannot be dodged:
#   - every src/<module>/ has a wr_module() line and every wr_module() a src/ folder;
#   - no #include "../..." under src/ (a relative path bypasses the per-module include roots);
#   - every #include "<other>/..." in src/<module>/*.c is declared in DEPS or PUBLIC_DEPS (or in
#     PUBLIC_DEPS of a declared module), every one in src/<module>/*.h in PUBLIC_DEPS;
#   - no declared dependency is unused (the table in docs/architecture.md stays true).
# usage: modules.sh SOURCE_DIR                 check the tree
#        modules.sh --selftest SOURCE_DIR      show that each check fails on a broken copy
#        modules.sh --compile CC DIRS SOURCE_DIR
#            DIRS: ';'-separated include directories of the wrsim_system target; a file including
#            "fit/fit_internal.h" (declared) must compile, "model/model_internal.h" must not.
#        modules.sh --calls OBJ_DIR SOURCE_DIR
#            OBJ_DIR: the build's CMakeFiles/. The modules whose functions each module's objects
#            call (nm), which must equal the "calls into" column of docs/architecture.md.
set -euo pipefail
export LC_ALL=C

check() { # SOURCE_DIR -> prints failures, returns 1 on any
  local root=$1 fail=0 m d f inc x ok w mode
  declare -A deps pub
  while read -r m rest; do
    deps[$m]="" pub[$m]="" mode=""
    for w in $rest; do
      case $w in PUBLIC_DEPS|DEPS) mode=$w ;;
        *) if [ "$mode" = DEPS ]; then deps[$m]+=" $w"; else pub[$m]+=" $w"; fi ;; esac
    done
  done < <(sed -nE 's/^wr_module\(([a-z]+)(.*)\)$/\1 \2/p' "$root/cmake/modules.cmake")
  for d in "$root"/src/*/; do
    m=$(basename "$d")
    [ -n "${deps[$m]+x}" ] || { echo "FAIL: src/$m/ has no wr_module($m) in cmake/modules.cmake"; fail=1; }
  done
  for m in "${!deps[@]}"; do
    [ -d "$root/src/$m" ] || { echo "FAIL: wr_module($m) but no src/$m/"; fail=1; }
  done
  if x=$(cd "$root" && grep -rnE '^\s*#\s*include\s*"\.\./' src); then
    echo "FAIL: relative include across modules (include \"<module>/<name>.h\" and declare it):"
    echo "$x"; fail=1
  fi
  declare -A used
  for f in "$root"/src/*/*.[ch]; do
    m=$(basename "$(dirname "$f")")
    while read -r inc; do
      x=${inc%%/*}
      [ "$x" = "$m" ] || [ "$x" = wrsim ] || [ ! -d "$root/src/$x" ] && continue
      ok=0
      if [ "${f##*.}" = h ]; then
        [[ " ${pub[$m]} " == *" $x "* ]] && ok=1
      else
        [[ " ${deps[$m]} ${pub[$m]} " == *" $x "* ]] && ok=1
        for d in ${deps[$m]} ${pub[$m]}; do [[ " ${pub[$d]:-} " == *" $x "* ]] && ok=1; done
      fi
      if [ $ok = 1 ]; then used[$m:$x]=1; else
        echo "FAIL: src/$m/$(basename "$f") includes \"$inc\" but wr_module($m) does not declare $x"
        fail=1
      fi
    done < <(sed -nE 's/^\s*#\s*include\s*"([^"]+)".*/\1/p' "$f")
  done
  for m in "${!deps[@]}"; do
    for d in ${deps[$m]} ${pub[$m]}; do
      [ -n "${used[$m:$d]+x}" ] || { echo "FAIL: wr_module($m) declares $d, which no file of src/$m/ includes"; fail=1; }
    done
  done
  return $fail
}

case "${1:-}" in
--selftest)
  root=$2 tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  n=0
  broken() { # NAME EDIT-COMMAND: a fresh copy, the edit, the check must fail naming it
    rm -rf "$tmp/t"; mkdir -p "$tmp/t/cmake"; cp -r "$root/src" "$tmp/t/"
    cp "$root/cmake/modules.cmake" "$tmp/t/cmake/"
    (cd "$tmp/t" && eval "$2")
    if out=$(check "$tmp/t"); then echo "FAIL: selftest '$1': the check passed"; exit 1; fi
    grep -q FAIL <<<"$out" || { echo "FAIL: selftest '$1': no message"; exit 1; }
    echo "ok: $1 -> $(head -1 <<<"$out")"; n=$((n+1))
  }
  check "$root" >/dev/null || { echo "FAIL: the tree itself fails"; exit 1; }
  broken "undeclared internal include" 'sed -i "1i #include \"model/model_internal.h\"" src/lti/tf.c'
  broken "relative include" 'sed -i "1i #include \"../model/model_internal.h\"" src/lti/tf.c'
  broken "header passes on undeclared" 'sed -i "1i #include \"sim/sim_internal.h\"" src/fit/fit_internal.h'
  broken "stale dependency" 'sed -i "s/^wr_module(lti)$/wr_module(lti DEPS sim)/" cmake/modules.cmake'
  broken "module not declared" 'mkdir src/newmod && touch src/newmod/a.c'
  echo "selftest: $n broken trees caught"
  ;;
--compile)
  cc=$2 dirs=$3 root=$4 tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  flags=()
  IFS=';' read -ra ds <<<"$dirs"
  for d in "${ds[@]}"; do flags+=("-I$d"); done
  printf '#include "fit/fit_internal.h"\nint wr_modules_probe;\n' >"$tmp/ok.c"
  printf '#include "model/model_internal.h"\nint wr_modules_probe;\n' >"$tmp/bad.c"
  "$cc" -fsyntax-only "${flags[@]}" "$tmp/ok.c" || { echo "FAIL: a declared include (system -> fit) does not compile"; exit 1; }
  if "$cc" -fsyntax-only "${flags[@]}" "$tmp/bad.c" 2>"$tmp/err"; then
    echo "FAIL: system includes model's internal header without declaring it, and it compiles"; exit 1
  fi
  grep -q 'model/model_internal.h' "$tmp/err" || { cat "$tmp/err"; echo "FAIL: unexpected error"; exit 1; }
  echo "ok: declared include compiles; undeclared one fails: $(head -1 "$tmp/err")"
  ;;
--calls)
  obj=$2 root=$3 tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  mods=$(ls "$root/src")
  for m in $mods; do
    nm --defined-only -g "$obj"/wrsim_$m.dir/src/$m/*.o | awk -v m=$m 'NF==3{print $3, m}'
  done | sort >"$tmp/defs"
  for m in $mods; do
    calls=$(nm -u "$obj"/wrsim_$m.dir/src/$m/*.o | awk '$2 ~ /^wr_/{print $2}' | sort -u |
            join - "$tmp/defs" | awk -v m=$m '$2!=m{print $2}' | sort -u | tr '\n' ' ')
    echo "$m: ${calls% }"
  done >"$tmp/nm"
  sed -nE 's/^\| `([a-z]+)` \|[^|]*\|[^|]*\| ([a-z ]*[a-z]|—) *\|$/\1: \2/p' "$root/docs/architecture.md" |
    sed 's/: —$/: /' | sort >"$tmp/doc"
  sort "$tmp/nm" >"$tmp/nm.s"
  if ! diff "$tmp/doc" "$tmp/nm.s" >"$tmp/d"; then
    echo "FAIL: docs/architecture.md 'calls into' (<) differs from the objects (>):"; cat "$tmp/d"; exit 1
  fi
  echo "ok: docs/architecture.md lists the calls of all $(wc -l <"$tmp/nm.s") modules"
  ;;
*)
  check "$1" && echo "ok: src/ includes match the graph of cmake/modules.cmake"
  ;;
esac
