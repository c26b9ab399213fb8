# Tile synthesis: four-step vs diamond (Planar16): re-plot with `gnuplot synth_methods.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "synth_methods.png"
set title "Tile synthesis: four-step vs diamond (Planar16)"
set xlabel "synthesis time (s)"
set ylabel "seam ratio (1 = as smooth as the exemplar)"
set grid
set key outside right top
set xrange [0.041859:3.2686]
set logscale x
set xtics add (0.05, 0.07, 0.2, 0.3, 0.5, 0.7, 2, 3)
set yrange [1.00539:2.12546]
$S0 << EOD
2.195304512 1.441074154897523 "four-step"
0.074923164 2.0482126934951097 "diamond"
EOD
$L0_0 << EOD
2.195304512 1.441074154897523 "four-step"
0.074923164 2.0482126934951097 "diamond"
EOD
$P0 << EOD
0.074923164 2.0482126934951097
2.195304512 1.441074154897523
EOD
$S1 << EOD
2.420131585 1.0826355784617059 "four-step"
0.056534127 1.1853064341483064 "diamond"
EOD
$L1_0 << EOD
2.420131585 1.0826355784617059 "four-step"
0.056534127 1.1853064341483064 "diamond"
EOD
$P1 << EOD
0.056534127 1.1853064341483064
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
