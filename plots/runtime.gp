# Runtime vs number of points, log-log, one line per metric (median wall time, random inputs, 1 thread),
# from the CSV that scripts/bench.sh extracts from results/bench/benchmarks.json.
#   gnuplot -e "csv='results/bench/runtime.csv'; png='plots/runtime.png'; subtitle='rev'" plots/runtime.gp
if (!exists("csv")) csv = 'results/bench/runtime.csv'
if (!exists("png")) png = 'plots/runtime.png'
if (!exists("subtitle")) subtitle = ''
set terminal pngcairo size 1100,750 font ",11" noenhanced
set output png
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
# One colour per metric: its value solid, its gradient dashed in the same colour (13 lines would
# otherwise exhaust gnuplot's 8-colour default cycle).
metrics = "cd hd emd emd_exact sinkhorn swd sgw"
colors = "#1b9e77 #d95f02 #7570b3 #e7298a #66a61e #e6ab02 #000000"
# column 1 metric, 2 input, 3 threads, 4 N, 5 real_s, 6 cpu_s
sel(m) = sprintf("< awk -F, '$1==\"%s\" && $2==\"random\" && $3==1 {print $4\",\"$5}' %s", m, csv)
plot for [i=1:words(metrics)] sel(word(metrics,i)) using 1:2 with linespoints lw 2 dt 1 \
       lc rgb word(colors,i) pt (2*i) title word(metrics,i), \
     for [i=1:words(metrics)] sel(word(metrics,i)."_gradient") using 1:2 with linespoints lw 2 dt 2 \
       lc rgb word(colors,i) pt (2*i) title word(metrics,i)." gradient"
