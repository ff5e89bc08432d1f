#!/usr/bin/env bash
# --plot on every computing command (issue 21): the image (a PNG of the stated size, an SVG, a
# PDF), its data CSV with unit-bearing headers and an editable gnuplot script that re-renders
# it by hand; the command's own output unchanged; a bad name, a missing or failing gnuplot and
# a batch case refused without leaving anything behind.
set -u
W="$1"; SRC=$(realpath "$2")
. "$(dirname "$0")/clilib.sh"
cd "$T" || exit 1
command -v gnuplot >/dev/null || { echo "gnuplot missing: scripts/install-deps.sh installs it"; exit 1; }
# png_size FILE: "W H" from the IHDR chunk, or nothing
png_size() { python3 -c "
import struct, sys
b = open(sys.argv[1], 'rb').read(33)
if b[:8] == b'\x89PNG\r\n\x1a\n' and b[12:16] == b'IHDR': print(*struct.unpack('>II', b[16:24]))" "$1"; }
# check NAME WxH HEADER-PREFIX CMD...: run CMD with --plot NAME.png; the PNG's size, the CSV's
# header, the script's references; then the script alone re-renders the PNG
check() {
  local name=$1 size=$2 head=$3; shift 3
  mkdir -p "$name" && ( cd "$name" && "$W" "$@" --plot "$name.png" >out.txt 2>err.txt ) ||
    { bad "$name: $* --plot failed: $(cat "$name/err.txt")"; return; }
  [ "$(png_size "$name/$name.png")" = "${size/x/ }" ] && ok || bad "$name.png: size $(png_size "$name/$name.png"), expected $size"
  head -1 "$name/$name.csv" | grep -q "^$head" && ok || bad "$name.csv header: $(head -1 "$name/$name.csv")"
  grep -q "'$name.csv'" "$name/$name.gp" && grep -q "outfile = '$name.png'" "$name/$name.gp" && ok ||
    bad "$name.gp does not name its data and image"
  rm "$name/$name.png"
  ( cd "$name" && gnuplot "$name.gp" ) 2>/dev/null && [ "$(png_size "$name/$name.png")" = "${size/x/ }" ] && ok ||
    bad "$name.gp does not re-render $name.png by hand"
  ls -a "$name" | grep -q 'tmp' && bad "$name: a temporary file was left" || ok
}
check harmonic 900x500 't_s,roughness_m,wheel_m,rail_m,deflection_m,force_N' harmonic --freq 180 --amp-scale 1.6
check harmonic2 900x500 't_s,roughness_1_m' harmonic --freq 300 --amplitude 10um --wheels 2 --axle-spacing 2.5 --excite 1 --track continuous
check sweep 800x500 'f_Hz,roughness_amplitude_m,max_force_nl_N' sweep --fmin 200 --fmax 400
check contact 800x500 'deflection_m,force_hertz_N' contact
check receptance 800x700 'f_Hz,re_m_N,im_m_N,mag_m_N,phase_deg' receptance --track discrete --points 60
check fit 800x700 'f_Hz,exact_mag_m_N' fit --points 80
check bands 800x500 'f_Hz,level_dB_re_1um' roughness --spectrum corrugated --bands
check series 900x400 't_s,roughness_m' roughness --spectrum corrugated --df 10 --fs 40960
check analyse 800x500 'lambda_mm,level_dB_re_1um,left_dB_re_1um' roughness --analyse "$SRC/examples/data/rail_profile.csv"
check random 800x700 'f_Hz,f_centre_Hz,level_nl_dB_re_1N' random --spectrum corrugated --df 10 --fs 40960
check study 800x500 'spectrum,speed_m_s,load_N' study --spectra corrugated,extreme --loads 25kN,50kN --df 10 --fs 40960
check flat 900x500 't_s,roughness_m' flat --speed 20
check flats 800x500 'speed_m_s,speed_km_h,max_force_N' flat --speeds 5,10,20
check emission 800x500 'f_Hz,f_centre_Hz,roughness_total_dB_re_1um,lw_track_dB_re_1pW' emission --speed 80km/h
check impact 800x700 'f_Hz,roughness_eq_dB_re_1um,rolling_roughness_dB_re_1um' impact --flat 50mm --speed 20 --tail 0.02
check threshold 800x500 'run,stage,amplitude_m,g' threshold --quantity loss-of-contact --over amplitude --freq 200 --tol 1e-2 --scan-points 3
# a plot in another directory (the script runs there, by relative names)
mkdir -p sub/dir && "$W" contact --plot sub/dir/c.png >/dev/null && [ "$(png_size sub/dir/c.png)" = "800 500" ] &&
  [ -s sub/dir/c.csv ] && ( cd sub/dir && gnuplot c.gp ) && ok || bad "--plot into another directory"
# the command's own output does not change with --plot
"$W" random --spectrum corrugated --df 10 --fs 40960 --json >r0.json 2>/dev/null
"$W" random --spectrum corrugated --df 10 --fs 40960 --json --plot rp.png >r1.json 2>/dev/null
cmp -s r0.json r1.json && ok || bad "random --json changed with --plot"
"$W" sweep --fmin 200 --fmax 400 >s0.csv 2>/dev/null; "$W" sweep --fmin 200 --fmax 400 --plot sp.png >s1.csv 2>/dev/null
cmp -s s0.csv s1.csv && cmp -s s0.csv sp.csv && ok || bad "sweep's table changed with --plot, or its plot data differs"
# SVG and PDF by the extension
"$W" emission --speed 80km/h --plot e.svg >/dev/null && grep -q '<svg' e.svg && ok || bad "--plot e.svg"
if gnuplot -e 'print GPVAL_TERMINALS' 2>&1 | grep -q pdfcairo; then
  "$W" emission --speed 80km/h --plot e.pdf >/dev/null && [ "$(head -c 5 e.pdf)" = "%PDF-" ] && ok || bad "--plot e.pdf"
fi
# refusals leave nothing
mkdir bad1 && cd bad1
expect_fail 1 "give FILE.png, FILE.svg or FILE.pdf" "$W" contact --plot fig.jpg
[ -z "$(ls -A)" ] && ok || bad "a refused --plot left $(ls -A)"
WRSIM_GNUPLOT=/bin/false "$W" contact --plot fig.png >/dev/null 2>err.txt; rc=$?
[ $rc -eq 2 ] && grep -q "gnuplot could not render it" err.txt && ok || bad "failing gnuplot: exit $rc: $(cat err.txt)"
[ "$(ls -A | grep -v err.txt)" = "" ] && ok || bad "a failed rendering left $(ls -A)"
WRSIM_GNUPLOT=no-such-gnuplot "$W" contact --plot fig.png >/dev/null 2>err.txt; rc=$?
[ $rc -eq 2 ] && grep -q "no gnuplot to render it" err.txt && [ ! -e fig.csv ] && ok || bad "missing gnuplot: exit $rc: $(cat err.txt)"
WRSIM_GNUPLOT=none "$W" contact --plot fig.png >/dev/null 2>err.txt && [ -s fig.csv ] && [ -s fig.gp ] && [ ! -e fig.png ] &&
  grep -q "not rendered" err.txt && ok || bad "WRSIM_GNUPLOT=none: $(cat err.txt); $(ls)"
cd ..
# never an input or output overwritten; an earlier plot replaced; a failed re-render keeps it
mkdir clash && cd clash
cp "$SRC/examples/data/rail_profile.csv" p.csv && md5=$(md5sum < p.csv)
expect_fail 1 "which is not an earlier plot's" "$W" roughness --analyse p.csv --plot p.png
[ "$(md5sum < p.csv)" = "$md5" ] && [ ! -e p.png ] && ok || bad "--plot replaced the input it analyses"
expect_fail 1 "the command's own output" "$W" roughness --analyse p.csv --out spec.csv --plot spec.png
expect_fail 1 "a single quote" "$W" contact --plot "it's.png"
"$W" contact --plot c.png >/dev/null && "$W" contact --load 30kN --plot c.png >/dev/null && grep -q 30000 c.csv && ok ||
  bad "an earlier plot is not replaced"
cp c.csv c0.csv; cp c.gp c0.gp; cp c.png c0.png
WRSIM_GNUPLOT=/bin/false "$W" contact --plot c.png >/dev/null 2>/dev/null
cmp -s c.csv c0.csv && cmp -s c.gp c0.gp && cmp -s c.png c0.png && ok || bad "a failed re-render changed the earlier plot"
[ -z "$(ls -A | grep tmp)" ] && ok || bad "temporary files left: $(ls -A)"
mkdir real && ln -s real/target.png link.png && : > real/target.png
"$W" contact --plot link.png >/dev/null && [ -L link.png ] && [ "$(png_size real/target.png)" = "800 500" ] && ok ||
  bad "--plot through a symlink"
mkdir d.png && expect_fail 1 "is a directory" "$W" contact --plot d.png
cd ..
# a batch case does not plot (it writes only under DIR/cases/<row>/)
printf 'freq,plot\n180,/tmp/wrsim-evil.png\n' > pb.csv
expect_fail 1 "a batch does not plot" "$W" batch pb.csv --out pb --command harmonic
printf 'freq\n180\n' > pc.csv
expect_fail 1 "a batch does not plot" "$W" batch pc.csv --out pc --command harmonic -- --plot /tmp/wrsim-evil.png
[ ! -e /tmp/wrsim-evil.png ] && [ ! -e /tmp/wrsim-evil.csv ] && ok || bad "a batch case plotted outside its directory"
finish
