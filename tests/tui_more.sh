#!/bin/sh
# tui_more.sh - the designer in tmux, continued (tests/tui.sh has the
# basics): terminals it refuses, the cursor kept by frequency, Ctrl-Z, the
# status row at 90 columns, questions in small and narrow windows, the help
# screen at 80 columns, names, messages, and the commands and keys of
# doc/designer.md §2-3 that tui.sh does not drive (/ find, :drop, :reload,
# :run, unknown keys).  Needs tmux (else skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

# bottom NAME: the status row (the last but one)
status_row() {
	tail -2 "$T/screen" | head -1
}

# ---- TERM=dumb is refused, with --batch suggested ---------------------------
EXTRA_ENV="TERM=dumb" start dumb 80x24 C.UTF-8 --load "$A"
wait_dead dumb "TERM=dumb: the designer does not start"
[ "$dead_status" = 2 ] && pass || fail "TERM=dumb: exit status 2, not $dead_status"
wait_joined dumb "TERM=dumb cannot move the cursor" "TERM=dumb: says why"
wait_joined dumb "use --batch for scripts" "TERM=dumb: suggests --batch"
EXTRA_ENV="TERM=no-such-terminal-xyz" start unk 80x24 C.UTF-8 --load "$A"
wait_dead unk
wait_joined unk "TERM=no-such-terminal-xyz is not a terminal type" "an unknown TERM: says so"

# ---- the frequency cursor keeps its frequency when the grid changes ----------
# 30 log points 0.1 .. 3 Hz: the middle one (15) is 0.1 * 30^(15/29) = 0.581 Hz.
# With 60 points the nearest grid point to it on the log axis is
# 0.1 * 30^(31/59) = 0.597 Hz (index 31; index 30 is 0.564 Hz, farther), not
# the old index 15's 0.1 * 30^(15/59) = 0.237 Hz.
start fc 100x30 C.UTF-8 --load "$A"
sweep_done fc
wait_for fc "0.581 Hz  base" "the cursor starts mid-band at 0.581 Hz"
text fc ":set points 60"
key fc Enter
sweep_done fc
wait_for fc "0.597 Hz  base" "after :set points 60 the cursor is at the nearest frequency"
if grep -F -q "0.237 Hz" "$T/screen"; then fail "the cursor did not keep the grid index"; else pass; fi
key fc Right
wait_for fc "0.633 Hz  base" "Right moves one point of the new grid (0.1 * 30^(32/59))"
# the edit's message names the vehicle it went to
wait_for fc "baseline: points = 60" "an edit's message names the vehicle"

# ---- unknown keys answer; / finds a parameter; n finds the next ------------------
key fc Z
wait_for fc "'Z': no such key here (? lists the keys)" "an unbound key says so"
text fc "/roll_s"
key fc Enter
wait_re fc '^>roll_stiffness ' "/roll_s selects roll_stiffness"
text fc "/cornering"
key fc Enter
wait_re fc '^>corner[a-z_~]*front ' "/cornering selects the first match"
key fc n
wait_re fc '^>corner[a-z_~]*rear ' "n finds the next"
text fc "/no_such_key"
key fc Enter
wait_for fc "/no_such_key: no such key" "a find without a match says so"
text fc ":set roll_stifness 80000"
key fc Enter
wait_for fc "roll_stifness: unknown key (did you mean roll_stiffness?)" ":set names the key it nearly is"
wait_re fc '^>corner[a-z_~]*rear ' "... and keeps the selection"
# the list is longer than the panel: the header says where the selection is
wait_re fc '[↑↓]+ [0-9]+/77' "a scroll indicator with the position"
key fc q y
wait_dead fc

# ---- Ctrl-Z suspends; fg brings the designer back --------------------------------
if have dash; then SH=dash; else SH=sh; fi
TM new-session -d -s js -x 100 -y 30 \
	"exec env -i PATH='$PATH' HOME='$HOME' XDG_STATE_HOME='$XDG_STATE_HOME' \
	LC_ALL=C.UTF-8 TERM=screen ZMPTUI_DATADIR='$top_srcdir/share/zmptui' \
	PS1='PROMPT\$ ' $SH -i"
