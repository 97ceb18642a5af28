set terminal svg size 1000,900 dynamic background rgb 'white' font 'sans,12'
set datafile missing 'nan'
set output 'path.svg'
set title 'Desired and executed tool path (top view, mm) - ppfc'
set xlabel 'x [mm]'
set ylabel 'y [mm]'
set size ratio -1
set grid
plot 'plot_path.txt' using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#999999' title 'desired path', 'plot_data.txt' using ($2*1e3):($3*1e3) with lines lw 1 lc rgb '#d62728' title 'executed'
set size noratio
unset title
set output 'errors.svg'
set multiplot layout 4,1 title 'Errors over time (ppfc, gpsqp)'
set xlabel 'time [s]'
set ylabel 'lateral error [mm]'
plot 'plot_data.txt' using 1:8 with lines lc rgb '#1f77b4' notitle
set ylabel 'axis misalignment [deg]'
plot 'plot_data.txt' using 1:9 with lines lc rgb '#2ca02c' notitle
set ylabel 'layer height [mm]'
plot 'plot_data.txt' using 1:11 with lines lc rgb '#bbbbbb' title 'measured', '' using 1:10 with lines lw 2 lc rgb '#d62728' title 'true', 0.8 with lines dt 2 lc rgb 'black' title 'h_d'
set ylabel 'speed [mm/s]'
plot 'plot_data.txt' using 1:14 with lines lc rgb '#bbbbbb' title 'arc-length rate', '' using 1:13 with lines lw 2 lc rgb '#9467bd' title 'tool speed e_k . J_p q''', 5 with lines dt 2 lc rgb 'black' title 'v_d'
unset multiplot
set output 'solve_time.svg'
set title 'OCP solve time per period (gpsqp)'
set xlabel 'solve time [ms]'
set ylabel 'periods'
set style fill solid 0.6
binwidth = 0.206988
bin(x) = binwidth * floor(x / binwidth) + binwidth / 2
plot 'plot_data.txt' using (bin($12)):(1.0) smooth frequency with boxes lc rgb '#1f77b4' notitle
