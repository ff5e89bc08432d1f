# noise3.gp: impact noise of a 50 mm wheel flat against rolling noise over speed
# Written by scripts/noise_figures.py. Edit freely, then render it in this directory with:
#   gnuplot noise3.gp      (reads noise3.csv, writes noise3.png and noise3.svg)
W = 800; H = 520
png_term = strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png"
do for [fmt in "png svg"] {
if (fmt eq "png") {
  eval sprintf("set terminal %s size %d,%d enhanced font 'DejaVu Sans,10'", png_term, W, H)
} else {
  eval sprintf("set terminal svg size %d,%d enhanced font 'DejaVu Sans,10' background rgb 'white'", W, H)
}
set output 'noise3.'.fmt
reset
set datafile separator ','
set grid lc rgb '#d0d0d0'
set key box opaque samplen 3
set linetype 1 lc rgb '#0b3d91' lw 2 dt 1
set linetype 2 lc rgb '#c0392b' lw 2 dt 1
set linetype 3 lc rgb '#1e8449' lw 2 dt 1
set linetype 4 lc rgb '#7d3c98' lw 2 dt 2
set linetype 5 lc rgb '#b9770e' lw 2 dt 2
set linetype 6 lc rgb '#555555' lw 1 dt 3
set logscale x
set xrange [28:215]
set xtics (30, 40, 50, 60, 80, 100, 120, 160, 200)
set xlabel 'speed (km/h)'
set ylabel 'L_{WA} per vehicle (dB(A) re 1 pW)'
set title "CNOSSOS sound power, 4 axles, vehicle 6 / track 7: rolling (EN ISO 3095 rail) and the equivalent\nroughness of a new 50 mm flat on every wheel (wrsim impact, one flat impact per revolution)"
set key left top
plot 'noise3.csv' skip 1 u 1:2 w lp lt 1 pt 7 t sprintf('rolling, cast-iron wheel (%.0f lg V)', 28.652020), \
     '' skip 1 u 1:3 w lp lt 6 pt 6 t sprintf('rolling, disc-braked wheel (%.0f lg V)', 26.770388), \
     '' skip 1 u 1:4 w lp lt 4 pt 4 t sprintf('flat, 25 kN (%.0f lg V)', 18.377492), \
     '' skip 1 u 1:5 w lp lt 2 pt 5 t sprintf('flat, 50 kN (%.0f lg V)', 20.330185), \
     '' skip 1 u 1:6 w lp lt 5 pt 13 t sprintf('flat, 100 kN (%.0f lg V)', 22.896750), \
     '' skip 1 u 1:7 w l lt 3 t 'cast-iron rolling + flat, 50 kN'
unset output
}
