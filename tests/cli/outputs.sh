# Outputs that never harm what they replace; write errors that say why;
# signals that leave no temporary file.  Every special file is made here,
# in the test's own directory: no test writes to a path under /dev.
. "$(dirname "$0")/lib.sh"
no_input
ulimit -c 0                     # SIGQUIT and SIGXFSZ would dump core
P=ftanalyze:
trap 'cd /; umount "$tmp/mnt" 2>/dev/null; rm -rf "$tmp"' EXIT
SPIRAL=$SRC/data/paths/spiral.path
cd "$tmp" || exit 1

# nothing left beside the outputs: no *.tmp.* file in DIR
no_temporaries() { [ -z "$(ls -a "$1" | grep '\.tmp\.')" ]; }

# device nodes: written through, never replaced (root makes them; skip otherwise)
if mknod "$tmp/null" c 1 3 2>/dev/null && mknod "$tmp/full" c 1 7 2>/dev/null; then
	"$FT" sweep -s 30 -o "$tmp/null" >"$tmp/o" 2>"$tmp/e"
	check "-o a null device: status 0, nothing on stdout or stderr" sh -c '[ $0 -eq 0 ] && [ ! -s "$1" ] && [ ! -s "$2" ]' $? "$tmp/o" "$tmp/e"
	check "... and the device node is still a character device" test -c "$tmp/null"
	for fmt in text binary; do
		fails 1 "$P $tmp/full: write error: No space left on device" "-o a full device, $fmt sweep: exit 1 with the reason" \
			"$FT" sweep -s 30 -f $fmt -o "$tmp/full"
	done
	check "... and the full device is still a character device" test -c "$tmp/full"
	printf '0 60 120\n' >"$tmp/configs"
	fails 1 "$P $tmp/full: write error: No space left on device" "measure -i FILE -o a full device" \
		"$FT" measure -i "$tmp/configs" -o "$tmp/full"
	fails 1 "$P $tmp/full: write error: No space left on device" "simulate -o a full device" \
		"$FT" simulate --path "$SPIRAL" --dt 1 -o "$tmp/full"
	check "no temporary file beside the devices" no_temporaries "$tmp"
else
	ok "device nodes # SKIP mknod is not permitted here"
fi

# standard output on a full device (a redirection, not an output option)
for fmt in text binary; do
	fails 1 "$P <stdout>: write error: No space left on device" "sweep -f $fmt >/dev/full: exit 1 with the reason" \
		sh -c '"$0" sweep -s 30 -f "$1" >/dev/full' "$FT" $fmt
done
fails 1 "$P <stdout>: write error: No space left on device" "simulate >/dev/full" \
	sh -c '"$0" simulate --path "$1" --dt 1 >/dev/full' "$FT" "$SPIRAL"

# a FIFO: its reader gets the whole output
"$FT" sweep -s 30 >"$tmp/sweep30"
mkfifo "$tmp/fifo"
cat "$tmp/fifo" >"$tmp/got" &
reader=$!
"$FT" sweep -s 30 -o "$tmp/fifo"
rc=$?
wait $reader
check "-o a FIFO: status 0 and its reader gets every byte" sh -c '[ $0 -eq 0 ] && cmp -s "$1" "$2"' $rc "$tmp/sweep30" "$tmp/got"
check "... and the FIFO is still a FIFO" test -p "$tmp/fifo"

# symbolic links: followed, the link kept, the target written
echo old >"$tmp/target"
ln -s target "$tmp/link"
"$FT" sweep -s 30 -o "$tmp/link"
check "-o a symbolic link: the link stays a link" test -L "$tmp/link"
check "... and its target holds the output" cmp -s "$tmp/sweep30" "$tmp/target"
mkdir "$tmp/sub"
ln -s ../target2 "$tmp/sub/dangling"
"$FT" sweep -s 30 -o "$tmp/sub/dangling"
check "-o a dangling relative link: its target is created beside the link's directory" cmp -s "$tmp/sweep30" "$tmp/target2"
check "... the link kept, no temporary file anywhere" sh -c '[ -L "$0/sub/dangling" ] && [ -z "$(ls -aR "$0" | grep "\.tmp\.")" ]' "$tmp"
# a link to /proc/self/fd/1 (what /dev/stdout is): a pipe behind it is written
# through; a regular file behind it gets the output
ln -s /proc/self/fd/1 "$tmp/stdout"
"$FT" sweep -s 30 -o "$tmp/stdout" | cat >"$tmp/piped"
check "-o a link to /proc/self/fd/1 on a pipe: the reader gets every byte" cmp -s "$tmp/sweep30" "$tmp/piped"
"$FT" sweep -s 30 -o "$tmp/stdout" >"$tmp/redirected"
check "... and on a file: the file gets the output" cmp -s "$tmp/sweep30" "$tmp/redirected"
ln -s loop1 "$tmp/loop2"
ln -s loop2 "$tmp/loop1"
fails 1 "$P $tmp/loop1: cannot create: Too many levels of symbolic links" "-o a loop of links" \
	"$FT" sweep -s 30 -o "$tmp/loop1"

