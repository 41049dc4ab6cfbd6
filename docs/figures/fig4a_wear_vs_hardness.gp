# Written by wearsim plot from out/figures/fig4_hardness/points.csv; run: gnuplot docs/figures/fig4a_wear_vs_hardness.gp
set terminal pngcairo size 800,540 enhanced font "DejaVu Sans,12"
set encoding utf8
set output "docs/figures/fig4a_wear_vs_hardness.png"
set title "Fig. 4 (top): normal impact, R_p = 1 cm, V_z = 45 m/s"
set xlabel "hardness H [GPa]"
set ylabel "wear volume [mm^3]"
set grid lc rgb "#d8d8d8"
set bars small
set datafile missing "nan"
set autoscale xfix
set offsets graph 0.02, graph 0.02, 0, 0
set yrange [0:*]
set key top right spacing 1.2
$c0 << EOD
0.5 62.89783018 0.01092201479 67.85840132
0.75 42.21327628 0.004299541751 45.23893421
1 31.69342038 0.002027607952 33.92920066
1.25 25.30385576 0.003419545011 27.14336053
1.5 21.00861566 0.003851327011 22.61946711
1.75 17.94863281 0.003476413043 19.38811466
2 15.62515164 0.003869023071 16.96460033
2.25 13.80140115 0.00363338654 15.07964474
2.5 12.34133602 0.001044691475 13.57168026
2.75 11.15271406 0.003517350605 12.33789115
3 10.15670558 0.001920528693 11.30973355
3.25 9.314276254 0.001874141942 10.43975405
3.5 8.586478661 0.004515219143 9.694057331
3.75 7.951753329 0.003065791193 9.047786842
4 7.39130342 0.002247542638 8.482300165
EOD
plot $c0 using 1:2:3 with yerrorlines lw 2.5 lc rgb "#1f77b4" dt 1 pt 7 ps 0.9 title "simulation", \
     $c0 using 1:4 with lines lc rgb "black" lw 1.5 dt 4 title "Eq. 16: m V_z^2/(2H)"
