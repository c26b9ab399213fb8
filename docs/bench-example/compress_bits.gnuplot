# Compression: quantization bits (CLS, CPU): re-plot with `gnuplot compress_bits.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "compress_bits.png"
set title "Compression: quantization bits (CLS, CPU)"
set xlabel "quantization bits per coefficient (the .shbtf stores one byte each)"
set ylabel "held-out RMSE after quantization (linear radiance)"
set grid
set key outside right top
set xrange [2.6:8.4]
set yrange [0.00465595:0.00558434]
set logscale y
set ytics add (0.0048, 0.005, 0.0052, 0.0054)
$S0 << EOD
3 0.005514756552877247 ""
4 0.0048769143183299375 ""
5 0.004753621269224884 ""
6 0.004723935080600092 ""
7 0.004716364373434458 ""
8 0.004714696309578617 ""
EOD
$PARETO << EOD
3 0.005514756552877247
4 0.0048769143183299375
5 0.004753621269224884
6 0.004723935080600092
7 0.004716364373434458
8 0.004714696309578617
EOD
$DEFAULT << EOD
8 0.004714696309578617
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "runs", \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $PARETO using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
