#!/bin/sh
# readme.sh - the README is a newcomer's short path and the reference lives in
# doc/ and the manual pages, once:
#  - README.md is at most 300 lines and opens with the two set-up commands;
#  - every relative link in it (and in doc/README.md) resolves in the tree;
#  - every option `zmptui --help` lists appears in man/zmptui.1 and in doc/;
#  - every designer command of the command table (src/tui/cmdparse.c)
#    appears in man/zmptui.1 and in doc/designer.md;
#  - doc/README.md names every page of doc/, and every page it names exists;
#  - the README's figure is not stale: a fresh export of the example pair
#    plots the numbers doc/images/review-gain.dat holds (tools/readme-images.sh
#    regenerates both).
. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

R=$top_srcdir/README.md
n=$(wc -l <"$R")
check "README.md is at most 300 lines ($n)" [ "$n" -le 300 ]

# the two commands, first thing in the first code block
awk '/^```/ { if (++b == 2) exit; next } b == 1 { print }' "$R" >"$T/first"
check "README opens with the set-up and open command" \
	grep -q '^sh tools/setup-debian.sh && ./zmptui ' "$T/first"
check "README opens with the test command" \
	grep -q '^sh tools/setup-debian.sh && make check ' "$T/first"
check "the two commands are the first code block's only lines" [ "$(wc -l <"$T/first")" -eq 2 ]
check "the first code block comes before any section" \
	sh -c "awk '/^\`\`\`/ { print NR; exit }' '$R' | { read a; b=\$(grep -n '^## ' '$R' | head -n 1 | cut -d: -f1); [ \"\$a\" -lt \"\$b\" ]; }"

# relative links: [text](path) and ![alt](path), anchors and URLs aside
links() {
	grep -o -E '\]\([^)#]+(#[^)]*)?\)' "$1" | sed -E 's/^\]\(//; s/\)$//; s/#.*//' |
		grep -v -E '^[a-z]+:' | sort -u
}
for f in "$R" "$top_srcdir/doc/README.md"; do
	d=$(dirname "$f")
	for l in $(links "$f"); do
		check "${f#$top_srcdir/}: link $l resolves" [ -e "$d/$l" ]
	done
done
check "README.md has links to follow" [ "$(links "$R" | wc -l)" -ge 8 ]

# doc/README.md maps every page of doc/ and nothing else
for p in "$top_srcdir"/doc/*.md; do
	b=${p##*/}
	[ "$b" = README.md ] && continue
	check "doc/README.md maps $b" grep -q "doc/$b\|($b)" "$top_srcdir/doc/README.md"
done

# the manual as rendered text, so groff's escapes (\-) do not hide a name
if have groff; then
	groff -man -t -Tascii -rHY=0 -rLL=300n -P-c -P-b -P-u "$top_srcdir/man/zmptui.1" \
		2>/dev/null >"$T/z1.txt"
else
	sed 's/\\-/-/g; s/\\(aq/'"'"'/g' "$top_srcdir/man/zmptui.1" >"$T/z1.txt"
fi
cat "$top_srcdir"/doc/*.md >"$T/doc.txt"

# every --help option in the manual and in doc/
run "$ZMPTUI" --help
opts=$(grep -o -E -- '--[a-z][a-z-]*' "$T/out" | sort -u)
check "--help lists options" [ -n "$opts" ]
for o in $opts; do
	check "$o is in man/zmptui.1" grep -q -E -e "$o([^a-z-]|\$)" "$T/z1.txt"
	check "$o is in doc/" grep -q -E -e "$o([^a-z-]|\$)" "$T/doc.txt"
done

# every designer command of the command table
grep -o -E '\[CMD_[A-Z_]+\] = "[a-z!]+"' "$top_srcdir/src/tui/cmdparse.c" |
	sed 's/.*= "\(.*\)"/\1/' | sort -u >"$T/cmds"
nc=$(wc -l <"$T/cmds")
check "the command table reads ($nc commands)" [ "$nc" -ge 15 ]
while read -r c; do
	check ":$c is in doc/designer.md" grep -q -F -e ":$c " -e ":$c\`" -e ":$c," -e ":$c)" \
		"$top_srcdir/doc/designer.md"
	check ":$c is in man/zmptui.1" grep -q -E -e ":$c([^a-z!]|\$)" "$T/z1.txt"
done <"$T/cmds"

# the figure's data against a fresh export
if have gnuplot || true; then
	ZMPTUI_GNUPLOT= "$ZMPTUI" --batch --load "$EXAMPLES/gmc2500-unladen.cfg" \
		--variant "$EXAMPLES/gmc2500-loaded.cfg" --export "$T/review" >/dev/null 2>&1
	{ grep -v '^#' "$T/review/baseline.dat" | cut -f1,2; echo
	  grep -v '^#' "$T/review/variant.dat" | cut -f1,2; } >"$T/gain.dat"
	if cmp -s "$T/gain.dat" "$top_srcdir/doc/images/review-gain.dat"; then pass; else
		fail "the README's figure is stale: run sh tools/readme-images.sh" \
			"$(diff "$top_srcdir/doc/images/review-gain.dat" "$T/gain.dat" | head -5)"
	fi
	check "the README's figure is a PNG" \
		sh -c "od -An -tx1 -N8 '$top_srcdir/doc/images/review-gain.png' | tr -d ' \n' | grep -q 89504e470d0a1a0a"
fi
finish