wait_for js 'PROMPT$' "a shell with job control"
text js "set -m; '$ZMPTUI' --load '$A'"
key js Enter
wait_for js "baseline: gmc2500-unladen.cfg" "the designer runs from the shell"
key js C-z
wait_re js 'PROMPT\$ *$' "Ctrl-Z gives the shell back"
if grep -F -q "baseline: gmc2500-unladen.cfg" "$T/screen"; then
	fail "the designer's screen is gone while suspended"
else
	pass
fi
text js "fg"
key js Enter
wait_for js "welcome back (suspended with Ctrl-Z)" "fg redraws the designer"
wait_for js "baseline: gmc2500-unladen.cfg"
key js q
wait_re js 'PROMPT\$ *$' "q quits after fg"
TM kill-session -t js >/dev/null 2>&1

# ---- the status row at 90 columns: by priority, never overdrawn -----------------
# Each curve's state is one of these; the row is the sweep, then the states
# (long or short form) if they fit, then the unsaved mark, right-aligned.
S='(simulated|analytic [0-9]+/30|analytic \(cancelled [0-9]+/30\)|[0-9]+ failed)'
ROW="^ sweep \\[[#.]{16}\\] [0-9]+/60(  baseline $S, variant $S|  $S / $S)? +(edited: mass \\(unsaved\\)|\\(unsaved\\)) *\$"
start st 90x30 C.UTF-8
sweep_done st
text st ":set mass 2600 kg"
key st Enter
wait_for st "(unsaved)"
for i in 1 2 3 4 5; do
	grab st
	status_row >"$T/row"
	if grep -E -q "$ROW" "$T/row"; then pass; else
		fail "the status row at 90 columns is laid out whole ($i)" "$(cat "$T/row")"
	fi
	sleep 0.05
done
sweep_done st
status_row >"$T/row"
check "the status row after the sweep, at 90 columns" grep -E -q "$ROW" "$T/row"

# ---- metrics side by side; the deltas that worsen rollover marked --------------
TM resize-window -t st -x 120 -y 44
wait_re st '^ +base +var +delta' "a table of baseline, variant and delta"
# the loaded variant's dc gain is higher: worse, marked '!'
wait_re st '^ dc dB +-?[0-9.]+ +-?[0-9.]+ +\+[0-9.]+!' "a worsening delta is marked"
wait_re st '^ crit deg ' "the critical steer in the table"
key st u q y
wait_dead st

# ---- the quit question in a window too small for the screen ----------------------
start sm 100x30 C.UTF-8 --load "$A"
wait_for sm "baseline: gmc2500-unladen.cfg"
text sm ":set mass 2600 kg"
key sm Enter
wait_for sm "(unsaved)"
TM resize-window -t sm -x 60 -y 15
wait_for sm "terminal too small" "60x15 is too small"
key sm q
wait_bottom sm "Quit without saving? (y/n)" "the quit question shows in a too-small window"
wait_for sm "(answer y or n below)"
key sm n
wait_for sm "(q quits)" "n: back to the too-small screen"
check "n keeps the designer running" alive sm
key sm q y
wait_dead sm "y quits from the too-small window"

# ---- SIGHUP names the recovery file; the question at 80 columns is whole ---------
rm -f "$STATE"/recover-*
start hp 80x24 C.UTF-8 --load "$A"
wait_for hp "baseline: gmc2500-unladen.cfg"
text hp ":set mass 2600 kg"
key hp Enter
wait_for hp "(unsaved)"
kill -HUP "$(pid_of hp)"
wait_dead hp
wait_joined hp "unsaved edits written to the recovery folder: $STATE/recover-" \
	"the hang-up message names the recovery file"
start hp2 80x24 C.UTF-8 --load "$A"
wait_bottom hp2 "Unsaved edits of gmc2500-unladen.cfg from " \
	"the recovery question at 80 columns starts whole"
wait_bottom hp2 "were recovered. Restore them? (y/n)" "... and ends with the question"
key hp2 y
wait_for hp2 "baseline: edits restored" "the restore names the vehicle"
key hp2 q y
wait_dead hp2
rm -f "$STATE"/recover-*

