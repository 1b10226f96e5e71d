#!/bin/sh
# tui_amp.sh - the designer's y_cop overlay ('c') and amplitude views ('a':
# family, critical steer; doc/designer.md §2) in tmux.  Expected values are
# the physics', not the program's: the family's curve at the Bode plot's
# own steer reads the Bode plot's value, and with linear tyres a smaller
# steer reads less (eq. 3's |tan| term adds gain with the steer,
# doc/physics.md §12); the
# family's progress counts amplitudes x points, the unladen example's
# critical steer at 0.1 Hz is doc/physics.md §12's 6.22 deg (within eq. 3's
# 0.5 % of the linear estimate 6.255 deg), and an edit restarts the views'
# work for the new parameters.  Needs tmux (else skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

# The plot area's glyphs only (right of the editor, without the title and
# legend rows, which hold letters of their own).
canvas() {
	sed -n '3,31p' "$T/screen" | sed 's/^[^|]*|//' | grep -v -E 'deg|dB|Hz|y_cop' |
		sed 's/^ *[-0-9.]*[+|]//'
}

# ---- 'c': y_cop over y_zmp -------------------------------------------------------
start cop 120x36 C --ascii --load "$A"
sweep_done cop
# the [tyre] keys are listed and editable whatever the model; yawroll does not
# read them, and the editor says so (doc/config.md §6)
text cop "/tyre.friction"
key cop Enter
wait_for cop "[tyre] unused by yawroll" "model yawroll: the [tyre] header says it is unused"
text cop ":set model yawroll-mf"
key cop Enter
wait_for cop "baseline: model = yawroll-mf" "the model is edited like any key"
wait_re cop '^ \[tyre\] +\|' "model yawroll-mf: a plain [tyre] header"
text cop ":set tyre.friction 0.7"
key cop Enter
wait_for cop "baseline: tyre.friction = 0.7" "a tyre key is edited like any key"
sweep_done cop
key cop u
key cop u
wait_for cop "[tyre] unused by yawroll" "undo: back to yawroll"
sweep_done cop
grab cop
if canvas | grep -q 'c'; then fail "no y_cop curve before 'c'"; else pass; fi
key cop c
wait_for cop "y_cop shown over y_zmp (c hides it)" "c shows y_cop"
wait_for cop "c y_cop" "the gain and phase plots name the overlay"
grab cop
canvas | grep -q 'c' && pass || fail "c: the y_cop curve ('c' cells) is drawn"
no_high_bytes "$T/screen" && pass || fail "c in ASCII mode: 7-bit only"
key cop c
wait_for cop "y_cop hidden" "c again hides it"
grab cop
if canvas | grep -q 'c'; then fail "c again: the y_cop curve is gone"; else pass; fi
key cop q

# ---- 'a': the family of a linear model: one gain at every steer --------------------
cat >"$W/fam.cfg" <<CFG
include = $A
[test]
steer_amplitude = 0.3
amplitudes = 0.1, 0.3 deg
CFG
start fam 120x36 C --ascii --load "$W/fam.cfg"
sweep_done fam
wait_re fam '0\.581 Hz  base [0-9.]+ dB' "the Bode readout at the cursor"
bode=$(grep -o '0\.581 Hz  base [0-9.]* dB' "$T/screen" | sed 's/.*base //; s/ dB//')
key fam a
wait_for fam "family view: the baseline at each steer" "a opens the family view"
wait_for fam "*=0.1 deg 2=0.3 deg" "the legend lists [test] amplitudes, one glyph each (the first the plot's own *)"
wait_re fam "0\\.581 Hz:  0\\.1 deg [0-9.]+ dB  0\\.3 deg $bode dB" \
	"the 0.3 deg curve reads the Bode gain at 0.3 deg ($bode dB) at the cursor"
g01=$(grep -o '0\.1 deg [0-9.]* dB' "$T/screen" | sed 's/0\.1 deg //; s/ dB//')
awk -v a="$g01" -v b="$bode" 'BEGIN { exit !(a < b) }' && pass ||
	fail "linear tyres: 0.1 deg reads less than 0.3 deg ($g01 vs $bode dB)"
grab fam
canvas | grep -q '\*' && pass || fail "the first steer's curve is drawn"
# an edit restarts the family for the new parameters: again the Bode gain
text fam ":set speed 30"
key fam Enter
wait_for fam "baseline: speed = 30" "the edit goes through in the family view"
key fam a
key fam a
sweep_done fam
wait_re fam '0\.581 Hz  base [0-9.]+ dB' "the new Bode readout"
bode2=$(grep -o '0\.581 Hz  base [0-9.]* dB' "$T/screen" | sed 's/.*base //; s/ dB//')
[ "$bode2" != "$bode" ] && pass || fail "speed 30 changes the gain ($bode dB)"
key fam a
wait_re fam "0\\.581 Hz:  0\\.1 deg [0-9.]+ dB  0\\.3 deg $bode2 dB" \
	"after the edit the family is the new parameters' ($bode2 dB)"
key fam q
wait_for fam "Unsaved edits" "quitting asks about the edit"
key fam y

