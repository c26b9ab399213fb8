# Dressing: tile scale vs area distortion (polycube map): re-plot with `gnuplot dress_area.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "dress_area.png"
set title "Dressing: tile scale vs area distortion (polycube map)"
set xlabel "dressing time (s)"
set ylabel "area ratio spread p95 / p5 (1 = uniform)"
set grid
set key outside right top
set logscale x
$S0 << EOD
6.960881823999999 2.6256763687170093 "100"
6.73415085 2.534610361459679 "300"
EOD
$P0 << EOD
6.73415085 2.534610361459679
EOD
$S1 << EOD
0.09119867200000001 1.0298780201088882 "100"
0.096810325 1.0318793200160454 "300"
EOD
$P1 << EOD
0.09119867200000001 1.0298780201088882
EOD
$S2 << EOD
0.26055145300000004 1.4141373413585239 "100"
0.275840747 1.417194118149767 "300"
EOD
$P2 << EOD
0.26055145300000004 1.4141373413585239
EOD
$S3 << EOD
1.449985523 1.8956874012916023 "100"
1.280008007 2.0434669287703064 "300"
EOD
$P3 << EOD
1.280008007 2.0434669287703064
1.449985523 1.8956874012916023
EOD
$S4 << EOD
0.102445191 2.092682628791772 "100"
0.105353468 1.5767752875952874 "300"
EOD
$P4 << EOD
0.102445191 2.092682628791772
0.105353468 1.5767752875952874
EOD
$DEFAULT << EOD
6.73415085 2.534610361459679
0.275840747 1.417194118149767
0.096810325 1.0318793200160454
1.280008007 2.0434669287703064
0.105353468 1.5767752875952874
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
