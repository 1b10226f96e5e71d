#!/bin/sh
# tui_views.sh - the designer's right-hand views in tmux (doc/designer.md
# §2.2): the view asked for is the view shown - by its key, by ':view NAME',
# after a manoeuvre, a study or a design analysis - at 80x24 and 120x40 in
# UTF-8, ASCII and NO_COLOR, with no nan on screen; 'p' says why it cannot
# switch; the trace view gives every plot it shows its four rows, draws no
# flat ASCII row and keeps its titles whole after ']'; the help names the
# glyphs as drawn, the ASCII editor header's scroll mark is not the 'v' of
# its key hint, and the editor shows the steers the family view uses; 200
# edits keep the designer under 40 MB resident (undo holds edits, not
# configs).  The expected texts are each view's own header and the
# documented behaviour, not screens pasted from a run.  Needs tmux (else
# skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

cp "$EXAMPLES/gmc2500.study" "$W/"
S=$W/gmc2500.study

# the header each view draws on its first row (draw_*.c)
header() {
	case $1 in
	bode) echo "gain dB re 1 m/rad  " ;;
	trace) echo "time history" ;;
	family) echo "amplitude family (baseline)" ;;
	critical) echo "critical steer" ;;   # "(deg to lift a wheel)" where it fits
	manoeuvre) echo "fishhook at 50 mph" ;;
	study) echo "study gmc2500.study" ;;
	design) echo "sensitivity of the baseline" ;;
	esac
}

# view_text: the screen right of the editor (up to its separator and the
# blank before a title), one line a row
view_text() {
	LC_ALL=C.UTF-8 sed 's/^[^│|]*[│|] \{0,1\}//' "$T/screen"
}

# shows NAME VIEW DESC: VIEW's header is the view's first row (the
# screen's second), polled against the deadline.
shows() {
	_want=$(header "$2")
	_end=$(($(date +%s) + DEADLINE))
	while :; do
		grab "$1"
		if view_text | sed -n 2p | grep -F -q -- "$_want"; then
			pass
			return 0
		fi
		if [ "$(date +%s)" -ge "$_end" ]; then
			fail "$3: the $2 view is shown (its first row: '$_want')" \
				"(waited ${DEADLINE}s; the screen:)"
			sed 's/^/        |/' "$T/screen"
			return 0
		fi
		sleep 0.1
	done
}

no_nan() {
	grab "$1"
	if grep -E -q -i '(^|[^a-z])(nan|inf)([^a-z]|$)' "$T/screen"; then
		fail "$2: nan or inf on screen"
		sed 's/^/        |/' "$T/screen"
	else
		pass
	fi
}

# ---- defect: after ':manoeuvre fishhook', 'a' shows the family view ----------
start man 80x24 C.UTF-8
sweep_done man
text man ":manoeuvre fishhook"
key man Enter
shows man manoeuvre ":manoeuvre fishhook"
key man a
wait_bottom man "family view:" "a: the family view's message"
shows man family "a after :manoeuvre"
key man a
shows man critical "a again"
key man a
shows man bode "a a third time: back to the Bode plots"
text man ":manoeuvre"
key man Enter
shows man manoeuvre ":manoeuvre alone: the manoeuvre view again"
key man t
shows man trace "t from the manoeuvre view"
key man Escape
shows man bode "Esc from the trace view"
text man ":view study"
key man Enter
wait_bottom man "study view: no study loaded (:study FILE)" ":view study with none: why not"
shows man bode ":view study refused: the view stays"
text man ":view nosuch"
key man Enter
wait_bottom man ":view: 'nosuch' is not one of bode, trace, family" ":view NOSUCH: the names"
text man ":view fa"
key man Tab
wait_for man ":view family" ":view fa<Tab> completes from the view table"
key man Escape
wait_for man "? help  : command" "Esc drops the line"
text man ":view"
key man Enter
wait_bottom man "views: bode (shown), trace, family, critical, manoeuvre, study, design" \
	":view alone lists the views"
key man q

