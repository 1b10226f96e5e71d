#!/bin/sh
# tui_names.sh - the designer's :w writes a hostile name so that it reads
# back as itself (doc/config.md §1, the writers' one quoting rule): names
# from tests/data/hostile-names.txt set with :set name (which takes the rest
# of the line as it is, unless it is wholly in quotes) and saved, then the
# file loaded by the batch CLI and the name compared.  tests/names.sh does
# the same for --export and --write-variant.
. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "$top_srcdir/tests/tui_lib.sh"

if ! have python3; then
	echo "$me: SKIP: python3 is needed to read the names back from JSON" >&2
	exit 77
fi

i=0
for name in 'Truck "A" #2' 'back\slash; "q" # x' "x' ; system('touch PWNED') ; '"; do
	i=$((i + 1))
	cp "$T/pristine.cfg" "$W/n$i.cfg"
	start nm$i 100x30 C.UTF-8 --load "$W/n$i.cfg"
	wait_for nm$i "baseline: n$i.cfg" "designer $i up"
	text nm$i ":set name $name"
	key nm$i Enter
	text nm$i ":w"
	key nm$i Enter
	wait_for nm$i "saved n$i.cfg" ":w saves name $i"
	text nm$i ":q"
	key nm$i Enter
	wait_dead nm$i "designer $i quits"
	"$ZMPTUI" --check --format json --load "$W/n$i.cfg" >"$T/j$i" 2>"$T/e$i"
	printf '%s' "$name" >"$T/w$i"
	got=$(python3 -c 'import json, sys
sys.stdout.write(json.load(open(sys.argv[1]))["baseline"]["name"])' "$T/j$i" 2>/dev/null)
	if [ "$got" = "$name" ]; then pass; else
		fail ":w of name $i reads back as '$got', not '$name'" "$(cat "$T/e$i")"
	fi
done
check "nothing a name holds was run" test ! -e PWNED -a ! -e "$W/PWNED"

finish
