#!/bin/sh
# tui.sh - drive the real designer in tmux (doc/designer.md): type
# keys with send-keys, read the screen with capture-pane, compare.
#
# A private tmux server (socket in the test's own folder, no config file),
# fixed window sizes, a temporary HOME and XDG_STATE_HOME (lib.sh).  Every
# wait polls the screen against a deadline instead of sleeping a fixed time.
# Needs tmux (else skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

# ---- 1. plain zmptui opens on the bundled example, plot drawn -------------
start ex 100x30 C.UTF-8
wait_for ex "baseline: gmc2500-unladen.cfg" "opens on the example baseline"
wait_for ex "variant: gmc2500-loaded.cfg" "with the loaded example as variant"
wait_for ex "gain dB re 1 m/rad" "the gain plot is drawn"
sweep_done ex
check "the plot uses braille in a UTF-8 locale" has_braille "$T/screen"
wait_for ex "delta gain dB" "the delta plot is shown with a variant"
wait_for ex "[vehicle]" "the editor lists [vehicle]"
wait_for ex "roll mode" "derived values and metrics below the editor"
key ex q
wait_dead ex "q quits at once without unsaved edits"
[ "$dead_status" = 0 ] && pass || fail "exit status after q is $dead_status, not 0"

# ---- 2. an edit in the editor, one via :set ----------------------------------
start ed 100x30 C.UTF-8 --load "$A"
wait_for ed "baseline: gmc2500-unladen.cfg"
sweep_done ed
cp "$T/screen" "$T/before"
# cg_height is the 7th key: name mass sprung_mass a b track cg_height
key ed j j j j j j
wait_re ed '^>cg_height +0\.747 m' "j moves the selection to cg_height"
key ed Enter
wait_for ed "Enter sets, Esc cancels" "Enter opens the in-place editor"
key ed C-u
text ed "0.9 m"
key ed Enter
wait_re ed 'cg_height +\* *0\.9 m|cg_height +0\.9 m' "the edited value is shown"
wait_for ed "h 0.900 m" "derived values follow the edit"
wait_for ed "(unsaved)" "the status line shows unsaved edits"
sweep_done ed "the new sweep completes"
plots "$T/before" >"$T/p1"
plots "$T/screen" >"$T/p2"
if cmp -s "$T/p1" "$T/p2"; then fail "the plot changes after an editor edit"; else pass; fi
cp "$T/screen" "$T/before"
text ed ":set roll_stiffness 60000 N*m/rad"
key ed Enter
wait_re ed 'roll_stiffness +\*? *60000 N\*m/rad' ":set changes the value"
sweep_done ed
plots "$T/before" >"$T/p1"
plots "$T/screen" >"$T/p2"
if cmp -s "$T/p1" "$T/p2"; then fail "the plot changes after :set"; else pass; fi

# +/- nudges (about 1 %, on a power of ten), u undoes, Ctrl-R redoes
key ed +
wait_re ed '^>cg_height +\*? *0\.91 m' "+ nudges the selected value"
key ed - -
wait_re ed '^>cg_height +\*? *0\.89 m' "- nudges it down"
key ed u u u
wait_re ed '^>cg_height +\*? *0\.9 m' "u undoes the nudges"
wait_re ed 'roll_stiffness +\*? *60000 N\*m/rad'
key ed u
wait_re ed 'roll_stiffness +70450 N\*m/rad' "u undoes the :set"
key ed u
wait_re ed '^>cg_height +0\.747 m' "u undoes the editor edit"
key ed C-r
wait_re ed '^>cg_height +\*? *0\.9 m' "Ctrl-R redoes"

