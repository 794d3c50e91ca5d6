# Whole-scan runtime vs number of points, log-log: one colour per metric, 1 thread solid, 2 threads dashed
# (simulated HDL-64E scans subsampled to N; N = 131072: the whole scans), from results/bench/scan.csv
# (scripts/bench_scan.py). Writes the PNG and an SVG beside it. N is a continuous size parameter: lines.
#   gnuplot -e "csv='results/bench/scan.csv'; png='plots/runtime_scale.png'; subtitle='rev'" plots/runtime_scale.gp
# (/usr/bin/python3 scripts/bench_scan.py --plot-only: the figures from the committed results/bench/scan.*)
if (!exists("csv")) csv = 'results/bench/scan.csv'
if (!exists("png")) png = 'plots/runtime_scale.png'
if (!exists("subtitle")) subtitle = ''
do for [ext in "png svg"] {
  if (ext eq "png") {
    set terminal pngcairo size 1100,700 font "DejaVu Sans,11" noenhanced
    set output png
  } else {
    set terminal svg size 1100,700 font "DejaVu Sans,11" noenhanced background "#ffffff"
    set output png[1:strlen(png) - 4] . ".svg"
  }
  set datafile separator ","
  set logscale xy 2
  set logscale y 10
  set format y "%g"
  set xlabel "N (points per scan; 131072 = whole scans, equalised to the smaller: 127990)"
  set ylabel "wall time per call [s]"
  set title "pcdist on whole simulated lidar scans (2-core shared machine)\n".subtitle
  set key outside right top
  set grid xtics ytics mytics
  set xrange [7000:150000]
  set xtics (8192, 16384, 32768, 65536, 131072)
  load "plots/palette.gp"
  metrics = "cd hd emd swd sgw sinkhorn"
  # columns: metric, threads, N, real_s
  sel(m, t) = sprintf("< awk -F, '$1==\"%s\" && $2==%d {print $3\",\"$4}' %s", m, t, csv)
  plot for [i=1:words(metrics)] sel(word(metrics,i), 1) using 1:2 with linespoints lw 2 dt 1 \
         lc rgb colour(word(metrics,i)) pt marker(word(metrics,i)) title word(metrics,i)." 1 thread", \
       for [i=1:words(metrics)] sel(word(metrics,i), 2) using 1:2 with linespoints lw 2 dt 2 \
         lc rgb colour(word(metrics,i)) pt marker(word(metrics,i)) - 1 title word(metrics,i)." 2 threads"
  unset output
}
