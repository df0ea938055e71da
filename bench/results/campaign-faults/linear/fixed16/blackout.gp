# gnuplot blackout.gp  (run in this directory)
set terminal pngcairo size 1100,750 font 'Sans,10'
set output 'blackout.png'
set termoption noenhanced
set multiplot layout 2,1 title 'Bridged blackouts (blackout_025): truth vs the runtime estimate (VE dead reckoning while dark)'
set grid
set key top right
set object 1 rect from 2, graph 0 to 2.5, graph 1 fc rgb '#f4c2c2' fs solid 0.5 noborder behind
set object 2 rect from 6, graph 0 to 6.5, graph 1 fc rgb '#f4c2c2' fs solid 0.5 noborder behind
set ylabel 'theta (rad)'
plot 'blackout.dat' using 2:3 with lines lw 2 lc rgb '#1f77b4' title 'true theta', \
     '' using 2:4 with lines lw 1 dt 2 lc rgb '#d62728' title 'estimate', \
     '' using 2:($7 == 1 ? $4 : 1/0) with lines lw 3 lc rgb '#d62728' title 'VE dead reckoning (sensor dark)'
set xlabel 'time (s)'
set ylabel 'x (m)'
plot 'blackout.dat' using 2:5 with lines lw 2 lc rgb '#2ca02c' title 'true x', \
     '' using 2:6 with lines lw 1 dt 2 lc rgb '#9467bd' title 'estimate', \
     '' using 2:($7 == 1 ? $6 : 1/0) with lines lw 3 lc rgb '#9467bd' title 'VE dead reckoning (sensor dark)'
unset multiplot
