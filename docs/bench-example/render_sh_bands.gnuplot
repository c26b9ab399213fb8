# Environment in the SH domain (no shadows): bands and rotation: re-plot with `gnuplot render_sh_bands.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "render_sh_bands.png"
set title "Environment in the SH domain (no shadows): bands and rotation"
set xlabel "render time (s)"
set ylabel "relative RMSE vs Monte Carlo"
set grid
set key outside right top
set xrange [0.0535764:0.164411]
set logscale x
set xtics add (0.06, 0.07, 0.08, 0.09)
set yrange [0.0288803:0.0469484]
set logscale y
set ytics add (0.03, 0.035, 0.04, 0.045)
$S0 << EOD
0.065378868 0.03630163418366325 "3"
0.057883803 0.04290967935937508 "4"
0.086249004 0.029864432257081772 "5"
EOD
$L0_0 << EOD
0.065378868 0.03630163418366325 "3"
0.057883803 0.04290967935937508 "4"
0.086249004 0.029864432257081772 "5"
EOD
$S1 << EOD
0.110081434 0.03859685588287821 "3"
0.109537684 0.04540123546691796 "4"
0.152176883 0.030507437555762094 "5"
EOD
$L1_0 << EOD
0.110081434 0.03859685588287821 "3"
0.109537684 0.04540123546691796 "4"
0.152176883 0.030507437555762094 "5"
EOD
$PARETO << EOD
0.057883803 0.04290967935937508
0.065378868 0.03630163418366325
0.086249004 0.029864432257081772
EOD
$DEFAULT << EOD
0.086249004 0.029864432257081772
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "method = sh-per-pixel", \
     $L0_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "method = sh-per-vertex", \
     $L1_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $PARETO using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
