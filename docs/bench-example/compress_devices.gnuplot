# Compression: CPU vs GPU fit (CLS, 8 bits, 32×32 texels): re-plot with `gnuplot compress_devices.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "compress_devices.png"
set title "Compression: CPU vs GPU fit (CLS, 8 bits, 32×32 texels)"
set xlabel "compression time (s)"
set ylabel "held-out RMSE after quantization (linear radiance)"
set grid
set key outside right top
set xrange [0.274901:15.5297]
set logscale x
set xtics add (0.3, 0.5, 0.7, 2, 3, 5, 7)
set yrange [0.00237814:0.0214788]
set logscale y
set ytics add (0.003, 0.004, 0.005, 0.006, 0.007, 0.008, 0.009, 0.02)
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
4.797218665 0.01845405093911947 "2"
6.087807515 0.0068158174869491295 "3"
7.752564056 0.004714648123908015 "4"
11.758046376 0.002767915350742376 "5"
EOD
$L1_0 << EOD
4.797218665 0.01845405093911947 "2"
6.087807515 0.0068158174869491295 "3"
7.752564056 0.004714648123908015 "4"
11.758046376 0.002767915350742376 "5"
EOD
$PARETO << EOD
0.363080931 0.018454166358040997
0.411618003 0.006816047141657452
0.486992452 0.004714696309578617
0.528679006 0.0027679661901753826
11.758046376 0.002767915350742376
EOD
$DEFAULT << EOD
0.486992452 0.004714696309578617
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "device = cpu", \
     $L0_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "device = gpu", \
     $L1_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $PARETO using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
