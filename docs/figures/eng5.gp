# docs/figures/eng5.gp: sleeper-passing harmonics against speed (engineering.md section 5).
# Top: the hysteretic Table 1 track, three methods; bottom: the same track with causal support
# damping (docs/track.md), the periodic solver and the ring. Data: eng5.csv from the program
# examples/sleeper_passing.c:
#   sleeper_passing > eng5.csv ; gnuplot eng5.gp   (writes eng5.png; edit the terminal for SVG/PDF)
set terminal pngcairo size 1200,780 font "DejaVu Sans,10"
set output "eng5.png"
set datafile separator ","
set key top left
set grid
set xlabel "speed V (m/s)"
set ylabel "amplitude (N)"
set multiplot layout 2,3 title "Sleeper-passing force, 50 kN, Table 1 discrete track, no roughness"
do for [h=1:3] {
    set title sprintf("hysteretic damping: harmonic %d (h V/d)", h)
    plot "eng5.csv" using 1:(column(1+h)) skip 1 with linespoints lw 2 lc rgb "black" pt 7 title "periodic (exact)", \
         "" using 1:(column(4+h)) skip 1 with linespoints lw 2 lc rgb "#1f77b4" dt 2 pt 5 title "ring track", \
         "" using 1:(column(7+h)) skip 1 with linespoints lw 2 lc rgb "#d62728" dt 3 pt 9 title "fitted LTV, split B"
}
do for [h=1:3] {
    set title sprintf("causal support damping: harmonic %d (h V/d)", h)
    plot "eng5.csv" using 1:(column(10+h)) skip 1 with linespoints lw 2 lc rgb "black" pt 7 title "periodic (exact)", \
         "" using 1:(column(13+h)) skip 1 with linespoints lw 2 lc rgb "#1f77b4" dt 2 pt 5 title "ring track"
}
unset multiplot
