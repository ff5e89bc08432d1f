# random_plot.gp: contact force spectra, corrugated, 25 kN (spectrum RECONSTRUCTED, TM 852 Fig. 11)
# Written by wrsim 0.1.0 (`wrsim random --plot`). Edit freely, then render it in this
# directory with:   gnuplot random_plot.gp      (reads random_plot.csv, writes random_plot.png)
W = 800; H = 700
if (!exists("outfile")) outfile = 'random_plot.png'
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
set title 'contact force spectra, corrugated, 25 kN (spectrum RECONSTRUCTED, TM 852 Fig. 11)' noenhanced
# ---- the figure ----
set multiplot layout 2,1
set logscale x
set xrange [40:6300]
unset xlabel
set ylabel 'force level (dB re 1 N)'
set key bottom left
plot 'random_plot.csv' using 'f_Hz':'level_nl_dB_re_1N' with linespoints lt 1 pt 7 ps 0.6 title 'non-linear (Hertz)', \
     '' using 'f_Hz':'level_lin_dB_re_1N' with linespoints lt 2 pt 5 ps 0.6 title 'linearised', \
     '' using 'f_Hz':'level_eq1_dB_re_1N' with lines lt 3 title 'eq. (1)'
unset title
set xlabel '1/3-octave band (Hz)'
set ylabel 'non-linear - linear (dB)'
set key top left
plot 'random_plot.csv' using 'f_Hz':'diff_dB' with linespoints lt 4 pt 7 ps 0.6 title 'difference', 0 with lines lt 7 lw 1 notitle
unset multiplot
# ---- end of the figure ----
set output
