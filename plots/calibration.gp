# plots/calibration.gp — the metric calibration figure: for each known corruption of held-out ground-truth scans,
# each metric's score as a ratio to its score for the duplicated input (log scale; < 1: the metric rates the
# corruption better than copying the input). Left: whole scans, right: patches. Reads results/calibration_{whole,patches}.csv
# (scripts/calibration_table.py), writes plots/calibration.png. Run from the repository root.
set terminal pngcairo size 1800,700 font ",11"
set output "plots/calibration.png"
set datafile separator " "
set logscale y
set format y "10^{%L}"
set yrange [1e-5:1e2]
set ylabel "score / score of the duplicated input"
set grid ytics
set xtics rotate by -35 noenhanced
set key outside right top noenhanced
set style data linespoints
array P[2] = ["whole", "patches"]
array T[2] = ["whole held-out scans", "patches of held-out scans"]
set multiplot layout 1,2 title "Metric calibration (results/calibration.md): which metrics see scan lines"
do for [k=1:2] {
  set title T[k]
  csv = "results/calibration_".P[k].".csv"
  plot for [c=4:12] csv using 2:(column(c) > 0 ? column(c) : NaN):xtic(strcol(3)) \
       title columnhead(c) lw 2 pt (c % 7) + 1 ps 1.2
}
unset multiplot
