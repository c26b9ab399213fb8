# Tile synthesis (wrinkles): PCA rank of the candidate search: re-plot with `gnuplot synth_rank.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "synth_rank.png"
set title "Tile synthesis (wrinkles): PCA rank of the candidate search"
set xlabel "synthesis time (s)"
set ylabel "seam ratio (1 = as smooth as the exemplar)"
set grid
set key outside right top
set logscale x
$S0 << EOD
1.997436347 1.0868601580357204 "8"
2.202937073 1.0989335338704114 "16"
2.469094711 1.0826355784617059 "32"
EOD
$PARETO << EOD
1.997436347 1.0868601580357204
2.469094711 1.0826355784617059
EOD
$DEFAULT << EOD
2.469094711 1.0826355784617059
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "runs", \
     $S0 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
