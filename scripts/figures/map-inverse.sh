#!/bin/sh
# Map an inverse table (r theta2 theta3 ...) into the workspace with
# theta1 = 0, by ftanalyze's forward kinematics: prints r theta2 theta3 x y.
#   map-inverse.sh FTANALYZE [ROBOT OPTIONS..] -- TABLE OUT
set -eu
ft=$1; shift
opts=
while [ "$1" != "--" ]; do opts="$opts $1"; shift; done
shift
table=$1 out=$2
awk '!/^#/ && NF { print $1 }' "$table" >"$out.r"
# shellcheck disable=SC2086
awk '!/^#/ && NF { print 0, $2, $3 }' "$table" | "$ft" $opts measure -e -m km -P 17 --no-header |
	paste -d' ' "$out.r" - | awk '{ print $1, $3, $4, $5, $6 }' >"$out.tmp"
rm -f "$out.r"
mv "$out.tmp" "$out"
