#!/bin/sh
# tui_chirp.sh - a chirp test in the designer, in tmux (doc/designer.md §2):
# the sweep runs in the background and completes, the trace view shows the
# chirp's whole record (its band and sweep_time in the header, the record
# not recomputed when the cursor moves), an edit re-runs it, and an edit
# cancels a long chirp in flight (the new one completes well before the old
# one could have).  Needs tmux (else skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

C=$W/chirp.cfg
sed 's/^\[test\]$/[test]\nexcitation = chirp/' "$A" >"$C"
grep -q '^excitation = chirp$' "$C" || { fail "made the chirp config"; exit 1; }

start ch 160x44 C.UTF-8 --load "$C"
sweep_done ch "the chirp's sweep completes in the background"
wait_for ch "(sim)  coherence 1.000" "the readout gives the point's coherence (ratio: 1)"
key ch t
wait_for ch "time history of the chirp, 0.05-6 Hz in 20 s" "t: the chirp's record, band and sweep_time"
wait_for ch "t s  0" "the record's time axis from 0"
grab ch
check "the record runs past the sweep (the tail): a 25 s tick" grep -q ' 25 *$' "$T/screen"
key ch Right Right
sleep 0.3
grab ch
if grep -q "computing" "$T/screen"; then fail "moving the cursor does not recompute the record"; else pass; fi
text ch ":set sweep_time 40 s"
key ch Enter
wait_for ch "time history of the chirp, 0.05-6 Hz in 40 s" "an edit re-runs the chirp and its record"
sweep_done ch "the edited chirp completes"

# ---- an edit cancels a long chirp in flight --------------------------------
L=$W/long.cfg
sed 's/^\[test\]$/[test]\nexcitation = chirp\nsweep_time = 3600 s\ntolerance = 1e-14\nf_max = 10 Hz/' \
	"$EXAMPLES/gmc2500-loaded-mf.cfg" >"$L"
start lg 160x44 C.UTF-8 --load "$L"
wait_re lg 'sweep \[[#.]*\] [0-9]+/30 ' "the long chirp shows its progress"
grab lg
check "the long chirp is still running" grep -E -q 'sweep \[[#.]*\] ([0-9]|[12][0-9])/30 ' "$T/screen"
text lg ":set sweep_time 20 s"
key lg Enter
sweep_done lg "the edit cancels the long chirp: the short one completes"
key lg q y
wait_dead lg
key ch q y
wait_dead ch
finish
