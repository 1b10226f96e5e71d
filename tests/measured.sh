#!/bin/sh
# measured.sh - measured logs through the batch CLI (doc/physics.md §15,
# doc/output.md §6): logs made by tests/mklog (the model simulated under a
# chirp or a band-limited random steer, with sensor noise) must give the
# analytic response within 0.5 dB / 5 deg wherever the coherence is above
# 0.9; the channel conversions (handwheel, accelerometer, units, logged
# y_zmp and accelerations) must agree with the plain log; every bad log of
# tests/data/bad/log is exit 2 with its FILE:LINE[:COLUMN] message and
# nothing on stdout; memory does not grow with the log's size.
. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

MKLOG=$top_builddir/tests/mklog
if [ ! -x "$MKLOG" ]; then
	echo "measured.sh: SKIP: $MKLOG not built (make check builds it)" >&2
	exit 77
fi
UNL=$EXAMPLES/gmc2500-unladen.cfg
LOD=$EXAMPLES/gmc2500-loaded.cfg

# accuracy TSV: "ok"/"FAIL" per point with coherence > 0.9 against the
# analytic columns (lin_*) of the same run, and a FAIL when fewer than 25 of
# the 30 points were compared (a test that compares nothing passes nothing)
accuracy() {
	awk -F'\t' '
	NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
	{
		coh = $c["measured_coherence"]
		if (coh == "" || coh <= 0.9) next
		dg = $c["measured_gain_db"] - $c["lin_gain_db"]
		dp = $c["measured_phase_deg"] - $c["lin_phase_deg"]
		while (dp > 180) dp -= 360
		while (dp <= -180) dp += 360
		n++
		if (dg > 0.5 || dg < -0.5 || dp > 5 || dp < -5)
			printf "FAIL f = %s Hz: gain %+.3f dB, phase %+.2f deg (coherence %s)\n",
			       $1, dg, dp, coh
		else
			print "ok " $1
	}
	END { if (n < 25) printf "FAIL only %d points with coherence > 0.9\n", n }' "$1"
}

# case NAME CFG MKLOG-ARGS -- ZMPTUI-ARGS
acc_case() {
	name=$1 cfg=$2
	shift 2
	margs=
	while [ "$1" != -- ]; do margs="$margs $1"; shift; done
	shift
	# shellcheck disable=SC2086
	"$MKLOG" "$cfg" "$T/$name.csv" $margs || { fail "mklog $name"; return; }
	run "$ZMPTUI" --batch --load "$cfg" "$@" --measured "$T/$name.csv"
	check "$name: exit 0" test "$rc" -eq 0
	accuracy "$T/out" >"$T/acc"
	tally "$name: within 0.5 dB / 5 deg of the analytic response where coherence > 0.9" "$T/acc"
}

# 180 s at 100 Hz with sensor noise: the unladen truck, both inputs
acc_case unladen-chirp "$UNL" --input chirp --noise 1 --
acc_case unladen-random "$UNL" --input random --noise 1 --
# The loaded truck's response falls 5 dB per 0.1 Hz near 1 Hz, and a
# segment of 2/f_min resolves 0.05 Hz: a longer log for the chirp, and for
# the random input (power everywhere at once) a lower f_min, i.e. longer
# segments (doc/physics.md §13).
acc_case loaded-chirp "$LOD" --input chirp --noise 0.5 --duration 600 --
acc_case loaded-random "$LOD" --input random --noise 0.5 --duration 600 -- --set f_min=0.05

