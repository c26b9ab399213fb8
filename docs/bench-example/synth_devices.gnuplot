# Tile synthesis (four-step, Planar16, rank 32, 64×64): error maps on CPU vs GPU: re-plot with `gnuplot synth_devices.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "synth_devices.png"
set title "Tile synthesis (four-step, Planar16, rank 32, 64×64): error maps on CPU vs GPU"
set xlabel "synthesis time (s)"
set ylabel "seam ratio (1 = as smooth as the exemplar)"
set grid
set key outside right top
set xrange [1.92323:13.0992]
set logscale x
set xtics add (2, 3, 4, 5, 6, 7, 8, 9)
set yrange [1.05396:1.46975]
$S0 << EOD
2.195304512 1.441074154897523 "cpu"
11.475778803 1.441074154897523 "gpu"
EOD
$L0_0 << EOD
2.195304512 1.441074154897523 "cpu"
11.475778803 1.441074154897523 "gpu"
EOD
$P0 << EOD
2.195304512 1.441074154897523
EOD
$S1 << EOD
2.420131585 1.0826355784617059 "cpu"
10.112316741 1.0826355784617059 "gpu"
EOD
$L1_0 << EOD
2.420131585 1.0826355784617059 "cpu"
10.112316741 1.0826355784617059 "gpu"
EOD
$P1 << EOD
2.420131585 1.0826355784617059
EOD
$DEFAULT << EOD
2.420131585 1.0826355784617059
2.195304512 1.441074154897523
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "preset = holes", \
     $L0_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $P0 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P0 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "preset = wrinkles", \
     $L1_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $P1 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P1 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' title 'Pareto front (per series)', \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
