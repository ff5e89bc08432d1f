#!/usr/bin/env bash
# The installed package as a user sees it (issue 10 part 4): configure and build wrsim with an
# install prefix in a scratch directory, `cmake --install` it, then, outside the source tree,
# build the examples with pkg-config (shared and static) and with find_package(wrsim), a C++
# program with g++ -Wall -Wextra -pedantic, and run them. Checks that the installed `wrsim`
# and the installed library find the installed data without WRSIM_DATA, and that the examples
# give the numbers the installed CLI gives (same library, two callers).
# Then pip-installs python/ offline into a scratch venv and runs its tests against the
# installed library (found through the loader path) and the installed wrsim.
# usage: install.sh SOURCE_DIR WORK_DIR [PYTHON3]
set -euo pipefail
src=$1
work=$2
py=${3:-/usr/bin/python3}
prefix=$work/prefix
mkdir -p "$work"
unset WRSIM_DATA
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DWRSIM_BUILD_TESTS=OFF \
      -DCMAKE_INSTALL_PREFIX="$prefix" >/dev/null
cmake --build "$work/build" -j2 >/dev/null
rm -rf "$prefix"
cmake --install "$work/build" >/dev/null
libdir=$(ls -d "$prefix"/lib*/pkgconfig | head -1 | xargs dirname)
for f in bin/wrsim include/wrsim.h include/wrsim/common.h share/wrsim/roughness/iso3095.csv \
         share/doc/wrsim/LICENSE; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
for f in libwrsim.a libwrsim.so pkgconfig/wrsim.pc cmake/wrsim/wrsimConfig.cmake; do
  [ -e "$libdir/$f" ] || fail "not installed: $libdir/$f"
done
# Man pages: wrsim(1) and one per command that `wrsim --help` lists, rendering without errors.
for c in $("$prefix/bin/wrsim" --help | awk '/^commands:/ {on = 1; next} on && /^$/ {exit} on {print $1}') ""; do
  page=$prefix/share/man/man1/wrsim${c:+-$c}.1
  [ -s "$page" ] || fail "no man page $page"
  errs=$(groff -man -Tutf8 -z "$page" 2>&1 | grep -v "warning" || true)
  [ -z "$errs" ] || fail "$page: $errs"
done
grep -qF 'pad\-stiffness' "$prefix/share/man/man1/wrsim-harmonic.1" || fail "wrsim-harmonic(1) lacks the track options"
soname=$(objdump -p "$libdir/libwrsim.so" | awk '/SONAME/ {print $2}')
[ "$soname" = "libwrsim.so.0.3" ] || fail "SONAME '$soname'"
# Only WR_API symbols are exported: no internal helper (wr_fit_lsq, wr_csv2_*) leaks.
if nm -D --defined-only "$libdir/libwrsim.so" | awk '{print $3}' | grep -E '^wr_(fit_lsq|csv2_)'; then
  fail "internal symbols exported"
fi
echo "installed into $prefix (SONAME $soname)"