# ---- 3. a bad value is refused with the engine's message ----------------------
text ed ":set mass -5"
key ed Enter
wait_for ed "mass: must be > 0" "a bad :set value is refused with its message"
wait_re ed 'mass +2553 kg' "the old value stays"
key ed g j Enter C-u
text ed "abc"
key ed Enter
wait_for ed "mass: bad number" "a bad value typed in the editor is refused"
wait_re ed '^>mass +abc' "... the text typed stays in the field, to be corrected"
key ed Escape
wait_re ed '^>mass +2553 kg' "... and Esc leaves the old value"
text ed ":set roll_stiffness 1000"
key ed Enter
wait_for ed "unstable" "an unstable set is refused with the engine's reason"
# ... whole, though longer than the line: it takes the status row too, and
# the next key gives the row back to the sweep status
wait_re ed "exceed m_s g h_s = [0-9.]+ N\\*m/rad" "a long message is shown whole, over two lines"
if grep -q 'sweep \[' "$T/screen"; then fail "the long message has the status row"; else pass; fi
key ed j
wait_re ed 'sweep \[' "a key gives the status row back"
key ed k
text ed ":frobnicate"
key ed Enter
wait_for ed "frobnicate: unknown command" "an unknown command is refused"
# Ctrl-C clears the command line, it does not quit
text ed ":set mass 1"
key ed C-c
sleep 0.3
check "Ctrl-C does not quit" alive ed
wait_re ed 'mass +2553 kg' "Ctrl-C dropped the command line unapplied"

# a word key: + steps through its words (propagation: exact <-> integrate),
# and the sweep runs again by the other method.  G is the last key; the 23
# manoeuvre keys (doc/config.md §8) come after [measured]'s one, which
# follows [test]'s last, estimator; propagation is 4 above that.
key ed G
wait_re ed '^>manoeuvre\.~ofile\.file|^>manoeuvre\.profile\.file' "G selects the last key, manoeuvre.profile.file"
key ed k k k k k k k k k k k k k k k k k k k k k k k k k k k k
wait_re ed '^>propagation +exact' "28 up from it: propagation"
key ed +
wait_re ed '^>propagation +\*? *integrate' "+ steps a word key to its next word"
sweep_done ed "the integrator's sweep completes"
key ed +
wait_re ed '^>propagation +\*? *exact' "... and round to the first"
key ed u u
wait_re ed '^>propagation +exact' "u undoes word steps"

# ---- 4. :q with unsaved edits asks -----------------------------------------
text ed ":q"
key ed Enter
wait_for ed "Quit without saving? (y/n)" ":q with unsaved edits asks"
key ed n
wait_for ed "not quitting"
check "n keeps the designer running" alive ed
key ed q
wait_for ed "Quit without saving? (y/n)" "q with unsaved edits asks too"
key ed y
wait_dead ed "y quits"
check "the file is untouched by quitting without saving" cmp -s "$A" "$T/pristine.cfg"

# ---- 5. a variant overlays; baseline edits move an including variant ----------
start va 100x30 C.UTF-8 --load "$A"
wait_for va "baseline: gmc2500-unladen.cfg"
sweep_done va
if grep -F -q "delta gain" "$T/screen"; then fail "no delta plot without a variant"; else pass; fi
text va ":variant $B"
key va Enter
wait_for va "variant: gmc2500-loaded.cfg" ":variant loads the variant"
wait_for va "delta gain dB" "the delta plot appears"
wait_for va "variant simulated" "the variant is swept"
wait_re va 'var -?[0-9.]+ dB' "the cursor reads the variant off"
grep -E -o 'var -?[0-9.]+ dB' "$T/screen" >"$T/var1"
text va ":set cg_height 0.9 m"
key va Enter
# the edit first (its sweeps restart with it), then their end: a bare
# sweep_done could read the last frame before the edit (seen under ASan)
wait_for va "edited: cg_height" "the baseline edit is applied"
sweep_done va
grep -E -o 'var -?[0-9.]+ dB' "$T/screen" >"$T/var2"
if cmp -s "$T/var1" "$T/var2"; then
	fail "a baseline edit moves the including variant's curve" "$(cat "$T/var1")"
else
	pass
fi
key va v
wait_for va "[Variant]" "v shows the variant's parameters"
wait_re va 'cg_height +0\.9 m' "the variant inherits the baseline's unsaved value"
# G is the last key; 23 manoeuvre keys, [measured]'s 1, the 19 [test] keys and the payload's 6 above it
key va G k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k k
wait_for va "[payload rack]" "the variant's payload is listed"
wait_re va '^> +mass +784 kg' "with its values"
key va v
wait_for va "[Baseline]" "v toggles back"
key va Tab Right Right
wait_re va '(0\.[0-9]+|[0-9.]+) Hz +base' "the frequency cursor reads gain and phase"
key va q y
wait_dead va

