# Compression: CPU vs GPU (CLS, 8 bits): re-plot with `gnuplot compress_devices.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "compress_devices.png"
set title "Compression: CPU vs GPU (CLS, 8 bits)"
set xlabel "compression time (s)"
set ylabel "held-out RMSE after quantization (linear radiance)"
set grid
set key outside right top
set logscale x
set logscale y
$S0 << EOD
0.939578722 0.018454166358040997 "2"
1.018528099 0.006816047141657452 "3"
1.011472457 0.004714696309578617 "4"
1.097426218 0.0027679661901753826 "5"
EOD
$S1 << EOD
5.921002142 0.01845405093911947 "2"
7.340147725 0.0068158174869491295 "3"
9.324599283 0.004714648123908015 "4"
12.139854321 0.002767915350742376 "5"
EOD
$PARETO << EOD
0.939578722 0.018454166358040997
1.011472457 0.004714696309578617
1.097426218 0.0027679661901753826
12.139854321 0.002767915350742376
EOD
$DEFAULT << EOD
1.011472457 0.004714696309578617
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "device = cpu", \
     $S0 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "device = gpu", \
     $S1 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
