# Simulated (pcdist simulate, hdl64) vs real KITTI scans, same crop. Reads the CSVs `pcdist scanstats` writes
# (results/lidar/sim_vs_kitti_{rings,range}.csv) and writes plots/sim_vs_kitti.png and plots/sim_vs_kitti.svg.
# Run from the repository root: gnuplot plots/sim_vs_kitti.gp  (lidar/tools/sim_vs_kitti.sh does it all;
# lidar/tools/sim_vs_kitti.sh --plots only the figures, from the committed CSVs).
# Rings are discrete, so the per-ring panels show markers without joining lines; ranges are 5 m bins: bars.
load "plots/palette.gp"
rings = "results/lidar/sim_vs_kitti_rings.csv"
ranges = "results/lidar/sim_vs_kitti_range.csv"
do for [ext in "png svg"] {
  if (ext eq "png") {
    set terminal pngcairo size 1400,1000 font "DejaVu Sans,11" noenhanced
  } else {
    set terminal svg size 1400,1000 font "DejaVu Sans,11" noenhanced background "#ffffff"
  }
  set output "plots/sim_vs_kitti." . ext
  set datafile missing "-"
  set key top right box opaque
  set grid
  set style fill solid 0.0
  set multiplot layout 2,2 title "Simulated HDL-64E street scans vs 8 real KITTI scans (front-camera crop, <= 80 m)"
  set title "points per ring (mean per scan)"
  set xlabel "ring index (0 = top beam)"
  set ylabel "points per ring (count)"
  set xrange [-1:64]
  set yrange [0:*]
  plot rings using 1:2 with points pt marker("kitti") ps 0.9 lc rgb colour("kitti") title "KITTI", \
       rings using 1:3 with points pt marker("simulated") ps 0.9 lc rgb colour("simulated") title "simulated"
  set title "no-return fraction per ring"
  set ylabel "fraction of the ring's firings without a return"
  plot rings using 1:4 with points pt marker("kitti") ps 0.9 lc rgb colour("kitti") title "KITTI (estimated)", \
       rings using 1:5 with points pt marker("simulated") ps 0.9 lc rgb colour("simulated") title "simulated"
  set title "range distribution"
  set xlabel "range [m], 5 m bins"
  set ylabel "fraction of points"
  set style fill transparent solid 0.55 noborder
  set boxwidth 2.2
  set xrange [0:82]
  plot ranges using (($1+$2)/2-1.2):3 with boxes lc rgb colour("kitti") title "KITTI", \
       ranges using (($1+$2)/2+1.2):4 with boxes lc rgb colour("simulated") title "simulated"
  set style fill solid 0.0
  set title "ground rings straight ahead: x of each ring's ground hits"
  set xlabel "ring index (0 = top beam)"
  set ylabel "ground x [m] (log scale)"
  set xrange [-1:64]
  set autoscale y
  set logscale y
  plot rings using 1:8 with points pt marker("kitti") ps 0.9 lc rgb colour("kitti") title "KITTI", \
       rings using 1:9 with points pt marker("simulated") ps 0.9 lc rgb colour("simulated") title "simulated"
  unset logscale y
  unset multiplot
  unset output
}
