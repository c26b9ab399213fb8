# Tile synthesis (wrinkles): refinement threshold (max texel error): re-plot with `gnuplot synth_threshold.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "synth_threshold.png"
set title "Tile synthesis (wrinkles): refinement threshold (max texel error)"
set xlabel "synthesis time (s)"
set ylabel "seam ratio (1 = as smooth as the exemplar)"
set grid
set key outside right top
set logscale x
$S0 << EOD
2.411387574 1.0826355784617059 "2"
2.449924196 1.0826355784617059 "0.5"
2.469094711 1.0826355784617059 "1"
EOD
$PARETO << EOD
2.411387574 1.0826355784617059
EOD
$DEFAULT << EOD
2.469094711 1.0826355784617059
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "runs", \
     $S0 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
