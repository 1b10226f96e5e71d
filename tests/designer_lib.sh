#!/bin/sh
# designer_lib.sh - the designer's terminal-free library really is free of
# the terminal: no symbol src/tui/libdesigner.a needs comes from ncurses or
# readline (doc/architecture.md §1).  The libraries zmptui itself links
# (ldd) say which symbols those are; a list of their well-known prefixes
# stands in where ldd cannot tell (a static build).
. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

lib="$top_builddir/src/tui/libdesigner.a"
if ! have nm; then
	echo "$me: SKIP: nm not found" >&2
	exit 77
fi
check "libdesigner.a is built" test -s "$lib"
nm -u "$lib" 2>/dev/null | awk '{ print $NF }' | sed 's/@.*//' | sort -u >"$T/undef"
check "libdesigner.a needs some symbols (nm read it)" test -s "$T/undef"

: >"$T/term"
if have ldd; then
	ldd "$ZMPTUI" 2>/dev/null | awk '/curses|tinfo|readline|history/ { print $3 }' |
	while read -r so; do
		[ -f "$so" ] && nm -D --defined-only "$so" 2>/dev/null | awk '{ print $NF }'
	done | sed 's/@.*//' | sort -u >"$T/term"
fi
if [ -s "$T/term" ]; then
	comm -12 "$T/undef" "$T/term" >"$T/bad"
else
	grep -E '^(rl_|readline|add_history|history_|tilde_|initscr|endwin|newwin|w?refresh|w?move|w?addn?w?ch|w?addn?w?str|mvw?|w?getch|stdscr|curscr|keypad|attr_|wattr|init_pair|start_color|COLS$|LINES$)' \
		"$T/undef" >"$T/bad"
fi
if [ -s "$T/bad" ]; then
	fail "libdesigner.a uses terminal symbols" "$(head -10 "$T/bad" | tr '\n' ' ')"
else
	pass
fi
finish