# an existing file keeps its mode and, where root may set it, its owner
echo secret >"$tmp/private"
chmod 600 "$tmp/private"
"$FT" sweep -s 30 -o "$tmp/private"
check "-o an existing mode-600 file: still mode 600" test "$(stat -c %a "$tmp/private")" = 600
check "... with the new content" cmp -s "$tmp/sweep30" "$tmp/private"
if [ "$(id -u)" -eq 0 ]; then
	echo x >"$tmp/owned"
	chown 65534:65534 "$tmp/owned"
	chmod 640 "$tmp/owned"
	"$FT" sweep -s 30 -o "$tmp/owned"
	check "-o a file owned by another user (as root): owner, group and mode kept" \
		test "$(stat -c '%u %g %a' "$tmp/owned")" = "65534 65534 640"
else
	ok "owner kept # SKIP not root"
fi
(umask 077; "$FT" sweep -s 30 -o "$tmp/new")
check "a new file gets 0666 less the umask" test "$(stat -c %a "$tmp/new")" = 600
fails 1 "$P $tmp/sub: is a directory" "-o a directory" "$FT" sweep -s 30 -o "$tmp/sub"

# all outputs of a run appear together, or none does
mkdir "$tmp/all"
echo keep >"$tmp/all/fo"
fails 1 "$P nodir/x: cannot create: No such file or directory" "optimum -o FILE -d nodir/x: exit 1" \
	"$FT" optimum -S 36 -o "$tmp/all/fo" -d nodir/x
check "... and the main output is untouched" test "$(cat "$tmp/all/fo")" = keep
fails 1 "$P nodir/x: cannot create: No such file or directory" "regions -o FILE -g nodir/x: exit 1" \
	"$FT" regions -s 10 -o "$tmp/all/r" -g nodir/x
check "... and no main output appears" test ! -e "$tmp/all/r"
"$FT" inverse --radii 0:3:0.1 -o "$tmp/ik"
fails 1 "$P nodir/x: cannot create: No such file or directory" "failure -o FILE --draw nodir/x: exit 1" \
	"$FT" failure --path "$SPIRAL" --table "$tmp/ik" -o "$tmp/all/f" --draw nodir/x
fails 1 "$P nodir/x: cannot create: No such file or directory" "failure -o FILE --grid nodir/x: exit 1" \
	"$FT" failure --path "$SPIRAL" --table "$tmp/ik" -o "$tmp/all/f" --draw "$tmp/all/d" --grid nodir/x
check "... and neither the main nor the draw output appears" sh -c '[ ! -e "$0/f" ] && [ ! -e "$0/d" ]' "$tmp/all"
"$FT" failure --path "$SPIRAL" --table "$tmp/ik" -o "$tmp/all/f" --draw "$tmp/all/d" --grid "$tmp/all/g"
check "failure with three good outputs: all three appear" sh -c '[ -s "$0/f" ] && [ -s "$0/d" ] && [ -s "$0/g" ]' "$tmp/all"
check "no temporary file is left by any of these runs" no_temporaries "$tmp/all"

# a small full file system: the write error says why (root may mount one)
mkdir "$tmp/mnt"
if mount -t tmpfs -o size=64k tmpfs "$tmp/mnt" 2>/dev/null; then
	for fmt in text binary; do
		fails 1 "$P $tmp/mnt/x: write error: No space left on device" "a full tmpfs, $fmt sweep" \
			"$FT" sweep -s 5 -f $fmt -o "$tmp/mnt/x"
	done
	seq 1 5000 | awk '{ print 0, $1, 90 }' >"$tmp/many"
	fails 1 "$P $tmp/mnt/x: write error: No space left on device" "a full tmpfs, measure -i" \
		"$FT" measure -i "$tmp/many" -o "$tmp/mnt/x"
	fails 1 "$P $tmp/mnt/x: write error: No space left on device" "a full tmpfs, simulate" \
		"$FT" simulate --path "$SPIRAL" --dt 0.01 -o "$tmp/mnt/x"
	check "... nothing left on it" test -z "$(ls -A "$tmp/mnt")"
	umount "$tmp/mnt"
