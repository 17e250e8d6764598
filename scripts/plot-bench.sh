#!/usr/bin/env bash
# Plots `vfix bench --csv` output: compute-phase latency (p50, p99) and the
# free-running rate against mesh size, one line per closest-point backend.
#   scripts/plot-bench.sh BENCH.csv OUT.png
# Needs gnuplot (Debian: gnuplot-nox), installed with apt-get when missing.
set -euo pipefail
csv=${1:?usage: plot-bench.sh BENCH.csv OUT.png}
png=${2:?usage: plot-bench.sh BENCH.csv OUT.png}
if ! command -v gnuplot >/dev/null; then
  if [ "$(id -u)" = 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends gnuplot-nox >/dev/null
  else
    echo "plot-bench.sh: gnuplot is missing (apt-get install gnuplot-nox)" >&2
    exit 1
  fi
fi
backends=$(tail -n +2 "$csv" | cut -d, -f2 | awk '!seen[$0]++' | tr '\n' ' ')
gnuplot <<GP
set datafile separator ","
set terminal pngcairo size 1100,480 font "sans,10"
set output "$png"
set multiplot layout 1,2 title "vfix bench: full haptic loop (sim devices, surface + curve following, Algorithm 1)"
set logscale x
set format x "10^{%T}"
set xlabel "mesh triangles"
set grid
set key top left
set ylabel "compute phase per tick (us)"
set title "latency at 1 kHz: p99 (solid), p50 (dashed)"
rows(b) = sprintf("< awk -F, -v b=%s 'NR > 1 && \$2 == b' '$csv'", b)
plot for [i=1:words("$backends")] rows(word("$backends", i)) using 1:5 with linespoints lw 2 lc i title word("$backends", i)." p99", \
     for [i=1:words("$backends")] rows(word("$backends", i)) using 1:4 with lines dt 2 lc i notitle, \
     25 with lines lc rgb "red" dt 3 title "goal p99 25 us"
set title "highest sustainable free-running rate"
set ylabel "ticks per second (kHz)"
set logscale y
plot for [i=1:words("$backends")] rows(word("$backends", i)) using 1:(\$12/1000) with linespoints lw 2 lc i title word("$backends", i), \
     20 with lines lc rgb "red" dt 3 title "goal 20 kHz"
unset multiplot
GP
echo "wrote $png"