# ---- every view at two sizes, three ways of drawing ----------------------------
for size in 80x24 120x40; do
	for how in utf8 ascii nocolor; do
		case $how in
		utf8) loc=C.UTF-8 env= args= ;;
		ascii) loc=C.UTF-8 env= args=--ascii ;;
		nocolor) loc=C.UTF-8 env="NO_COLOR=1" args= ;;
		esac
		n=m$how${size%x*}
		d="$size $how"
		EXTRA_ENV=$env start "$n" "$size" "$loc" $args
		sweep_done "$n" "$d: the sweep"
		for v in trace family critical bode; do
			text "$n" ":view $v"
			key "$n" Enter
			shows "$n" "$v" "$d :view $v"
			[ "$v" = bode ] || sleep 1   # the view's job runs; then no nan
			no_nan "$n" "$d :view $v"
		done
		text "$n" ":manoeuvre fishhook"
		key "$n" Enter
		shows "$n" manoeuvre "$d :manoeuvre fishhook"
		wait_re "$n" "delta_03g [0-9]" "$d: the manoeuvre's result"
		no_nan "$n" "$d manoeuvre"
		text "$n" ":study $S"
		key "$n" Enter
		shows "$n" study "$d :study"
		wait_re "$n" "15/15" "$d: the study's cases done"
		no_nan "$n" "$d study"
		text "$n" ":view manoeuvre"
		key "$n" Enter
		shows "$n" manoeuvre "$d :view manoeuvre after the study"
		text "$n" ":sensitivity"
		key "$n" Enter
		shows "$n" design "$d :sensitivity"
		wait_bottom "$n" "sensitivity of the baseline (analytic)" "$d: the sensitivity ends"
		no_nan "$n" "$d design"
		text "$n" ":view study"
		key "$n" Enter
		shows "$n" study "$d :view study after the analysis"
		key "$n" Escape
		shows "$n" bode "$d Esc"
		text "$n" ":view design"
		key "$n" Enter
		shows "$n" design "$d :view design"
		grab "$n"
		if [ "$how" = ascii ]; then
			no_high_bytes "$T/screen" && pass || fail "$d: 7-bit only"
		fi
		key "$n" q
	done
done

# ---- 'p' says what it did, or why not --------------------------------------------
start p3 120x40 C.UTF-8
sweep_done p3
key p3 p
wait_bottom p3 "p: gain, phase and delta are all shown" "p with three plots: why not"
key p3 q
start p2 80x24 C.UTF-8
sweep_done p2
key p2 p
wait_bottom p2 "second plot: phase" "p with two plots: what it shows now"
key p2 p
wait_bottom p2 "second plot: delta" "p again"
key p2 q
start p1 80x24 C.UTF-8 --load "$A"
sweep_done p1
key p1 p
wait_bottom p1 "p: no variant, so no delta plot" "p without a variant: why not"
key p1 q

# ---- the trace view at 80x24 -----------------------------------------------------
# the canvas rows of the plot titled $2: from below its title to the next
# title (or the time axis), in the screen $T/screen
rows_of() {
	view_text | awk -v t="$1" '
		index($0, t) == 1 { on = 1; n = 0; next }
		on && (/^[a-z]/ || /^ *(└|\+\+)/) { print n; exit }
		on { n++ }'
}
for how in utf8 ascii; do
	args=
	[ "$how" = ascii ] && args=--ascii
	start tr 80x24 C.UTF-8 $args
	sweep_done tr
	key tr t
	wait_re tr "time history at [0-9.]+ Hz" "$how: the trace view"
	wait_for tr "roll deg" "$how: steer, y_zmp and roll at 80x24"
	grab tr
	for q in "steer deg" "roll deg"; do
		r=$(rows_of "$q")
		[ "$r" = 4 ] && pass || fail "$how 80x24: '$q' gets 4 rows (doc/designer.md §1), got ${r:-none}"
	done
	if [ "$how" = ascii ]; then
		# steer and roll are curves, not one flat row of # (both vehicles
		# in a cell): no canvas row is a run of 20 #, and each has cells
		# on at least three rows
		for q in "steer deg" "roll deg"; do
			view_text | awk -v t="$q" '
				index($0, t) == 1 { on = 1; next }
				on && (/^[a-z]/ || /^ *\+\+/) { exit }
				on { sub(/^ *[-0-9.]*[+|]/, ""); print }' >"$T/rows"
			if grep -q '#\{20\}' "$T/rows"; then
				fail "ascii: '$q' is a flat row of #" "$(cat "$T/rows")"
			else
				pass
			fi
			[ "$(grep -c '[#*o]' "$T/rows")" -ge 3 ] && pass ||
				fail "ascii: '$q' drawn on fewer than three rows" "$(cat "$T/rows")"
		done
	fi
	key tr "]"
	wait_re tr "(│|\\|) y_zmp m" "$how: ] puts y_zmp first"
	sleep 0.3
	grab tr
	title=$(view_text | sed -n 3p)
	case $title in
	*baseline*) fail "$how: after ], the legend is not on y_zmp's title row" "$title" ;;
	*) pass ;;
	esac
	case $title in
	*"% of T/2"* | *"wheel lift"*) pass ;;
	*) fail "$how: after ], y_zmp's title is whole" "$title" ;;
	esac
	grep -E -q '(roll|steer) deg +[*⠒]' "$T/screen" && pass ||
		fail "$how: after ], the legend moves to the next title row"
	key tr q
