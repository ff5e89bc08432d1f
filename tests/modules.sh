#!/usr/bin/env bash
# Module boundaries (issue 10, part 3). cmake/modules.cmake declares, per src/<module>/, the
# modules whose internal headers (src/<dep>/*.h, included as "<dep>/<name>.h") it may include;
# the build makes an undeclared one fail to compile. This test checks the same graph from the
# sources, so a boundary cannot be dodged:
#   - every src/<module>/ has a wr_module() line and every wr_module() a src/ folder;
#   - no #include "../..." under src/ (a relative path bypasses the per-module include roots);
#   - every #include "<other>/..." in src/<module>/*.c is declared in DEPS or PUBLIC_DEPS (or in
#     PUBLIC_DEPS of a declared module), every one in src/<module>/*.h in PUBLIC_DEPS;
#   - no declared dependency is unused (the table in docs/architecture.md stays true);
#   - the declared graph and the link-level graph (the "calls into" column of
#     docs/architecture.md, which --calls holds equal to nm) are acyclic.
# usage: modules.sh SOURCE_DIR                 check the tree
#        modules.sh --selftest SOURCE_DIR      show that each check fails on a broken copy
#        modules.sh --compile CC DIRS SOURCE_DIR
#            DIRS: ';'-separated include directories of the wrsim_system target; a file including
#            "fit/fit_internal.h" (declared) must compile, "model/model_internal.h" must not.
#        modules.sh --calls OBJ_DIR SOURCE_DIR
#            OBJ_DIR: the build's CMakeFiles/. The modules whose functions each module's objects
#            call (nm), which must equal the "calls into" column of docs/architecture.md, and
#            which must be acyclic.
#        modules.sh --cli OBJ_DIR LIBWRSIM_SO CC SOURCE_DIR
#            The CLI uses the library through its public API only: every #include "..." in
#            cli/ is a cli/ header, the generated cli_commands.h, "wrsim.h" or a public
#            "wrsim/<name>.h" (and no <module/...> form); include/wrsim.h includes every public
#            header; every symbol the CLI's objects take from libwrsim's objects is exported by
#            LIBWRSIM_SO. Then shows that both checks fail on an injected internal include and
#            on an object calling an internal function (compiled with CC).
set -euo pipefail
export LC_ALL=C

acyclic() { # WHAT < lines "module: dep dep ..." -> FAIL naming the modules on a cycle, returns 1
  local what=$1 out
  if ! out=$(awk -F': *' '{ print $1, $1; n = split($2, d, " ")
                            for (i = 1; i <= n; i++) if (d[i] != $1) print $1, d[i] }' |
             tsort 2>&1 >/dev/null); then
    echo "FAIL: $what has a cycle through: $(sed -n 's/^tsort: //p' <<<"$out" | grep -v 'input contains a loop' | paste -sd ' ')"
    return 1
  fi
}

doc_calls() { # SOURCE_DIR -> "module: dep ..." from the "calls into" column of docs/architecture.md
  sed -nE 's/^\| `([a-z]+)` \|[^|]*\|[^|]*\| ([a-z ]*[a-z]|—) *\|$/\1: \2/p' "$1/docs/architecture.md" |
    sed 's/: —$/: /'
}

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
  for m in "${!deps[@]}"; do echo "$m: ${deps[$m]} ${pub[$m]}"; done |
    acyclic "the declared include graph (cmake/modules.cmake)" || fail=1
  doc_calls "$root" | acyclic "the link graph (docs/architecture.md 'calls into')" || fail=1
  return $fail
}

