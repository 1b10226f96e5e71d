#!/bin/sh
# no_outside_refs.sh - no comment in src/ or tests/ cites the product brief.
#
# The brief (its spec and design notes, and the issue tracker's numbers)
# does not ship with the program; doc/ does.  A comment that needs a
# reference cites a page of doc/ and a section (doc/README.md, "How to cite").
# Refused: the spec's upper-case name as a word (its file name, "section
# 6", a bare number, the possessive, "the ... formulas"), the design notes'
# upper-case name, and "issue" followed by a number.  The plot canvas's
# plot_spec parameter, upper-cased in its comments as C comments name
# parameters, is not a citation and is allowed (the two phrases in $allow).
#
# Not in make check yet: the comments are being rewritten in one pass
# (doc/.spec-map, kept out of git, maps each phrase to its citation).
# Run it by hand:  sh tests/no_outside_refs.sh   (exit 1 lists each line).
: "${top_srcdir:=$(cd "$(dirname "$0")/.." && pwd)}"
me=no_outside_refs.sh
LC_ALL=C
export LC_ALL

# The patterns are assembled from pieces so that this file does not match
# itself.
S=SPE; S=${S}C
D=DESI; D=${D}GN
pat="\\b$S\\b|\\b$D\\b|\\b[Ii]ssue [0-9]"
allow="$S's series|Render $S into"

out=$(cd "$top_srcdir" &&
	find src tests -type f ! -name '*.o' ! -name '*.a' ! -name '*.log' ! -name '*.trs' |
	sort | while IFS= read -r f; do
		grep -Iq . "$f" 2>/dev/null || continue
		grep -nE "$pat" "$f" | grep -vE "$allow" | sed "s|^|$f:|"
	done)
if [ -n "$out" ]; then
	n=$(printf '%s\n' "$out" | wc -l)
	echo "$me: FAIL: $n lines cite the brief instead of doc/:" >&2
	printf '%s\n' "$out" >&2
	exit 1
fi
echo "$me: PASS"
exit 0