# ---- 5b. :load and :variant over unsaved edits ask first -----------------------
start ld 100x30 C.UTF-8 --load "$A"
wait_for ld "baseline: gmc2500-unladen.cfg"
text ld ":set mass 2600 kg"
key ld Enter
wait_re ld 'mass +\*? *2600 kg'
text ld ":load $B"
key ld Enter
wait_for ld "Unsaved edits in gmc2500-unladen.cfg. Drop them and load gmc2500-loaded.cfg? (y/n)" \
	":load over unsaved edits asks"
key ld n
wait_for ld "gmc2500-loaded.cfg not loaded (your edits are kept)" "n keeps the edits"
wait_re ld 'mass +\*? *2600 kg' "the edited baseline is still shown"
text ld ":variant $B"
key ld Enter
wait_for ld "variant gmc2500-loaded.cfg (u undoes)" ":variant without unsaved variant edits does not ask"
key ld v
wait_for ld "[Variant]"
text ld ":set payload.rack.mass 800 kg"
key ld Enter
wait_for ld "payload.rack.mass = 800 kg"
text ld ":variant $B"
key ld Enter
wait_for ld "Unsaved edits in gmc2500-loaded.cfg. Drop them and load gmc2500-loaded.cfg? (y/n)" \
	":variant over unsaved variant edits asks"
key ld y
wait_for ld "variant gmc2500-loaded.cfg (u undoes)" "y loads the variant"
text ld ":q"
key ld Enter
wait_for ld "Quit without saving? (y/n)" "the baseline's edits still hold :q"
key ld n
text ld ":load $B"
key ld Enter
wait_for ld "Drop them and load gmc2500-loaded.cfg? (y/n)" ":load asks while the baseline has edits"
key ld y
wait_for ld "baseline gmc2500-loaded.cfg (u undoes)" "y loads the baseline"
text ld ":q"
key ld Enter
wait_dead ld ":q quits once the edits were dropped on purpose"
check "loading writes no file" cmp -s "$A" "$T/pristine.cfg"

# ---- 6. LANG=C: no braille, no byte >= 0x80 ------------------------------------
start asc 100x30 C
wait_for asc "gain dB re 1 m/rad" "the plot is drawn in the C locale"
sweep_done asc
check "no byte >= 0x80 on the screen in the C locale" no_high_bytes "$T/screen"
wait_for asc "* baseline" "ASCII legend: * baseline"
wait_for asc "o variant" "ASCII legend: o variant"
key asc q
wait_dead asc
# --ascii in a UTF-8 locale
start asc2 100x30 C.UTF-8 --ascii
wait_for asc2 "gain dB re 1 m/rad"
sweep_done asc2
check "--ascii: no byte >= 0x80" no_high_bytes "$T/screen"
key asc2 q
wait_dead asc2

# ---- 7. 80x24 works; resizing redraws -----------------------------------------
start small 80x24 C.UTF-8
wait_for small "gain dB re 1 m/rad" "80x24 shows the plot"
sweep_done small "80x24 shows the status line"
wait_for small "[vehicle]" "80x24 shows the editor"
if grep -F -q "too small" "$T/screen"; then fail "80x24 is not too small"; else pass; fi
TM resize-window -t small -x 70 -y 20
wait_for small "terminal too small" "below 80x24: a clear message"
TM resize-window -t small -x 120 -y 40
wait_for small "phase deg" "a bigger window redraws (three plots fit)"
wait_for small "delta gain dB"
if grep -F -q "too small" "$T/screen"; then fail "the message goes after the resize"; else pass; fi
key small "?"
wait_for small "zmptui - keys" "? shows the help"
key small x
wait_re small 'sweep \[' "any key closes the help"
key small q
wait_dead small

# ---- 8. SIGHUP writes a recovery file; the next start offers it -----------------
start hup 100x30 C.UTF-8 --load "$A"
wait_for hup "baseline: gmc2500-unladen.cfg"
text hup ":set mass 2600 kg"
key hup Enter
wait_re hup 'mass +\*? *2600 kg' "the edit before the hang-up"
kill -HUP "$(pid_of hup)"
wait_dead hup "SIGHUP ends the designer"
[ "$dead_status" = 129 ] && pass || fail "exit status after SIGHUP is $dead_status, not 129"
set -- "$STATE"/recover-*.cfg
if [ -f "$1" ]; then
	pass
	check "the recovery file holds the edit" grep -q '^mass = 2600 kg' "$1"