# y_cop from logged wheel loads against its analytic response (lin_cop_*)
cop_accuracy() {
	awk -F'\t' '
	NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
	{
		coh = $c["measured_cop_coherence"]
		if (coh == "" || coh <= 0.9) next
		dg = $c["measured_cop_gain_db"] - $c["lin_cop_gain_db"]
		dp = $c["measured_cop_phase_deg"] - $c["lin_cop_phase_deg"]
		while (dp > 180) dp -= 360
		while (dp <= -180) dp += 360
		n++
		if (dg > 0.5 || dg < -0.5 || dp > 5 || dp < -5)
			printf "FAIL f = %s Hz: y_cop gain %+.3f dB, phase %+.2f deg\n", $1, dg, dp
		else
			print "ok " $1
	}
	END { if (n < 25) printf "FAIL only %d points with coherence > 0.9\n", n }' "$1"
}
"$MKLOG" "$UNL" "$T/cop-u.csv" --input random --noise 1 --loads
run "$ZMPTUI" --batch --load "$UNL" --measured "$T/cop-u.csv"
cop_accuracy "$T/out" >"$T/acc"
tally "wheel loads, unladen, random: y_cop within 0.5 dB / 5 deg where coherence > 0.9" "$T/acc"
accuracy "$T/out" >"$T/acc"
tally "... and y_zmp as without them" "$T/acc"
"$MKLOG" "$LOD" "$T/cop-l.csv" --input chirp --noise 0.5 --duration 600 --loads
run "$ZMPTUI" --batch --load "$LOD" --measured "$T/cop-l.csv" --format json
check "wheel loads: JSON points carry cop_gain_db, cop_phase_deg, cop_coherence" \
	grep -q '"low_coherence": [a-z]*, "cop_gain_db": [0-9.e-]*, "cop_phase_deg": [0-9.e-]*, "cop_coherence": ' "$T/out"
run "$ZMPTUI" --batch --load "$LOD" --measured "$T/cop-l.csv"
cop_accuracy "$T/out" >"$T/acc"
tally "wheel loads, loaded, chirp: y_cop within 0.5 dB / 5 deg where coherence > 0.9" "$T/acc"
run "$ZMPTUI" --batch --load "$UNL" --measured "$T/unladen-random.csv" --format json
check "without wheel loads: no cop keys" sh -c "! grep -q cop_coherence '$T/out'"

# ---- the same run in other channels: the same estimate ---------------------
# columns: measured_gain_db, measured_phase_deg, measured_coherence of a TSV
est() {
	awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
	{ print $c["measured_gain_db"], $c["measured_phase_deg"], $c["measured_coherence"] }' "$1"
}
# same A B TOL: every number of two est outputs within TOL
same() {
	paste -d' ' "$1" "$2" | awk -v tol="$3" '
	{ for (i = 1; i <= 3; i++) { d = $i - $(i + 3); if (d < 0) d = -d; if (d > tol) bad++ } n++ }
	END { exit !(n == 30 && bad == 0) }'
}
"$MKLOG" "$UNL" "$T/ref.csv" --input random --duration 120
"$ZMPTUI" --batch --load "$UNL" --measured "$T/ref.csv" >"$T/ref.tsv"
est "$T/ref.tsv" >"$T/ref.est"
variant() {   # variant NAME MKLOG-ARGS -- ZMPTUI-ARGS; TOL from $tol
	name=$1
	shift
	margs=
	while [ "$1" != -- ]; do margs="$margs $1"; shift; done
	shift
	# shellcheck disable=SC2086
	"$MKLOG" "$UNL" "$T/$name.csv" --input random --duration 120 $margs
	run "$ZMPTUI" --batch --load "$UNL" "$@" --measured "$T/$name.csv"
	est "$T/out" >"$T/$name.est"
	check "$name: exit 0 and the plain log's estimate" same "$T/ref.est" "$T/$name.est" "$tol"
}
tol=1e-6
variant handwheel --handwheel --                  # divided by steering_ratio 17
variant radians --units rad --
variant ay-in-g --ay-in-g --
variant handwheel-ratio --handwheel -- --set steering_ratio=17
# the logged derivatives against the 5-point Savitzky-Golay one, whose gain
# is 1 - 0.567 (w dt)^2 (2 % at 3 Hz) on the I_xx pdot term
tol=0.5
variant logged-accel --accel --
tol=1e-5
variant accelerometer --accelerometer -- --set measured.ay_kind=accelerometer
# the accelerometer's reading taken for the kinematic ay is another estimate:
# the conversion is not a no-op
"$MKLOG" "$UNL" "$T/acc.csv" --input random --duration 120 --accelerometer
"$ZMPTUI" --batch --load "$UNL" --measured "$T/acc.csv" >"$T/acc.tsv"
est "$T/acc.tsv" >"$T/acc.est"
if same "$T/ref.est" "$T/acc.est" 0.05; then
	fail "an accelerometer's ay read as kinematic changes the estimate"