# ---- the dropped link of the report: kill-session, y to both, the same comparison -----
rm -f "$STATE"/recover-*
RV=$T/rv
mkdir -p "$RV"
cp "$EXAMPLES/gmc2500-unladen.cfg" "$EXAMPLES/gmc2500-loaded.cfg" "$RV/"
start ks 100x30 C.UTF-8 --load "$RV/gmc2500-unladen.cfg" --variant "$RV/gmc2500-loaded.cfg"
wait_for ks "variant: gmc2500-loaded.cfg"
text ks ":set cg_height 0.85 m"
key ks Enter
key ks v
text ks ":set payload.rack.mass 800 kg"
key ks Enter
wait_for ks "variant: payload.rack.mass = 800 kg"
sweep_done ks
grep -E -o '^ dc dB .*' "$T/screen" >"$T/dc1"
check "the session's metrics row is read" test -s "$T/dc1"
kspid=$(pid_of ks)
TM kill-session -t ks
# the launcher dies of the hang-up too: wait for the designer's pid to go
_end=$(($(date +%s) + DEADLINE))
while kill -0 "$kspid" 2>/dev/null && [ "$(date +%s)" -lt "$_end" ]; do
	sleep 0.1
done
if kill -0 "$kspid" 2>/dev/null; then fail "kill-session (the link dropped) ends the designer"; else pass; fi
set -- "$STATE"/recover-*.cfg
[ "$#" -eq 2 ] && [ -f "$1" ] && pass || fail "both configs have a recovery file" "$*"
start ks2 100x30 C.UTF-8 --load "$RV/gmc2500-unladen.cfg" --variant "$RV/gmc2500-loaded.cfg"
wait_bottom ks2 "Unsaved edits of gmc2500-unladen.cfg"
key ks2 y
wait_bottom ks2 "Unsaved edits of gmc2500-loaded.cfg"
key ks2 y
wait_for ks2 "variant: edits restored"
sweep_done ks2
grep -E -o '^ dc dB .*' "$T/screen" >"$T/dc2"
if cmp -s "$T/dc1" "$T/dc2"; then pass; else
	fail "after recovery the comparison is the session's (dc row)" "$(cat "$T/dc1")" "$(cat "$T/dc2")"
fi
key ks2 v
wait_re ks2 '^ *cg_height +0\.85 m' "the variant inherits cg_height, not '*0.747 m'"
key ks2 q y
wait_dead ks2
rm -f "$STATE"/recover-*

# ---- recovery of only my edits over a colleague's newer save --------------------
rm -f "$STATE"/recover-*
cp "$T/pristine.cfg" "$A"
start mi 100x30 C.UTF-8 --load "$A"
wait_for mi "baseline: gmc2500-unladen.cfg"
text mi ":set cg_height 0.8 m"
key mi Enter
wait_for mi "(unsaved)"
kill -HUP "$(pid_of mi)"
wait_dead mi
# a colleague saves a new mass meanwhile
sed 's/^mass = 2553 kg/mass = 2650 kg/' "$A" >"$A.new" && mv "$A.new" "$A"
touch -d "@$(($(date +%s) + 60))" "$A"
start mi2 100x30 C.UTF-8 --load "$A"
wait_bottom mi2 "(y: all values, m: my edits only, n: discard)" \
	"a file changed since the hang-up: the question offers my edits only"
key mi2 m
wait_for mi2 "baseline: your edits (the file's newer values kept) restored" "m restores my edits"
wait_re mi2 'cg_height +\*? *0\.8 m' "... my cg_height"
wait_re mi2 'mass +2650 kg' "... and the colleague's mass"
set -- "$STATE"/recover-*
[ -e "$1" ] && fail "the recovery file and its key list are removed" "$*" || pass
key mi2 q y
wait_dead mi2
cp "$T/pristine.cfg" "$A"