# Outside the source tree.
ex=$(mktemp -d)
trap 'rm -rf "$ex"' EXIT
cp "$src"/examples/*.c "$src"/examples/*.cpp "$src"/examples/CMakeLists.txt "$ex"/
cd "$ex"
export PKG_CONFIG_PATH=$libdir/pkgconfig
export LD_LIBRARY_PATH=$libdir
[ "$(pkg-config --modversion wrsim)" = "$(sed -n 's/^#define WRSIM_VERSION "\(.*\)"/\1/p' "$prefix/include/wrsim/common.h")" ] \
  || fail "pkg-config version"
# shellcheck disable=SC2046
cc -std=c11 -Wall -Wextra -pedantic -Werror harmonic.c $(pkg-config --cflags --libs wrsim) -lm -o harmonic_pc
# (ldd's output captured first: under pipefail, grep -q closing the pipe early can SIGPIPE ldd)
deps=$(ldd harmonic_pc)
grep -qF "libwrsim.so.0.3 => $libdir" <<<"$deps" || fail "harmonic_pc does not use the installed libwrsim.so: $deps"
# shellcheck disable=SC2046
cc -std=c11 harmonic.c $(pkg-config --cflags wrsim) -Wl,-Bstatic -lwrsim -Wl,-Bdynamic \
   $(pkg-config --static --libs wrsim) -o harmonic_pc_static
deps=$(ldd harmonic_pc_static)
if grep -q libwrsim <<<"$deps"; then fail "harmonic_pc_static links libwrsim.so"; fi
# shellcheck disable=SC2046
g++ -std=c++11 -Wall -Wextra -pedantic -Werror cxx_api.cpp $(pkg-config --cflags --libs wrsim) -o cxx_pc
cmake -S . -B cm -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build cm -j2 >/dev/null

# Same numbers from the installed CLI and from each example build (shared, static, CMake).
cli=$("$prefix/bin/wrsim" harmonic --freq 180 --json)
want=$(python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["max_dynamic_force_N"]))' <<<"$cli")
for prog in ./harmonic_pc ./harmonic_pc_static cm/harmonic cm/harmonic_static; do
  got=$($prog 180 | awk '$1 == "max_dynamic_force_N" {print $2}')
  python3 -c "import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); sys.exit(abs(a - b) > 1e-9 * abs(b))" "$got" "$want" \
    || fail "$prog: max dynamic force $got N, installed wrsim harmonic --json: $want N"
done
echo "harmonic: max dynamic force $want N from the CLI and all four example builds"

cm/receptance_fit > fit.txt
clifit=$("$prefix/bin/wrsim" fit --track continuous --json)
python3 - "$clifit" <<'PY' || fail "receptance_fit differs from wrsim fit --json"
import json, sys
cli = json.loads(sys.argv[1])
ex = {l.split()[0]: l.split()[1:] for l in open("fit.txt")}
rms = float(ex["rms_error_dB"][0])
assert abs(rms - cli["rms_error_dB"]) <= 1e-5, (rms, cli["rms_error_dB"])
print("receptance_fit: rms error %.6g dB (CLI %.6g dB)" % (rms, cli["rms_error_dB"]))
PY

# The installed CLI finds the installed data (a built-in spectrum) without WRSIM_DATA; the
# random example reads an installed spectrum file as a user's measured one.
"$prefix/bin/wrsim" roughness --spectrum iso3095 --speed 27.78 --bands >/dev/null \
  || fail "installed wrsim does not find its data"
spec=$prefix/share/wrsim/roughness/cnossos-disc.csv
cm/random_measured "$spec" 27.78 > rnd.txt
clirnd=$("$prefix/bin/wrsim" random --spectrum "$spec" --speed 27.78 --json 2>/dev/null)
python3 - "$clirnd" <<'PY' || fail "random_measured differs from wrsim random --json"
import json, sys
cli = json.loads(sys.argv[1])
ex = {l.split()[0]: l.split()[1:] for l in open("rnd.txt")}
d = float(ex["mean_abs_diff_dB"][0])
assert abs(d - cli["mean_abs_diff_dB"]) <= 1e-9, (d, cli["mean_abs_diff_dB"])
print("random_measured: mean |diff| %.6g dB (CLI %.6g dB)" % (d, cli["mean_abs_diff_dB"]))
PY
# Several wheels on one borrowed track: the example's forces and the installed CLI's (wheel 1
# alone; two wheels 2.5 m apart at 30 m/s). 1e-9 relative: the N x N fit's last digits follow
# the BLAS thread count.
cm/bogie > bogie.txt || fail "examples/bogie failed"
one=$("$prefix/bin/wrsim" harmonic --track discrete --freq 500 --json 2>/dev/null)
two=$("$prefix/bin/wrsim" harmonic --wheels 2 --axle-spacing 2.5 --track discrete --speed 30 \
      --freq 500 --json 2>/dev/null)
python3 - "$one" "$two" <<'PY' || fail "examples/bogie differs from wrsim harmonic --wheels 2 --json"
import json, sys
one, two = json.loads(sys.argv[1]), json.loads(sys.argv[2])
ex = {l.split()[0]: float(l.split()[1]) for l in open("bogie.txt")}
pairs = [("single", one["max_dynamic_force_N"])] + [
    ("wheel%d" % w["index"], w["max_dynamic_force_N"]) for w in two["wheels"]]
for k, want in pairs:
    got = ex[k + "_max_dynamic_force_N"]
    assert abs(got - want) <= 1e-9 * abs(want), (k, got, want)
print("bogie: %s N from the library example and the installed CLI"
      % ", ".join("%s %.6g" % (k, v) for k, v in pairs))
PY
# The paper's study through the library: the example's verdict on claim 4 and the CLI's.
cm/repro fig05 > repro.txt 2>/dev/null || fail "examples/repro failed"
"$prefix/bin/wrsim" reproduce --quick --figures fig05 --out repro_cli >/dev/null 2>&1 \
  || fail "installed wrsim reproduce failed"
want=$(python3 -c 'import csv,sys; print([r["verdict"] for r in csv.DictReader(open(sys.argv[1])) if r["id"] == "4"][0])' repro_cli/claims.csv)
grep -q "^claim 4 $want: " repro.txt || fail "examples/repro: claim 4 is not '$want' as in wrsim reproduce"
grep -q "^table fig05.csv: " repro.txt || fail "examples/repro: no fig05.csv table"
echo "repro: claim 4 $want from the library example and the installed CLI"
for prog in ./cxx_pc cm/cxx_api; do
  $prog > cxx.txt
  grep -q "^u0_m 4.14445" cxx.txt || fail "$prog: static deflection"
  grep -q "^iso3095_path $prefix/share/wrsim/roughness/iso3095.csv$" cxx.txt \
    || fail "$prog: the installed library does not look in the installed data: $(grep path cxx.txt)"
done

# Python: `pip install --no-build-isolation ./python` offline, into a venv that sees Debian's
# numpy and pytest; the library through LD_LIBRARY_PATH (no WRSIM_LIBRARY).
"$py" -m venv --system-site-packages --without-pip venv
venv/bin/python -m pip install -q --no-build-isolation --no-index "$src/python" \
  || fail "pip install --no-build-isolation ./python"
cp -r "$src/python/tests" pytests
cp "$src/python/README.md" README.md # test_parity checks its table
# (the first suite and the parity test: the whole suite runs against the build tree, `python`)
(cd pytests && env -u PYTHONPATH -u WRSIM_LIBRARY WRSIM_CLI="$prefix/bin/wrsim" \
   ../venv/bin/python -m pytest -q -p no:cacheprovider test_wrsim.py test_parity.py) \
  || fail "python tests against the installed package"
venv/bin/python -c "import wrsim; print('python: wrsim', wrsim.library_version(), 'from', wrsim.__file__)"
echo "install: OK"
