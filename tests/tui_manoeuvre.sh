#!/bin/sh
# tui_manoeuvre.sh - the designer's manoeuvre view in tmux (doc/designer.md):
# :manoeuvre NAME opens it over baseline and variant, delta_03g as the
# bicycle model's steady gain gives it (worked out here in awk), lift
# readouts and the linear-tyre note, an edit recomputes it in the
# background, a bad name is refused, Esc and :manoeuvre leave and return.
# Needs tmux (else skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

# delta_03g of the unladen example (yawroll): 0.3 g over the steady gain
# U^2 / (L + K U^2), K = m (b Cr - a Cf) / (L Cf Cr), at the sis speed 50 mph
D03=$(awk 'BEGIN { m = 2553; a = 1.416; b = 1.924; L = a + b; cf = 130000; cr = 150000
	U = 50 * 0.44704; K = m * (b * cr - a * cf) / (L * cf * cr)
	printf "%.3g", 0.3 * 9.80665 / (U * U / (L + K * U * U)) * 180 / 3.14159265358979 }')

start mv 120x40 C.UTF-8 --load "$A" --variant "$B"
sweep_done mv
text mv ":manoeuvre fishook"
key mv Enter
wait_bottom mv ":manoeuvre: 'fishook' is not one of sis, j-turn, fishhook" "a bad name is refused"
text mv ":manoeuvre fishhook"
key mv Enter
wait_for mv "fishhook at 50 mph, yawroll: delta_03g $D03 deg" "the view: manoeuvre, speed, delta_03g"
wait_re mv "base +lift zmp [0-9.]+ s left" "the baseline's first lifts"
wait_re mv "var +lift zmp [0-9.]+ s left" "the variant's first lifts"
wait_for mv "linear tyres never saturate" "yawroll: the note"
wait_for mv "T/2 = 0.85 m: wheel lift" "y_zmp against +-T/2"
text mv ":set speed 30 mph"
key mv Enter
wait_for mv "fishhook at 30 mph, yawroll" "an edit recomputes the view"
key mv Escape
wait_for mv "gain dB re 1 m/rad" "Esc returns to the Bode plots"
text mv ":manoeuvre"
key mv Enter
wait_for mv "fishhook at 30 mph, yawroll" ":manoeuvre brings the view back"
text mv ":set model yawroll-mf"
key mv Enter
wait_for mv "fishhook at 30 mph, yawroll-mf" "a model change recomputes it too"
# :export while the view is current: the manoeuvre's plot, data and events
text mv ":export $T/mx"
key mv Enter
wait_for mv "exported to $T/mx" ":export from the manoeuvre view"
check "the export has manoeuvre.gp and manoeuvre.dat" test -s "$T/mx/manoeuvre.gp" -a -s "$T/mx/manoeuvre.dat"
check "its summary has the event table" grep -q "^Manoeuvre: fishhook at 30 mph" "$T/mx/summary.txt"
key mv Escape
text mv ":q!"
key mv Enter
wait_dead mv

finish
