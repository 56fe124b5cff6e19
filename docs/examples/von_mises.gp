# The von Mises stress under the paper's punch (a = 12.4 mm, a* = 10.8 mm, f = 0.5) as a map.
# gnuplot -e "data='FILE.csv'" von_mises.gp   (punchline eval --field stress on a grid)
set terminal pngcairo size 900,460 font "Sans,11"
set output "von_mises.png"
set datafile separator comma
set title "von Mises stress (N/mm^2), a = 12.4 mm, a* = 10.8 mm, f = 0.5, plane strain"
set xlabel "x (mm)"
set ylabel "z (mm)"
set size ratio -1
set palette rgbformulae 33,13,10
set cbrange [0:*]
set xrange [-10:10]
set yrange [-8:0]
set arrow from -6.2,0 to 6.2,0 nohead lw 4 lc rgb "black" front
plot data skip 1 using 1:2:6 with image notitle
