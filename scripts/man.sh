#!/usr/bin/env bash
# Man pages from the program's own --help (issue 10): wrsim(1) from `wrsim --help` and one page
# wrsim-CMD(1) per command listed there, from `wrsim CMD --help`, converted to troff by
# help2man (Debian help2man). The option tables that print --help are the only source, so the
# pages cannot drift from the program. Run by the build (target wrsim_man); installed by
# `make install` into share/man/man1.
# usage: man.sh WRSIM OUT_DIR VERSION
set -euo pipefail
wrsim=$1
out=$2
version=$3
mkdir -p "$out/bin"
rm -f "$out"/*.1
# Commands and their one-line summaries, as `wrsim --help` lists them.
cmds=$("$wrsim" --help | awk '/^commands:/ {on = 1; next} on && /^$/ {exit} on {print $1}')
see=""
for c in $cmds; do see="$see, wrsim-$c (1)"; done
common=$(mktemp)
trap 'rm -f "$common"' EXIT
cat > "$common" <<TXT
[EXIT STATUS]
0 success, 1 usage error (bad option or value), 2 computation or I/O failure.
[ENVIRONMENT]
.TP
.B WRSIM_DATA
Directory holding the data (roughness/ spectra); default: the installed share/wrsim, else the
source tree's data/ for a build-tree wrsim.
.TP
.B OMP_NUM_THREADS
Threads of the parallel studies (OpenMP).
[REFERENCE]
T.X. Wu and D.J. Thompson, Theoretical investigations of wheel/rail non-linear interaction due
to roughness excitation, ISVR Technical Memorandum 852, University of Southampton, 2000.
[COPYRIGHT]
GPL-3.0-or-later (see LICENSE).
TXT
{ cat "$common"; printf '[SEE ALSO]\n%s\n' "${see#, }"; } > "$out/wrsim.h2m"
help2man -N --no-discard-stderr --version-string="$version" \
  -n "wheel/rail vertical interaction simulator (Wu & Thompson, ISVR TM 852)" \
  --include "$out/wrsim.h2m" -o "$out/wrsim.1" "$wrsim"
for c in $cmds; do
  summary=$("$wrsim" --help | awk -v c="$c" '$1 == c {sub(/^ *[^ ]+ +/, ""); print; exit}')
  printf '#!/bin/sh\nexec "%s" %s "$@"\n' "$wrsim" "$c" > "$out/bin/wrsim-$c"
  chmod +x "$out/bin/wrsim-$c"
  { cat "$common"; printf '[SEE ALSO]\nwrsim (1)\n'; } > "$out/wrsim-$c.h2m"
  help2man -N --no-discard-stderr --version-string="$version" -n "$summary" \
    --include "$out/wrsim-$c.h2m" -o "$out/wrsim-$c.1" "$out/bin/wrsim-$c"
done
rm -f "$out"/*.h2m
