#!/bin/sh
# FTANALYZE for the CLI tests under valgrind memcheck: any error, and any
# definitely lost block, makes the command exit 99, which the tests' exact
# status checks catch; the reports go to $VG_LOGDIR.  The suppressions
# (tests/valgrind.supp) cover the OpenMP runtime's own allocations only.
exec valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
	--suppressions="$(dirname "$0")/valgrind.supp" \
	--log-file="${VG_LOGDIR:?}/vg.%p.log" "${VG_BINARY:?}" "$@"
