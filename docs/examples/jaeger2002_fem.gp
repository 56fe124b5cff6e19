# README's figure: the paper's punch, pressure at the normal steps and traction at the tangential ones.
# gnuplot -e "data='DIR'" jaeger2002_fem.gp   (the CSVs of docs/examples/make.sh)
set terminal pngcairo size 1200,460 font "Sans,11" linewidth 1.5
set output "jaeger2002_fem.png"
set datafile separator comma
set grid
set xzeroaxis
set key top center box opaque
set multiplot layout 1,2
set title "Normal load: pressure p(x)"
set xlabel "x (mm)"
set ylabel "p (N/mm^2)"
plot for [a in "10.8 11.6 12.4"] sprintf("%s/paper_pressure_%s.csv", data, a) skip 1 using 1:2 \
     with lines title sprintf("a = %s mm", a)
set title "Then tangential load, friction f = 0.5: traction q(x) at a = 12.4 mm"
set ylabel "q (N/mm^2)"
plot for [s in "11.6 10.8 0"] sprintf("%s/paper_traction_%s.csv", data, s) skip 1 using 1:2 \
     with lines title sprintf("stick zone a* = %s mm", s)
unset multiplot
