#!/bin/sh
# option_modes.sh - what goes with what on the command line (zmptui.1,
# OPTIONS; doc/architecture.md §2.3).  A command line is in one mode: the
# designer, the batch sweep (--batch), --check, --trace, --manoeuvre or
# --tip-up, --sensitivity, --optimise, --fit, --list-keys, --study,
# --collect.  Every pair of modes is refused (exit 2, nothing on stdout,
# both options named), and every option given in a mode it means nothing in
# is refused naming itself and the mode's option.  The table of which option
# goes with which mode is written out here from the manual, not read from
# src/main.c, so the program's table is checked against it.
. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
S=$EXAMPLES/gmc2500.study
printf 'time [s], steer [deg], a_y [m/s^2], roll [deg]\n0, 0, 0, 0\n' >"$T/log.csv"
mkdir "$T/coll"

# mode NAME: the options that put a command line in mode NAME, and the
# option a refusal names for it
mode_args() {
	case $1 in
	sweep) echo "--batch --load $U" ;;
	check) echo "--check --load $U" ;;
	trace) echo "--batch --load $U --trace 1" ;;
	manoeuvre) echo "--batch --load $U --manoeuvre sis" ;;
	tipup) echo "--batch --load $U --tip-up" ;;
	sens) echo "--batch --load $U --sensitivity" ;;
	opt) echo "--batch --load $U --optimise min:peak_gain_db --free roll_stiffness=5e4..9e4" ;;
	fit) echo "--batch --load $U --fit roll_stiffness --measured $T/log.csv" ;;
	listkeys) echo "--list-keys --load $U" ;;
	study) echo "--study $S --list" ;;
	collect) echo "--collect $T/coll" ;;
	designer) echo "--load $U" ;;
	esac
}
mode_opt() {
	case $1 in
	sweep) echo --batch ;;
	check) echo --check ;;
	trace) echo --trace ;;
	manoeuvre) echo --manoeuvre ;;
	tipup) echo --tip-up ;;
	sens) echo --sensitivity ;;
	opt) echo --optimise ;;
	fit) echo --fit ;;
	listkeys) echo --list-keys ;;
	study) echo --study ;;
	collect) echo --collect ;;
	esac
}
# the option that chooses each mode, with its argument, to add to another
selector() {
	case $1 in
	check) echo --check ;;
	trace) echo "--trace 1" ;;
	manoeuvre) echo "--manoeuvre sis" ;;
	tipup) echo --tip-up ;;
	sens) echo --sensitivity ;;
	opt) echo "--optimise min:ssf" ;;
	fit) echo "--fit mass" ;;
	listkeys) echo --list-keys ;;
	study) echo "--study $S" ;;
	collect) echo "--collect $T/coll" ;;
	esac
}

MODES="check trace manoeuvre tipup sens opt fit listkeys study collect"

# ---- every pair of modes ---------------------------------------------------
for a in $MODES sweep; do
	for b in $MODES; do
		[ "$a" = "$b" ] && continue
		# --manoeuvre and --tip-up are one mode: both run; --batch is a
		# part of the batch modes, not one of its own beside them
		case "$a $b" in "manoeuvre tipup" | "tipup manoeuvre") continue ;; esac
		case "$a $b" in "sweep check" | "sweep trace" | "sweep manoeuvre" | "sweep tipup" \
			| "sweep sens" | "sweep opt" | "sweep fit") continue ;; esac
		# shellcheck disable=SC2046 # word splitting wanted: no path has spaces
		expect_exit 2 "$ZMPTUI" $(mode_args "$a") $(selector "$b")
		expect_quiet_failure "$a with $b"
		ob=$(mode_opt "$b")
		oa=$(mode_opt "$a")
		if grep -q -e "$ob" "$T/err" && grep -q -e "$oa" "$T/err"; then pass; else
			fail "$a with $b: the message names $oa and $ob" "$(cat "$T/err")"
		fi
	done
done

# ---- every option in every mode it does not go with -------------------------
# "OPTION (with its argument) : the modes it goes with", from zmptui.1
cat >"$T/matrix" <<EOF
--variant $U:designer sweep check trace manoeuvre tipup
--set mass=2600kg:sweep check trace manoeuvre tipup sens opt fit
--format json:sweep check trace manoeuvre tipup sens opt fit collect
--output $T/o:sweep check trace manoeuvre tipup sens opt fit study collect
--jobs 2:designer sweep check trace manoeuvre tipup sens opt fit study collect
--export $T/e:sweep trace manoeuvre tipup sens opt fit collect
--force:sweep trace manoeuvre tipup sens opt fit study collect
--amplitudes 1,2:sweep
--critical:sweep
--measured $T/log.csv:sweep fit
--ascii:designer
--list:study
--case 0:study
--cases 0-1:study
--metric ssf:collect
--over mass,speed:collect
--simulated:sens
--free roll_stiffness=1..2:opt
--constraint ssf>=1:opt
--band 1..2:opt
--write-variant $T/v.cfg:opt fit
--max-iterations 3:fit
EOF
while IFS=: read -r opt modes; do
	name=${opt%% *}
	for m in $MODES sweep designer; do
		case " $modes " in *" $m "*) continue ;; esac
		# shellcheck disable=SC2046,SC2086
		expect_exit 2 "$ZMPTUI" $(mode_args "$m") $opt
		expect_quiet_failure "$name in mode $m"
		if [ "$m" = designer ]; then
			grep_err "$name goes with --batch" "$name without --batch"
		else
			o=$(mode_opt "$m")
			if grep -q -e "$name" "$T/err" && grep -q -e "$o" "$T/err"; then pass; else
				fail "$name in mode $m: the message names $name and $o" "$(cat "$T/err")"
			fi
		fi
	done
done <"$T/matrix"

# the modes that need --batch say so
for m in trace manoeuvre tipup sens opt fit; do
	# shellcheck disable=SC2046
	expect_exit 2 "$ZMPTUI" --load "$U" $(selector "$m")
	grep_err "$(mode_opt "$m") goes with --batch" "$m without --batch"
done

# what is allowed is not refused for its mode (a quick one of each: the
# parse gets past the table; these fail later, or succeed)
expect_exit 0 "$ZMPTUI" --check --load "$U" --variant "$U" --format json --set mass=2600kg
expect_exit 0 "$ZMPTUI" --study "$S" --list
expect_exit 0 "$ZMPTUI" --list-keys --load "$U"
run "$ZMPTUI" --batch --load "$U" --manoeuvre sis --tip-up --output /dev/full
check "--manoeuvre with --tip-up: not refused as a combination" \
	sh -c "! grep -q 'go with' '$T/err'"

finish
