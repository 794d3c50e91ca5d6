# plots/calibration.gp — the metric calibration figure: for each known corruption of held-out ground-truth scans,
# each metric's score as a ratio to its score for the duplicated input (log scale; < 1: the metric rates the
# corruption better than copying the input). Left: whole scans, right: patches. Reads results/calibration_{whole,patches}.csv
# (scripts/calibration_table.py), writes plots/calibration.png and plots/calibration.svg. Run from the repository root.
# The corruptions are categories, so each metric is a column of markers, one per corruption, with no joining line.
load "plots/palette.gp"
array P[2] = ["whole", "patches"]
array T[2] = ["whole held-out scans", "patches of held-out scans"]
do for [ext in "png svg"] {
  if (ext eq "png") {
    set terminal pngcairo size 1800,760 noenhanced font "DejaVu Sans,11"
  } else {
    set terminal svg size 1800,760 noenhanced font "DejaVu Sans,11" background "#ffffff"
  }
  set output "plots/calibration." . ext
  set datafile separator " "
  set logscale y
  set format y "1e%L"
  set yrange [1e-5:1e2]
  set ylabel "score / score of the duplicated input (ratio, log scale)"
  set xlabel "corruption of the ground-truth scan (results/calibration.md describes each)"
  set grid ytics
  set xtics rotate by -35
  set key outside right top
  set offsets 0.5, 0.5, 0, 0
  set multiplot layout 1,2 title "Metric calibration (results/calibration.md): which metrics see scan lines"
  do for [k=1:2] {
    set title T[k]
    csv = "results/calibration_".P[k].".csv"
    head = system("head -n 1 " . csv)
    plot csv using 2:(NaN):xtic(strcol(3)) with points notitle, \
         for [c=4:12] csv using ($2 + (c - 8) * 0.08):(column(c) > 0 ? column(c) : NaN) \
         with points pt marker(word(head, c)) ps 1.4 lc rgb colour(word(head, c)) title label(word(head, c)), \
         1 with lines dt 2 lc rgb "#444444" title "= duplicated input"
  }
  unset multiplot
  unset output
}
