#!/bin/sh
# tui_tyre.sh - the designer's tyre view in tmux (doc/designer.md §3.4):
# :tyre over a baseline on a .tir file and a variant on the built-in tyre,
# each tyre's static load, cornering stiffness and peak friction as
# tests/tir_fy0.py's equations and doc/physics.md §8.1's formula give them
# (worked out here), the figures whole at 80x24, an edit redrawn at once,
# Esc and :tyre leave.  Needs tmux and python3 (else skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
if ! have python3; then
	echo "$me: SKIP: python3 not found"
	exit 77
fi
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

cp "$EXAMPLES/gmc2500-tir.cfg" "$EXAMPLES/lt245-75r16.tir" "$W/"
TIRCFG=$W/gmc2500-tir.cfg
# Fz, K (kN/rad, -dFy/dalpha at 0) and mu (max |Fy|/Fz on the curve's grid)
# of each axle, from the published equations (tests/tir_fy0.py)
figures() {   # MASS
	python3 - "$top_srcdir/tests" "$W/lt245-75r16.tir" "$1" <<'PY'
import math, sys
sys.path.insert(0, sys.argv[1])
import tir_fy0 as t
p = t.read_tir(sys.argv[2]); m = float(sys.argv[3])
for ax, arm in (('front', 1.924), ('rear', 1.416)):
    fz = m * 9.80665 * arm / (2 * 3.34)
    f = lambda a: t.fy_mf61(p, a, fz, 0, p['INFLPRES'])
    K = (f(-1e-6) - f(1e-6)) / 2e-6
    mu = max(abs(f(math.radians(-20 + 0.5 * k))) for k in range(81)) / fz
    print('%s Fz %.4g N  K %.4g kN/rad  mu %.3g' % (ax, fz, K / 1e3, mu))
PY
}
figures 2553 >"$T/fig"
FRONT=$(sed -n 's/^front //p' "$T/fig")
REAR=$(sed -n 's/^rear //p' "$T/fig")

start ty 80x24 C.UTF-8 --load "$TIRCFG" --variant "$A"
sweep_done ty
text ty ":tyre"
key ty Enter
wait_for ty "front: Fy N over slip deg, ISO-W" "the view at 80x24, front axle"
wait_for ty "rear: Fy N over slip deg, ISO-W" "... and the rear"
wait_for ty "base $FRONT" "the baseline's front tyre: $FRONT"
wait_for ty "base $REAR" "the baseline's rear tyre: $REAR"
# the variant's built-in tyre: K = C_axle / 2 at the nominal (= static) load, mu0
wait_for ty "var  Fz 7211 N  K 65 kN/rad  mu 0.85" "the variant's built-in front tyre"
wait_for ty "var  Fz 5307 N  K 75 kN/rad  mu 0.85" "the variant's built-in rear tyre"
wait_for ty " slip -20" "the slip axis"
text ty ":set mass 3000 kg"
key ty Enter
figures 3000 >"$T/fig"
wait_for ty "base $(sed -n 's/^front //p' "$T/fig")" "an edit redraws the tyre figures"
key ty Escape
wait_for ty "gain dB re 1 m/rad" "Esc returns to the Bode plots"
text ty ":tyre"
key ty Enter
wait_for ty "front: Fy N over slip deg" ":tyre brings the view back"
text ty ":tyre"
key ty Enter
wait_for ty "gain dB re 1 m/rad" ":tyre again returns"
text ty ":tyre"
key ty Enter
wait_for ty "front: Fy N over slip deg" "the tyre view once more"
text ty ":manoeuvre step"
key ty Enter
wait_for ty "step at " "another view's command leaves the tyre view"
finish
