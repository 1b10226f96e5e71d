#!/bin/sh
# tui_refined.sh - the designer shows the core's peak and notch located
# between grid points (doc/designer.md §2, doc/physics.md §4.10): the info
# lines, the plot title's note and the baseline/variant table carry the
# batch's refined metrics (formatted here from its JSON), not a grid point
# or a parabola of the designer's own.  Needs tmux (else skipped, exit 77)
# and python3 (the JSON).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

if ! have python3; then
	echo "$me: SKIP: python3 is needed to read the JSON"
	exit 77
fi

# the batch's metrics, formatted as the designer formats them
"$ZMPTUI" --batch --load "$A" --variant "$B" --format json >"$T/r.json" ||
	fail "the batch run for the reference"
python3 - "$T/r.json" >"$T/want" 2>"$T/want.err" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
b, v = d["baseline"]["metrics"], d["variant"]["metrics"]
print("notch %.1f dB @%.3g Hz" % (b["notch_gain_refined_db"], b["notch_freq_refined_hz"]))
print("  notch %.3g Hz, peak at the band edge" % b["notch_freq_refined_hz"])
print("%-9s%7s %7s %7s" % ("notch Hz", "%.3f" % b["notch_freq_refined_hz"],
      "%.3f" % v["notch_freq_refined_hz"],
      "%+.3f" % (v["notch_freq_refined_hz"] - b["notch_freq_refined_hz"])))
print("%-9s%7s %7s %7s" % ("peak dB", "%.2f" % b["peak_gain_refined_db"],
      "%.2f" % v["peak_gain_refined_db"],
      "%+.2f" % (v["peak_gain_refined_db"] - b["peak_gain_refined_db"])))
# what a grid point would have shown
print("notch %.1f dB @%.3g Hz" % (b["notch_gain_db"], b["notch_freq_hz"]))
EOF
if [ "$(wc -l <"$T/want")" -ne 5 ]; then
	fail "the reference lines from the batch's refined metrics" "$(cat "$T/want.err")"
	finish
fi
INFO=$(sed -n 1p "$T/want")
TITLE=$(sed -n 2p "$T/want")
ROW=$(sed -n 3p "$T/want")
PEAKROW=$(sed -n 4p "$T/want")
GRID=$(sed -n 5p "$T/want")
[ "$INFO" != "$GRID" ] && pass || fail "the refined notch line differs from the grid's" "$INFO"

# ---- one vehicle: the info line and the plot title's note --------------------
start one 120x30 C.UTF-8 --load "$A"
sweep_done one
wait_for one "$INFO" "the info lines give the refined notch ($INFO)"
wait_for one "$TITLE" "the gain plot's title notes the refined notch ($TITLE)"
if grep -F -q "$GRID" "$T/screen"; then fail "no grid notch on screen ($GRID)"; else pass; fi
key one q
wait_dead one

# ---- with a variant and room for the table: its peak and notch rows ----------
start two 120x40 C.UTF-8 --load "$A" --variant "$B"
sweep_done two
wait_for two "$ROW" "the table's notch row is the refined ($ROW)"
wait_for two "$PEAKROW" "the table's peak row is the refined ($PEAKROW)"
key two q
wait_dead two

finish
