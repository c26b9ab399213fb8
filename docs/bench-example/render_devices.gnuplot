# Environment lighting: CPU reference vs Vulkan: re-plot with `gnuplot render_devices.gnuplot` in this folder
set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'
set output "render_devices.png"
set title "Environment lighting: CPU reference vs Vulkan"
set xlabel "render time (s)"
set ylabel "relative RMSE vs Monte Carlo"
set grid
set key outside right top
set logscale x
set logscale y
$S0 << EOD
0.08817505 0.03630163418366325 "sh-per-pixel"
0.068325213 0.04290967935937508 "sh-per-pixel"
0.100299556 0.029864432257081772 "sh-per-pixel"
0.123452639 0.03859685588287821 "sh-per-vertex"
0.139667658 0.04540123546691796 "sh-per-vertex"
0.163465704 0.030507437555762094 "sh-per-vertex"
0.08834677 0.14099313899161933 "q2tree"
0.091350741 0.019257463264843833 "q2tree"
0.268595954 0.011572451951944174 "q2tree"
0.066922945 0.04277474037518838 "median-cut"
0.121084352 0.013612832885837405 "median-cut"
0.183185546 0.006630384030587978 "median-cut"
EOD
$P0 << EOD
0.066922945 0.04277474037518838
0.08817505 0.03630163418366325
0.091350741 0.019257463264843833
0.121084352 0.013612832885837405
0.183185546 0.006630384030587978
EOD
$S1 << EOD
0.188222738 0.036301682135670955 "sh-per-pixel"
0.156585672 0.04290980444015162 "sh-per-pixel"
0.17165893 0.02986479224081362 "sh-per-pixel"
0.207816858 0.03859710558838438 "sh-per-vertex"
0.223949107 0.04540144256057646 "sh-per-vertex"
0.263901 0.030507635973545277 "sh-per-vertex"
0.219892643 0.1409932185215189 "q2tree"
0.303224317 0.01925736933190402 "q2tree"
0.8846088 0.011572332002223167 "q2tree"
0.213380502 0.04277475275720122 "median-cut"
0.306118435 0.013612480924637722 "median-cut"
0.800195563 0.006630394697473449 "median-cut"
EOD
$P1 << EOD
0.156585672 0.04290980444015162
0.17165893 0.02986479224081362
0.303224317 0.01925736933190402
0.306118435 0.013612480924637722
0.800195563 0.006630394697473449
EOD
$DEFAULT << EOD
0.091350741 0.019257463264843833
EOD
plot $S0 using 1:2 with linespoints lc 1 pt 7 ps 1.2 title "device = cpu", \
     $S0 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $P0 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P0 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle, \
     $S1 using 1:2 with linespoints lc 2 pt 7 ps 1.2 title "device = gpu", \
     $S1 using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle, \
     $P1 using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle, \
     $P1 using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' title 'Pareto front (per series)', \
     $DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'
