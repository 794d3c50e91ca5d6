# Runtime vs number of points, log-log, one line per metric (median wall time, random inputs, 1 thread),
# from the CSV that scripts/bench.sh extracts from results/bench/benchmarks.json. Writes the PNG and an SVG beside it.
#   gnuplot -e "csv='results/bench/runtime.csv'; png='plots/runtime.png'; subtitle='rev'" plots/runtime.gp
# (scripts/bench.sh plot results/bench/benchmarks.json: the CSV and the figures from a committed run, no benchmark)
if (!exists("csv")) csv = 'results/bench/runtime.csv'
if (!exists("png")) png = 'plots/runtime.png'
if (!exists("subtitle")) subtitle = ''
do for [ext in "png svg"] {
  if (ext eq "png") {
    set terminal pngcairo size 1100,750 font "DejaVu Sans,11" noenhanced
    set output png
  } else {
    set terminal svg size 1100,750 font "DejaVu Sans,11" noenhanced background "#ffffff"
    set output png[1:strlen(png) - 4] . ".svg"
  }
  set datafile separator ","
  set logscale xy 2
  set logscale y 10
  set format y "%g"
  set xlabel "N (points per cloud)"
  set ylabel "median wall time per call [s]"
  set title "pcdist metric runtime (random clouds in the unit cube, 1 thread, 2-core shared machine)\n".subtitle
  set key outside right top
  set grid xtics ytics mytics
  set xrange [200:21000]
  set xtics (256, 512, 1024, 2048, 4096, 8192, 16384)
  # One colour and marker per metric (plots/palette.gp): its value solid with filled markers, its gradient
  # dashed in the same colour. N is a continuous size parameter, so each metric's points are joined.
  load "plots/palette.gp"
  metrics = "cd hd emd emd_exact sinkhorn swd sgw"
  # column 1 metric, 2 input, 3 threads, 4 N, 5 real_s, 6 cpu_s
  sel(m) = sprintf("< awk -F, '$1==\"%s\" && $2==\"random\" && $3==1 {print $4\",\"$5}' %s", m, csv)
  plot for [i=1:words(metrics)] sel(word(metrics,i)) using 1:2 with linespoints lw 2 dt 1 \
         lc rgb colour(word(metrics,i)) pt marker(word(metrics,i)) title word(metrics,i), \
       for [i=1:words(metrics)] sel(word(metrics,i)."_gradient") using 1:2 with linespoints lw 2 dt 2 \
         lc rgb colour(word(metrics,i)) pt marker(word(metrics,i)) - 1 title word(metrics,i)." gradient"
  unset output
}
