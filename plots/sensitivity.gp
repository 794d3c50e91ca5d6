# Normalised sensitivity curves, one line per metric, from a CSV written by `pcdist sensitivity --csv`
# (like the paper's "Distance metrics on jitter (normalized)" figure). Writes a PNG and an SVG beside it.
#
#   gnuplot -e "csv='results/sensitivity/sim_jitter.csv'; out='plots/sensitivity_sim_jitter.png'; xlabel='jitter sigma [m]'" plots/sensitivity.gp
#
# Variables: csv (input, required), out (PNG; default: csv with .png; the SVG: out with .svg), xlabel, title.
# CSV layout: a '# command' line, then the header level,<m>_mean,<m>_std,<m>_normalized,... .
# The sweep level is a continuous parameter, so the points of a metric are joined by a line.

if (!exists("csv")) { print "usage: gnuplot -e \"csv='FILE.csv'\" plots/sensitivity.gp"; exit status 1 }
if (!exists("out")) { out = csv[1:strlen(csv) - 4] . ".png" }
if (!exists("xlabel")) { xlabel = "level" }
load "plots/palette.gp"
header = system(sprintf("grep -v '^#' '%s' | head -n 1 | tr ',' ' '", csv))
command = system(sprintf("grep -m 1 '^#' '%s' | cut -c 3-", csv))
option(name) = strstrt(command, "--" . name . " ") > 0 ? word(command[strstrt(command, "--" . name . " "):], 2) : ""
if (!exists("title")) {
  perturbation = option("perturbation")
  input = option("input")
  scan = input ne "" ? system(sprintf("basename %s .bin", input)) : ""
  source = strstrt(command, "--simulate") > 0 ? "the built-in simulated street patch" : \
           strstrt(input, "kitti") > 0 ? "a patch of KITTI scan " . scan : input ne "" ? "a patch of " . scan : "a patch"
  title = "Distance metrics against " . label(perturbation) . " (normalised), on " . source . \
          " (" . option("points") . " points, " . option("repeats") . " repeats)"
}
metric_count = (words(header) - 1) / 3
name(i) = word(header, 3 * i + 4)[1:strstrt(word(header, 3 * i + 4), "_normalized") - 1]

do for [ext in "png svg"] {
  if (ext eq "png") {
    set terminal pngcairo size 1000,620 noenhanced font "DejaVu Sans,11"
    set output out
  } else {
    set terminal svg size 1000,620 noenhanced font "DejaVu Sans,11" background "#ffffff"
    set output out[1:strlen(out) - 4] . ".svg"
  }
  set datafile separator ","
  set datafile commentschars "#"
  set title title
  set xlabel xlabel
  set ylabel "mean distance / mean distance at the largest level (unitless)"
  set yrange [0:1.05]
  set key left top box opaque
  set grid
  set autoscale xfix
  plot for [i = 0:metric_count - 1] csv every ::1 using 1:3 * i + 4 with linespoints lw 2 \
       lc rgb colour(name(i)) pt marker(name(i)) ps 1.0 title name(i)
  unset output
}
