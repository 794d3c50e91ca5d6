# Simulated (pcdist simulate, hdl64) vs real KITTI scans, same crop. Reads the CSVs `pcdist scanstats` writes.
# Run from the repository root: gnuplot plots/sim_vs_kitti.gp  (lidar/tools/sim_vs_kitti.sh does it all)
set terminal pngcairo size 1400,1000 font "DejaVu Sans,11" noenhanced
set output "plots/sim_vs_kitti.png"
set datafile missing "-"
set key top right
set grid
rings = "results/lidar/sim_vs_kitti_rings.csv"
ranges = "results/lidar/sim_vs_kitti_range.csv"
set multiplot layout 2,2 title "Simulated HDL-64E street scans vs 8 real KITTI scans (front-camera crop, <= 80 m)"
set title "points per ring (mean per scan)"
set xlabel "ring (0 = top)"
plot rings using 1:2 with linespoints pt 7 ps 0.6 lw 2 title "KITTI", \
     rings using 1:3 with linespoints pt 5 ps 0.6 lw 2 title "simulated"
set title "no-return fraction per ring"
set yrange [0:*]
plot rings using 1:4 with linespoints pt 7 ps 0.6 lw 2 title "KITTI (estimated)", \
     rings using 1:5 with linespoints pt 5 ps 0.6 lw 2 title "simulated"
set autoscale y
set title "range distribution"
set xlabel "range (m), 5 m bins"
set ylabel "fraction of points"
set style fill transparent solid 0.45
set boxwidth 2.2
set xrange [0:82]
plot ranges using (($1+$2)/2-1.2):3 with boxes title "KITTI", \
     ranges using (($1+$2)/2+1.2):4 with boxes title "simulated"
unset ylabel
set autoscale x
set title "ground rings straight ahead: x of each ring's ground hits"
set xlabel "ring (0 = top)"
set ylabel "ground x (m)"
set logscale y
plot rings using 1:8 with linespoints pt 7 ps 0.6 lw 2 title "KITTI", \
     rings using 1:9 with linespoints pt 5 ps 0.6 lw 2 title "simulated"
unset multiplot
