# Dressing: tile scale vs angle distortion (polycube map): re-plot with `gnuplot dress_angle.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "dress_angle.png"
set title "Dressing: tile scale vs angle distortion (polycube map)"
set xlabel "dressing time (s)"
set ylabel "angle distortion, p95 over triangles (degrees)"
set grid
set key outside right top
set logscale x
$S0 << EOD
6.960881823999999 40.45593423922867 "100"
6.73415085 34.12332222530621 "300"
EOD
$P0 << EOD
6.73415085 34.12332222530621
EOD
$S1 << EOD
0.09119867200000001 3.410331172838074 "100"
0.096810325 3.3722551167773522 "300"
EOD
$P1 << EOD
0.09119867200000001 3.410331172838074
0.096810325 3.3722551167773522
EOD
$S2 << EOD
0.26055145300000004 6.279091145627132 "100"
0.275840747 6.348494049772346 "300"
EOD
$P2 << EOD
0.26055145300000004 6.279091145627132
EOD
$S3 << EOD
1.449985523 30.80017709255449 "100"
1.280008007 22.838654300618874 "300"
EOD
$P3 << EOD
1.280008007 22.838654300618874
EOD
$S4 << EOD
0.102445191 24.050967094855068 "100"
0.105353468 23.227584671729353 "300"
EOD
$P4 << EOD
0.102445191 24.050967094855068
0.105353468 23.227584671729353
EOD
$DEFAULT << EOD
6.73415085 34.12332222530621
0.275840747 6.348494049772346
0.096810325 3.3722551167773522
1.280008007 22.838654300618874
0.105353468 23.227584671729353
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "mesh = bunny", \
     $S0 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $P0 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P0 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "mesh = procedural:rounded-cube", \
     $S1 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $P1 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P1 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $S2 using 1:2 with linespoints lc 3 pt 7 ps 1.2 title "mesh = procedural:sphere", \
     $S2 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $P2 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P2 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $S3 using 1:2 with linespoints lc 4 pt 7 ps 1.2 title "mesh = procedural:three-holes", \
     $S3 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $P3 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P3 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $S4 using 1:2 with linespoints lc 5 pt 7 ps 1.2 title "mesh = procedural:torus", \
     $S4 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $P4 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P4 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' title 'Pareto front (per series)', \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
