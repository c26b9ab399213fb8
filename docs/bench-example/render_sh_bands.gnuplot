# Environment in the SH domain (no shadows): bands and rotation: re-plot with `gnuplot render_sh_bands.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "render_sh_bands.png"
set title "Environment in the SH domain (no shadows): bands and rotation"
set xlabel "render time (s)"
set ylabel "relative RMSE vs Monte Carlo"
set grid
set key outside right top
set logscale x
set logscale y
$S0 << EOD
0.08817505 0.03630163418366325 "3"
0.068325213 0.04290967935937508 "4"
0.100299556 0.029864432257081772 "5"
EOD
$S1 << EOD
0.123452639 0.03859685588287821 "3"
0.139667658 0.04540123546691796 "4"
0.163465704 0.030507437555762094 "5"
EOD
$PARETO << EOD
0.068325213 0.04290967935937508
0.08817505 0.03630163418366325
0.100299556 0.029864432257081772
EOD
$DEFAULT << EOD
0.100299556 0.029864432257081772
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "method = sh-per-pixel", \
     $S0 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "method = sh-per-vertex", \
     $S1 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
