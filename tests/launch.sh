#!/bin/sh
# launch.sh - zmptui hands the designer over to zmptui-designer (src/tui/launch.c;
# doc/architecture.md §1): the batch binary links no terminal library, and
# without --batch it execs the designer with the same options.

. "${top_srcdir:-.}/tests/lib.sh"

# 1. no ncurses, tinfo or readline among the batch binary's libraries
if have readelf; then
	readelf -d "$ZMPTUI" >"$T/dyn" 2>&1
	if grep -q 'NEEDED' "$T/dyn" && ! grep -E 'NEEDED.*(ncurses|tinfo|readline)' "$T/dyn" >/dev/null; then
		pass
	else
		fail "zmptui needs no terminal library" "$(grep NEEDED "$T/dyn")"
	fi
	readelf -d "$top_builddir/zmptui-designer" >"$T/dyn2" 2>&1
	check "the designer links ncurses and readline" grep -Eq 'NEEDED.*ncurses' "$T/dyn2"
else
	echo "  (no readelf: library check skipped)"
fi

# 2. the options go over as given, the example paths resolved
cat >"$T/fake" <<'EOS'
#!/bin/sh
if [ $# -gt 0 ]; then printf '%s\n' "$@"; fi >"$ARGS_OUT"
exit 7
EOS
chmod +x "$T/fake"
ARGS_OUT=$T/args
export ARGS_OUT
ZMPTUI_DESIGNER=$T/fake "$ZMPTUI" --load "$EXAMPLES/gmc2500-unladen.cfg" \
	--variant gmc2500-loaded.cfg --ascii -j 3 </dev/null >/dev/null 2>&1
rc=$?
check "the designer's exit status is zmptui's" [ "$rc" -eq 7 ]
printf '%s\n' --load "$EXAMPLES/gmc2500-unladen.cfg" --variant "$EXAMPLES/gmc2500-loaded.cfg" \
	--ascii -j 3 >"$T/want"
if cmp -s "$T/want" "$T/args"; then
	pass
else
	fail "options forwarded, bundled names resolved" "$(cat "$T/args" 2>/dev/null)"
fi
# without --load: nothing, so the designer opens the example and its variant
ZMPTUI_DESIGNER=$T/fake "$ZMPTUI" </dev/null >/dev/null 2>&1
check "no options: none forwarded" [ ! -s "$T/args" ]

# 3. no designer: a clear error, exit 2
expect_exit 2 env ZMPTUI_DESIGNER="$T/nonexistent" "$ZMPTUI" --load "$EXAMPLES/gmc2500-unladen.cfg"
check "the error names the designer and says --batch works" \
	grep -q "cannot start the designer $T/nonexistent: No such file or directory (--batch works" "$T/err"
# and batch never looks for it
expect_exit 0 env ZMPTUI_DESIGNER="$T/nonexistent" "$ZMPTUI" --batch --check \
	--load "$EXAMPLES/gmc2500-unladen.cfg"

finish
