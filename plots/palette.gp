# plots/palette.gp: the one colour and marker of every metric and method in pcdist's figures, so that a
# metric looks the same in every figure and no two series share a colour or a marker
# (Okabe-Ito colours, readable with colour-vision deficiencies, then a few darker ones).
#   load "plots/palette.gp"
#   plot ... lc rgb colour("swd") pt marker("swd") title label("swd")
# Names are matched lower-cased, with the spelling of the CSV headers ("Sinkhorn_div.", "1_-_F@0.1", ...);
# an unknown name gets grey and an open circle. label() turns underscores into spaces (CSV headers use them
# for spaces); titles that show a file or option name keep theirs, as every figure sets noenhanced text.

lower(s) = system(sprintf("printf '%%s' '%s' | tr 'A-Z' 'a-z'", s))
key(s) = (s[1:8] eq "sinkhorn") ? "sinkhorn" : s
# metrics
colour_of(k) = \
  k eq "cd" ? "#0072B2" : k eq "hd" ? "#D55E00" : k eq "emd" ? "#009E73" : k eq "emd_exact" ? "#56B4E9" : \
  k eq "sinkhorn" ? "#CC79A7" : k eq "swd" ? "#E69F00" : k eq "sgw" ? "#000000" : \
  k eq "1_-_f@0.1" ? "#8C564B" : k eq "1_-_dropped_r@0.1" ? "#7F7F7F" : k eq "range_mae" ? "#BCBD22" : \
  k eq "duplicate" ? "#7F7F7F" : k eq "interp" ? "#000000" : k eq "punet" ? "#56B4E9" : k eq "3pu" ? "#009E73" : \
  k eq "pugan" ? "#CC79A7" : k eq "ring" ? "#D55E00" : \
  k eq "kitti" ? "#0072B2" : k eq "simulated" ? "#E69F00" : "#999999"
# gnuplot point types: 5 filled square, 7 filled circle, 9 filled triangle, 11 filled down-triangle,
# 13 filled diamond, 15 filled pentagon, 4 open square, 6 open circle, 8 open triangle, 10 open down-triangle,
# 12 open diamond, 2 cross, 3 star
marker_of(k) = \
  k eq "cd" ? 5 : k eq "hd" ? 7 : k eq "emd" ? 9 : k eq "emd_exact" ? 11 : k eq "sinkhorn" ? 13 : \
  k eq "swd" ? 15 : k eq "sgw" ? 3 : k eq "1_-_f@0.1" ? 8 : k eq "1_-_dropped_r@0.1" ? 10 : k eq "range_mae" ? 12 : \
  k eq "duplicate" ? 2 : k eq "interp" ? 3 : k eq "punet" ? 8 : k eq "3pu" ? 10 : k eq "pugan" ? 12 : k eq "ring" ? 6 : \
  k eq "kitti" ? 7 : k eq "simulated" ? 5 : 6
colour(s) = colour_of(key(lower(s)))
marker(s) = marker_of(key(lower(s)))
label(s) = strstrt(s, "_") ? label(s[1:strstrt(s, "_") - 1] . " " . s[strstrt(s, "_") + 1:]) : s
