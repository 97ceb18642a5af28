set terminal svg size 800,500 dynamic font 'sans,11'
set output 'iterations_sparse.svg'
set title 'inner iterations per solve, sparse formulation'
set xlabel 'prediction horizon hp'
set ylabel 'inner iterations (mean)'
set logscale x 2
set logscale y
set key left top
set grid
set xtics (4, 8, 12, 16, 24, 32, 64)
plot 'plot-data/iterations_sparse-0.dat' using 1:2 with linespoints title 'gpsqp warm', 'plot-data/iterations_sparse-1.dat' using 1:2 with linespoints title 'gpsqp cold', 'plot-data/iterations_sparse-2.dat' using 1:2 with linespoints title 'ipopt warm', 'plot-data/iterations_sparse-3.dat' using 1:2 with linespoints title 'ipopt cold', 'plot-data/iterations_sparse-6.dat' using 1:2 with linespoints title 'gpsqp-dense warm', 'plot-data/iterations_sparse-8.dat' using 1:2 with linespoints title 'gpsqp-cholmod warm'
