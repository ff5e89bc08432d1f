# docs/figures/eng6.gp: a bogie (2 wheels, 2.5 m) rolling over the Table 1 discrete track at 20
# and 40 m/s, 50 kN per wheel, no roughness, on the ring track (engineering.md section 6).
# Data: eng6_20.csv, eng6_40.csv (every 4th sample, 0.1-0.2 s) from
#   wrsim harmonic --freq 100 --amplitude 0 --track discrete --wheels 2 --axle-spacing 2.5 \
#     --moving --speed V --load 50kN --time-track ring --out bogie_V.csv
# gnuplot eng6.gp writes eng6.png (edit the terminal for SVG/PDF).
set terminal pngcairo size 1200,420 font "DejaVu Sans,10"
set output "eng6.png"
set datafile separator ","
set key top right
set grid
set xlabel "time t (s)"
set ylabel "contact force (kN)"
set multiplot layout 1,2 title "A bogie over the sleepers: per-wheel contact force, ring track (wheel 2 leads, 2.5 m ahead)"
do for [V in "20 40"] {
    set title sprintf("V = %s m/s (sleeper passing %.1f Hz)", V, V / 0.6)
    f = sprintf("eng6_%s.csv", V)
    plot f using 1:($2/1000) skip 1 with lines lw 1.5 lc rgb "#1f77b4" title "wheel 1", \
         f using 1:($3/1000) skip 1 with lines lw 1.5 lc rgb "#d62728" title "wheel 2"
}
unset multiplot
