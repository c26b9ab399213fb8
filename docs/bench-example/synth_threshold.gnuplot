# Tile synthesis (wrinkles): refinement threshold (max texel error): re-plot with `gnuplot synth_threshold.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "synth_threshold.png"
set title "Tile synthesis (wrinkles): refinement threshold (max texel error)"
set xlabel "synthesis time (s)"
set ylabel "seam ratio (1 = as smooth as the exemplar)"
set grid
set key outside right top
set xrange [2.29947:2.42932]
set logscale x
set xtics add (2.3, 2.4)
set yrange [1.0285:1.13677]
$S0 << EOD
2.308193849 1.0826355784617059 "0.5"
2.3246914370000002 1.0826355784617059 "2"
2.420131585 1.0826355784617059 "1"
EOD
$L0_0 << EOD
2.308193849 1.0826355784617059 "0.5"
2.3246914370000002 1.0826355784617059 "2"
2.420131585 1.0826355784617059 "1"
EOD
$PARETO << EOD
2.308193849 1.0826355784617059
EOD
$DEFAULT << EOD
2.420131585 1.0826355784617059
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "runs", \
     $L0_0 using 1:2:3 with labels offset 0.6,0.6 left font ',9' notitle, \
     $PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front', \
     $PARETO using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
