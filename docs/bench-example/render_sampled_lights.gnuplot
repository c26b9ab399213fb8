# Environment with shadows: Q2-tree vs median cut: re-plot with `gnuplot render_sampled_lights.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "render_sampled_lights.png"
set title "Environment with shadows: Q2-tree vs median cut"
set xlabel "render time (s)"
set ylabel "relative RMSE vs shadowed Monte Carlo"
set grid
set key outside right top
set logscale x
set logscale y
$S0 << EOD
0.066922945 0.04277474037518838 "16"
0.121084352 0.013612832885837405 "50"
0.183185546 0.006630384030587978 "200"
EOD
$S1 << EOD
0.08834677 0.14099313899161933 "16"
0.091350741 0.019257463264843833 "50"
0.268595954 0.011572451951944174 "200"
EOD
$PARETO << EOD
0.066922945 0.04277474037518838
0.091350741 0.019257463264843833
0.121084352 0.013612832885837405
0.183185546 0.006630384030587978
EOD
$DEFAULT << EOD
0.091350741 0.019257463264843833
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "method = median-cut", \
     $S0 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "method = q2tree", \
     $S1 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
