set terminal svg size 800,500 dynamic font 'sans,11'
set output 'iterations_condensed.svg'
set title 'inner iterations per solve, condensed formulation'
set xlabel 'prediction horizon hp'
set ylabel 'inner iterations (mean)'
set logscale x 2
set logscale y
set key left top
set grid
set xtics (4, 8, 12, 16, 24, 32, 64)
plot 'plot-data/iterations_condensed-0.dat' using 1:2 with linespoints title 'gpsqp warm', 'plot-data/iterations_condensed-1.dat' using 1:2 with linespoints title 'gpsqp cold', 'plot-data/iterations_condensed-2.dat' using 1:2 with linespoints title 'ipopt warm', 'plot-data/iterations_condensed-3.dat' using 1:2 with linespoints title 'ipopt cold', 'plot-data/iterations_condensed-4.dat' using 1:2 with linespoints title 'ipopt-lbfgs warm', 'plot-data/iterations_condensed-5.dat' using 1:2 with linespoints title 'ipopt-lbfgs cold'
