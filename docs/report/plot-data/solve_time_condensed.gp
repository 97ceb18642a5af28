set terminal svg size 800,500 dynamic font 'sans,11'
set output 'solve_time_condensed.svg'
set title 'OCP solve time, condensed formulation (median)'
set xlabel 'prediction horizon hp'
set ylabel 'solve time [ms]'
set logscale x 2
set logscale y
set key left top
set grid
set xtics (4, 8, 12, 16, 24, 32, 64)
plot 'plot-data/solve_time_condensed-0.dat' using 1:2 with linespoints title 'gpsqp warm', 'plot-data/solve_time_condensed-1.dat' using 1:2 with linespoints title 'gpsqp cold', 'plot-data/solve_time_condensed-2.dat' using 1:2 with linespoints title 'ipopt warm', 'plot-data/solve_time_condensed-3.dat' using 1:2 with linespoints title 'ipopt cold', 'plot-data/solve_time_condensed-4.dat' using 1:2 with linespoints title 'ipopt-lbfgs warm', 'plot-data/solve_time_condensed-5.dat' using 1:2 with linespoints title 'ipopt-lbfgs cold'