else
	ok "a full tmpfs # SKIP mounting is not permitted here"
fi

# signals that end the process by default remove the temporary file and
# end it with 128 + the signal's number; env --default-signal undoes the
# "ignore" that sh gives SIGINT and SIGQUIT of a background job
LONG="sweep -s 0.05 -m km --lapack -T 1 -f binary"
started() {     # wait (at most 20 s) for the temporary file of a run in DIR
	i=0
	while [ $i -lt 1000 ] && ! ls -a "$1" | grep -q '\.tmp\.'; do sleep 0.02; i=$((i + 1)); done
}
for spec in HUP:1 INT:2 QUIT:3 USR1:10 USR2:12 PIPE:13 ALRM:14 TERM:15 XFSZ:25; do
	sig=${spec%%:*} num=${spec#*:}
	d=$tmp/sig-$sig
	mkdir "$d"
	env --default-signal "$FT" $LONG -o "$d/out" 2>/dev/null &
	pid=$!
	started "$d"
	kill -s $sig $pid
	wait $pid
	rc=$?
	check "SIG$sig ends a run with status $((128 + num)) and leaves no file" \
		sh -c '[ "$0" -eq "$1" ] && [ -z "$(ls -A "$2")" ]' $rc $((128 + num)) "$d"
done
# the real cases: a closed pipe on stderr, a file-size limit
mkdir "$tmp/pipe"
"$FT" sweep --progress -s 0.05 -o "$tmp/pipe/big.dat" 2>&1 | head -c 20 >/dev/null
check "a progress bar into a closed pipe: SIGPIPE leaves no file" test -z "$(ls -A "$tmp/pipe")"
mkdir "$tmp/fsize"
(ulimit -f 100; exec "$FT" sweep -s 1 -o "$tmp/fsize/x")
rc=$?
check "a file-size limit: SIGXFSZ, status 153, no file" sh -c '[ "$0" -eq 153 ] && [ -z "$(ls -A "$1")" ]' $rc "$tmp/fsize"

# an inherited "ignore" is respected: the run goes on to the end
SHORT="sweep -s 0.1 -m km --lapack -T 1 --no-header -R -180:-174,-180:180"   # about 0.25 s
"$FT" $SHORT >"$tmp/short.want"
for spec in "HUP:nohup" "HUP:trap '' HUP;" "INT:trap '' INT;"; do
	sig=${spec%%:*} how=${spec#*:}
	d=$tmp/ign-$sig-${how%% *}
	mkdir "$d"
	if [ "$how" = nohup ]; then
		nohup "$FT" $SHORT -o "$d/out" >/dev/null 2>&1 &
	else
		sh -c "$how"' exec "$0" "$@"' "$FT" $SHORT -o "$d/out" 2>/dev/null &
	fi
	pid=$!
	started "$d"
	kill -s $sig $pid 2>/dev/null
	wait $pid
	rc=$?
	check "SIG$sig ignored by the caller ($how): the run ends with status 0 and its whole output" \
		sh -c '[ "$0" -eq 0 ] && cmp -s "$1" "$2"' $rc "$tmp/short.want" "$d/out"
done

# two outputs of one command into one file: refused before anything runs
printf 'keep\n' >"$tmp/one"
ln -sf "$tmp/one" "$tmp/one-alias"
for spec in "optimum|--draw|-o $tmp/one --draw $tmp/one-alias|$tmp/one-alias|-o" \
	"failure --path $SRC/data/paths/spiral.path|--grid|--draw $tmp/one --grid $tmp/one|$tmp/one|--draw" \
	"failure --path $SRC/data/paths/spiral.path|--draw|-o $tmp/one --draw $tmp/one|$tmp/one|-o" \
	"survival --path $SRC/data/paths/spiral.path|--map|-o $tmp/one --map $tmp/one-alias|$tmp/one-alias|-o"; do
	IFS='|' read -r cmd opt args file first <<EOF2
$spec
EOF2
	fails 2 "ftanalyze: $opt: '$file' is also $first's file: each output needs its own" "${cmd%% *} $args" \
		"$FT" $cmd $args
done
check "... and the file is untouched" test "$(cat "$tmp/one")" = keep

done_testing