else pass; fi
# a handwheel log read with another steering ratio scales G by the ratio
"$MKLOG" "$UNL" "$T/hw.csv" --input random --duration 120 --handwheel
"$ZMPTUI" --batch --load "$UNL" --set steering_ratio=34 --measured "$T/hw.csv" >"$T/hw.tsv"
est "$T/hw.tsv" | paste -d' ' "$T/ref.est" - | awk '
	{ d = $4 - $1 - 20 * log(2) / log(10); if (d < 0) d = -d; if (d > 1e-6) bad++; n++ }
	END { exit !(n == 30 && bad == 0) }' && pass ||
	fail "steering_ratio 34 instead of 17: the gain 6.02 dB higher everywhere"
# a logged y_zmp is taken as it is (eq. 3 of the same states: the same estimate)
"$MKLOG" "$UNL" "$T/yz.csv" --input random --duration 120 --y-zmp
"$ZMPTUI" --batch --load "$UNL" --measured "$T/yz.csv" >"$T/yz.tsv"
est "$T/yz.tsv" >"$T/yz.est"
check "a logged y_zmp: the estimate from its states and accelerations" \
	same "$T/logged-accel.est" "$T/yz.est" 1e-5

# ---- outputs ------------------------------------------------------------------
run "$ZMPTUI" --batch --load "$UNL" --measured "$T/ref.csv" --format json
check "JSON: exit 0" test "$rc" -eq 0
check "JSON: a measured block with source and file" \
	grep -q "\"measured\": {\"source\": \"measured\", \"file\": \"$T/ref.csv\"" "$T/out"
check "JSON: the log's description" grep -q '"log": {"samples": 12001, "sample_interval_s": 0.01' "$T/out"
check "JSON: the derivative named" grep -q '"roll_accel": "differentiated"' "$T/out"
check "JSON: coherence and its flag per point" \
	grep -q '"coherence": [0-9.e-]*, "low_coherence": false}' "$T/out"
if command -v python3 >/dev/null 2>&1; then
	python3 - "$T/out" >"$T/py" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
m = r["measured"]
b = r["baseline"]
print("ok" if m["source"] == "measured" and len(m["points"]) == len(b["points"]) else "FAIL shape")
print("ok" if [p["freq_hz"] for p in m["points"]] == [p["freq_hz"] for p in b["points"]]
      else "FAIL the baseline's grid")
print("ok" if all(0 <= p["coherence"] <= 1 and p["low_coherence"] == (p["coherence"] < 0.8)
                  for p in m["points"]) else "FAIL coherence flags")
EOF
	tally "JSON parses; the baseline's grid; flags at coherence 0.8" "$T/py"
fi
run "$ZMPTUI" --batch --load "$UNL" --measured "$T/ref.csv" --format csv
check "CSV: the measured_ columns last" \
	sh -c "head -1 '$T/out' | grep -q ',measured_gain_db,measured_phase_deg,measured_coherence,measured_low_coherence\$'"
run "$ZMPTUI" --batch --load "$UNL"
check "without --measured: no measured_ columns" sh -c "! grep -q measured_ '$T/out'"
# a log with no power at a grid frequency: null, empty cells, flagged low
# (the steer a sine at 0.5 Hz: 2 cycles a 4 s segment, none at 1 Hz)
awk -F', ' 'NR == 1 { print; next }
	{ $2 = sprintf("%.9f", sin(2 * 3.14159265358979 * 0.5 * $1)); print }' OFS=', ' \
	"$T/ref.csv" >"$T/sine.csv"
run "$ZMPTUI" --batch --load "$UNL" --set f_min=0.5 --set points=2 --set f_max=1.0 \
	--measured "$T/sine.csv" --format json
check "a steer at 0.5 Hz only: an estimate there" grep -q '{"freq_hz": 0.5, "gain_db": [0-9-]' "$T/out"
check "... and none at 1 Hz: null, coherence 0, flagged" grep -q \
	'{"freq_hz": 1, "gain_db": null, "phase_deg": null, "coherence": 0, "low_coherence": true}' "$T/out"
run "$ZMPTUI" --batch --load "$UNL" --set f_min=0.5 --set points=2 --set f_max=1.0 \
	--measured "$T/sine.csv"