done

# ---- the help and the editor name what is drawn ----------------------------------
sed '/^amplitudes/d' "$A" >"$W/noamp.cfg"
start hu 120x40 C.UTF-8 --load "$W/noamp.cfg"
sweep_done hu
key hu "?"
wait_for hu "keys" "the help"
for i in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30; do
	key hu j j j
done
wait_for hu "▼ above a peak, ▲" "UTF-8 help: the peak and notch glyphs the plots draw"
key hu Escape
text hu "/amplitudes"
key hu Enter
wait_re hu ">amplitudes +1 2 4 8 deg" "no [test] amplitudes: the editor shows the family's 1 2 4 8 deg"
grab hu
if grep -q "amplitudes *none" "$T/screen"; then fail "the editor shows amplitudes none"; else pass; fi
key hu q

start ha 80x24 C.UTF-8 --ascii
sweep_done ha
grab ha
if sed -n 2p "$T/screen" | grep -E -q ' v [0-9]+/[0-9]+'; then
	fail "ascii editor header: a 'v' scroll mark beside the (v) key hint" "$(sed -n 2p "$T/screen")"
else
	pass
fi
sed -n 2p "$T/screen" | grep -F -q '... 1/' && pass ||
	fail "ascii editor header: '...' marks the rows below" "$(sed -n 2p "$T/screen")"
key ha "?"
wait_for ha "keys" "the ASCII help"
for i in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35; do
	key ha j j j
done
wait_for ha "v above a peak, ^ below" "ASCII help: v and ^ as drawn"
grab ha
no_high_bytes "$T/screen" && pass || fail "ASCII help: 7-bit only"
key ha q

# ---- 200 edits stay under 40 MB resident -----------------------------------------
start mem 80x24 C.UTF-8
sweep_done mem
key mem j   # mass: + and - in turn, 200 nudges
i=0
while [ $i -lt 20 ]; do
	key mem + - + - + - + - + -
	i=$((i + 1))
done
text mem ":set name edited"
key mem Enter
wait_for mem "baseline: name = edited" "201 edits made"
sweep_done mem "the last edit's sweep"
rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$(pid_of mem)/status" 2>/dev/null)
if [ "${ZMP_SANITIZED:-no}" = yes ]; then
	# ASan's shadow memory and quarantine hold several times what the
	# program does: the bound is the plain build's (and test_undo's heap
	# count holds under every build)
	echo "note: sanitizer build: the 40 MB bound is not checked (VmRSS $rss kB)"
	pass
elif [ -z "$rss" ]; then
	fail "VmRSS of the designer (pid $(pid_of mem))"
elif [ "$rss" -lt 40960 ]; then
	pass
else
	fail "200 edits: $rss kB resident, over 40 MB"
fi
key mem u
wait_bottom mem "undone: name" "undo after 200 edits"
key mem u
wait_bottom mem "undone: mass" "undo: then the nudges of mass"
key mem q

finish
