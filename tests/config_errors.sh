#!/bin/sh
# config_errors.sh - the catalogue of bad configs, run through the real binary.
#
# Each tests/data/bad/*.cfg names the message it must produce in its first
# "# expect: " line.  An expectation that starts with a digit is "LINE: key:
# message" in that file itself; otherwise it starts with a path relative to
# the file's folder (for errors inside an included file).  " ... " separates
# parts that must all appear, the first right after "FILE:".
# `zmptui --batch --check --load FILE` must exit 2, print nothing on stdout
# and say so on stderr.

: "${top_srcdir:=$(cd "$(dirname "$0")/.." && pwd)}"
: "${top_builddir:=$top_srcdir}"
: "${ZMPTUI:=$top_builddir/zmptui}"

if [ ! -x "$ZMPTUI" ]; then
	echo "config_errors.sh: $ZMPTUI not built; skipping"
	exit 77
fi

dir="$top_srcdir/tests/data/bad"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/zmp-cfgerr.XXXXXX") || exit 99
trap 'rm -rf "$tmp"' EXIT INT TERM

fail=0
n=0
for f in "$dir"/*.cfg; do
	n=$((n + 1))
	expect=$(sed -n 's/^# expect: //p' "$f" | head -n 1)
	if [ -z "$expect" ]; then
		echo "FAIL: $f has no '# expect:' line"
		fail=$((fail + 1))
		continue
	fi
	case $expect in
	[0-9]*) prefix="$f:" ;;
	*) prefix="$dir/" ;;
	esac
	"$ZMPTUI" --batch --check --load "$f" >"$tmp/out" 2>"$tmp/err" </dev/null
	rc=$?
	ok=1
	if [ "$rc" -ne 2 ]; then
		echo "FAIL: $f: exit status $rc, want 2"
		ok=0
	fi
	if [ -s "$tmp/out" ]; then
		echo "FAIL: $f: printed on stdout:"
		sed 's/^/    /' "$tmp/out" | head -n 5
		ok=0
	fi
	# Split the expectation on " ... "; the first part follows FILE: directly.
	rest=$expect
	first=1
	while [ -n "$rest" ]; do
		case $rest in
		*" ... "*) part=${rest%%" ... "*}; rest=${rest#*" ... "} ;;
		*) part=$rest; rest= ;;
		esac
		if [ $first -eq 1 ]; then
			part="$prefix$part"
			first=0
		fi
		if ! grep -qF -- "$part" "$tmp/err"; then
			echo "FAIL: $f: stderr lacks: $part"
			ok=0
		fi
	done
	if [ $ok -eq 0 ]; then
		echo "    stderr was:"
		sed 's/^/    /' "$tmp/err" | head -n 5
		fail=$((fail + 1))
	fi
done

echo "config_errors.sh: $n bad configs: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
