# plots/ablation.gp — the loss ablation's figure (like the paper's): one held-out patch as the source
# (low-resolution input), the CD-, EMD- and SWD-trained outputs and the ground truth.
# Top row: azimuth vs elevation seen from the sensor (scan lines are horizontal rows of points);
# bottom row: side view (horizontal range vs height). Reads results/ablation_views/ (written by
# `pcdist upsample ablation`), writes plots/ablation.png. Run from the repository root: gnuplot plots/ablation.gp
set terminal pngcairo size 2000,820 font ",11"
set output "plots/ablation.png"
dir = "results/ablation_views/"
files = dir."source/input.xyz ".dir."cd/output.xyz ".dir."emd/output.xyz ".dir."swd/output.xyz ".dir."source/target.xyz"
array T[5] = ["source (low-resolution input)", "CD-trained", "EMD-trained", "SWD-trained", "ground truth"]
d2r = pi / 180
set multiplot layout 2,5 title "Loss ablation on a held-out patch (results/ablation.md)"
unset key
set xlabel "azimuth (deg)"
set ylabel "elevation (deg)"
do for [i=1:5] {
  set title T[i] noenhanced
  plot word(files, i) using (atan2($2,$1)/d2r):(atan2($3, sqrt($1**2+$2**2))/d2r) with points pt 7 ps 0.35 lc rgb "#1f4e9c"
}
set xlabel "horizontal range (m)"
set ylabel "z (m)"
do for [i=1:5] {
  set title T[i] noenhanced
  plot word(files, i) using (sqrt($1**2+$2**2)):3 with points pt 7 ps 0.35 lc rgb "#b03a2e"
}
unset multiplot
