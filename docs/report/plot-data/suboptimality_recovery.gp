set terminal svg size 1100,560 dynamic font 'sans,11'
set output 'suboptimality_recovery.svg'
set title 'recovery from a 3 mm displaced start (default scenario; dashed: tool-speed cap lifted)'
set xlabel 'time [s]'
set ylabel '|lateral error| [mm]'
set logscale y
set format y '10^{%L}'
set yrange [1e-6:10]
set xrange [0:1.5]
set key outside right top
set grid
plot 'plot-data/recovery-gpsqp_converged-off3-cap-on.dat' using 1:(abs($2) > 1e-6 ? abs($2) : 1e-6) with lines lc 1 dashtype 1 lw 1.5 title 'gpsqp converged', 'plot-data/recovery-gpsqp_converged-off3-cap-off.dat' using 1:(abs($2) > 1e-6 ? abs($2) : 1e-6) with lines lc 1 dashtype 2 lw 1.5 title 'gpsqp converged, cap lifted', 'plot-data/recovery-gpsqp_rti-off3-cap-on.dat' using 1:(abs($2) > 1e-6 ? abs($2) : 1e-6) with lines lc 2 dashtype 1 lw 1.5 title 'gpsqp rti', 'plot-data/recovery-gpsqp_rti-off3-cap-off.dat' using 1:(abs($2) > 1e-6 ? abs($2) : 1e-6) with lines lc 2 dashtype 2 lw 1.5 title 'gpsqp rti, cap lifted', 'plot-data/recovery-gpsqp_cap_1-off3-cap-on.dat' using 1:(abs($2) > 1e-6 ? abs($2) : 1e-6) with lines lc 3 dashtype 1 lw 1.5 title 'gpsqp cap 1', 'plot-data/recovery-gpsqp_cap_1-off3-cap-off.dat' using 1:(abs($2) > 1e-6 ? abs($2) : 1e-6) with lines lc 3 dashtype 2 lw 1.5 title 'gpsqp cap 1, cap lifted', 'plot-data/recovery-gpsqp_gp_cap_1-off3-cap-on.dat' using 1:(abs($2) > 1e-6 ? abs($2) : 1e-6) with lines lc 4 dashtype 1 lw 1.5 title 'gpsqp gp cap 1', 'plot-data/recovery-gpsqp_gp_cap_1-off3-cap-off.dat' using 1:(abs($2) > 1e-6 ? abs($2) : 1e-6) with lines lc 4 dashtype 2 lw 1.5 title 'gpsqp gp cap 1, cap lifted', 'plot-data/recovery-ipopt_converged-off3-cap-on.dat' using 1:(abs($2) > 1e-6 ? abs($2) : 1e-6) with lines lc 5 dashtype 1 lw 1.5 title 'ipopt converged', 'plot-data/recovery-ipopt_converged-off3-cap-off.dat' using 1:(abs($2) > 1e-6 ? abs($2) : 1e-6) with lines lc 5 dashtype 2 lw 1.5 title 'ipopt converged, cap lifted', 0.01 with lines lc 'gray' dashtype 2 title 'settled (10 um)'