# ---- the help at 80 columns: generated, whole, and explains * and dim (100 rows hold it) ----
start hl 80x100 C.UTF-8 --load "$A"
wait_for hl "baseline: gmc2500-unladen.cfg"
key hl "?"
wait_for hl "zmptui - keys" "? opens the help"
wait_for hl ":wq [FILE]" "the help lists :wq (from the command table)"
wait_for hl ":q, :quit" "... and :quit"
wait_for hl ":drop" "... and the commands added since"
wait_for hl "* marks a value edited in this session" "the help explains *"
wait_for hl "a dim value is inherited from the included file" "... and dim"
wait_for hl "was loaded it asks first" "a long entry is wrapped, not cut"
wait_for hl "a second export waits for the first" "the export entry whole"
key hl x
wait_for hl "u undo  q quit" "the key hints fit 80 columns whole"
key hl q
wait_dead hl

# ---- names: quotes dropped, long names whole or cut in the middle, UTF-8 in C ------
start nm 80x24 C.UTF-8
sweep_done nm
wait_re nm '^>name +1989 GMC[^~]*~.*unladen' "at 80 columns the baseline's name keeps its end"
key nm v
wait_re nm '^>name +1989 GMC[^~]*~.*kg rack' "... and the variant's: the two tell apart"
TM resize-window -t nm -x 200 -y 50
wait_re nm '^>name +1989 GMC 2500 pickup, 784 kg rack' "a wide window shows the name whole"
text nm ':set name "Truck #2"'
key nm Enter
wait_re nm '^>name +\*? *Truck #2 *$|^>name +\*? *Truck #2 ' ":set name \"Truck #2\" drops the quotes"
# the name's row only: the command line may still echo what was typed
# for a frame (seen under ASan)
if grep -E '^.name ' "$T/screen" | grep -F -q '"Truck'; then
	fail "no quotes kept in the name"; else pass; fi
key nm q y
wait_dead nm
sed 's/^name = .*/name = Lkw Größe/' "$A" >"$W/utf8.cfg"
start u8 100x30 C --load "$W/utf8.cfg"
wait_re u8 '^>name +Lkw Gr\?\?e' "LANG=C: one '?' per UTF-8 character"
check "LANG=C: no byte >= 0x80" no_high_bytes "$T/screen"
key u8 q
wait_dead u8

# ---- the bands do not overlap: no delta metrics ------------------------------------
start bd 100x30 C.UTF-8
sweep_done bd
key bd v
text bd ":set f_max 10 Hz"
key bd Enter
text bd ":set f_min 5 Hz"
key bd Enter
wait_for bd "(no delta: the bands do not overlap)" "no delta metrics without an overlap"
if grep -F -q "delta dc" "$T/screen"; then fail "no delta dc without an overlap"; else pass; fi

# ---- :drop, u, :reload, :run ---------------------------------------------------------
key bd u u
text bd ":drop"
key bd Enter
wait_for bd "variant dropped (u undoes)" ":drop drops the variant"
if grep -F -q "variant:" "$T/screen"; then fail "the title has no variant after :drop"; else pass; fi
key bd u
wait_for bd "variant: gmc2500-loaded.cfg" "u brings the variant back"
key bd q
wait_dead bd

cp "$T/pristine.cfg" "$A"
start rl 100x30 C.UTF-8 --load "$A"
sweep_done rl
sed 's/^cg_height = 0\.747 m/cg_height = 0.75 m/' "$A" >"$A.new" && mv "$A.new" "$A"
text rl ":reload"
key rl Enter
wait_for rl "reloaded from disk" ":reload reads the file again"
wait_re rl 'cg_height +0\.75 m' "... with the newer value"
text rl ":set mass 2600 kg"
key rl Enter
text rl ":reload"
key rl Enter
wait_for rl "Drop them and reload gmc2500-unladen.cfg? (y/n)" ":reload over unsaved edits asks"
key rl n
wait_re rl 'mass +\*? *2600 kg' "n keeps the edits"
# :run restarts what Ctrl-C cancelled (integrate: a sweep long enough to
# be caught; Enter and Ctrl-C in one burst, before the first frame)
text rl ":set propagation integrate"
key rl Enter
sweep_done rl
text rl ":set mass 2610 kg"
key rl Enter C-c
wait_for rl "sweep cancelled" "Ctrl-C cancels the sweep"
wait_for rl "cancelled"
text rl ":run"
key rl Enter
wait_for rl "sweep restarted" ":run restarts it"
sweep_done rl "the restarted sweep completes"
text rl ":run"
key rl Enter
wait_for rl "nothing to run" ":run with nothing cancelled says so"
key rl q y
wait_dead rl
cp "$T/pristine.cfg" "$A"

