# Written by tools/claims_study.py; run: gnuplot docs/figures/claims_normal_fraction.gp
set terminal pngcairo size 800,540 enhanced font "DejaVu Sans,12"
set encoding utf8
set output "docs/figures/claims_normal_fraction.png"
set title "Fig. 5 scene, μ_a = 0.25: normal part of the wear volume (1/2: the crossover)"
set xlabel "impact angle θ [deg]"
set ylabel "normal part / wear volume"
set grid lc rgb "#d8d8d8"
set bars small
set xrange [5:92]
set xtics 0,15,90
set mxtics 2
set yrange [0:1.05]
set arrow from graph 0, first 0.5 to graph 1, first 0.5 nohead lc rgb "#888888" dt 3
set key bottom right spacing 1.1 font ",11"
$rs0 << EOD
7.5 nan
10 nan
12.5 nan
15 nan
22.5 0
30 0
37.5 0
45 0
52.5 0
60 0
67.5 0
75 1
82.5 1
90 1
EOD
$rs8 << EOD
7.5 0.01418896746
10 0.1056929269
12.5 0.206724692
15 0.2958220836
22.5 0.490703898
30 0.6324537162
37.5 0.7588382052
45 0.8509205215
52.5 0.9061031415
60 0.9402357386
67.5 0.965264012
75 0.9819813902
82.5 0.9952759771
90 1
EOD
$rs9 << EOD
7.5 0.08307664244
10 0.1998236321
12.5 0.2999936266
15 0.3815299319
22.5 0.5513753567
30 0.6725982767
37.5 0.7855995496
45 0.8651513701
52.5 0.9110455341
60 0.9418038635
67.5 0.96520899
75 0.9825027457
82.5 0.9951199949
90 1
EOD
$rs10 << EOD
7.5 0.1652044633
10 0.2833617743
12.5 0.375622143
15 0.4482127757
22.5 0.5965855892
30 0.7019377966
37.5 0.8050749002
45 0.8732159743
52.5 0.9136477683
60 0.9429031938
67.5 0.9670619998
75 0.984211421
82.5 0.9955651385
90 1
EOD
$rs11 << EOD
7.5 0.2403400627
10 0.351312357
12.5 0.4345202102
15 0.499077406
22.5 0.6303872061
30 0.7236371079
37.5 0.8182099792
45 0.8784531815
52.5 0.9157809077
60 0.9454145569
67.5 0.9695934629
75 0.9859631823
82.5 0.9956430326
90 1
EOD
$limit << EOD
7.5 nan
10 nan
12.5 0.6616254751
15 0.6771609016
22.5 0.7361871123
30 0.7889786714
37.5 0.844988313
45 0.8888858093
52.5 0.9213171225
60 0.948778508
67.5 0.9709811015
75 0.9884905279
82.5 0.9954647038
90 1
EOD
plot $rs0 using 1:2 with linespoints lw 2 lc rgb "#7f7f7f" dt 2 pt 6 ps 0.8 title "r_s = 250 μm (paper)", \
     $rs8 using 1:2 with linespoints lw 2 lc rgb "#1f77b4" dt 1 pt 7 ps 0.7 title "r_s = 15.6 μm", \
     $rs9 using 1:2 with linespoints lw 2 lc rgb "#d62728" dt 1 pt 7 ps 0.7 title "r_s = 11 μm", \
     $rs10 using 1:2 with linespoints lw 2 lc rgb "#2ca02c" dt 1 pt 7 ps 0.7 title "r_s = 7.81 μm", \
     $rs11 using 1:2 with linespoints lw 2 lc rgb "#ff7f0e" dt 1 pt 7 ps 0.7 title "r_s = 5.52 μm", \
     $limit using 1:2 with linespoints lw 3 lc rgb "black" dt 1 pt 5 ps 0.8 title "limit (11, 7.81, 5.52 μm)"