cli_includes() { # SOURCE_DIR -> prints failures, returns 1 on any
  local root=$1 fail=0 f inc h
  for f in "$root"/cli/*.[ch]; do
    while read -r inc; do
      case $inc in
        *..*) ;; # "wrsim/../../src/..." would reach an internal header through -Iinclude
        wrsim.h|cli_commands.h) continue ;;
        wrsim/*.h) [ -f "$root/include/$inc" ] && continue ;;
        */*) ;;
        *) [ -f "$root/cli/$inc" ] && continue ;;
      esac
      echo "FAIL: cli/$(basename "$f") includes \"$inc\": the CLI includes only cli/ headers and the public \"wrsim.h\" (wrsim/*.h)"
      fail=1
    done < <(sed -nE 's/^\s*#\s*include\s*"([^"]+)".*/\1/p' "$f")
    while read -r inc; do
      [ -d "$root/src/${inc%%/*}" ] || continue
      echo "FAIL: cli/$(basename "$f") includes <$inc>, an internal header of src/${inc%%/*}/"
      fail=1
    done < <(sed -nE 's/^\s*#\s*include\s*<([^>]+)>.*/\1/p' "$f")
  done
  for h in "$root"/include/wrsim/*.h; do
    h=wrsim/$(basename "$h")
    grep -q "^#include \"$h\"" "$root/include/wrsim.h" ||
      { echo "FAIL: include/wrsim.h does not include \"$h\" (the CLI includes only wrsim.h)"; fail=1; }
  done
  return $fail
}

cli_symbols() { # OBJ_DIR SO -> FAIL naming each symbol the CLI takes from libwrsim unexported
  local obj=$1 so=$2 x
  x=$(comm -12 <(nm -u "$obj"/wrsim_cli.dir/cli/*.o | awk '{print $2}' | sort -u) \
               <(nm --defined-only -g "$obj"/wrsim_*.dir/src/*/*.o | awk 'NF==3{print $3}' | sort -u) |
      comm -23 - <(nm -D --defined-only "$so" | awk '{print $3}' | sort -u))
  [ -z "$x" ] && return 0
  echo "FAIL: the CLI calls libwrsim functions that are not exported (not public API):"
  sed 's/^/  /' <<<"$x"
  return 1
}

case "${1:-}" in
--selftest)
  root=$2 tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  n=0
  broken() { # NAME EDIT-COMMAND [CHECK [PATTERN]]: a fresh copy, the edit, CHECK (default check)
    # must fail with a FAIL message (matching PATTERN when given)
    rm -rf "$tmp/t"; mkdir -p "$tmp/t/cmake" "$tmp/t/docs"; cp -r "$root/src" "$root/cli" "$root/include" "$tmp/t/"
    cp "$root/cmake/modules.cmake" "$tmp/t/cmake/"; cp "$root/docs/architecture.md" "$tmp/t/docs/"
    (cd "$tmp/t" && eval "$2")
    if out=$(${3:-check} "$tmp/t"); then echo "FAIL: selftest '$1': the check passed"; exit 1; fi
    grep -q "FAIL.*${4:-}" <<<"$out" || { echo "FAIL: selftest '$1': no message${4:+ matching '$4'}"; echo "$out"; exit 1; }
    echo "ok: $1 -> $(grep "FAIL.*${4:-}" <<<"$out" | head -1)"; n=$((n+1))
  }
  check "$root" >/dev/null || { echo "FAIL: the tree itself fails"; exit 1; }
  cli_includes "$root" >/dev/null || { echo "FAIL: the tree's cli/ fails"; exit 1; }
  broken "undeclared internal include" 'sed -i "1i #include \"model/model_internal.h\"" src/lti/tf.c'
  broken "relative include" 'sed -i "1i #include \"../model/model_internal.h\"" src/lti/tf.c'
  broken "header passes on undeclared" 'sed -i "1i #include \"sim/sim_internal.h\"" src/fit/fit_internal.h'
  broken "stale dependency" 'sed -i "s/^wr_module(lti)$/wr_module(lti DEPS sim)/" cmake/modules.cmake'
  broken "module not declared" 'mkdir src/newmod && touch src/newmod/a.c'
  # common -> fit -> common, each include declared and used: only the cycle is wrong
  broken "cyclic include graph" 'sed -i "1i #include \"fit/fit_internal.h\"" src/common/error.c &&
    sed -i "s/^wr_module(common)$/wr_module(common DEPS fit)/" cmake/modules.cmake' check cycle
  # the table with lti calling fit (fit calls lti): a link cycle
  broken "cyclic link graph" "sed -i -E 's/^(\\| \`lti\` \\|.*\\| )common \\|\$/\\1common fit |/' docs/architecture.md" check cycle
  broken "cli includes an internal header" 'sed -i "1i #include \"common/textio.h\"" cli/opt.c' cli_includes common/textio.h
  broken "cli includes <module/...>" 'sed -i "1i #include <sim/sim_internal.h>" cli/opt.c' cli_includes sim/sim_internal.h
  broken "cli includes through wrsim/../" 'sed -i "1i #include \"wrsim/../../src/common/textio.h\"" cli/opt.c' cli_includes 'wrsim/\.\./'
  broken "wrsim.h misses a public header" 'touch include/wrsim/newpart.h' cli_includes newpart.h
  echo "selftest: $n broken trees caught"
  ;;
