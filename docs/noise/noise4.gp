# noise4.gp: rail joints against rolling noise over speed
# Written by scripts/noise_figures.py. Edit freely, then render it in this directory with:
#   gnuplot noise4.gp      (reads noise4.csv, writes noise4.png and noise4.svg)
W = 800; H = 520
png_term = strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png"
do for [fmt in "png svg"] {
if (fmt eq "png") {
  eval sprintf("set terminal %s size %d,%d enhanced font 'DejaVu Sans,10'", png_term, W, H)
} else {
  eval sprintf("set terminal svg size %d,%d enhanced font 'DejaVu Sans,10' background rgb 'white'", W, H)
}
set output 'noise4.'.fmt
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
set xrange [38:210]
set xtics (40, 60, 80, 100, 140, 200)
set xlabel 'speed (km/h)'
set ylabel 'L_{WA} per vehicle (dB(A) re 1 pW)'
set title "One joint per 100 m, 50 kN wheels, 4 axles, vehicle 6 / track 7 (impact alone)\nagainst rolling noise of a cast-iron wheel on EN ISO 3095 rail"
set key left top
plot 'noise4.csv' skip 1 u 1:2 w lp lt 1 pt 7 t sprintf('rolling (%.0f lg V)', 30.467412), \
     '' skip 1 u 1:3 w lp lt 6 pt 6 t sprintf('CNOSSOS table, single joint (%.0f lg V)', 34.695248), \
     '' skip 1 u 1:4 w lp lt 2 pt 5 t sprintf('step down 2 mm, 5 mm gap (%.0f lg V)', 17.250884), \
     '' skip 1 u 1:5 w lp lt 3 pt 9 t sprintf('step up 1 mm, 5 mm gap (%.0f lg V)', 31.775916), \
     '' skip 1 u 1:6 w lp lt 4 pt 4 t sprintf('dipped joint 1 mm / 0.6 m + 0.5 mm step (%.0f lg V)', 22.552146)
unset output
}
