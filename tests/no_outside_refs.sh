#!/bin/sh
# no_outside_refs.sh - nothing in the tree cites the product brief.
#
# The brief (its spec and design notes, and the issue tracker's numbers)
# does not ship with the program; doc/ does.  A comment, message or page
# that needs a reference cites a page of doc/ and a section (doc/README.md,
# "How to cite"); tests/docs.sh checks that the section exists.
# Refused: the spec's upper-case name as a word (its file name, "section
# 6", a bare number, the possessive, "the ... formulas"), the design notes'
# upper-case name, and "issue" followed by a number.  Lower-case "spec" (the
# plot canvas's plot_spec parameter) is not a citation.
# Scanned: src/, tests/, doc/, man/, README.md, Makefile.am, configure.ac,
# .ci/run and tools/ (build products and binaries skipped; a path that is
# absent, as in a tree without .ci/, is skipped too).
#
# The scanner is first run on a small tree made here, with one clean and
# three citing files, so that a scanner that can no longer fail fails.
: "${top_srcdir:=$(cd "$(dirname "$0")/.." && pwd)}"
me=no_outside_refs.sh
LC_ALL=C
export LC_ALL

# The patterns are assembled from pieces so that this file does not match
# itself.
S=SPE; S=${S}C
D=DESI; D=${D}GN
pat="\\b$S\\b|\\b$D\\b|\\b[Ii]ssue [0-9]"

# scan ROOT: print "FILE:LINE:text" for every line under ROOT that cites
# the brief.
scan() {
	(cd "$1" &&
	for p in src tests doc man README.md Makefile.am configure.ac .ci/run \
		tools; do
		[ -e "$p" ] && find "$p" -type f
	done |
	sort | while IFS= read -r f; do
		case "$f" in *.o|*.a|*.log|*.trs) continue ;; esac
		grep -Iq . "$f" 2>/dev/null || continue
		grep -nE "$pat" "$f" | sed "s|^|$f:|"
	done)
}

# ---- the scanner on a tree of its own ----------------------------------------
tmp=$(mktemp -d "${TMPDIR:-/tmp}/zmp-refs.XXXXXX") || exit 99
trap 'rm -rf "$tmp"' EXIT INT TERM HUP
d=doc
mkdir -p "$tmp/src" "$tmp/$d" "$tmp/.ci"
printf '/* plot_spec *spec: see doc/physics.md; tissue 3 */\n' >"$tmp/src/ok.c"
printf '/* as %s 5 says */\n' "$S" >"$tmp/src/bad1.c"
printf 'see %s notes\n' "$D" >"$tmp/$d/bad2.md"
printf '# ---- hardening (%s 5)\n' issue >"$tmp/.ci/run"
got=$(scan "$tmp")
n=$(printf '%s\n' "$got" | grep -c 'bad[12]\|\.ci/run')
if [ "$n" -ne 3 ] || printf '%s\n' "$got" | grep -q ok.c; then
	echo "$me: FAIL: the scanner found $n of 3 citing files, or the clean one:" >&2
	printf '%s\n' "$got" >&2
	exit 1
fi

# ---- the real tree -----------------------------------------------------------
out=$(scan "$top_srcdir")
if [ -n "$out" ]; then
	n=$(printf '%s\n' "$out" | wc -l)
	echo "$me: FAIL: $n lines cite the brief instead of doc/:" >&2
	printf '%s\n' "$out" >&2
	exit 1
fi
echo "$me: PASS"
exit 0
