# Environment in the SH domain: CPU reference vs Vulkan: re-plot with `gnuplot render_devices_sh.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "render_devices_sh.png"
set title "Environment in the SH domain: CPU reference vs Vulkan"
set xlabel "render time (s)"
set ylabel "relative RMSE vs Monte Carlo"
set grid
set key outside right top
set xrange [0.0535041:0.167437]
set logscale x
set xtics add (0.06, 0.07, 0.08, 0.09)
set yrange [0.0288803:0.0469486]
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
$S2 << EOD
0.119183067 0.036301682135670955 "3"
0.143411198 0.04290980444015162 "4"
0.105331227 0.02986479224081362 "5"
EOD
$L2_0 << EOD
0.119183067 0.036301682135670955 "3"
0.143411198 0.04290980444015162 "4"
0.105331227 0.02986479224081362 "5"
EOD
$S3 << EOD
0.148261073 0.03859710558838438 "3"
0.102010504 0.04540144256057646 "4"
0.154767737 0.030507635973545277 "5"
EOD
$L3_0 << EOD
0.148261073 0.03859710558838438 "3"
0.102010504 0.04540144256057646 "4"
EOD
$L3_1 << EOD
0.154767737 0.030507635973545277 "5"
EOD
$PARETO << EOD
0.057883803 0.04290967935937508
0.065378868 0.03630163418366325
0.086249004 0.029864432257081772
EOD
$DEFAULT << EOD
0.086249004 0.029864432257081772
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "device, method = cpu, sh-per-pixel", \
     $L0_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "device, method = cpu, sh-per-vertex", \
     $L1_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $S2 using 1:2 with linespoints lc 3 pt 7 ps 1.2 title "device, method = gpu, sh-per-pixel", \
     $L2_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $S3 using 1:2 with linespoints lc 4 pt 7 ps 1.2 title "device, method = gpu, sh-per-vertex", \
     $L3_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $L3_1 using 1:2:3 with labels offset 0.6,-0.7 left font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $PARETO using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
