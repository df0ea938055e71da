set terminal pngcairo size 800,480
set output 'sweep.png'
set title 'Single blackout from rest, bridge-only survival (100 episodes, seed 1)'
set xlabel 'blackout length (steps of 20 ms)'
set ylabel 'survival (%)'
set yrange [-5:105]
set key top right
set grid
plot 'sweep.dat' using 1:2 with linespoints title 'in-loop VE', \
     'sweep.dat' using 1:3 with linespoints title 'fitted VE, floor 1/4 of default', \
     'sweep.dat' using 1:4 with linespoints title 'fitted VE, floor = default'
