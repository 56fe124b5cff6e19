#!/usr/bin/env bash
# Regenerates the figures of docs/examples/ and README's from the shipped profiles:
#   bash docs/examples/make.sh [BUILD_DIR]      (default: build)
# Each figure is `punchline eval` at a few contact lengths, drawn by gnuplot (Debian gnuplot-nox)
# with the scripts beside this file; the CSVs go to docs/examples/data/ (not kept in git).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
pl="$(cd "$root" && realpath "${1:-build}")/punchline"
data="$here/data"
mkdir -p "$data"
cd "$here"

# pressure curves of one profile: NAME "A1 A2 A3" LO HI N "GNUPLOT SETTINGS"
pressure_curves() {
  local name=$1 lengths=$2 lo=$3 hi=$4 n=$5 settings=$6
  local files="" keys=""
  for a in $lengths; do
    "$pl" eval "$root/profiles/$name.prof" --set "a=$a" --field pressure --at="$lo:$hi:$n" \
      -o "$data/${name}_$a.csv" --force
    files+="data/${name}_$a.csv "
    keys+="\"a = $a\" "
  done
  gnuplot -e "out='$name.png'; files='$files'; keys='$keys'; ttl='$name.prof: pressure at three contact lengths'" \
          -e "xl='x (punch frame)'; yl='p(a, x)'; $settings" curves.gp
}

# a square edge (at x = 0) is singular: its curves are cut at ymax
pressure_curves hertz_edge "1 1.5 2" 0.001 2.4 2400 "ymax = 4"
pressure_curves rounded "1.5 2 2.5" 0.001 3 3000 "ymax = 2"
pressure_curves rounded_wedge "1.5 2 2.5" 0.001 3 3000 "ymax = 2"
pressure_curves power "1 1.5 2" 0.001 2.4 2400 "ymax = 1"
pressure_curves sympower "1 1.5 2" -1.2 1.2 601 ""
pressure_curves flat_rounded "10.8 11.6 12.4" -7 7 561 ""
pressure_curves flat_rounded_asym "11 12.4 14" -8 8 641 ""

# README's figure: the paper's steps (profiles/jaeger2002_fem.scene) on a finer line
fr="$root/profiles/flat_rounded.prof"
for a in 10.8 11.6 12.4; do
  "$pl" eval "$fr" --set "a=$a" --field pressure --at=-7:7:561 -o "$data/paper_pressure_$a.csv" --force
done
for s in 11.6 10.8 0; do
  "$pl" eval "$fr" --set a=12.4 --set "astar=$s" --set f=0.5 --field traction --at=-7:7:561 \
    -o "$data/paper_traction_$s.csv" --force
done
gnuplot -e "data='data'" jaeger2002_fem.gp

# the paper's Fig. 9: von Mises at step 5 (a = 12.4, a* = 10.8)
"$pl" eval "$fr" --set a=12.4 --set astar=10.8 --set f=0.5 --set nu=0.4999 --field stress \
  --at=-10:10:401,-8:-0.02:400 -o "$data/von_mises.csv" --force
gnuplot -e "data='data/von_mises.csv'" von_mises.gp

# README's fretting cycle: the scene's own figures (its traction curves and its Q-delta loop)
rm -rf "$data/fretting"
"$pl" run "$root/profiles/fretting_cycle.scene" -o "$data/fretting" > /dev/null
cp "$data/fretting/traction_cycle.png" fretting_traction.png
cp "$data/fretting/loop.png" fretting_loop.png
echo "figures written to $here"
