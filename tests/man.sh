#!/bin/sh
# man.sh - the manual pages lint clean (groff -ww: any warning fails) and
# zmptui.1 documents every long option that `zmptui --help` lists.
. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

if ! have groff; then
	echo "$me: SKIP: groff not found" >&2
	exit 77
fi

for page in "$top_srcdir/man/zmptui.1" "$top_srcdir/man/zmptui.cfg.5"; do
	if [ ! -s "$page" ]; then
		fail "${page##*/}: missing or empty"
		continue
	fi
	groff -ww -z -man -t "$page" >"$T/lint" 2>&1
	if [ $? -eq 0 ] && [ ! -s "$T/lint" ]; then
		pass
	else
		fail "${page##*/}: groff -ww warns" "$(head -5 "$T/lint")"
	fi
	# rendered, the page has the sections a reader looks for
	groff -man -t -Tascii -rHY=0 -rLL=300n -P-c -P-b -P-u "$page" 2>/dev/null >"$T/page.txt"
	for sect in NAME SYNOPSIS DESCRIPTION "SEE ALSO"; do
		case ${page##*/} in
		zmptui.cfg.5) [ "$sect" = SYNOPSIS ] && continue ;;
		esac
		check "${page##*/}: section $sect" grep -q "^$sect" "$T/page.txt"
	done
done

groff -man -t -Tascii -rHY=0 -rLL=300n -P-c -P-b -P-u "$top_srcdir/man/zmptui.1" 2>/dev/null >"$T/z1.txt"
for sect in OPTIONS KEYS COMMANDS FILES ENVIRONMENT "EXIT STATUS" EXAMPLES EXPORTS; do
	check "zmptui.1: section $sect" grep -q "^$sect" "$T/z1.txt"
done

# every long option of --help appears in the page (as rendered text, so
# groff's escapes such as \- do not hide it)
run "$ZMPTUI" --help
check "--help exits 0" [ "$rc" -eq 0 ]
opts=$(grep -o -- '--[a-z][a-z0-9-]*' "$T/out" | sort -u)
[ -n "$opts" ] || fail "--help lists no long options"
for o in $opts; do
	if grep -q -e "$o\\b" "$T/z1.txt"; then
		pass
	else
		fail "zmptui.1 does not document $o"
	fi
done

# every [vehicle], [payload] and [test] key of the example files appears
# in zmptui.cfg.5
groff -man -t -Tascii -rHY=0 -rLL=300n -P-c -P-b -P-u "$top_srcdir/man/zmptui.cfg.5" 2>/dev/null >"$T/c5.txt"
for k in $(sed -n 's/^\([a-z_]*\) *=.*/\1/p' "$EXAMPLES"/*.cfg | sort -u) \
	speed steer_amplitude bank_angle f_min f_max points spacing settle cycles tolerance propagation \
	product_inertia_xz product_inertia_yz; do
	check "zmptui.cfg.5 documents $k" grep -q -e "$k" "$T/c5.txt"
done

finish