else
	fail "SIGHUP leaves a recovery file in $STATE" "$(ls -la "$STATE" 2>&1)"
fi
check "the original file is untouched" cmp -s "$A" "$T/pristine.cfg"

start rec 100x30 C.UTF-8 --load "$A"
wait_for rec "Restore them? (y/n)" "the next start offers the recovery"
key rec y
wait_re rec 'mass +\*? *2600 kg' "y restores the edit"
wait_for rec "(unsaved)" "restored edits are unsaved"
set -- "$STATE"/recover-*.cfg
if [ -f "$1" ]; then fail "an accepted recovery file is removed"; else pass; fi

# ---- 9. :w keeps the file's comments ----------------------------------------------
text rec ":w"
key rec Enter
wait_for rec "saved gmc2500-unladen.cfg" ":w saves"
check "the saved file has the new value" grep -q '^mass = 2600 kg' "$A"
check "the saved file keeps the comment on the edited line" \
	grep -q '^mass = 2600 kg .*# m: NHTSA measured curb mass' "$A"
check "the saved file keeps the header comments" grep -q '^# A STAND-IN, NOT THE PAPER' "$A"
n1=$(grep -c '#' "$T/pristine.cfg")
n2=$(grep -c '#' "$A")
[ "$n1" = "$n2" ] && pass || fail "comment lines kept ($n1 before, $n2 after)"
key rec q
wait_dead rec "q quits without asking after a save"
check "the command history is kept in XDG_STATE_HOME" grep -q 'set mass 2600 kg' "$STATE/history"

# ---- 10. SIGTERM too; declining a recovery discards it -------------------------
start term 100x30 C.UTF-8 --load "$A"
wait_for term "baseline: gmc2500-unladen.cfg"
text term ":set cg_height 0.8 m"
key term Enter
wait_re term 'cg_height +\*? *0\.8 m'
kill -TERM "$(pid_of term)"
wait_dead term "SIGTERM ends the designer"
set -- "$STATE"/recover-*.cfg
[ -f "$1" ] && pass || fail "SIGTERM leaves a recovery file"
start rec2 100x30 C.UTF-8 --load "$A"
wait_for rec2 "Restore them? (y/n)"
key rec2 n
wait_for rec2 "recovered edits discarded" "n discards the recovery"
wait_re rec2 'cg_height +0\.747 m' "the file's own value is shown"
key rec2 q
wait_dead rec2

# ---- 10b. a recovered variant still inherits the recovered baseline ------------
RV=$T/rv
mkdir "$RV"
cp "$EXAMPLES/gmc2500-unladen.cfg" "$EXAMPLES/gmc2500-loaded.cfg" "$RV/"
start rv 100x30 C.UTF-8 --load "$RV/gmc2500-unladen.cfg" --variant "$RV/gmc2500-loaded.cfg"
wait_for rv "variant: gmc2500-loaded.cfg"
text rv ":set cg_height 0.85 m"
key rv Enter
wait_for rv "cg_height = 0.85 m"
key rv v
wait_for rv "[Variant]"
text rv ":set payload.rack.mass 800 kg"
key rv Enter
wait_for rv "payload.rack.mass = 800 kg"
kill -HUP "$(pid_of rv)"
wait_dead rv
start rv2 100x30 C.UTF-8 --load "$RV/gmc2500-unladen.cfg" --variant "$RV/gmc2500-loaded.cfg"
wait_for rv2 "Unsaved edits of gmc2500-unladen.cfg" "the baseline's recovery is offered"
key rv2 y
wait_for rv2 "Unsaved edits of gmc2500-loaded.cfg" "then the variant's"
key rv2 y
wait_for rv2 "edits restored"
key rv2 v
wait_for rv2 "[Variant]"
wait_re rv2 '^ *cg_height +0\.85 m' "the variant's cg_height is inherited, not its own edit"
key rv2 q y
wait_dead rv2
rm -f "$STATE"/recover-*

