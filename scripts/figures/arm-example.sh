#!/bin/sh
# The data of the 4-link example: the most fault-tolerant configuration that
# puts the end effector at a point (optimum --point, drawn as an arm), and a
# c-space map of the measure over theta2, theta3 through it (theta1 and
# theta4 at the optimum's angles).
#   arm-example.sh FTANALYZE MEASURE X,Y OUT.draw OUT.map [ROBOT OPTIONS..]
# (ARM_STEP: the map's step in degrees, default 1)
set -eu
ft=$1 m=$2 pt=$3 draw=$4 map=$5
shift 5
"$ft" "$@" optimum --point "$pt" -m "$m" --draw "$draw.tmp" --output "$draw.opt" --no-header
# the optimum's theta1 and theta4 (columns: rank value theta1..theta4 ...)
at=$(awk 'NR == 1 { printf "1=%.17g,4=%.17g", $3, $6 }' "$draw.opt")
"$ft" "$@" sweep --axes 2,3 --at "$at" --step "${ARM_STEP:-1}" -m "$m" --output "$map.tmp"
sed "s/^/# optimum: /" "$draw.opt" >>"$draw.tmp"
rm -f "$draw.opt"
mv "$draw.tmp" "$draw"
mv "$map.tmp" "$map"
