# Written by rd_robustness; run in this directory: gnuplot robustness_plots.gp
set terminal pngcairo size 1560,900 font 'sans,9'
set logscale x
set grid
unset key
set xtics ("0" 1e-16, "1e-14" 1e-14, "1e-12" 1e-12, "1e-10" 1e-10, "1e-08" 1e-08, "1e-06" 1e-06, "0.0001" 0.0001, "0.01" 0.01)
set xtics rotate by -45
set xlabel 'jitter (fraction of the bbox diagonal)'
set arrow 1 from screen 0.08,0.07 to screen 0.11,0.07 nohead lw 1.5 lc rgb '#1b9e77' dt 2
set label 1 'exact/walk/vis-on' at screen 0.115,0.07 left font 'sans,9' textcolor rgb '#1b9e77'
set arrow 2 from screen 0.3,0.07 to screen 0.33,0.07 nohead lw 1.5 lc rgb '#66c2a5' dt 2
set label 2 'exact/walk/vis-off' at screen 0.335,0.07 left font 'sans,9' textcolor rgb '#66c2a5'
set arrow 3 from screen 0.52,0.07 to screen 0.55,0.07 nohead lw 1.5 lc rgb '#386cb0' dt 2
set label 3 'exact/grid/vis-on' at screen 0.555,0.07 left font 'sans,9' textcolor rgb '#386cb0'
set arrow 4 from screen 0.74,0.07 to screen 0.77,0.07 nohead lw 1.5 lc rgb '#80b1d3' dt 2
set label 4 'exact/grid/vis-off' at screen 0.775,0.07 left font 'sans,9' textcolor rgb '#80b1d3'
set arrow 5 from screen 0.08,0.03 to screen 0.11,0.03 nohead lw 1.5 lc rgb '#d95f02' dt 1
set label 5 'inexact/walk/vis-on' at screen 0.115,0.03 left font 'sans,9' textcolor rgb '#d95f02'
set arrow 6 from screen 0.3,0.03 to screen 0.33,0.03 nohead lw 1.5 lc rgb '#e41a1c' dt 1
set label 6 'inexact/walk/vis-off' at screen 0.335,0.03 left font 'sans,9' textcolor rgb '#e41a1c'
set arrow 7 from screen 0.52,0.03 to screen 0.55,0.03 nohead lw 1.5 lc rgb '#e6ab02' dt 1
set label 7 'inexact/grid/vis-on' at screen 0.555,0.03 left font 'sans,9' textcolor rgb '#e6ab02'
set arrow 8 from screen 0.74,0.03 to screen 0.77,0.03 nohead lw 1.5 lc rgb '#984ea3' dt 1
set label 8 'inexact/grid/vis-off' at screen 0.775,0.03 left font 'sans,9' textcolor rgb '#984ea3'
set output 'robustness_failure.png'
set multiplot layout 2,3 title 'Runs degraded, crashed or timed out, by policy (predicates/location/visibility); lines offset by up to 2.8 points to stay apart' margins 0.06,0.98,0.16,0.92 spacing 0.07,0.14
set ylabel 'failure rate (%)'
set yrange [-5:105]
set title 'exact regular grid'
plot 'robustness_failure.dat' index 0 using 1:($2 + -2.8) with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_failure.dat' index 0 using 1:($3 + -2) with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_failure.dat' index 0 using 1:($4 + -1.2) with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_failure.dat' index 0 using 1:($5 + -0.4) with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_failure.dat' index 0 using 1:($6 + 0.4) with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_failure.dat' index 0 using 1:($7 + 1.2) with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_failure.dat' index 0 using 1:($8 + 2) with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_failure.dat' index 0 using 1:($9 + 2.8) with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
set title 'co-spherical points'
plot 'robustness_failure.dat' index 1 using 1:($2 + -2.8) with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_failure.dat' index 1 using 1:($3 + -2) with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_failure.dat' index 1 using 1:($4 + -1.2) with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_failure.dat' index 1 using 1:($5 + -0.4) with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_failure.dat' index 1 using 1:($6 + 0.4) with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_failure.dat' index 1 using 1:($7 + 1.2) with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_failure.dat' index 1 using 1:($8 + 2) with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_failure.dat' index 1 using 1:($9 + 2.8) with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
set title 'co-planar points'
plot 'robustness_failure.dat' index 2 using 1:($2 + -2.8) with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_failure.dat' index 2 using 1:($3 + -2) with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_failure.dat' index 2 using 1:($4 + -1.2) with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_failure.dat' index 2 using 1:($5 + -0.4) with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_failure.dat' index 2 using 1:($6 + 0.4) with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_failure.dat' index 2 using 1:($7 + 1.2) with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_failure.dat' index 2 using 1:($8 + 2) with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_failure.dat' index 2 using 1:($9 + 2.8) with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
set title 'surface, g = 10 (ellipsoid.off)'
plot 'robustness_failure.dat' index 3 using 1:($2 + -2.8) with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_failure.dat' index 3 using 1:($3 + -2) with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_failure.dat' index 3 using 1:($4 + -1.2) with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_failure.dat' index 3 using 1:($5 + -0.4) with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_failure.dat' index 3 using 1:($6 + 0.4) with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_failure.dat' index 3 using 1:($7 + 1.2) with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_failure.dat' index 3 using 1:($8 + 2) with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_failure.dat' index 3 using 1:($9 + 2.8) with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
set title 'surface, g = 20 (ellipsoid.off)'
plot 'robustness_failure.dat' index 4 using 1:($2 + -2.8) with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_failure.dat' index 4 using 1:($3 + -2) with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_failure.dat' index 4 using 1:($4 + -1.2) with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_failure.dat' index 4 using 1:($5 + -0.4) with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_failure.dat' index 4 using 1:($6 + 0.4) with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_failure.dat' index 4 using 1:($7 + 1.2) with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_failure.dat' index 4 using 1:($8 + 2) with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_failure.dat' index 4 using 1:($9 + 2.8) with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
set title 'near-degenerate sliver clusters'
plot 'robustness_failure.dat' index 5 using 1:($2 + -2.8) with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_failure.dat' index 5 using 1:($3 + -2) with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_failure.dat' index 5 using 1:($4 + -1.2) with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_failure.dat' index 5 using 1:($5 + -0.4) with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_failure.dat' index 5 using 1:($6 + 0.4) with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_failure.dat' index 5 using 1:($7 + 1.2) with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_failure.dat' index 5 using 1:($8 + 2) with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_failure.dat' index 5 using 1:($9 + 2.8) with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
unset multiplot
set output 'robustness_tets.png'
set multiplot layout 2,3 title 'Tet count (surface: tets inside the surface; others: all tets of the cube)' margins 0.06,0.98,0.16,0.92 spacing 0.07,0.14
set ylabel 'mean tet count'
set autoscale y
set title 'exact regular grid'
plot 'robustness_tets.dat' index 0 using 1:2 with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_tets.dat' index 0 using 1:3 with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_tets.dat' index 0 using 1:4 with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_tets.dat' index 0 using 1:5 with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_tets.dat' index 0 using 1:6 with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_tets.dat' index 0 using 1:7 with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_tets.dat' index 0 using 1:8 with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_tets.dat' index 0 using 1:9 with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
set title 'co-spherical points'
plot 'robustness_tets.dat' index 1 using 1:2 with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_tets.dat' index 1 using 1:3 with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_tets.dat' index 1 using 1:4 with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_tets.dat' index 1 using 1:5 with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_tets.dat' index 1 using 1:6 with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_tets.dat' index 1 using 1:7 with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_tets.dat' index 1 using 1:8 with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_tets.dat' index 1 using 1:9 with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
set title 'co-planar points'
plot 'robustness_tets.dat' index 2 using 1:2 with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_tets.dat' index 2 using 1:3 with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_tets.dat' index 2 using 1:4 with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_tets.dat' index 2 using 1:5 with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_tets.dat' index 2 using 1:6 with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_tets.dat' index 2 using 1:7 with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_tets.dat' index 2 using 1:8 with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_tets.dat' index 2 using 1:9 with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
set title 'surface, g = 10 (ellipsoid.off)'
plot 'robustness_tets.dat' index 3 using 1:2 with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_tets.dat' index 3 using 1:3 with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_tets.dat' index 3 using 1:4 with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_tets.dat' index 3 using 1:5 with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_tets.dat' index 3 using 1:6 with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_tets.dat' index 3 using 1:7 with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_tets.dat' index 3 using 1:8 with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_tets.dat' index 3 using 1:9 with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
set title 'surface, g = 20 (ellipsoid.off)'
plot 'robustness_tets.dat' index 4 using 1:2 with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_tets.dat' index 4 using 1:3 with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_tets.dat' index 4 using 1:4 with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_tets.dat' index 4 using 1:5 with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_tets.dat' index 4 using 1:6 with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_tets.dat' index 4 using 1:7 with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_tets.dat' index 4 using 1:8 with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_tets.dat' index 4 using 1:9 with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
set title 'near-degenerate sliver clusters'
plot 'robustness_tets.dat' index 5 using 1:2 with linespoints lw 1.5 lc rgb '#1b9e77' pt 4 dt 2 title 'exact/walk/vis-on', \
     'robustness_tets.dat' index 5 using 1:3 with linespoints lw 1.5 lc rgb '#66c2a5' pt 5 dt 2 title 'exact/walk/vis-off', \
     'robustness_tets.dat' index 5 using 1:4 with linespoints lw 1.5 lc rgb '#386cb0' pt 6 dt 2 title 'exact/grid/vis-on', \
     'robustness_tets.dat' index 5 using 1:5 with linespoints lw 1.5 lc rgb '#80b1d3' pt 7 dt 2 title 'exact/grid/vis-off', \
     'robustness_tets.dat' index 5 using 1:6 with linespoints lw 1.5 lc rgb '#d95f02' pt 8 dt 1 title 'inexact/walk/vis-on', \
     'robustness_tets.dat' index 5 using 1:7 with linespoints lw 1.5 lc rgb '#e41a1c' pt 9 dt 1 title 'inexact/walk/vis-off', \
     'robustness_tets.dat' index 5 using 1:8 with linespoints lw 1.5 lc rgb '#e6ab02' pt 10 dt 1 title 'inexact/grid/vis-on', \
     'robustness_tets.dat' index 5 using 1:9 with linespoints lw 1.5 lc rgb '#984ea3' pt 11 dt 1 title 'inexact/grid/vis-off'
unset multiplot
