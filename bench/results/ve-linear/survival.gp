# gnuplot survival.gp  (run in this directory): survival vs single-blackout length from rest
set terminal pngcairo size 1000,600 font 'Sans,10'
set output 'survival.png'
set termoption noenhanced
set title 'Single blackout from rest (cart-pole, tests/data/trained_cartpole.imb), ve-bridging survival, 100 episodes a point'
set xlabel 'blackout length (steps of 20 ms)'
set ylabel 'survival (%)'
set yrange [-5:105]
set xrange [0:310]
set grid
set key bottom left
set arrow 1 from 125, graph 0 to 125, graph 1 nohead dt 3 lc rgb '#888888'
plot 'survival.dat' using 1:(100*$4) with linespoints lw 2 pt 7 lc rgb '#d62728' title 'linear VE, float', \
     '' using 1:(100*$8) with linespoints lw 2 pt 5 lc rgb '#ff7f0e' title 'linear VE, Fixed16', \
     '' using 1:(100*$2) with linespoints lw 2 pt 7 lc rgb '#1f77b4' title 'trained VE, float', \
     '' using 1:(100*$6) with linespoints lw 2 pt 5 dt 2 lc rgb '#17becf' title 'trained VE, Fixed16', \
     '' using 1:(100*$10) with linespoints lw 1 pt 6 lc rgb '#2ca02c' title 'hold-last, float', \
     '' using 1:(100*$11) with linespoints lw 1 pt 4 dt 2 lc rgb '#2ca02c' title 'hold-last, Fixed16'
