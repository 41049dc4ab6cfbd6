# Written by wearsim plot from out/figures/fig4_speed/points.csv; run: gnuplot docs/figures/fig4b_wear_vs_speed.gp
set terminal pngcairo size 800,540 enhanced font "DejaVu Sans,12"
set encoding utf8
set output "docs/figures/fig4b_wear_vs_speed.png"
set title "Fig. 4 (bottom): normal impact, R_p = 1 cm, H = 1.7 GPa"
set xlabel "impact speed V [m/s]"
set ylabel "wear volume [mm^3]"
set grid lc rgb "#d8d8d8"
set bars small
set datafile missing "nan"
set autoscale xfix
set offsets graph 0.02, graph 0.02, 0, 0
set yrange [0:*]
set key top left spacing 1.2
$c0 << EOD
5 0.1656272636 0.0007348738456 0.2463994238
10 0.8100800043 0.0005348432964 0.9855976952
15 1.939146523 0.001563478526 2.217594814
20 3.535203178 0.00154595192 3.942390781
25 5.608307715 0.001426423214 6.159985595
30 8.143670392 0.003334458102 8.870379257
35 11.13734057 0.0008664209917 12.07357177
40 14.58802469 0.005552093271 15.76956312
45 18.49063681 0.002918950249 19.95835333
EOD
plot $c0 using 1:2:3 with yerrorlines lw 2.5 lc rgb "#1f77b4" dt 1 pt 7 ps 0.9 title "simulation", \
     $c0 using 1:4 with lines lc rgb "black" lw 1.5 dt 4 title "Eq. 16: m V_z^2/(2H)"
