# A field along the surface at several load states, one curve per CSV file (punchline eval output).
# gnuplot -e "out='F.png'; files='a.csv b.csv'; keys='\"a = 1\" \"a = 2\"'; ttl='...'; xl='x'; yl='p'" curves.gp
# (a key with spaces is quoted: gnuplot's word() keeps a quoted word whole)
set terminal pngcairo size 720,440 font "Sans,11" linewidth 1.5 noenhanced
set output out
set datafile separator comma
set title ttl
set xlabel xl
set ylabel yl
set grid
set key top right box opaque
set xzeroaxis
if (exists("ymax")) { set yrange [0:ymax] }
n = words(files)
plot for [i = 1:n] word(files, i) skip 1 using 1:2 with lines title word(keys, i)
