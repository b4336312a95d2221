#!/usr/bin/env bash
# Turns a run's telemetry CSV into the paper's figures, as PNG files (gnuplot, Debian's
# gnuplot-nox, in the test profile of scripts/install-deps.sh):
#   PREFIX-path3d.png     the flown path and the reference in 3D
#   PREFIX-position.png   x, y, z, ψ against their references
#   PREFIX-attitude.png   roll φ and pitch θ (with the φ_d, θ_d the position loop asks for)
#   PREFIX-thrusts.png    the eight rotor thrusts F1..F8
# Usage: scripts/plot-figures.sh RUN.csv [OUT_DIR] [PREFIX] [TITLE]
#   e.g. build/octosim run --scenario paper --record-every 10 --csv out.csv
#        scripts/plot-figures.sh out.csv docs/img paper "paper scenario, it2_adaptive"
# With no CSV argument but --paper, flies the paper scenario under it2_adaptive with
# build/octosim and regenerates the README's figures in docs/img/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
command -v gnuplot >/dev/null || { echo "plot-figures: gnuplot missing (scripts/install-deps.sh test)" >&2; exit 1; }

if [ "${1:-}" = --paper ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  "$root/build/octosim" run --scenario paper --controller it2_adaptive --record-every 10 \
    --csv "$tmp/paper.csv" >/dev/null
  exec "$0" "$tmp/paper.csv" "$root/docs/img" paper "paper scenario (test 2), it2_adaptive"
fi

csv=${1:?usage: plot-figures.sh RUN.csv [OUT_DIR] [PREFIX] [TITLE]   (or --paper)}
out=${2:-.}
prefix=${3:-$(basename "${csv%.csv}")}
title=${4:-$prefix}
mkdir -p "$out"
head -1 "$csv" | grep -q '^t,x,y,z,' || { echo "plot-figures: $csv is not an octosim telemetry CSV" >&2; exit 1; }

gnuplot <<EOF
set datafile separator ","
set datafile columnheaders
set terminal pngcairo size 1000,750 font "DejaVu Sans,10" linewidth 1.3 noenhanced
set grid
set key top right opaque box
ref = 'dt 2 lw 1.6 lc rgb "#d62728"'

set output "$out/$prefix-path3d.png"
set title "$title: 3D path"
set xlabel "x [m]"; set ylabel "y [m]"; set zlabel "z [m]" rotate parallel
set view 60, 35
set xyplane at 0
splot "$csv" using "x_d":"y_d":"z_d" with lines @ref title "reference", \
      "$csv" using "x":"y":"z" with lines lw 1.6 lc rgb "#1f77b4" title "flown"
unset zlabel

set output "$out/$prefix-position.png"
set multiplot layout 2,2 title "$title: position and yaw against their references"
set xlabel "t [s]"
set title "x"; set ylabel "[m]"
plot "$csv" using "t":"x_d" with lines @ref title "x_d", "" using "t":"x" with lines lc rgb "#1f77b4" title "x"
set title "y"
plot "$csv" using "t":"y_d" with lines @ref title "y_d", "" using "t":"y" with lines lc rgb "#1f77b4" title "y"
set title "z"
plot "$csv" using "t":"z_d" with lines @ref title "z_d", "" using "t":"z" with lines lc rgb "#1f77b4" title "z"
set title "ψ"; set ylabel "[rad]"
plot "$csv" using "t":"psi_d" with lines @ref title "ψ_d", "" using "t":"psi" with lines lc rgb "#1f77b4" title "ψ"
unset multiplot

set output "$out/$prefix-attitude.png"
set multiplot layout 2,1 title "$title: roll and pitch"
set title "roll φ"; set ylabel "[rad]"
plot "$csv" using "t":"phi_d" with lines @ref title "φ_d", "" using "t":"phi" with lines lc rgb "#1f77b4" title "φ"
set title "pitch θ"
plot "$csv" using "t":"theta_d" with lines @ref title "θ_d", "" using "t":"theta" with lines lc rgb "#1f77b4" title "θ"
unset multiplot

set output "$out/$prefix-thrusts.png"
set title "$title: rotor thrusts"
set ylabel "[N]"
set key outside right
plot for [j=1:8] "$csv" using "t":(column(sprintf("F%d", j))) with lines title sprintf("F%d", j)
EOF
ls "$out/$prefix"-{path3d,position,attitude,thrusts}.png
