# Written by tools/claims_study.py; run: gnuplot docs/figures/claims_wv_mu_a_ratio.gp
set terminal pngcairo size 800,540 enhanced font "DejaVu Sans,12"
set encoding utf8
set output "docs/figures/claims_wv_mu_a_ratio.png"
set title "Fig. 6 scene: wear volume at lower μ_a over that at μ_a = 0.25"
set xlabel "impact angle θ [deg]"
set ylabel "WV(μ_a) / WV(0.25)"
set grid lc rgb "#d8d8d8"
set bars small
set xrange [12:92]
set xtics 0,15,90
set mxtics 2
set arrow from graph 0, first 1 to graph 1, first 1 nohead lc rgb "#888888" dt 3
set key top right spacing 1.1 font ",11"
$r10 << EOD
15 1.295307808 1.210801799 1.159377196 1.066306314
22.5 1.149715834 1.108994604 1.082640056 1.029556883
30 1.071782192 1.052051997 1.039618394 1.017822001
37.5 1.038408398 1.02535311 1.018365937 1.034527754
45 1.020286894 1.019305197 1.01751918 1.001718743
52.5 1.023242002 1.022793469 1.021783382 1.015159768
60 1.026289066 1.025277924 1.021352711 1.007083598
67.5 1.024132793 1.018847117 1.014319663 1.009508258
75 1.012751186 1.010007076 1.008856389 1.008002061
82.5 1.0064739 1.005259889 1.005429243 1.009306594
90 1 1 1 1
EOD
$r15 << EOD
15 1.17769004 1.128338131 1.097483792 1.034415824
22.5 1.091467723 1.067323748 1.051460404 1.018451865
30 1.044338501 1.032534177 1.024993994 1.010637088
37.5 1.023628885 1.015269314 1.010494809 1.010697575
45 1.010651044 1.011058752 1.010234532 0.9968880047
52.5 1.01320313 1.013182444 1.013391036 1.015401654
60 1.0158444 1.016241895 1.014099073 1.004062909
67.5 1.014524471 1.011987997 1.009233244 1.005873544
75 1.007730646 1.006157199 1.00535965 1.004551622
82.5 1.004023575 1.003279237 1.003247726 1.004715214
90 1 1 1 1
EOD
plot $r10 using 1:2 with linespoints lw 1.5 lc rgb "#1f77b4" dt 4 pt 7 ps 0.6 title "μ_a = 0.1, r_s = 15.6 μm", \
     $r10 using 1:3 with linespoints lw 1.5 lc rgb "#1f77b4" dt 3 pt 7 ps 0.6 title "μ_a = 0.1, r_s = 11 μm", \
     $r10 using 1:4 with linespoints lw 1.5 lc rgb "#1f77b4" dt 2 pt 7 ps 0.6 title "μ_a = 0.1, r_s = 7.81 μm", \
     $r10 using 1:5 with linespoints lw 3 lc rgb "#1f77b4" dt 1 pt 5 ps 0.8 title "μ_a = 0.1, limit (15.6, 11, 7.81 μm)", \
     $r15 using 1:2 with linespoints lw 1.5 lc rgb "#d62728" dt 4 pt 7 ps 0.6 title "μ_a = 0.15, r_s = 15.6 μm", \
     $r15 using 1:3 with linespoints lw 1.5 lc rgb "#d62728" dt 3 pt 7 ps 0.6 title "μ_a = 0.15, r_s = 11 μm", \
     $r15 using 1:4 with linespoints lw 1.5 lc rgb "#d62728" dt 2 pt 7 ps 0.6 title "μ_a = 0.15, r_s = 7.81 μm", \
     $r15 using 1:5 with linespoints lw 3 lc rgb "#d62728" dt 1 pt 5 ps 0.8 title "μ_a = 0.15, limit (15.6, 11, 7.81 μm)"