# ---- 11. :export runs in the background; refusals; :export! ---------------------
# A gnuplot that takes a second per run, so the export is still running when
# the next key arrives: the designer must answer it meanwhile.  Without
# gnuplot the stand-in only sleeps and fails (the export then fails whole).
{
	echo '#!/bin/sh'
	echo 'sleep 1'
	if have gnuplot; then echo 'exec gnuplot "$@"'; else echo 'exit 1'; fi
} >"$T/slowgp"
chmod +x "$T/slowgp"
EXTRA_ENV="ZMPTUI_GNUPLOT='$T/slowgp'" start exp 120x30 C.UTF-8
wait_for exp "variant: gmc2500-loaded.cfg"
sweep_done exp
text exp ":export $T/exp1"
key exp Enter
wait_for exp "exporting..." ":export shows that it is exporting"
key exp v
wait_for exp "[Variant]" "a key is answered while the export runs"
if grep -F -q "exporting..." "$T/screen"; then pass; else
	fail "the export was still running when the key was answered" "$(tail -2 "$T/screen")"
fi
text exp ":export $T/exp2"
key exp Enter
wait_for exp "export to $T/exp2 waits for the one to $T/exp1 (1 waiting)" \
	"a second :export while one runs waits for it (queued)"
wait_for exp "exporting (1 waiting)..." "the status line counts the waiting export"
[ -e "$T/exp2" ] && fail "the queued export has not started yet" || pass
wait_for exp "exported to $T/exp1" "the export reports its folder when done"
wait_for exp "exported to $T/exp2" "then the queued one runs and reports"
check "the queued export wrote its folder" test -s "$T/exp2/gain.gp"
check ":export writes gain.gp" test -s "$T/exp1/gain.gp"
check ":export writes the summary" test -s "$T/exp1/summary.txt"
check ":export writes the trace script" test -s "$T/exp1/trace.gp"
if have gnuplot; then
	check ":export renders gain.png (gnuplot installed)" test -s "$T/exp1/gain.png"
	wait_for exp "(png svg" "the message names the formats rendered"
fi
mkdir "$T/full"
echo keep >"$T/full/keep.txt"
text exp ":export $T/full"
key exp Enter
wait_for exp "exists and is not empty" ":export to a non-empty folder is refused"
if grep -F -q "exporting..." "$T/screen"; then
	fail "the refusal comes before any work"
else
	pass
fi
check "the refused folder is untouched" test "$(ls "$T/full")" = keep.txt
text exp ":export! $T/full"
key exp Enter
wait_for exp "exported to $T/full" ":export! replaces a non-empty folder"
check ":export! wrote gain.gp" test -s "$T/full/gain.gp"
[ -e "$T/full/keep.txt" ] && fail ":export! replaced the old folder's content" || pass
set -- "$T"/full.tmp* "$T"/exp1.tmp*
[ -e "$1" ] && fail "no temporary export folders are left" "$*" || pass
key exp q
wait_dead exp "q quits after exports"

# ---- 12. the trace view: time histories at the cursor's frequency ---------------
start tv 100x30 C
wait_for tv "variant: gmc2500-loaded.cfg"
sweep_done tv
key tv t
wait_re tv 'time history at [0-9.]+ Hz' "t shows the trace view"
wait_for tv "steer deg" "with the steer"
wait_for tv "y_zmp m" "y_zmp"
wait_for tv "+-T/2 = 0.85 m" "against +-T/2 (ASCII)"
wait_for tv "roll deg" "roll"
wait_for tv "a_y m/s^2" "lateral acceleration"
wait_re tv 't s +0 ' "a time axis from the trim"
wait_for tv "* : baseline" "the legend names glyph and window marker"
wait_for tv "base peak" "the readout gives the peak against T/2"
check "the trace view in the C locale: no byte >= 0x80" no_high_bytes "$T/screen"
if grep -F -q "gain dB re 1 m/rad" "$T/screen"; then
	fail "the trace view replaces the Bode plots"
else
	pass
