# Re-render with: cd bench/results/training/protocol-interim && gnuplot learning_curves.gp
set terminal pngcairo size 1100,650 noenhanced font 'DejaVu Sans,11'
set key left top
set grid
set yrange [0:2100]
set ylabel 'last-40 average of real episodes (steps)'
set style fill transparent solid 0.18 noborder

set output 'learning_curves.png'
set title 'Protocol so far (interim: 22 of 54 runs)'
set xlabel 'real episode'
set label 1 'paper: IMB-DDPG 1500 at ~310' at 310,1500 point pt 7 ps 1.2 offset 1,-1
set label 2 'paper: DDPG < 1000 at 500' at 500,1000 point pt 6 ps 1.2 right offset -1,-1
plot 'curve_seed_ddpg_10.dat' using 1:2 with lines lw 0.6 lc rgb '#d62728' notitle, 'curve_seed_ddpg_20.dat' using 1:2 with lines lw 0.6 lc rgb '#d62728' notitle, 'curve_seed_ddpg_30.dat' using 1:2 with lines lw 0.6 lc rgb '#d62728' notitle, 'curve_episode_ddpg.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#d62728' notitle, '' using 1:2 with lines lw 2 lc rgb '#d62728' title 'ddpg (3 seeds)', \
     'curve_seed_mb-const_10.dat' using 1:2 with lines lw 0.6 lc rgb '#ff7f0e' notitle, 'curve_episode_mb-const.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#ff7f0e' notitle, '' using 1:2 with lines lw 2 lc rgb '#ff7f0e' title 'mb-const (1 seeds)', \
     'curve_seed_mb-var_10.dat' using 1:2 with lines lw 0.6 lc rgb '#2ca02c' notitle, 'curve_episode_mb-var.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#2ca02c' notitle, '' using 1:2 with lines lw 2 lc rgb '#2ca02c' title 'mb-var (1 seeds)', \
     'curve_seed_mb-var-seb_10.dat' using 1:2 with lines lw 0.6 lc rgb '#9467bd' notitle, 'curve_episode_mb-var-seb.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#9467bd' notitle, '' using 1:2 with lines lw 2 lc rgb '#9467bd' title 'mb-var-seb (1 seeds)', \
     'curve_seed_imb_10.dat' using 1:2 with lines lw 0.6 lc rgb '#1f77b4' notitle, 'curve_seed_imb_20.dat' using 1:2 with lines lw 0.6 lc rgb '#1f77b4' notitle, 'curve_seed_imb_30.dat' using 1:2 with lines lw 0.6 lc rgb '#1f77b4' notitle, 'curve_episode_imb.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#1f77b4' notitle, '' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'imb (3 seeds)', \
     'curve_seed_imb-gated_10.dat' using 1:2 with lines lw 0.6 lc rgb '#17becf' notitle, 'curve_seed_imb-gated_20.dat' using 1:2 with lines lw 0.6 lc rgb '#17becf' notitle, 'curve_seed_imb-gated_30.dat' using 1:2 with lines lw 0.6 lc rgb '#17becf' notitle, 'curve_seed_imb-gated_40.dat' using 1:2 with lines lw 0.6 lc rgb '#17becf' notitle, 'curve_episode_imb-gated.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#17becf' notitle, '' using 1:2 with lines lw 2 lc rgb '#17becf' title 'imb-gated (4 seeds)', \
     'curve_seed_ddpg-gated_10.dat' using 1:2 with lines lw 0.6 lc rgb '#000000' notitle, 'curve_seed_ddpg-gated_20.dat' using 1:2 with lines lw 0.6 lc rgb '#000000' notitle, 'curve_seed_ddpg-gated_30.dat' using 1:2 with lines lw 0.6 lc rgb '#000000' notitle, 'curve_episode_ddpg-gated.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#000000' notitle, '' using 1:2 with lines lw 2 lc rgb '#000000' title 'ddpg-gated (3 seeds)', \
     'curve_seed_ddpg-matched_10.dat' using 1:2 with lines lw 0.6 lc rgb '#e377c2' notitle, 'curve_seed_ddpg-matched_20.dat' using 1:2 with lines lw 0.6 lc rgb '#e377c2' notitle, 'curve_seed_ddpg-matched_30.dat' using 1:2 with lines lw 0.6 lc rgb '#e377c2' notitle, 'curve_episode_ddpg-matched.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#e377c2' notitle, '' using 1:2 with lines lw 2 lc rgb '#e377c2' title 'ddpg-matched (3 seeds)', \
     'curve_seed_imb-ens_10.dat' using 1:2 with lines lw 0.6 lc rgb '#bcbd22' notitle, 'curve_seed_imb-ens_20.dat' using 1:2 with lines lw 0.6 lc rgb '#bcbd22' notitle, 'curve_seed_imb-ens_30.dat' using 1:2 with lines lw 0.6 lc rgb '#bcbd22' notitle, 'curve_episode_imb-ens.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#bcbd22' notitle, '' using 1:2 with lines lw 2 lc rgb '#bcbd22' title 'imb-ens (3 seeds)'
set format x '%g'

set output 'real_steps.png'
set title 'Protocol so far (interim: 22 of 54 runs)'
set xlabel 'real environment steps'
unset label 1
unset label 2
set format x '%.0s%c'
plot 'curve_steps_ddpg.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#d62728' notitle, '' using 1:2 with lines lw 2 lc rgb '#d62728' title 'ddpg (3 seeds)', \
     'curve_steps_mb-const.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#ff7f0e' notitle, '' using 1:2 with lines lw 2 lc rgb '#ff7f0e' title 'mb-const (1 seeds)', \
     'curve_steps_mb-var.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#2ca02c' notitle, '' using 1:2 with lines lw 2 lc rgb '#2ca02c' title 'mb-var (1 seeds)', \
     'curve_steps_mb-var-seb.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#9467bd' notitle, '' using 1:2 with lines lw 2 lc rgb '#9467bd' title 'mb-var-seb (1 seeds)', \
     'curve_steps_imb.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#1f77b4' notitle, '' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'imb (3 seeds)', \
     'curve_steps_imb-gated.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#17becf' notitle, '' using 1:2 with lines lw 2 lc rgb '#17becf' title 'imb-gated (4 seeds)', \
     'curve_steps_ddpg-gated.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#000000' notitle, '' using 1:2 with lines lw 2 lc rgb '#000000' title 'ddpg-gated (3 seeds)', \
     'curve_steps_ddpg-matched.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#e377c2' notitle, '' using 1:2 with lines lw 2 lc rgb '#e377c2' title 'ddpg-matched (3 seeds)', \
     'curve_steps_imb-ens.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#bcbd22' notitle, '' using 1:2 with lines lw 2 lc rgb '#bcbd22' title 'imb-ens (3 seeds)'
set format x '%g'
