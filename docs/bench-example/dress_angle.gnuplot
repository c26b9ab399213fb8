# Dressing: tile scale vs angle distortion (polycube map): re-plot with `gnuplot dress_angle.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "dress_angle.png"
set title "Dressing: tile scale vs angle distortion (polycube map)"
set xlabel "dressing time (s)"
set ylabel "angle distortion, p95 over triangles (degrees)"
set grid
set key outside right top
set xrange [0.0334242:5.3814]
set logscale x
set xtics add (0.05, 0.2, 0.5, 2, 5)
set yrange [0.405561:43.4226]
$S0 << EOD
3.7905264630000004 40.45593423922867 "100"
3.257124293 34.12332222530621 "300"
EOD
$L0_0 << EOD
3.7905264630000004 40.45593423922867 "100"
3.257124293 34.12332222530621 "300"
EOD
$P0 << EOD
3.257124293 34.12332222530621
EOD
$S1 << EOD
0.05123732400000001 3.410331172838074 "100"
0.04745216 3.3722551167773522 "300"
EOD
$L1_0 << EOD
0.05123732400000001 3.410331172838074 "100"
EOD
$L1_1 << EOD
0.04745216 3.3722551167773522 "300"
EOD
$P1 << EOD
0.04745216 3.3722551167773522
EOD
$S2 << EOD
0.11591370299999999 6.279091145627132 "100"
0.11636945300000001 6.348494049772346 "300"
EOD
$L2_0 << EOD
0.11591370299999999 6.279091145627132 "100"
EOD
$L2_1 << EOD
0.11636945300000001 6.348494049772346 "300"
EOD
$P2 << EOD
0.11591370299999999 6.279091145627132
EOD
$S3 << EOD
0.805416158 30.80017709255449 "100"
0.887817945 22.838654300618874 "300"
EOD
$L3_0 << EOD
0.805416158 30.80017709255449 "100"
0.887817945 22.838654300618874 "300"
EOD
$P3 << EOD
0.805416158 30.80017709255449
0.887817945 22.838654300618874
EOD
$S4 << EOD
0.09028252 24.050967094855068 "100"
0.07898216199999998 23.227584671729353 "300"
EOD
$L4_0 << EOD
0.09028252 24.050967094855068 "100"
EOD
$L4_1 << EOD
0.07898216199999998 23.227584671729353 "300"
EOD
$P4 << EOD
0.07898216199999998 23.227584671729353
EOD
$DEFAULT << EOD
3.257124293 34.12332222530621
0.11636945300000001 6.348494049772346
0.04745216 3.3722551167773522
0.887817945 22.838654300618874
0.07898216199999998 23.227584671729353
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "mesh = bunny", \
     $L0_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $P0 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P0 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "mesh = procedural:rounded-cube", \
     $L1_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $L1_1 using 1:2:3 with labels offset 0.6,-0.7 left font ',9' notitle, \
     $P1 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P1 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $S2 using 1:2 with linespoints lc 3 pt 7 ps 1.2 title "mesh = procedural:sphere", \
     $L2_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $L2_1 using 1:2:3 with labels offset 0.6,-0.7 left font ',9' notitle, \
     $P2 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P2 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $S3 using 1:2 with linespoints lc 4 pt 7 ps 1.2 title "mesh = procedural:three-holes", \
     $L3_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $P3 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P3 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $S4 using 1:2 with linespoints lc 5 pt 7 ps 1.2 title "mesh = procedural:torus", \
     $L4_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $L4_1 using 1:2:3 with labels offset 0.6,-0.7 left font ',9' notitle, \
     $P4 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P4 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' title 'Pareto front (per series)', \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
