# Dressing: tile scale vs area distortion (polycube map): re-plot with `gnuplot dress_area.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "dress_area.png"
set title "Dressing: tile scale vs area distortion (polycube map)"
set xlabel "dressing time (s)"
set ylabel "area ratio spread p95 / p5 (1 = uniform)"
set grid
set key outside right top
set xrange [0.0334242:5.3814]
set logscale x
set xtics add (0.05, 0.2, 0.5, 2, 5)
set yrange [0.902214:2.75334]
$S0 << EOD
3.7905264630000004 2.6256763687170093 "100"
3.257124293 2.534610361459679 "300"
EOD
$L0_0 << EOD
3.7905264630000004 2.6256763687170093 "100"
3.257124293 2.534610361459679 "300"
EOD
$P0 << EOD
3.257124293 2.534610361459679
EOD
$S1 << EOD
0.05123732400000001 1.0298780201088882 "100"
0.04745216 1.0318793200160454 "300"
EOD
$L1_0 << EOD
0.05123732400000001 1.0298780201088882 "100"
EOD
$L1_1 << EOD
0.04745216 1.0318793200160454 "300"
EOD
$P1 << EOD
0.04745216 1.0318793200160454
0.05123732400000001 1.0298780201088882
EOD
$S2 << EOD
0.11591370299999999 1.4141373413585239 "100"
0.11636945300000001 1.417194118149767 "300"
EOD
$L2_0 << EOD
0.11591370299999999 1.4141373413585239 "100"
EOD
$L2_1 << EOD
0.11636945300000001 1.417194118149767 "300"
EOD
$P2 << EOD
0.11591370299999999 1.4141373413585239
EOD
$S3 << EOD
0.805416158 1.8956874012916023 "100"
0.887817945 2.0434669287703064 "300"
EOD
$L3_0 << EOD
0.805416158 1.8956874012916023 "100"
0.887817945 2.0434669287703064 "300"
EOD
$P3 << EOD
0.805416158 1.8956874012916023
EOD
$S4 << EOD
0.09028252 2.092682628791772 "100"
0.07898216199999998 1.5767752875952874 "300"
EOD
$L4_0 << EOD
0.09028252 2.092682628791772 "100"
0.07898216199999998 1.5767752875952874 "300"
EOD
$P4 << EOD
0.07898216199999998 1.5767752875952874
EOD
$DEFAULT << EOD
3.257124293 2.534610361459679
0.11636945300000001 1.417194118149767
0.04745216 1.0318793200160454
0.887817945 2.0434669287703064
0.07898216199999998 1.5767752875952874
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
     $P4 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P4 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' title 'Pareto front (per series)', \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
