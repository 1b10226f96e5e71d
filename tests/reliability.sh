#!/bin/sh
# reliability.sh - inputs that could hang the program or leave it waiting: a
# named pipe (FIFO) with no writer as a config, an included file, a measured
# log, a manoeuvre profile, a study file and a study's base is refused at once
# by its type (it is not a regular file), while a pipe that is already open
# (standard input, a process substitution) is still read.
#
# Needs: POSIX sh, mkfifo, timeout.

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
if ! have mkfifo || ! have timeout; then
	echo "$me: SKIP: needs mkfifo and timeout" >&2
	exit 77
fi
mkfifo "$T/fifo.cfg" "$T/fifo.csv" "$T/fifo.study" || exit 99
cp "$U" "$T/u.cfg"

# refused DESC ARGS...: the run ends at once (exit 2, not the 10 s timeout)
# naming the named pipe
refused() {
	_d=$1
	shift
	run timeout 10 "$ZMPTUI" "$@"
	check "$_d: exit 2 at once, not a hang (exit $rc)" [ "$rc" -eq 2 ]
	grep_err "not a regular file (a named pipe" "$_d: says it is a named pipe"
}

refused "a FIFO as --load" --batch --load "$T/fifo.cfg"
printf 'include = fifo.cfg\n' >"$T/inc.cfg"
refused "a FIFO as an include" --batch --load "$T/inc.cfg"
refused "a FIFO as --variant" --batch --load "$U" --variant "$T/fifo.cfg"
refused "a FIFO as --measured" --batch --load "$U" --measured "$T/fifo.csv"
printf 'include = u.cfg\n[manoeuvre profile]\nfile = fifo.csv\n' >"$T/prof.cfg"
refused "a FIFO as a manoeuvre profile" --batch --load "$T/prof.cfg" --manoeuvre profile
refused "a FIFO as a study" --study "$T/fifo.study" --list
printf '[study]\nbase = fifo.cfg\n[vary roll_stiffness]\nvalues = 50000 60000\n' >"$T/s.study"
refused "a FIFO as a study's base" --study "$T/s.study" --list

# a pipe already open is read as before
run sh -c "\"\$ZMPTUI\" --batch --check --load /dev/stdin <'$U'"
check "a config on standard input is still read (exit $rc)" [ "$rc" -eq 0 ]
check "... and its values printed" grep -q '^mass	2553' "$T/out"
run sh -c "cat '$U' | \"\$ZMPTUI\" --batch --check --load /dev/stdin"
check "a config through a pipe is still read (exit $rc)" [ "$rc" -eq 0 ]
finish
