# ftanalyze robot, the presets, the robot options and the help texts.
. "$(dirname "$0")/lib.sh"
no_input

golden robot-paper.txt "robot prints the default arm exactly" "$FT" robot
golden robot-list.txt "robot --list names the presets" "$FT" robot --list

# round trip: what robot prints reads back to the same robot
"$FT" --preset paper-heavy robot >"$tmp/heavy.robot"
"$FT" --robot "$tmp/heavy.robot" robot >"$tmp/again"
check "robot output reads back unchanged" cmp "$tmp/heavy.robot" "$tmp/again"
"$FT" --robot - robot <"$tmp/heavy.robot" >"$tmp/again"
check "--robot - reads standard input" cmp "$tmp/heavy.robot" "$tmp/again"

# thin uniform rods: com = l/2, I = m l^2 / 12, recomputed for new lengths and masses
"$FT" --lengths 2,2,3 --masses 0.3,0.6,1.2 robot >"$tmp/r"
awk '$1 == "com" { if ($2 != 1 || $3 != 1 || $4 != 1.5) exit 1 }
     $1 == "inertia" { if (($2 - 0.1)^2 > 1e-30 || ($3 - 0.2)^2 > 1e-30 || ($4 - 0.9)^2 > 1e-30) exit 1 }' "$tmp/r"
check "thin-rod centres and inertias follow --lengths and --masses" test $? -eq 0
check "the name records the overrides" grep -q '^name *paper+lengths+masses$' "$tmp/r"
"$FT" --preset paper-heavy robot >"$tmp/r"
awk '$1 == "mass" { if ($2 != 0.8 || $3 != 0.1 || $4 != 0.1) exit 1 }' "$tmp/r"
check "paper-heavy has Fig. 3's masses 0.8, 0.1, 0.1 kg" test $? -eq 0
"$FT" robot | awk '$1 == "mass" { exit !($2 == 1/3 && $3 == 1/3 && $4 == 1/3) }'
check "paper's masses are exactly 1/3 kg to double precision" test $? -eq 0

# explicit centres of mass and inertias are kept when masses change
printf 'length 1 1 1\nmass 1 1 1\ncom 0.2 0.3 0.4\ninertia 0.01 0.02 0.03\n' >"$tmp/x.robot"
"$FT" --robot "$tmp/x.robot" --masses 2,2,2 robot >"$tmp/r"
awk '$1 == "com" { c = ($2 == 0.2 && $3 == 0.3 && $4 == 0.4) } $1 == "inertia" { i = ($2 == 0.01 && $4 == 0.03) }
     END { exit !(c && i) }' "$tmp/r"
check "explicit com and inertia survive --masses" test $? -eq 0

# help
"$FT" help measure >"$tmp/h1"; "$FT" measure --help >"$tmp/h2"
check "help measure is measure --help" cmp "$tmp/h1" "$tmp/h2"
"$FT" --help >"$tmp/h1"; "$FT" help >"$tmp/h2"
check "help is --help" cmp "$tmp/h1" "$tmp/h2"
check "--help lists every command" sh -c 'grep -q "^  measure " "$0" && grep -q "^  robot " "$0"' "$tmp/h1"
"$FT" --version >"$tmp/v"
check "--version names the version, LAPACK and GSL" grep -q '^ftanalyze [0-9.]* (LAPACK [0-9.]*, GSL [0-9.]*)$' "$tmp/v"
"$FT" >"$tmp/out" 2>"$tmp/err"
check "no command: usage on stderr, exit 2" sh -c '[ $0 -eq 2 ] && grep -q "^usage: ftanalyze" "$1"' $? "$tmp/err"

done_testing
