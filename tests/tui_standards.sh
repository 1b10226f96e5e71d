#!/bin/sh
# tui_standards.sh - the designer's standards numbers in tmux
# (doc/designer.md): the static rollover threshold beside SSF in the
# metrics table with its delta ("-" where the tyres slide first), and the
# :fmvss126 view: the verdicts, the table per amplitude (the same numbers
# the batch series gives, formatted here), the no-ESC note, an edit that
# recomputes it, Esc back to the plots; at 80x24 only what fits whole.
# Needs tmux (else skipped, exit 77); python3 for the batch numbers.

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

if ! have python3; then
	echo "$me: SKIP: needs python3 for the batch numbers"
	exit 77
fi
cp "$EXAMPLES/gmc2500-loaded-mf.cfg" "$W/"
C=$W/gmc2500-loaded-mf.cfg

# the batch's numbers, formatted as the view formats them
"$ZMPTUI" --batch --load "$A" --variant "$C" --fmvss126 --format json >"$T/fm.json" || fail "batch --fmvss126"
"$ZMPTUI" --batch --load "$A" --variant "$C" --set points=2 --format json >"$T/sw.json" || fail "batch sweep"
"$ZMPTUI" --batch --load "$A" --set mass=3000 --fmvss126 --format json >"$T/fm3.json" || fail "batch mass 3000"
python3 - "$T" <<'PYEOF' >"$T/want"
import json, sys
t = sys.argv[1]
f = json.load(open(t + "/fm.json"))
s = json.load(open(t + "/sw.json"))
f3 = json.load(open(t + "/fm3.json"))
b = f["baseline"]["fmvss126"]
r = b["runs"][-1]
print("%.1f  %.3f  %.3f   %.2f" % (r["handwheel_amplitude_deg"], r["yaw_rate_ratio_1s"],
                                  r["yaw_rate_ratio_1_75s"], r["lateral_displacement_m"]))
print("%.1f" % b["a_deg"])
print("%.1f" % f["variant"]["fmvss126"]["a_deg"])
print("%.3f" % s["baseline"]["metrics"]["srt_g"])
print("%.3f" % s["baseline"]["derived"]["ssf"])
print("%.1f" % f3["baseline"]["fmvss126"]["a_deg"])
print("pass" if b["pass"] else "FAIL")
print("pass" if f["variant"]["fmvss126"]["pass"] else "FAIL")
PYEOF
ROW=$(sed -n 1p "$T/want")
AB=$(sed -n 2p "$T/want")
AV=$(sed -n 3p "$T/want")
SRT=$(sed -n 4p "$T/want")
SSF=$(sed -n 5p "$T/want")
A3=$(sed -n 6p "$T/want")
VB=$(sed -n 7p "$T/want")
VV=$(sed -n 8p "$T/want")

start fm 130x44 C.UTF-8 --load "$A" --variant "$C"
sweep_done fm
# the metrics table: SRT beside SSF; the yawroll-mf variant slides first
wait_re fm "^ SSF +$SSF " "SSF in the metrics table"
wait_re fm "^ SRT g +$SRT +- +- *" "SRT beside it, '-' where the variant's tyres slide first"
text fm ":fmvss126"
key fm Enter
wait_for fm "FMVSS 126 at 50 mph: base $VB, var $VV" "the view: both verdicts"
wait_for fm " $ROW  pass*" "the baseline's final run as the batch gives it"
wait_re fm "base A $AB deg" "the baseline's A"
wait_re fm "var  A $AV deg  stab FAIL" "the variant fails stability"
wait_for fm "the model has no ESC: the verdict is the bare vehicle's" "the no-ESC note"
wait_for fm "COS + 1 s, COS + 1.75 s" "the check times are marked"
if grep -q -i 'nan\|inf' "$T/screen"; then fail "a NaN on the screen"; else pass; fi
text fm ":set mass 3000 kg"
key fm Enter
wait_re fm "base A $A3 deg" "an edit recomputes the series"
key fm Escape
wait_for fm "gain dB re 1 m/rad" "Esc returns to the Bode plots"
text fm ":manoeuvre"
key fm Enter
wait_for fm "FMVSS 126 at 50 mph" ":manoeuvre brings the view back"
key fm u q y
wait_dead fm

# 80x24: the variant's columns do not fit whole, so only the baseline's
start sm 80x24 C.UTF-8 --load "$A" --variant "$C"
sweep_done sm
text sm ":fmvss126"
key sm Enter
wait_for sm "FMVSS 126 at 50 mph: base $VB, var $VV"
wait_for sm "hw deg   r 1s r1.75s disp m  base" "the baseline's table"
wait_for sm " $ROW  pass*" "its final run whole"
wait_re sm "var  A $AV deg  stab FAIL" "the variant's verdict still there"
if grep -q -E "(pass|FAIL)\*? *\|" "$T/screen"; then fail "a cut variant column at 80x24" "$(cat "$T/screen")"; else pass; fi
key sm q
wait_dead sm
finish