fi
key tv Home
wait_for tv "time history at 0.1 Hz" "Home moves the trace to the lowest frequency"
wait_re tv 't s +0 +20 +40 +60' "0.1 Hz: about 70 s from the trim"
plots "$T/screen" >"$T/t1"
text tv ":set cg_height 0.9 m"
key tv Enter
sweep_done tv
wait_for tv "time history at 0.1 Hz  (t: Bode"
plots "$T/screen" >"$T/t2"
if cmp -s "$T/t1" "$T/t2"; then fail "an edit recomputes the trace"; else pass; fi
key tv Right
wait_re tv 'time history at 0\.1[0-9]+ Hz' "Right moves the trace's frequency up"
key tv t
wait_for tv "gain dB re 1 m/rad" "t again returns to the Bode plots"
if grep -F -q "time history" "$T/screen"; then fail "the trace view is gone"; else pass; fi
key tv q y
wait_dead tv
start tv2 100x30 C.UTF-8
sweep_done tv2
key tv2 t
wait_for tv2 "y_zmp m" "the trace view in UTF-8"
check "the trace view draws braille in a UTF-8 locale" has_braille "$T/screen"
key tv2 q
wait_dead tv2
start tv3 80x24 C.UTF-8 --ascii
sweep_done tv3
key tv3 t
wait_for tv3 "roll deg" "the trace view fits 80x24 (three plots; ] shows a_y: tests/tui_more.sh)"
check "the trace view with --ascii: no byte >= 0x80" no_high_bytes "$T/screen"
key tv3 q
wait_dead tv3

# ---- 13. :w over a file changed on disk asks first -----------------------------
cp "$T/pristine.cfg" "$A"
rm -f "$STATE"/recover-*
start chg 100x30 C.UTF-8 --load "$A"
wait_for chg "baseline: gmc2500-unladen.cfg"
text chg ":set mass 2700 kg"
key chg Enter
wait_re chg 'mass +\*? *2700 kg' "the edit before the file changes"
# another editor saves the file meanwhile (new file renamed over it)
sed 's/^cg_height = 0\.747 m/cg_height = 0.750 m/' "$A" >"$A.other"
mv "$A.other" "$A"
cp "$A" "$T/outside.cfg"
text chg ":w"
key chg Enter
wait_for chg "gmc2500-unladen.cfg changed on disk since it was loaded: overwrite? (y/n)" \
	":w over a file changed on disk asks"
key chg n
wait_for chg "not saved (changed on disk; your edits are kept)" "n: not saved"
check "n leaves the file as the other editor wrote it" cmp -s "$A" "$T/outside.cfg"
wait_for chg "(unsaved)" "n keeps the edits, unsaved"
wait_re chg 'mass +\*? *2700 kg' "n keeps the edited value"
text chg ":w"
key chg Enter
wait_for chg "changed on disk since it was loaded: overwrite? (y/n)" ":w asks again"
key chg y
wait_for chg "saved gmc2500-unladen.cfg" "y overwrites"
check "y wrote the edit" grep -q '^mass = 2700 kg .*# m: NHTSA measured curb mass' "$A"
check "y kept the header comments" grep -q '^# A STAND-IN, NOT THE PAPER' "$A"
check "the designer's values win over the other editor's" grep -q '^cg_height = 0\.747 m' "$A"
n1=$(grep -c '#' "$T/pristine.cfg")
n2=$(grep -c '#' "$A")
[ "$n1" = "$n2" ] && pass || fail "comment lines kept after y ($n1 before, $n2 after)"
# a file saved by the designer itself is not "changed": :w asks nothing
text chg ":set mass 2710 kg"
key chg Enter
wait_re chg 'mass +\*? *2710 kg'
text chg ":w"
key chg Enter
wait_for chg "saved gmc2500-unladen.cfg" "a second :w after our own save asks nothing"
if grep -F -q "overwrite?" "$T/screen"; then fail "no question after our own save"; else pass; fi
# :wq asks too, and quits after y
text chg ":set mass 2750 kg"
key chg Enter
wait_re chg 'mass +\*? *2750 kg'
echo '# appended by someone else' >>"$A"
text chg ":wq"
key chg Enter
wait_for chg "changed on disk since it was loaded: overwrite? (y/n)" ":wq asks too"
key chg y
wait_dead chg ":wq quits after y"
check ":wq wrote the edit" grep -q '^mass = 2750 kg' "$A"
if grep -F -q "appended by someone else" "$A"; then fail "y overwrote the outside edit"; else pass; fi
# a recovery offered for a file changed since the recovery was written says so
start chg2 100x30 C.UTF-8 --load "$A"
wait_for chg2 "baseline: gmc2500-unladen.cfg"
text chg2 ":set mass 2800 kg"
key chg2 Enter
wait_re chg2 'mass +\*? *2800 kg'
kill -HUP "$(pid_of chg2)"
wait_dead chg2
echo '# changed after the hang-up' >>"$A"
touch -d "@$(($(date +%s) + 60))" "$A"   # later than the recovery file, whatever the clock's grain
start chg3 100x30 C.UTF-8 --load "$A"
wait_bottom chg3 "(the file changed on disk since). Restore them? (y: all values, m: my edits only, n: discard)" \
	"the recovery question says the file changed since"
