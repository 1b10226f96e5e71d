#!/bin/sh
# tui_critical.sh - the designer's critical-steer view (doc/designer.md §2)
# shows the spin apart from the lift (doc/physics.md §12): on the loaded
# tyre-model example at 0.1 Hz the scan's runs spin from 2.91 deg
# (0.25 x 1.25^11, the scan's arithmetic) while a larger steer still unloads
# a wheel before it spins, so the load criterion has a value above the
# spin; the view draws the spin amplitude as its own curve ('s' in ASCII)
# and the readout gives both criteria and the spin.  :export keeps the
# brackets.  Needs tmux (else skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

cp "$EXAMPLES/gmc2500-loaded-mf.cfg" "$W/"   # it includes gmc2500-loaded.cfg, there too
cat >"$W/mf2.cfg" <<CFG
include = $W/gmc2500-loaded-mf.cfg
[test]
f_max = 0.2
points = 2
amplitudes = 1
CFG

start cr 120x36 C --ascii --load "$W/mf2.cfg"
sweep_done cr
key cr a
wait_for cr "(a: next view)" "the family view first"
DEADLINE=240   # every run is the sweep's own (a few seconds; more when loaded)
key cr a
wait_for cr "runs spin from 2.91 deg" "the view says where the runs spin, from the scan amplitude 2.91 deg"
DEADLINE=${ZMPTUI_TEST_DEADLINE:-15}
key cr Home
wait_re cr 'base 0\.1 Hz: ZMP 2\.8[0-9]* deg, load [12][0-9]\.[0-9]* deg, spins from 2\.91 deg' \
	"the readout at 0.1 Hz: the ZMP criterion, a load value above the spin, and the spin"
grab cr
grep -q "s spins" "$T/screen" && pass || fail "the legend names the spin curve"
# the plot area (right of the editor), without the title, legend and text rows
sed -n '3,28p' "$T/screen" | sed 's/^[^|]*|//' | grep -v -E 'deg|Hz' | grep -q 's' && pass ||
	fail "the spin amplitude is drawn as its own curve ('s')"
text cr ":export $T/ex"
key cr Enter
wait_for cr "exported to" "the designer's export"
pycheck ":export results.json" "$T/ex/results.json" '
p = d["baseline"]["points"][0]
b = p.get("critical_load_bracket_deg")
say(p.get("critical_spin_deg") is not None and abs(p["critical_spin_deg"] - 0.25 * 1.25 ** 11) < 1e-9, "critical_spin_deg 2.91 in the export")
say(b is not None and b[1] == p["critical_steer_load_deg"] and 0 < b[1] - b[0] <= 0.01 + 1e-12, "the load bracket in the export: %r" % b)'
key cr q
finish
