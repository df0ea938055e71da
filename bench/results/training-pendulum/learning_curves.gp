# Re-render in this folder with: gnuplot learning_curves.gp
set terminal pngcairo size 1100,650 noenhanced font 'DejaVu Sans,11'
set key right bottom
set grid
set ylabel 'last-40 average of real episodes (return)'
set style fill transparent solid 0.18 noborder

set output 'learning_curves.png'
set title 'The pendulum protocol: Pendulum-v1, ddpg, ddpg-matched and imb-gated-early x seeds 10-60 x 40 real episodes'
set xlabel 'real episode'
plot 'curve_seed_ddpg_10.dat' using 1:2 with lines lw 0.6 lc rgb '#d62728' notitle, 'curve_seed_ddpg_20.dat' using 1:2 with lines lw 0.6 lc rgb '#d62728' notitle, 'curve_seed_ddpg_30.dat' using 1:2 with lines lw 0.6 lc rgb '#d62728' notitle, 'curve_seed_ddpg_40.dat' using 1:2 with lines lw 0.6 lc rgb '#d62728' notitle, 'curve_seed_ddpg_50.dat' using 1:2 with lines lw 0.6 lc rgb '#d62728' notitle, 'curve_seed_ddpg_60.dat' using 1:2 with lines lw 0.6 lc rgb '#d62728' notitle, 'curve_episode_ddpg.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#d62728' notitle, '' using 1:2 with lines lw 2 lc rgb '#d62728' title 'ddpg (6 seeds)', \
     'curve_seed_ddpg-matched_10.dat' using 1:2 with lines lw 0.6 lc rgb '#e377c2' notitle, 'curve_seed_ddpg-matched_20.dat' using 1:2 with lines lw 0.6 lc rgb '#e377c2' notitle, 'curve_seed_ddpg-matched_30.dat' using 1:2 with lines lw 0.6 lc rgb '#e377c2' notitle, 'curve_seed_ddpg-matched_40.dat' using 1:2 with lines lw 0.6 lc rgb '#e377c2' notitle, 'curve_episode_ddpg-matched.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#e377c2' notitle, '' using 1:2 with lines lw 2 lc rgb '#e377c2' title 'ddpg-matched (4 seeds)', \
     'curve_seed_imb-gated-early_10.dat' using 1:2 with lines lw 0.6 lc rgb '#bcbd22' notitle, 'curve_seed_imb-gated-early_20.dat' using 1:2 with lines lw 0.6 lc rgb '#bcbd22' notitle, 'curve_seed_imb-gated-early_30.dat' using 1:2 with lines lw 0.6 lc rgb '#bcbd22' notitle, 'curve_seed_imb-gated-early_40.dat' using 1:2 with lines lw 0.6 lc rgb '#bcbd22' notitle, 'curve_seed_imb-gated-early_50.dat' using 1:2 with lines lw 0.6 lc rgb '#bcbd22' notitle, 'curve_seed_imb-gated-early_60.dat' using 1:2 with lines lw 0.6 lc rgb '#bcbd22' notitle, 'curve_episode_imb-gated-early.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#bcbd22' notitle, '' using 1:2 with lines lw 2 lc rgb '#bcbd22' title 'imb-gated-early (6 seeds)'
set format x '%g'

set output 'real_steps.png'
set title 'The pendulum protocol: Pendulum-v1, ddpg, ddpg-matched and imb-gated-early x seeds 10-60 x 40 real episodes'
set xlabel 'real environment steps'
unset label 1
unset label 2
set format x '%.0s%c'
plot 'curve_steps_ddpg.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#d62728' notitle, '' using 1:2 with lines lw 2 lc rgb '#d62728' title 'ddpg (6 seeds)', \
     'curve_steps_ddpg-matched.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#e377c2' notitle, '' using 1:2 with lines lw 2 lc rgb '#e377c2' title 'ddpg-matched (4 seeds)', \
     'curve_steps_imb-gated-early.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#bcbd22' notitle, '' using 1:2 with lines lw 2 lc rgb '#bcbd22' title 'imb-gated-early (6 seeds)'
set format x '%g'

set terminal pngcairo size 1050,340 noenhanced font 'DejaVu Sans,9'
set output 'learning_curves_by_variant.png'
unset label 1
unset label 2
unset key
set xtics 8
set xlabel 'real episode'
set ylabel 'last-40 average'
set arrow 1 from graph 0, first -200 to graph 1, first -200 nohead dt 2 lc rgb '#888888'
set multiplot layout 1,3 title 'The pendulum protocol: Pendulum-v1, ddpg, ddpg-matched and imb-gated-early x seeds 10-60 x 40 real episodes'."\n".'thin: seeds, thick: mean, grey: ddpg''s mean, dashed: -200'
set title 'ddpg (6 seeds)'
plot 'curve_episode_ddpg.dat' using 1:2 with lines lw 2 lc rgb '#bbbbbb', 'curve_seed_ddpg_10.dat' using 1:2 with lines lw 0.7 lc rgb '#d62728', 'curve_seed_ddpg_20.dat' using 1:2 with lines lw 0.7 lc rgb '#d62728', 'curve_seed_ddpg_30.dat' using 1:2 with lines lw 0.7 lc rgb '#d62728', 'curve_seed_ddpg_40.dat' using 1:2 with lines lw 0.7 lc rgb '#d62728', 'curve_seed_ddpg_50.dat' using 1:2 with lines lw 0.7 lc rgb '#d62728', 'curve_seed_ddpg_60.dat' using 1:2 with lines lw 0.7 lc rgb '#d62728', 'curve_episode_ddpg.dat' using 1:2 with lines lw 2.5 lc rgb '#d62728'
set title 'ddpg-matched (4 seeds)'
plot 'curve_episode_ddpg.dat' using 1:2 with lines lw 2 lc rgb '#bbbbbb', 'curve_seed_ddpg-matched_10.dat' using 1:2 with lines lw 0.7 lc rgb '#e377c2', 'curve_seed_ddpg-matched_20.dat' using 1:2 with lines lw 0.7 lc rgb '#e377c2', 'curve_seed_ddpg-matched_30.dat' using 1:2 with lines lw 0.7 lc rgb '#e377c2', 'curve_seed_ddpg-matched_40.dat' using 1:2 with lines lw 0.7 lc rgb '#e377c2', 'curve_episode_ddpg-matched.dat' using 1:2 with lines lw 2.5 lc rgb '#e377c2'
set title 'imb-gated-early (6 seeds)'
plot 'curve_episode_ddpg.dat' using 1:2 with lines lw 2 lc rgb '#bbbbbb', 'curve_seed_imb-gated-early_10.dat' using 1:2 with lines lw 0.7 lc rgb '#bcbd22', 'curve_seed_imb-gated-early_20.dat' using 1:2 with lines lw 0.7 lc rgb '#bcbd22', 'curve_seed_imb-gated-early_30.dat' using 1:2 with lines lw 0.7 lc rgb '#bcbd22', 'curve_seed_imb-gated-early_40.dat' using 1:2 with lines lw 0.7 lc rgb '#bcbd22', 'curve_seed_imb-gated-early_50.dat' using 1:2 with lines lw 0.7 lc rgb '#bcbd22', 'curve_seed_imb-gated-early_60.dat' using 1:2 with lines lw 0.7 lc rgb '#bcbd22', 'curve_episode_imb-gated-early.dat' using 1:2 with lines lw 2.5 lc rgb '#bcbd22'
unset multiplot
unset arrow 1
