# decay_discrete.gp: track decay rate, discrete track
# Written by wrsim 0.1.0 (`wrsim decay --plot`). Edit freely, then render it in this
# directory with:   gnuplot decay_discrete.gp      (reads decay_discrete.csv, writes decay_discrete.png)
W = 800; H = 500
if (!exists("outfile")) outfile = 'decay_discrete.png'
eval sprintf("set terminal %s size %d,%d enhanced font 'DejaVu Sans,10'", strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png", W, H)
set output outfile
set datafile separator ','
set grid lc rgb '#d0d0d0'
set key box opaque samplen 3
set linetype 1 lc rgb '#0b3d91' lw 2 dt 1
set linetype 2 lc rgb '#c0392b' lw 2 dt 3
set linetype 3 lc rgb '#1e8449' lw 2 dt 2
set linetype 4 lc rgb '#7d3c98' lw 2 dt 4
set linetype 5 lc rgb '#d68910' lw 2 dt 1
set linetype 6 lc rgb '#117a8b' lw 2 dt 1
set linetype 7 lc rgb '#444444' lw 2 dt 1
set title 'track decay rate, discrete track' noenhanced
# ---- the figure ----
set datafile separator ','
set datafile missing ''
set logscale xy
set xrange [40:6300]
set xlabel '1/3-octave band centre (Hz)'
set ylabel 'decay rate (dB/m)'
set key top right
plot 'decay_discrete.csv' using 'f_Hz':'decay_sum_dB_m' with linespoints lt 1 pt 7 title 'summation over the transfer receptances (EN 15461 formula)'
# ---- end of the figure ----
set output
