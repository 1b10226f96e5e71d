#!/bin/sh
# profile_bounds.sh - a steer profile whose values overflow or run past the
# steer limit is refused before anything runs (doc/physics.md §16.1): exit
# 2, FILE:LINE of the sample, nothing on stdout, and never a NaN in the
# message; both models.  A profile just inside the limit still runs.

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

mkdir "$T/pr"
for cfg in gmc2500-loaded.cfg gmc2500-loaded-mf.cfg; do
	printf 'include = %s\n[manoeuvre profile]\nfile = p.csv\n' "$EXAMPLES/$cfg" >"$T/pr/p.cfg"
	# refused CSV, the message it must carry, what the case is
	refused() {
		printf "$1" >"$T/pr/p.csv"
		expect_exit 2 "$ZMPTUI" --batch --load "$T/pr/p.cfg" --manoeuvre profile
		expect_quiet_failure "$cfg: $3"
		grep_err "$2" "$cfg: $3"
		if grep -q -i 'nan\|inf\b' "$T/err"; then
			fail "$cfg: $3: a NaN or inf in the message" "$(cat "$T/err")"
		else
			pass
		fi
	}
	refused 'time [s], steer [deg]\n0, 0\n1.1, 1e308\n' \
		"p.csv:3: steer 1e+308 deg is past steer_limit 30 deg" "1e308 deg"
	refused 'time [s], steer [deg]\n0, 0\n1, 1\n2, -1e308\n3, 0\n' \
		"p.csv:4: steer -1e+308 deg is past steer_limit 30 deg" "-1e308 deg on line 4"
	refused 'time [s], steer [rad]\n0, 1e308\n1.1, 0\n' \
		"p.csv:2: steer 1e+308 rad is past steer_limit 30 deg" "1e308 rad"
	refused 'time [s], steer [deg]\n0, 0\n1, 30.001\n' \
		"p.csv:3: steer 30.001 deg is past steer_limit 30 deg" "just past the limit"
	refused 'time [s], handwheel [deg]\n0, 0\n1, 600\n2, 0\n' \
		"p.csv:3: handwheel 600 deg is 35.2941 deg of road-wheel steer (steering_ratio 17), past steer_limit 30 deg" \
		"a handwheel past the limit"
	refused 'time [s], handwheel [rad]\n0, 0\n1, 1e308\n' \
		"p.csv:3: handwheel 1e+308 rad is 5.88235e+306 rad of road-wheel steer (steering_ratio 17)" \
		"a handwheel whose road-wheel degrees overflow"
	# a lower limit of the config's own
	printf 'include = %s\n[test]\nsteer_limit = 5\n[manoeuvre profile]\nfile = p.csv\n' \
		"$EXAMPLES/$cfg" >"$T/pr/p.cfg"
	refused 'time [s], steer [deg]\n0, 0\n1, 6\n' \
		"p.csv:3: steer 6 deg is past steer_limit 5 deg" "[test] steer_limit 5"
	# just inside: it runs
	printf 'time [s], steer [deg]\n0, 0\n0.5, 4.99\n1, 0\n' >"$T/pr/p.csv"
	expect_exit 0 "$ZMPTUI" --batch --load "$T/pr/p.cfg" --manoeuvre profile
done
finish
