# Written by wearsim plot from out/figures/fig5_6_7/points.csv; run: gnuplot docs/figures/fig5b_wear_parts.gp
set terminal pngcairo size 800,540 enhanced font "DejaVu Sans,12"
set encoding utf8
set output "docs/figures/fig5b_wear_parts.png"
set title "Fig. 5b: normal and scratch parts, V = 35 m/s, μ_a = 0.25"
set xlabel "impact angle θ [deg]"
set ylabel "wear volume [10^{-3} mm^3]"
set grid lc rgb "#d8d8d8"
set bars small
set datafile missing "nan"
set autoscale xfix
set offsets graph 0.02, graph 0.02, 0, 0
set yrange [0:*]
set key top right spacing 1.2
$c0 << EOD
5 0 0 0 0 0 0
10 0 0 0 0 0 0
15 0 0 0 0 0 0
20 0 0 0 0 0 0
25 0.136925659 0.08547215259 0 0 0.136925659 0.08547215259
30 0.6179003097 0.2541742888 0 0 0.6179003097 0.2541742888
35 1.439435965 0.2538568832 0 0 1.439435965 0.2538568832
40 1.752525909 0.1867702144 0 0 1.752525909 0.1867702144
45 1.782148338 0.1352838928 0 0 1.782148338 0.1352838928
50 1.588001813 0.1226450733 0 0 1.588001813 0.1226450733
55 1.322621961 0.114543801 0 0 1.322621961 0.114543801
60 0.9454526377 0.1361273926 0 0 0.9454526377 0.1361273926
65 0.5243914814 0.1268232486 0 0 0.5243914814 0.1268232486
70 0.1439387808 0.06476853819 0 0 0.1439387808 0.06476853819
75 0.1770027316 0.08574637653 0.1770027316 0.08574637653 0 0
80 0.2627868246 0.1210407052 0.2627868246 0.1210407052 0 0
85 0.3159726959 0.143471429 0.3159726959 0.143471429 0 0
90 0.3347968819 0.1502286414 0.3347968819 0.1502286414 0 0
EOD
plot $c0 using 1:2:3 with yerrorlines lw 2.5 lc rgb "#1f77b4" dt 1 pt 7 ps 0.9 title "total", \
     $c0 using 1:4 with linespoints lw 1.5 lc rgb "#d62728" dt 2 pt 4 ps 0.7 title "normal", \
     $c0 using 1:6 with linespoints lw 1.5 lc rgb "#2ca02c" dt 3 pt 8 ps 0.7 title "scratch"
