# Environment with shadows: CPU reference vs Vulkan (sampled lights): re-plot with `gnuplot render_devices.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "render_devices.png"
set title "Environment with shadows: CPU reference vs Vulkan (sampled lights)"
set xlabel "render time (s)"
set ylabel "relative RMSE vs shadowed Monte Carlo"
set grid
set key outside right top
set xrange [0.0550502:0.47851]
set logscale x
set xtics add (0.06, 0.07, 0.08, 0.09, 0.2, 0.3, 0.4)
set yrange [0.0051919:0.180057]
set logscale y
set ytics add (0.007, 0.02, 0.03, 0.05, 0.07)
$S0 << EOD
0.06390377 0.04277474037518838 "16"
0.100063275 0.013612832885837405 "50"
0.235795959 0.006630384030587978 "200"
EOD
$L0_0 << EOD
0.06390377 0.04277474037518838 "16"
0.100063275 0.013612832885837405 "50"
0.235795959 0.006630384030587978 "200"
EOD
$S1 << EOD
0.087705193 0.14099313899161933 "16"
0.096131696 0.019257463264843833 "50"
0.215758801 0.011572451951944174 "200"
EOD
$L1_0 << EOD
0.087705193 0.14099313899161933 "16"
0.096131696 0.019257463264843833 "50"
0.215758801 0.011572451951944174 "200"
EOD
$S2 << EOD
0.099900099 0.04277475275720122 "16"
0.143756999 0.013612480924637722 "50"
0.375971412 0.006630394697473449 "200"
EOD
$L2_0 << EOD
0.099900099 0.04277475275720122 "16"
0.143756999 0.013612480924637722 "50"
0.375971412 0.006630394697473449 "200"
EOD
$S3 << EOD
0.121172816 0.1409932185215189 "16"
0.152620618 0.01925736933190402 "50"
0.412214759 0.011572332002223167 "200"
EOD
$L3_0 << EOD
0.121172816 0.1409932185215189 "16"
0.152620618 0.01925736933190402 "50"
0.412214759 0.011572332002223167 "200"
EOD
$PARETO << EOD
0.06390377 0.04277474037518838
0.096131696 0.019257463264843833
0.100063275 0.013612832885837405
0.143756999 0.013612480924637722
0.215758801 0.011572451951944174
0.235795959 0.006630384030587978
EOD
$DEFAULT << EOD
0.096131696 0.019257463264843833
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "device, method = cpu, median-cut", \
     $L0_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "device, method = cpu, q2tree", \
     $L1_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $S2 using 1:2 with linespoints lc 3 pt 7 ps 1.2 title "device, method = gpu, median-cut", \
     $L2_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $S3 using 1:2 with linespoints lc 4 pt 7 ps 1.2 title "device, method = gpu, q2tree", \
     $L3_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $PARETO using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
