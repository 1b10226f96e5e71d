#!/bin/sh
# valgrind.sh - a batch sweep (the loaded example with a variant, JSON) under
# valgrind: any memory error or a definite/indirect leak fails the test.
# Skipped (77) without valgrind, or in a sanitizer build (ASan and valgrind
# do not mix).  A short grid keeps it to a few seconds under valgrind.

. "${top_srcdir:-.}/tests/lib.sh"

if ! have valgrind; then
	echo "valgrind.sh: SKIP: valgrind is not installed" >&2
	exit 77
fi
if [ "${ZMP_SANITIZED:-no}" = yes ]; then
	echo "valgrind.sh: SKIP: sanitizer build" >&2
	exit 77
fi

vg() {
	_log=$1
	shift
	valgrind -q --error-exitcode=99 --leak-check=full \
		--errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect \
		--track-origins=yes --log-file="$_log" "$@"
}

# the designer's batch twin: baseline + variant, every output path
vg "$T/vg1.log" "$ZMPTUI" --batch --load "$EXAMPLES/gmc2500-unladen.cfg" \
	--variant "$EXAMPLES/gmc2500-loaded.cfg" --set points=8 --set tolerance=1e-6 \
	--format json -j 2 >"$T/out" 2>"$T/err"
rc=$?
check "valgrind sweep exits 0 (is $rc; 99 = valgrind errors)" [ "$rc" -eq 0 ]
if [ -s "$T/vg1.log" ]; then
	fail "valgrind reported on the sweep" "$(head -n 30 "$T/vg1.log")"
else
	pass
fi
check "valgrind sweep printed JSON" grep -q '"delta"' "$T/out"

# the error paths free what they took: a bad config and a failing point
vg "$T/vg2.log" "$ZMPTUI" --batch --check --load "$top_srcdir/tests/data/bad/include-error-inside.cfg" \
	>"$T/out" 2>"$T/err"
rc=$?
check "valgrind bad config exits 2 (is $rc)" [ "$rc" -eq 2 ]
if [ -s "$T/vg2.log" ]; then
	fail "valgrind reported on a bad config" "$(head -n 30 "$T/vg2.log")"
else
	pass
fi
vg "$T/vg3.log" "$ZMPTUI" --batch --load "$EXAMPLES/gmc2500-unladen.cfg" \
	--set steer_amplitude=89 --set points=4 --set tolerance=1e-5 -j 2 >"$T/out" 2>"$T/err"
rc=$?
check "valgrind failing sweep exits 1 (is $rc)" [ "$rc" -eq 1 ]
if [ -s "$T/vg3.log" ]; then
	fail "valgrind reported on a failing sweep" "$(head -n 30 "$T/vg3.log")"
else
	pass
fi
vg "$T/vg4.log" "$ZMPTUI" --batch --load "$EXAMPLES/gmc2500-unladen.cfg" \
	--set points=3 --set tolerance=1e-5 --output "$T/res.csv" --format csv >"$T/out" 2>"$T/err"
rc=$?
check "valgrind --output exits 0 (is $rc)" [ "$rc" -eq 0 ]
if [ -s "$T/vg4.log" ]; then
	fail "valgrind reported on --output" "$(head -n 30 "$T/vg4.log")"
else
	pass
fi
# a measured log: a good one (eq. 3, the derivative, Welch) and a bad one
{
	echo 'time [s], steer [deg], roll [deg], roll_rate [deg/s], yaw_rate [deg/s], ay [m/s^2]'
	awk 'BEGIN { for (i = 0; i <= 2100; i++) { t = i * 0.02; s = sin(6.1 * t) + sin(1.3 * t)
		printf "%.2f, %.6f, %.6f, %.6f, %.6f, %.6f\n", t, s, 0.4 * s, 2 * s, 3 * s, 0.5 * s } }'
} >"$T/log.csv"
vg "$T/vg5.log" "$ZMPTUI" --batch --load "$EXAMPLES/gmc2500-unladen.cfg" \
	--set points=4 --measured "$T/log.csv" --format json >"$T/out" 2>"$T/err"
rc=$?
check "valgrind --measured exits 0 (is $rc)" [ "$rc" -eq 0 ]
check "... and printed the measured block" grep -q '"measured"' "$T/out"
vg "$T/vg6.log" "$ZMPTUI" --batch --load "$EXAMPLES/gmc2500-unladen.cfg" \
	--measured "$top_srcdir/tests/data/bad/log/short-line.csv" >"$T/out" 2>"$T/err"
rc=$?
check "valgrind bad log exits 2 (is $rc)" [ "$rc" -eq 2 ]
if [ -s "$T/vg5.log" ] || [ -s "$T/vg6.log" ]; then
	fail "valgrind reported on a measured log" "$(head -n 30 "$T/vg5.log" "$T/vg6.log")"
else
	pass
fi

finish