key chg3 n
wait_for chg3 "recovered edits discarded"
key chg3 q
wait_dead chg3
cp "$T/pristine.cfg" "$A"

# ---- 13b. undo past a save is unsaved work again -----------------------------------
cp "$T/pristine.cfg" "$A"
start un 100x30 C.UTF-8 --load "$A"
sweep_done un
text un ":set mass 2600 kg"
key un Enter
wait_for un "(unsaved)" "an edit is unsaved"
text un ":w"
key un Enter
wait_for un "saved gmc2500-unladen.cfg" ":w saves"   # not a regex on "saved": "(unsaved)" matches that too
check "the file holds the edit" grep -q '^mass = 2600 kg' "$A"
if grep -F -q "(unsaved)" "$T/screen"; then fail "clean after :w"; else pass; fi
key un u
wait_re un 'mass +\*? *2553 kg' "u undoes the edit past the save"
wait_for un "(unsaved)" "the undone state differs from the saved file: unsaved"
key un q
wait_for un "Quit without saving? (y/n)" "q asks after an undo past a save"
key un y
wait_dead un "y quits"
check "the file still holds the saved edit" grep -q '^mass = 2600 kg' "$A"
cp "$T/pristine.cfg" "$A"

# ---- 14. every way of ending gives the terminal back -----------------------------
# The designer runs from an interactive dash, which has no line editor of its
# own and leaves the terminal exactly as the program left it (bash would reset
# it after a death by signal and hide a broken restore).  After each ending
# the shell must work: canonical mode, echo, normal (not alternate) screen.
if have dash; then
	SH=dash
else
	SH="sh"
fi
TM kill-session -t sh >/dev/null 2>&1
TM new-session -d -s sh -x 100 -y 30 \
	"exec env -i PATH='$PATH' HOME='$HOME' XDG_STATE_HOME='$XDG_STATE_HOME' \
	LC_ALL=C.UTF-8 TERM=screen ZMPTUI_DATADIR='$top_srcdir/share/zmptui' \
	PS1='PROMPT\$ ' $SH -i"
wait_for sh 'PROMPT$' "an interactive shell in a pane"
text sh "ulimit -c 0; cd '$W'"
key sh Enter

alt_screen() {
	TM display-message -p -t sh '#{alternate_on}' 2>/dev/null
}

# shell_round NAME ENV WANT: start the designer from the shell (ENV before
# it), end it as the caller does, then check the status and the terminal.
launch_in_shell() {
	rm -f "$T/sh.pid"
	text sh "clear; $2 sh -c 'echo \$\$ >\"\$0\"; exec \"\$@\"' '$T/sh.pid' '$ZMPTUI' --load '$A'; echo \"exit-$1=\$?\""
	key sh Enter
}

