#!/bin/sh
# tui_measured.sh - the designer's ':measured FILE' in tmux (doc/physics.md
# §15): a bad log refused with FILE:LINE:COLUMN and nothing loaded, a log
# from tests/mklog drawn with the baseline (filled dots; open ones where
# the coherence is low) and in the cursor's readout, analysed again after
# an edit of the baseline, ':measured off' dropping it.  Needs tmux (else
# skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

MKLOG=$top_builddir/tests/mklog
[ -x "$MKLOG" ] || { echo "tui_measured.sh: SKIP: tests/mklog not built" >&2; exit 77; }
"$MKLOG" "$A" "$W/run.csv" --input random --noise 1 --duration 120
cp "$top_srcdir/tests/data/bad/log/nan.csv" "$W/nan.csv"

start me 160x44 C.UTF-8 --load "$A"
sweep_done me

text me ":measured"
key me Enter
wait_bottom me "usage: :measured FILE.csv | off (none loaded)" ":measured with none loaded: usage"
text me ":measured $W/nan.csv"
key me Enter
wait_bottom me "$W/nan.csv:4:2: steer: not a finite number 'nan'" "a bad log: FILE:LINE:COLUMN"
grab me
if grep -q '●' "$T/screen"; then fail "a bad log draws nothing"; else pass; fi

text me ":measured $W/run.csv"
key me Enter
wait_re me "measured log: $W/run.csv: 12001 samples, 120 s at 100 Hz, [0-9]+ segments" \
	"the log loaded: samples, length, rate"
grab me
n=$(grep -o '●' "$T/screen" | wc -l)
check "the estimate drawn: a filled dot a point, gain and phase ($n)" test "$n" -ge 30
check "the cursor's readout gives the measured point" grep -q 'meas [0-9.-]* dB .* coh [01]\.[0-9][0-9]' "$T/screen"

# an edit of the baseline: the log analysed again for the new grid
text me ":set f_max 2 Hz"
key me Enter
wait_for me "f_max" "the edit went through"
sweep_done me
grab me
check "after the edit the readout still has the measured point" grep -q 'meas [0-9.-]* dB' "$T/screen"

# a log whose steer is all below 0.5 Hz... low coherence above: open dots
awk -F', ' 'NR == 1 { print; next }
	{ $2 = sprintf("%.9f", 0.2 * sin(2 * 3.14159265 * 0.2 * $1) + 0.000001 * sin(2 * 3.14159265 * 1.7 * $1)); print }' \
	OFS=', ' "$W/run.csv" >"$W/narrow.csv"
text me ":measured $W/narrow.csv"
key me Enter
wait_re me "measured log: .*narrow.csv.* [1-9][0-9]* of [0-9]+ points below coherence" \
	"a log that cannot explain most of the band: points below 0.8 counted"
grab me
check "... drawn apart: open dots" grep -q '○' "$T/screen"

text me ":export $W/exp"
key me Enter
wait_re me "export.*$W/exp" "an export with the log loaded"
i=0
while [ ! -s "$W/exp/results.json" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
sleep 0.5
check "the export's results.json carries the measured block" \
	grep -q '"measured": {"source": "measured", "file": "'"$W"'/narrow.csv"' "$W/exp/results.json"

text me ":measured off"
key me Enter
wait_bottom me "measured log dropped" ":measured off"
grab me
if grep -q '●' "$T/screen" || grep -q '○' "$T/screen"; then
	fail ":measured off: no dots left"
else pass; fi

text me ":q!"
key me Enter
wait_dead me "the designer quits"
[ "$dead_status" = 0 ] && pass || fail "exit status 0, not $dead_status"
finish
