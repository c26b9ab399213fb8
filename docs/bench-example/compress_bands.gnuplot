# Compression: SH bands and fit (CPU, 8 bits): re-plot with `gnuplot compress_bands.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "compress_bands.png"
set title "Compression: SH bands and fit (CPU, 8 bits)"
set xlabel "compression time (s)"
set ylabel "held-out RMSE after quantization (linear radiance)"
set grid
set key outside right top
set xrange [0.343095:0.779766]
set logscale x
set xtics add (0.4, 0.5, 0.6, 0.7)
set yrange [0.00202053:0.193887]
set logscale y
set ytics add (0.003, 0.005, 0.007, 0.02, 0.03, 0.05, 0.07)
$S0 << EOD
0.363080931 0.018454166358040997 "2"
0.411618003 0.006816047141657452 "3"
0.486992452 0.004714696309578617 "4"
0.528679006 0.0027679661901753826 "5"
EOD
$L0_0 << EOD
0.363080931 0.018454166358040997 "2"
0.411618003 0.006816047141657452 "3"
0.486992452 0.004714696309578617 "4"
0.528679006 0.0027679661901753826 "5"
EOD
$S1 << EOD
0.37825914 0.0050738976897582305 "2"
0.418763682 0.0028711587575178873 "3"
0.446478276 0.003974547574084027 "4"
0.736842185 0.1415315249222739 "5"
EOD
$L1_0 << EOD
0.37825914 0.0050738976897582305 "2"
0.418763682 0.0028711587575178873 "3"
0.446478276 0.003974547574084027 "4"
0.736842185 0.1415315249222739 "5"
EOD
$PARETO << EOD
0.363080931 0.018454166358040997
0.37825914 0.0050738976897582305
0.418763682 0.0028711587575178873
0.528679006 0.0027679661901753826
EOD
$DEFAULT << EOD
0.486992452 0.004714696309578617
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "fit = cls", \
     $L0_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "fit = ls", \
     $L1_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $PARETO using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
