#!/bin/sh
# docs.sh - every citation of the technical documentation resolves.
#
# A citation is a doc page name followed by section marks, e.g. the physics
# page, section 3, written as in doc/README.md ("How to cite").  Each cited
# page must exist under doc/, and each cited section must exist there as a
# heading: section N as "## N. Title", subsection N.M as "### N.M Title".
# Scanned: src/, tests/, man/, README.md, and doc/ itself (except
# doc/README.md, whose examples use placeholder names).
#
# The checker is first run on a small tree made here, with one good and
# two bad citations, so that a checker that can no longer fail fails.
# Needs: POSIX sh, awk, grep, find.
: "${top_srcdir:=$(cd "$(dirname "$0")/.." && pwd)}"
me=docs.sh
LC_ALL=C
export LC_ALL

tmp=$(mktemp -d "${TMPDIR:-/tmp}/zmp-docs.XXXXXX") || exit 99
trap 'rm -rf "$tmp"' EXIT INT TERM HUP

# cites ROOT: print "SOURCE:LINE: PAGE SECTION" for every citation under
# ROOT (SECTION "-" when a page is cited without a section).
cites() {
	{
		for d in src tests man; do
			[ -d "$1/$d" ] && find "$1/$d" -type f
		done
		[ -f "$1/README.md" ] && echo "$1/README.md"
		[ -d "$1/doc" ] && find "$1/doc" -type f -name '*.md' ! -path "$1/doc/README.md"
	} | sort | while IFS= read -r f; do
		# binaries and build products are not documentation
		case "$f" in *.o|*.a|*.log|*.trs) continue ;; esac
		grep -Iq . "$f" 2>/dev/null || continue
		awk '{
			line = $0
			while (match(line, /doc\/[A-Za-z0-9_-]+\.md/)) {
				page = substr(line, RSTART + 4, RLENGTH - 4)
				line = substr(line, RSTART + RLENGTH)
				n = 0
				while (match(line, /^(, and |,? and |, |,| )?\302\247[0-9]+(\.[0-9]+)?/)) {
					tok = substr(line, 1, RLENGTH)
					line = substr(line, RLENGTH + 1)
					sub(/^.*\302\247/, "", tok)
					print FILENAME ":" FNR ": " page " " tok
					n++
				}
				if (n == 0)
					print FILENAME ":" FNR ": " page " -"
			}
		}' "$f"
	done
}

# check ROOT: report every citation under ROOT that does not resolve;
# status 1 if there is one.
check() {
	cites "$1" >"$tmp/cites" || return 2
	bad=0
	while IFS= read -r c; do
		where=${c%: * *}
		rest=${c#"$where": }
		page=${rest% *}
		sec=${rest#* }
		doc="$1/doc/$page"
		if [ ! -f "$doc" ]; then
			echo "$where: doc/$page does not exist"
			bad=1
			continue
		fi
		[ "$sec" = - ] && continue
		case "$sec" in
		*.*)
			n=${sec%%.*} m=${sec#*.}
			pat="^### $n\\.$m( |\$)" ;;
		*)
			pat="^## $sec\\.( |\$)" ;;
		esac
		if ! grep -Eq "$pat" "$doc"; then
			echo "$where: doc/$page has no section $sec (a heading matching '$pat')"
			bad=1
		fi
	done <"$tmp/cites"
	return $bad
}

# ---- the checker on a tree of its own ------------------------------------
# The citations are assembled from pieces so that this file itself holds
# none for the real scan to find.
d=doc s=$(printf '\302\247')
mkdir -p "$tmp/t/doc" "$tmp/t/src"
printf '# T\n\n## 1. One\n\n### 1.2 Sub\n\n## 2. Two\n' >"$tmp/t/$d/a.md"
printf '/* see %s/a.md %s1, %s2 and %s1.2 */\n' "$d" "$s" "$s" "$s" >"$tmp/t/src/ok.c"
if ! out=$(check "$tmp/t"); then
	echo "$me: FAIL: the checker refused good citations:" >&2
	echo "$out" >&2
	exit 1
fi
printf '/* see %s/a.md %s3 */\n' "$d" "$s" >"$tmp/t/src/bad1.c"
printf '# see %s/a.md %s1.3, %s/nothere.md\n' "$d" "$s" "$d" >"$tmp/t/src/bad2.sh"
out=$(check "$tmp/t")
n=$(printf '%s\n' "$out" | grep -c 'bad[12]')
if [ "$n" -ne 3 ]; then
	echo "$me: FAIL: the checker found $n of the 3 bad citations:" >&2
	echo "$out" >&2
	exit 1
fi

# ---- the real tree -----------------------------------------------------------
if [ ! -f "$top_srcdir/doc/README.md" ]; then
	echo "$me: FAIL: no doc/README.md under $top_srcdir" >&2
	exit 1
fi
if ! out=$(check "$top_srcdir"); then
	echo "$me: FAIL: citations that do not resolve:" >&2
	echo "$out" >&2
	exit 1
fi
echo "$me: PASS: $(wc -l <"$tmp/cites") citations resolve"
exit 0