--cli)
  obj=$2 so=$3 cc=$4 root=$5 tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  cli_includes "$root" || exit 1
  cli_symbols "$obj" "$so" || exit 1
  echo "ok: cli/ includes only cli/ headers and the public wrsim.h; wrsim.h includes all $(ls "$root"/include/wrsim/*.h | wc -l) public headers"
  echo "ok: the $(ls "$obj"/wrsim_cli.dir/cli/*.o | wc -l) CLI objects take only exported symbols from libwrsim"
  # each check fails on a broken CLI: an internal include; an object calling a hidden function
  mkdir -p "$tmp/t" && cp -r "$root/cli" "$root/include" "$root/src" "$tmp/t/"
  sed -i '1i #include "common/textio.h"' "$tmp/t/cli/opt.c"
  if out=$(cli_includes "$tmp/t"); then echo "FAIL: an internal include in cli/ passes"; exit 1; fi
  echo "ok: injected internal include -> $(head -1 <<<"$out")"
  hidden=$(comm -23 <(nm --defined-only -g "$obj"/wrsim_*.dir/src/*/*.o | awk 'NF==3 && $2=="T" && $3 ~ /^wr_/{print $3}' | sort -u) \
                    <(nm -D --defined-only "$so" | awk '{print $3}' | sort -u) | head -1)
  [ -n "$hidden" ] || { echo "FAIL: no hidden library function to probe with"; exit 1; }
  mkdir -p "$tmp/o/wrsim_cli.dir/cli"
  for d in "$obj"/wrsim_*.dir; do [ "${d##*/}" = wrsim_cli.dir ] || ln -s "$d" "$tmp/o/"; done
  cp "$obj"/wrsim_cli.dir/cli/*.o "$tmp/o/wrsim_cli.dir/cli/"
  printf 'void %s(void);\nvoid wr_cli_probe(void) { %s(); }\n' "$hidden" "$hidden" >"$tmp/probe.c"
  "$cc" -c -o "$tmp/o/wrsim_cli.dir/cli/probe.o" "$tmp/probe.c"
  if out=$(cli_symbols "$tmp/o" "$so"); then echo "FAIL: a CLI object calling hidden $hidden passes"; exit 1; fi
  grep -q "$hidden" <<<"$out" || { echo "FAIL: the failure does not name $hidden"; echo "$out"; exit 1; }
  echo "ok: an object calling the hidden $hidden -> $(head -1 <<<"$out") $hidden"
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
  doc_calls "$root" | sort >"$tmp/doc"
  sort "$tmp/nm" >"$tmp/nm.s"
  if ! diff "$tmp/doc" "$tmp/nm.s" >"$tmp/d"; then
    echo "FAIL: docs/architecture.md 'calls into' (<) differs from the objects (>):"; cat "$tmp/d"; exit 1
  fi
  acyclic "the link graph of the objects (nm)" <"$tmp/nm.s" || exit 1
  echo "ok: docs/architecture.md lists the calls of all $(wc -l <"$tmp/nm.s") modules; the graph is acyclic"
  ;;
*)
  check "$1" && echo "ok: src/ includes match the graph of cmake/modules.cmake"
  ;;
esac
