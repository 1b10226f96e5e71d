#!/bin/sh
# tui_study.sh - the designer's ':study' in tmux (doc/designer.md §3): a
# bad study refused as FILE:LINE: KEY, the example study's 15 cases run in
# the background and listed with their settings (checked against the study
# file by hand), a failed case listed with its error, a case opened as the variant (its settings in the
# variant's editor; asked first over unsaved variant edits), ':study'
# returning to the view, progress on the status row, and an edit cancelling
# a running study.  Needs tmux (else skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

cp "$EXAMPLES/gmc2500.study" "$W/"
S=$W/gmc2500.study

# The view: right of the editor's separator.
view() {
	sed 's/^.*│//' "$T/screen"
}

start st 160x40 C.UTF-8 --load "$A"
sweep_done st

# ---- no study yet; a bad one is refused with its line and key ---------------
text st ":study"
key st Enter
wait_bottom st "usage: :study FILE (no study loaded)" ":study with none loaded: usage"
printf '[study]\nbase = gmc2500-unladen.cfg\n\n[vary no_such_key]\nvalues = 1 2\n' \
	>"$W/bad.study"
text st ":study $W/bad.study"
key st Enter
wait_re st 'bad\.study:4: .*no_such_key' "a bad [vary] key: FILE:LINE: key in the message"

# ---- the example: 15 cases, all done ------------------------------------------
text st ":study $S"
key st Enter
wait_for st "(full, 15 cases): 15/15 done" "the 15 cases of the example study complete"
wait_bottom st "study $S: 15 cases done, 0 failed" "the summary message"
# full design, the last key fastest (doc/studies.md §2): case I has
# roll_stiffness value I / 5 of (50000 70450 90000) and rack height
# 1.2 + (I % 5) * (2.0 - 1.2) / 4 m.  Case 7: 70450, 1.6; case 14: 90000, 2.
view >"$T/view"
check "case 7's row: roll_stiffness 70450, height 1.6, ok" \
	grep -E -q '^ *7 +70450 +1\.6 +[0-9.]+ +[0-9.]+ +[0-9.]+ +ok' "$T/view"
check "case 14's row: roll_stiffness 90000, height 2, ok" \
	grep -E -q '^ *14 +90000 +2 +[0-9.]+ +[0-9.]+ +[0-9.]+ +ok' "$T/view"
check "the settings' keys in the header" \
	grep -F -q 'roll_stiffness  height' "$T/view"
check "... their units below them" \
	grep -E -q '\(N\*m/rad\) +\(m\)' "$T/view"
n=$(grep -E -c '^ *[0-9]+ +[0-9]+ +[0-9.]+ .* ok$' "$T/view")
[ "$n" = 15 ] && pass || fail "15 rows ok, not $n"

# ---- Enter opens a case as the variant ----------------------------------------
key st G
key st Enter
wait_bottom st "case 14 of $S is the variant" "Enter: case 14 becomes the variant"
wait_for st "variant: gmc2500.study case 14" "the title names the case"
key st v
text st "/rack.height"
key st Enter
wait_re st '^> height +2 m' "the variant's rack height is case 14's 2 m"
wait_re st 'roll_stiffness +90000 N\*m/rad' "the variant's roll_stiffness is case 14's 90000"
sweep_done st "the case's sweep completes as the variant"

# ---- over unsaved variant edits it asks first ---------------------------------
text st ":set mass 2600 kg"
key st Enter
wait_bottom st "variant" "an edit of the variant"
text st ":study"
key st Enter
wait_for st "15/15 done" ":study returns to the study view"
key st g
key st j
key st Enter
wait_bottom st "Unsaved edits in the variant. Drop them and open case 1? (y/n)" \
	"asked over unsaved variant edits"
key st n
wait_bottom st "case 1 not opened (your edits are kept)" "n keeps the edits"
key st Enter
wait_bottom st "open case 1? (y/n)" "asked again"
key st y
wait_bottom st "case 1 of $S is the variant" "y opens case 1"
key st Escape
key st u
wait_for st "variant: gmc2500.study case 14" "u brings case 14 back"

# ---- a failed case is listed with its error; the others run ------------------
# K_phi = 5000 N*m/rad < m_s g h_s (2050 * 9.80665 * 0.3353 = 6741): unstable
printf '[study]\nbase = gmc2500-unladen.cfg\n[vary roll_stiffness]\nvalues = 5000 70450 N*m/rad\n' \
	>"$W/f.study"
text st ":study $W/f.study"
key st Enter
wait_bottom st "2 cases done, 1 failed" "the summary counts the failed case"
wait_re st '│ +0 +5000 .*FAILED' "case 0 FAILED"
wait_for st "case 0 FAILED: unstable" "... its error shown whole below the rows (selected)"
wait_re st '│ +1 +70450 +[0-9.]+ +[0-9.]+ +[0-9.]+ +ok' "case 1 ran"

# ---- a long study shows progress; the next edit cancels it --------------------
printf '[study]\nbase = gmc2500-loaded.cfg\ndesign = lhs\nsamples = 200000\nseed = 3\n\n[vary roll_stiffness]\nrange = 50000 .. 90000 N*m/rad\n' \
	>"$W/long.study"
text st ":study $W/long.study"
key st Enter
wait_re st 'study [0-9]+/200000\.\.\.' "a running study's progress on the status row"
wait_for st "200000 running" "the view says it runs"
key st Escape
text st ":set cg_height 0.75 m"
key st Enter
wait_bottom st "study cancelled" "an edit cancels the running study"
text st ":study"
key st Enter
wait_re st 'cancelled at [0-9]+/200000' "the view shows where it stopped"
grab st
if grep -E -q 'study [0-9]+/200000\.\.\.' "$T/screen"; then
	fail "no progress once cancelled"
else pass; fi
text st ":q!"
key st Enter
wait_dead st "the designer quits with a study loaded"
[ "$dead_status" = 0 ] && pass || fail "exit status 0, not $dead_status"

finish
