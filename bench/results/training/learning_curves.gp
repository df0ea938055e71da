# Re-render with: cd bench/results/training && gnuplot learning_curves.gp
set terminal pngcairo size 1100,650 noenhanced font 'DejaVu Sans,11'
set key left top
set grid
set yrange [0:2100]
set ylabel 'last-40 average of real episodes (steps)'
set style fill transparent solid 0.18 noborder

set output 'learning_curves.png'
set title 'Cart-pole: last-40 average of real episodes (mean ± std over seeds)'
set xlabel 'real episode'
set label 1 'paper: IMB-DDPG 1500 at ~310' at 310,1500 point pt 7 ps 1.2 offset 1,-1
set label 2 'paper: DDPG < 1000 at 500' at 500,1000 point pt 6 ps 1.2 right offset -1,-1
plot 'curve_episode_ddpg.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#d62728' notitle, '' using 1:2 with lines lw 2 lc rgb '#d62728' title 'ddpg (6 seeds)', \
     'curve_episode_mb-const.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#ff7f0e' notitle, '' using 1:2 with lines lw 2 lc rgb '#ff7f0e' title 'mb-const (6 seeds)', \
     'curve_episode_mb-var.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#2ca02c' notitle, '' using 1:2 with lines lw 2 lc rgb '#2ca02c' title 'mb-var (6 seeds)', \
     'curve_episode_mb-var-seb.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#9467bd' notitle, '' using 1:2 with lines lw 2 lc rgb '#9467bd' title 'mb-var-seb (6 seeds)', \
     'curve_episode_imb.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#1f77b4' notitle, '' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'imb (6 seeds)'
set format x '%g'

set output 'real_steps.png'
set title 'Cart-pole: last-40 average of real episodes (mean ± std over seeds)'
set xlabel 'real environment steps'
unset label 1
unset label 2
set format x '%.0s%c'
plot 'curve_steps_ddpg.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#d62728' notitle, '' using 1:2 with lines lw 2 lc rgb '#d62728' title 'ddpg (6 seeds)', \
     'curve_steps_mb-const.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#ff7f0e' notitle, '' using 1:2 with lines lw 2 lc rgb '#ff7f0e' title 'mb-const (6 seeds)', \
     'curve_steps_mb-var.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#2ca02c' notitle, '' using 1:2 with lines lw 2 lc rgb '#2ca02c' title 'mb-var (6 seeds)', \
     'curve_steps_mb-var-seb.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#9467bd' notitle, '' using 1:2 with lines lw 2 lc rgb '#9467bd' title 'mb-var-seb (6 seeds)', \
     'curve_steps_imb.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#1f77b4' notitle, '' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'imb (6 seeds)'
set format x '%g'