# ---- the trace view at 80x24: three plots, y_zmp to scale, ] for the others --------
start tr 80x24 C --ascii
sweep_done tr
key tr t
wait_re tr 'time history at [0-9.]+ Hz \(t: Bode; \]: more\)' "80x24: the header says more plots are there"
wait_for tr "steer deg" "80x24: steer"
wait_re tr 'y_zmp m  max [0-9]+% of T/2' "80x24: y_zmp scaled to the signal, its size against T/2"
wait_for tr "roll deg" "80x24: roll"
if grep -F -q "a_y m/s^2" "$T/screen"; then fail "80x24: three plots, not four"; else pass; fi
key tr "]"
wait_for tr "a_y m/s^2" "] shows the next plot"
if grep -F -q "steer deg" "$T/screen"; then fail "] cycles steer out"; else pass; fi
wait_for tr "y_zmp m" "y_zmp stays"
key tr t
wait_for tr "gain dB re 1 m/rad"
# the gain plot marks the peak (v above it) and the notch (^ below it)
plots "$T/screen" | sed -n '2,10p' >"$T/gain"
check "the gain plot marks the peak" grep -q 'v' "$T/gain"
check "the gain plot marks the notch" grep -q '\^' "$T/gain"
key tr q
wait_dead tr
# wide: the notch refined between grid points, the peak at the band edge noted,
# and a legend for the cells both curves share
start wd 160x40 C
sweep_done wd
wait_re wd 'gain dB re 1 m/rad  notch 1\.[0-9]+ Hz, peak at the band edge' \
	"the title notes the refined notch and a peak at the band's edge"
wait_for wd "# both" "the legend names the overlap glyph"
key wd q
wait_dead wd

# ---- the title: same-named files told apart, the variant kept at 80 columns ------------
mkdir -p "$W/old" "$W/new"
cp "$A" "$W/old/truck.cfg"
cp "$A" "$W/new/truck.cfg"
start tt 100x30 C.UTF-8 --load "$W/old/truck.cfg" --variant "$W/new/truck.cfg"
wait_for tt "baseline: old/truck.cfg  variant: new/truck.cfg" "same-named files: the folder tells them apart"
key tt q
wait_dead tt
cp "$A" "$W/a-rather-long-file-name-for-the-baseline-truck-2026.cfg"
cp "$B" "$W/another-long-name-for-the-loaded-variant.cfg"
start tl 80x24 C.UTF-8 --load "$W/a-rather-long-file-name-for-the-baseline-truck-2026.cfg" \
	--variant "$W/another-long-name-for-the-loaded-variant.cfg"
wait_re tl '^ (zmptui - )?baseline: a-r[^ ]*~[^ ]*  variant: another-long-name-for-the-loaded-variant\.cfg' \
	"a long title at 80 columns keeps the variant's name"
key tl q
wait_dead tl

# ---- messages: where and why ---------------------------------------------------------
EXTRA_ENV="ZMPTUI_GNUPLOT=" start ms 100x30 C.UTF-8 --load "$A"
sweep_done ms
text ms ":export /"
key ms Enter
wait_bottom ms "/: not a folder the export can replace; name a new folder (e.g. /review)" \
	":export / says what to give instead"
text ms ":save /proc/zmptui-x.cfg"
key ms Enter
wait_bottom ms "cannot create a temporary file in /proc" ":save /proc/x says where"
# an export with unsaved edits carries the values used, marked
text ms ":set mass 2600 kg"
key ms Enter
text ms ":export $T/dx"
key ms Enter
wait_for ms "exported to $T/dx" ":export with unsaved edits"
check "the export's baseline.cfg has the unsaved value, marked" \
	grep -q '^mass = 2600 kg   # unsaved edit$' "$T/dx/baseline.cfg"
check "the export's summary says the file does not hold the values" \
	grep -q 'UNSAVED EDITS' "$T/dx/summary.txt"
key ms q y
wait_dead ms

finish
