# noise1.gp: CNOSSOS-EU sound power per part, 80 km/h
# Written by scripts/noise_figures.py. Edit freely, then render it in this directory with:
#   gnuplot noise1.gp      (reads noise1.csv, writes noise1.png and noise1.svg)
W = 800; H = 520
png_term = strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png"
do for [fmt in "png svg"] {
if (fmt eq "png") {
  eval sprintf("set terminal %s size %d,%d enhanced font 'DejaVu Sans,10'", png_term, W, H)
} else {
  eval sprintf("set terminal svg size %d,%d enhanced font 'DejaVu Sans,10' background rgb 'white'", W, H)
}
set output 'noise1.'.fmt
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
set xrange [40:12500]
set xlabel 'frequency (Hz)'
set ylabel 'sound power level per vehicle (dB re 1 pW)'
set title "CNOSSOS-EU, 80 km/h, 4 axles: cast-iron wheel, EN ISO 3095 rail, A_3 50 kN, vehicle 6, track 7\nrolling 118.6 dB(A); with one joint/100 m 119.1 dB(A)"
set yrange [65:125]
set key right bottom
plot 'noise1.csv' skip 1 u 1:3 w lp lt 1 pt 7 ps 0.6 t 'track L_{W,0,TR}', \
     '' skip 1 u 1:4 w lp lt 2 pt 5 ps 0.6 t 'vehicle L_{W,0,VEH}', \
     '' skip 1 u 1:6 w l lt 3 lw 3 t 'rolling (sum)', \
     '' skip 1 u 1:7 w l lt 4 t 'rolling + impact, 1 joint/100 m'
unset output
}
