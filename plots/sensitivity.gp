# Normalised sensitivity curves, one line per metric, from a CSV written by `pcdist sensitivity --csv`
# (like the paper's "Distance metrics on jitter (normalized)" figure).
#
#   gnuplot -e "csv='results/sensitivity_jitter.csv'; out='plots/sensitivity_jitter.png'; xlabel='jitter sigma [m]'" plots/sensitivity.gp
#
# Variables: csv (input, required), out (PNG; default: csv with .png), xlabel, title.
# CSV layout: a '# command' line, then the header level,<m>_mean,<m>_std,<m>_normalized,... .

if (!exists("csv")) { print "usage: gnuplot -e \"csv='FILE.csv'\" plots/sensitivity.gp"; exit status 1 }
if (!exists("out")) { out = csv[1:strlen(csv) - 4] . ".png" }
if (!exists("xlabel")) { xlabel = "level" }
header = system(sprintf("grep -v '^#' '%s' | head -n 1 | tr ',' ' '", csv))
command = system(sprintf("grep -m 1 '^#' '%s' | cut -c 3-", csv))
if (!exists("title")) {
  title = "Distance metrics (normalized)"
  p = strstrt(command, "--perturbation ")
  if (p > 0) { title = "Distance metrics on " . word(command[p:], 2) . " (normalized)" }
}
metric_count = (words(header) - 1) / 3

set terminal pngcairo size 900,600 enhanced font "sans,11"
set output out
set datafile separator ","
set datafile commentschars "#"
set title title
set xlabel xlabel
set ylabel "distance / max distance"
set yrange [0:1.05]
set key left top
set grid
name(i) = word(header, 3 * i + 4)[1:strstrt(word(header, 3 * i + 4), "_normalized") - 1]
plot for [i = 0:metric_count - 1] csv every ::1 using 1:3 * i + 4 with linespoints lw 2 pt 7 ps 0.6 title name(i)
