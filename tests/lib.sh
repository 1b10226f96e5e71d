# lib.sh - helpers shared by the shell tests.  POSIX sh (dash); source it:
#
#     . "${top_srcdir:-.}/tests/lib.sh"
#
# It gives each test script:
#   $T              a private temporary folder, removed on exit (trap)
#   HOME, XDG_STATE_HOME, XDG_CONFIG_HOME   inside $T, so a test never reads or
#                   writes the user's own history or recovery files
#   $ZMPTUI         the binary under test (exit 77 = skipped when not executable)
#   $top_srcdir, $top_builddir, $EXAMPLES
#   run CMD...      run CMD, stdout to $T/out, stderr to $T/err, status in $rc
#   check DESC COND...     one check: COND is run as a command, pass if it succeeds
#   pass DESC / fail DESC [SAW]   count one check by hand; fail prints what it saw
#   expect_exit CODE CMD...  one check: CMD exits with CODE (output kept in $T/out,
#                   $T/err as with run)
#   tally DESC FILE  count a checker's "ok TEXT" / "FAIL TEXT" lines (awk or
#                   python); a checker that printed nothing is a failure
#   finish          print "NAME: N checks, M failed" and exit 1 if any failed
#
# Every check that fails prints one line starting with "FAIL:", then what it saw,
# indented, so a log reads top to bottom.

me=${0##*/}
top_srcdir=${top_srcdir:-$(cd "$(dirname "$0")/.." && pwd)}
top_builddir=${top_builddir:-$top_srcdir}
ZMPTUI=${ZMPTUI:-$top_builddir/zmptui}
EXAMPLES=$top_srcdir/share/zmptui/examples
export top_srcdir top_builddir ZMPTUI

if [ ! -x "$ZMPTUI" ] || [ -d "$ZMPTUI" ]; then
	echo "$me: SKIP: ZMPTUI=$ZMPTUI is not an executable" >&2
	exit 77
fi

T=$(mktemp -d "${TMPDIR:-/tmp}/zmptui-test.XXXXXX") || {
	echo "$me: cannot create a temporary folder" >&2
	exit 99
}
trap 'rm -rf "$T"' EXIT
trap 'rm -rf "$T"; exit 130' INT
trap 'rm -rf "$T"; exit 143' TERM
mkdir "$T/home" "$T/home/.local" "$T/home/.local/state" "$T/home/.config"
HOME=$T/home
XDG_STATE_HOME=$T/home/.local/state
XDG_CONFIG_HOME=$T/home/.config
export HOME XDG_STATE_HOME XDG_CONFIG_HOME

# Under make check stdout is a log file: no colour, no pager, C locale unless
# a test asks for another one.
LC_ALL=C
export LC_ALL
unset LANG LANGUAGE LC_NUMERIC 2>/dev/null || :

nchecks=0
nfailed=0
rc=0

# show FILE: print a file's first lines indented, for a failure report
show() {
	if [ -s "$1" ]; then
		sed -n '1,8s/^/        /p' "$1"
		n=$(wc -l <"$1")
		[ "$n" -gt 8 ] && echo "        ... ($n lines)"
	else
		echo "        (empty)"
	fi
	return 0
}

pass() {
	nchecks=$((nchecks + 1))
}

# fail DESC [SAW...]: one failed check; SAW is printed indented below it.
fail() {
	nchecks=$((nchecks + 1))
	nfailed=$((nfailed + 1))
	echo "FAIL: $1"
	shift
	for _s in "$@"; do
		printf '        %s\n' "$_s"
	done
	return 0
}

# run CMD...: stdout in $T/out, stderr in $T/err, exit status in $rc.
run() {
	"$@" >"$T/out" 2>"$T/err"
	rc=$?
	return 0
}

# check DESC CMD...: pass when CMD succeeds.
check() {
	_d=$1
	shift
	if "$@"; then
		pass
	else
		fail "$_d" "(command: $*)"
	fi
}

# expect_exit CODE CMD...: pass when CMD exits with CODE; on failure show
# both streams.
expect_exit() {
	_want=$1
	shift
	run "$@"
	if [ "$rc" -eq "$_want" ]; then
		pass
		return 0
	fi
	fail "exit $rc, expected $_want: $*"
	echo "      stdout:"
	show "$T/out"
	echo "      stderr:"
	show "$T/err"
	return 1
}

# The usual after-checks of a refused run: a message, nothing on stdout.
expect_quiet_failure() {
	_what=$1
	if [ -s "$T/out" ]; then
		fail "$_what: stdout must be empty" "$(head -c 200 "$T/out")"
	else
		pass
	fi
	if [ -s "$T/err" ]; then
		pass
	else
		fail "$_what: no message on stderr"
	fi
}

# grep_err PATTERN DESC: stderr of the last run matches the fixed string.
grep_err() {
	if grep -F -q -- "$1" "$T/err"; then
		pass
	else
		fail "$2: stderr lacks '$1'" "$(head -c 300 "$T/err")"
	fi
}

have() {
	command -v "$1" >/dev/null 2>&1
}

tally() {
	if [ ! -s "$2" ]; then
		fail "$1: the checker printed nothing"
		[ -s "$T/chk.err" ] && show "$T/chk.err"
		return 0
	fi
	while IFS= read -r _line; do
		case $_line in
		ok*) pass ;;
		FAIL*) fail "$1: ${_line#FAIL }" ;;
		*) fail "$1: checker said: $_line" ;;
		esac
	done <"$2"
	return 0
}

# pycheck DESC FILE PROGRAM: PROGRAM (python, JSON FILE read as d, with
# json, math and sys imported) prints "ok ..." or "FAIL ..." lines through
# say(OK, WHAT); each line is a check (tally).  Needs python3.
pycheck() {
	python3 - "$2" >"$T/chk" 2>"$T/chk.err" <<PYEOF
import json, math, sys
d = json.load(open(sys.argv[1]))
def say(ok, what): print(("ok " if ok else "FAIL ") + what)
$3
PYEOF
	tally "$1" "$T/chk"
}

finish() {
	echo "$me: $nchecks checks, $nfailed failed"
	[ "$nfailed" -eq 0 ] || exit 1
	exit 0
}