# ---- progress, and cancelling by an edit, with saturating tyres --------------------
cp "$EXAMPLES/gmc2500-loaded-mf.cfg" "$W/"   # it includes gmc2500-loaded.cfg, there too
# a family long enough (5 x 100 points) to be caught computing
cat >"$W/mfbig.cfg" <<CFG
include = $W/gmc2500-loaded-mf.cfg
[test]
points = 100
amplitudes = 1 2 4 8 16
CFG
EXTRA_ENV="ZMPTUI_DEBUG_LOG=$T/amp.log" start big 120x36 C --ascii --load "$W/mfbig.cfg"
DEADLINE=60
sweep_done big
key big a
wait_re big 'computing: [0-9]+ of 500 points' "progress counts 5 steers x 100 points"
text big ":set points 20"
key big Enter
wait_for big "baseline: points = 20" "an edit while the family is computed"
wait_for big "(a: next view)" "the family of the new parameters finishes"
grep -E -q 'family job cancelled at [0-9]+ of 500 points: the parameters changed' "$T/amp.log" &&
	pass || fail "the edit cancelled the running family (log: $(grep family "$T/amp.log"))"
[ "$(grep -c 'family of 5 amplitudes' "$T/amp.log")" -eq 1 ] && pass ||
	fail "one family delivered: the new parameters', not the cancelled one"
grep -q "computing: [0-9]* of 100 points\|(a: next view)" "$T/screen" && pass ||
	fail "the restarted family counts 5 x 20 points"
key big q
wait_for big "Unsaved edits" "quitting asks about the edit"
key big y
DEADLINE=${ZMPTUI_TEST_DEADLINE:-15}

start mf 120x36 C --ascii --load "$W/gmc2500-loaded-mf.cfg"
sweep_done mf
key mf a
# [test] amplitudes = 1 2 4 8 (the example) x 30 points
wait_re mf 'computing: [0-9]+ of 120 points|\(a: next view\)' "progress counts 4 steers x 30 points"
text mf ":set points 10"
key mf Enter
wait_for mf "baseline: points = 10" "an edit in the family view"
DEADLINE=60
wait_re mf 'computing: [0-9]+ of 40 points|\(a: next view\)' \
	"the edit cancels it: the family restarts for 4 x 10 points"
wait_for mf "(a: next view)" "... and finishes"
grab mf
grep -q "\*=1 deg 2=2 deg 3=4 deg 4=8 deg" "$T/screen" && pass ||
	fail "the example's [test] amplitudes: the steers 1 2 4 8 deg"
# where the curves part, each is drawn in its own glyph
canvas | grep -q '3' && pass || fail "the 4 deg curve ('3') is drawn"
# the tyres saturate: 1 deg and 8 deg do not read the same gain
l=$(grep -o '@ [0-9.]* Hz:.*' "$T/screen")
g1=$(echo "$l" | sed -n 's/.* 1 deg \([-0-9.]*\) dB.*/\1/p')
g8=$(echo "$l" | sed -n 's/.* 4 deg \([-0-9.]*\) dB.*/\1/p')
[ -n "$g1" ] && [ -n "$g8" ] && [ "$g1" != "$g8" ] && pass ||
	fail "saturating tyres: 1 and 4 deg differ (readout: $l)"
# the critical-steer view: where nothing lifts it says so (every run is
# the sweep's own, settle extensions included: some seconds of CPU at 10
# points, longer on a loaded machine)
DEADLINE=240
key mf a
wait_for mf "critical-steer view" "a again: the critical-steer view"
wait_for mf "no lift below 30 deg" "the tyres slide first: 'no lift below 30 deg' in words"
wait_for mf "spins from" "and where the runs spin, from which steer"
DEADLINE=${ZMPTUI_TEST_DEADLINE:-15}
key mf a
wait_for mf "gain dB re 1 m/rad" "a a third time: the Bode plots again"
key mf q
wait_for mf "Unsaved edits" "quitting asks about the edit"
key mf y

# ---- the critical steer of the unladen example at 0.1 Hz ---------------------------
start crit 120x36 C.UTF-8 --load "$A"
sweep_done crit
key crit a
wait_for crit "steer: 1 deg 2 deg 4 deg 8 deg" "no [test] amplitudes: the family at 1 2 4 8 deg"
key crit a
wait_for crit "critical steer (deg to lift a wheel)" "the critical-steer view"
key crit Home
wait_re crit 'base 0\.1 Hz: ZMP 6\.2[0-9]* deg' \
	"at 0.1 Hz the ZMP reaches T/2 at 6.22 deg (doc/physics.md §12)"
has_braille "$T/screen" && pass || fail "UTF-8: the curves are braille"
# ':export' draws what the views computed: the critical steer, and y_cop always
text crit ":export $T/tex"
key crit Enter
wait_for crit "exported to" "the designer's export"
for f in cop.gp cop.dat critical.gp critical.dat; do
	[ -s "$T/tex/$f" ] && pass || fail ":export writes $f"
done
awk '!/^#/ && NF { print $2; exit }' "$T/tex/critical.dat" | grep -q '^6\.2' && pass ||
	fail ":export: critical.dat holds the 6.22 deg at 0.1 Hz"
key crit q

finish
