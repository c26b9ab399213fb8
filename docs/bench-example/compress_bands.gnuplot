# Compression: SH bands and fit (CPU, 8 bits): re-plot with `gnuplot compress_bands.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "compress_bands.png"
set title "Compression: SH bands and fit (CPU, 8 bits)"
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
0.903383981 0.0050738976897582305 "2"
0.961022754 0.0028711587575178873 "3"
0.915755969 0.003974547574084027 "4"
1.225320786 0.1415315249222739 "5"
EOD
$PARETO << EOD
0.903383981 0.0050738976897582305
0.915755969 0.003974547574084027
0.961022754 0.0028711587575178873
1.097426218 0.0027679661901753826
EOD
$DEFAULT << EOD
1.011472457 0.004714696309578617
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "fit = cls", \
     $S0 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "fit = ls", \
     $S1 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