check "... empty cells in TSV" sh -c "tail -1 '$T/out' | grep -q '	1\$'"

# an export carries it: results.json's block, results.csv's columns
run "$ZMPTUI" --batch --load "$UNL" --measured "$T/ref.csv" --export "$T/exp"
check "--export with --measured: exit 0" test "$rc" -eq 0
check "... results.json has the measured block" grep -q '"measured": {"source": "measured"' "$T/exp/results.json"
check "... results.csv the measured_ columns" grep -q 'measured_coherence' "$T/exp/results.csv"
check "... measured.dat: the baseline's 30 frequencies" \
	test "$(grep -vc '^#' "$T/exp/measured.dat")" -eq 30
check "... its points the JSON's (the first gain)" sh -c "
	a=\$(awk '!/^#/ { print \$2; exit }' '$T/exp/measured.dat')
	grep -q \"{\\\"freq_hz\\\": 0.1, \\\"gain_db\\\": \$a,\" '$T/exp/results.json'"
check "... the gain and phase plots draw both series" sh -c \
	"grep -q \"measured.dat' using 1:(\\\$5 == 0 ? \\\$2\" '$T/exp/gain.gp' &&
	 grep -q \"measured.dat' using 1:(\\\$5 != 0 ? \\\$3\" '$T/exp/phase.gp'"
run "$ZMPTUI" --batch --load "$UNL" --export "$T/exp0"
check "an export without a log: no measured.dat, no measured series" \
	sh -c "[ ! -e '$T/exp0/measured.dat' ] && ! grep -q measured '$T/exp0/gain.gp'"
run "$ZMPTUI" --batch --load "$UNL" --measured "$top_srcdir/tests/data/bad/log/nan.csv" --export "$T/exp2"
check "--export with a bad log: exit 2, no folder" test "$rc" -eq 2 -a ! -e "$T/exp2/results.json"

# ---- bad logs: exit 2, the message, nothing on stdout -------------------------
for f in "$top_srcdir"/tests/data/bad/log/*.csv; do
	want="$f:$(cat "${f%.csv}.expect")"
	run "$ZMPTUI" --batch --load "$UNL" --measured "$f"
	if [ "$rc" -eq 2 ] && [ ! -s "$T/out" ] && grep -qxF "zmptui: $want" "$T/err"; then
		pass
	else
		fail "${f##*/}: exit 2, no output, '$want'" "exit $rc" "$(cat "$T/err")"
	fi
done
run "$ZMPTUI" --batch --load "$UNL" --measured "$T/absent.csv"
check "a log that is not there: exit 2" test "$rc" -eq 2 -a ! -s "$T/out"
check "... and named" grep -q "absent.csv: No such file or directory" "$T/err"
run "$ZMPTUI" --batch --load "$UNL" --check --measured "$T/ref.csv"
check "--measured with --check: usage error" test "$rc" -eq 2
check "... said" grep -q -e "--measured does not go with --check" "$T/err"
run "$ZMPTUI" --batch --load "$UNL" --trace 1 --measured "$T/ref.csv"
check "--measured with --trace: usage error" test "$rc" -eq 2

# ---- memory: the log streams ---------------------------------------------------
# 20 times the lines must not cost 20 times the memory: the large log's
# maximum resident set within 2 MiB of the small one's
if [ -x /usr/bin/time ]; then
	"$MKLOG" "$UNL" "$T/small.csv" --lines 20000
	"$MKLOG" "$UNL" "$T/large.csv" --lines 400000
	rss() { /usr/bin/time -f %M "$ZMPTUI" --batch --load "$UNL" --measured "$1" \
		2>&1 >/dev/null | tail -n 1; }
	small=$(rss "$T/small.csv")
	large=$(rss "$T/large.csv")
	size=$(wc -c <"$T/large.csv")
	check "a $size-byte log costs no more memory than one of 1/20 its size ($small KiB, $large KiB)" \
		test "$large" -lt $((small + 2048))
	# (AddressSanitizer's shadow memory and quarantine are not the reader's)
	if [ "${ZMP_SANITIZED:-no}" != yes ]; then
		check "... which is less than the log" test $((large * 1024)) -lt "$size"
	fi
fi

finish