shell_works() {
	_sn=$1
	_want=$2
	wait_for sh "exit-$_sn=$_want" "$_sn: exit status $_want" || return 0
	_alt=$(alt_screen)
	[ "$_alt" = 0 ] && pass || fail "$_sn: back on the normal screen (alternate_on=$_alt)"
	text sh "echo \"$_sn-mode: \$(stty -a | grep -o -- '-\\?icanon')\"; echo ok-\$((40+2))-$_sn"
	key sh Enter
	wait_for sh "ok-42-$_sn" "$_sn: the shell runs a command afterwards" || return 0
	if grep -x -q "$_sn-mode: icanon" "$T/screen"; then
		pass
	else
		fail "$_sn: the terminal is back in canonical mode" "$(grep -- "-mode:" "$T/screen")"
	fi
	# what was typed is shown (echo on), lines start at column 0 (output
	# processing on), and a new prompt follows
	check "$_sn: typed text is echoed" grep -F -q "echo ok-\$((40+2))-$_sn" "$T/screen"
	check "$_sn: output starts at the left margin" grep -x -q "ok-42-$_sn" "$T/screen"
	_end=$(($(date +%s) + DEADLINE))
	while :; do
		_last=$(grep -v '^ *$' "$T/screen" | tail -1)
		case $_last in
		'PROMPT$'*) pass; break ;;
		esac
		if [ "$(date +%s)" -ge "$_end" ]; then
			fail "$_sn: a prompt follows" "$_last"
			break
		fi
		sleep 0.1
		grab sh
	done
}

# wait_running: the designer is up (its screen drawn) and in the alternate screen
wait_running() {
	wait_for sh "baseline: gmc2500-unladen.cfg" "$1: the designer starts from the shell" || return 1
	_alt=$(alt_screen)
	[ "$_alt" = 1 ] && pass || fail "$1: the designer uses the alternate screen (alternate_on=$_alt)"
	[ -s "$T/sh.pid" ]
}

rm -f "$STATE"/recover-*
for sig in INT TERM HUP QUIT; do
	case $sig in
	INT) want=130 ;;
	TERM) want=143 ;;
	HUP) want=129 ;;
	QUIT) want=131 ;;
	esac
	launch_in_shell "$sig" ""
	wait_running "$sig" || continue
	if [ "$sig" = INT ]; then
		# kill -INT (not the Ctrl-C key) keeps unsaved edits like SIGTERM
		text sh ":set mass 2600 kg"
		key sh Enter
		wait_re sh 'mass +\*? *2600 kg' "INT: the edit before the signal"
	fi
	kill -"$sig" "$(cat "$T/sh.pid")"
	shell_works "$sig" "$want"
	if [ "$sig" = INT ]; then
		wait_for sh "unsaved edits written to the recovery folder" \
			"INT: says where the edits went, on the normal screen"
		set -- "$STATE"/recover-*.cfg
		if [ -f "$1" ]; then
			pass
			check "INT: the recovery file holds the edit" grep -q '^mass = 2600 kg' "$1"
		else
			fail "kill -INT with unsaved edits leaves a recovery file" "$(ls -la "$STATE" 2>&1)"
		fi
		rm -f "$STATE"/recover-*
	fi
	if [ "$sig" = QUIT ]; then
		wait_for sh "zmptui: SIGQUIT: quitting at once" "QUIT: says so on the normal screen"
	fi
done

# fatal errors: a crash (the test hook ZMPTUI_TEST_CRASH fires after the
# first screen is drawn) and an error the program reports itself
# Under ASan/UBSan the sanitizers own these endings (UBSan stops at the null
# store, ASan takes SIGSEGV and SIGABRT, LeakSanitizer reports at exit), so
# the sanitized build checks the signals above and leaves these to the plain
# build.
crashes="segv abort fatal"
if [ "${ZMP_SANITIZED:-no}" = yes ]; then
	echo "note: sanitizer build: the crash and fatal-error endings are checked by the plain build only"
	crashes=
fi
for how in $crashes; do
	case $how in
	segv) want=139 msg="zmptui: SIGSEGV: crashed" ;;
	abort) want=134 msg="zmptui: SIGABRT: crashed" ;;
	fatal) want=2 msg="zmptui: fatal: ZMPTUI_TEST_CRASH=fatal (test hook)" ;;
	esac
	launch_in_shell "$how" "ZMPTUI_TEST_CRASH=$how"
	shell_works "$how" "$want"
	wait_for sh "$msg" "$how: the message is on the normal screen"
done
check "no recovery file is left by the endings without edits" \
	test -z "$(ls "$STATE" | grep '^recover-')"
check "the file is untouched by every ending" cmp -s "$A" "$T/pristine.cfg"
TM kill-session -t sh >/dev/null 2>&1

finish
