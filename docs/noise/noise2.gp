# noise2.gp: corrected against linear rolling noise, corrugated rail, 140 km/h
# Written by scripts/noise_figures.py. Edit freely, then render it in this directory with:
#   gnuplot noise2.gp      (reads noise2.csv, writes noise2.png and noise2.svg)
W = 800; H = 760
png_term = strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png"
do for [fmt in "png svg"] {
if (fmt eq "png") {
  eval sprintf("set terminal %s size %d,%d enhanced font 'DejaVu Sans,10'", png_term, W, H)
} else {
  eval sprintf("set terminal svg size %d,%d enhanced font 'DejaVu Sans,10' background rgb 'white'", W, H)
}
set output 'noise2.'.fmt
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
set multiplot layout 2,1
set logscale x
set xrange [40:6300]
set lmargin 10
set ylabel 'L_W per vehicle (dB re 1 pW)'
set title "TM 852 corrugated roughness (reconstructed) at 140 km/h, CNOSSOS vehicle 6 / track 7, 4 axles\nlinear 135.5 dB(A); non-linear 135.7 dB(A) at 25 kN, 135.5 dB(A) at 50 kN (5 realisations)"
set key left top
plot 'noise2.csv' skip 1 u 1:3 w lp lt 1 pt 7 ps 0.6 t 'linear contact (CNOSSOS)', \
     '' skip 1 u 1:4 w lp lt 2 pt 5 ps 0.6 t 'non-linear, 25 kN', \
     '' skip 1 u 1:8 w lp lt 3 pt 9 ps 0.6 t 'non-linear, 50 kN'
set title "{/Symbol D}L_F = L_{F,NL} - L_{F,L}, mean and 5-95 % of 5 realisations; verdict at 1 dB: 25 kN NOT adequate, 50 kN linear adequate"
set xlabel 'frequency (Hz)'
set ylabel '{/Symbol D}L_F (dB)'
set yrange [*:*]
plot 'noise2.csv' skip 1 u 1:5:6:7 w yerrorlines lt 2 pt 5 ps 0.6 t '25 kN', \
     '' skip 1 u 1:9:10:11 w yerrorlines lt 3 pt 9 ps 0.6 t '50 kN', 0 w l lt 6 notitle
unset multiplot
unset output
}
