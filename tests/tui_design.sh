#!/bin/sh
# tui_design.sh - the designer's ':sensitivity' and ':optimise' in tmux
# (doc/designer.md §3.3): the tornado of the baseline, ranked as the batch
# ranks it (the order checked against --sensitivity's rows), the selected
# row's numbers, b/v switching the vehicle; an optimisation opening the
# optimum as the variant (its value in the variant's editor, checked
# against --optimise); bad words refused with the batch's messages; a long
# analysis shows progress and the next edit cancels it.  Needs tmux (else
# skipped, exit 77) and python3 (the batch's JSON).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

if ! have python3; then
	echo "$me: SKIP: python3 is needed to read the batch's JSON"
	exit 77
fi
json() {
	python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"
}
view() {   # right of the editor's separator (the bars have their own)
	sed 's/^[^│]*│//' "$T/screen"
}

"$ZMPTUI" --batch --load "$A" --sensitivity --format json >"$T/sens.json"
first3=$(json "$T/sens.json" "' '.join(r['key'] for r in d['sensitivity']['rows'][:3])")

EXTRA_ENV="ZMPTUI_GNUPLOT=" start st 140x40 C.UTF-8 --load "$A"
sweep_done st
text st ":sensitivity"
key st Enter
wait_for st "sensitivity of the baseline (analytic" "the tornado's title"
wait_bottom st "sensitivity of the baseline (analytic): 22 keys" "the summary message"
grab st
got=$(view | sed -n '4,6p' | awk '{ printf "%s%s", sep, $1; sep = " " }')
check "the tornado's first rows are the batch's ranking ($first3)" [ "$got" = "$first3" ]
key st j
wait_re st "$(echo "$first3" | cut -d' ' -f2) = .*\(central\): peak_gain_refined_db" \
	"j selects the second row, its numbers below"
# b/v: no variant yet
key st v
wait_bottom st "no variant loaded" "v without a variant"
# :export carries the tornado (scripts and data; rendering switched off)
text st ":export $W/ex"
key st Enter
wait_bottom st "exported to" ":export after :sensitivity"
check ":export writes the tornado" [ -s "$W/ex/tornado.gp" -a -s "$W/ex/tornado.dat" ]
check "... with the batch's first key first" \
	[ "$(grep -v '^#' "$W/ex/tornado.dat" | head -n 1 | cut -f1)" = "${first3%% *}" ]
key st Escape
text st ":sensitivity"
key st Enter
wait_bottom st "sensitivity of the baseline (analytic): 22 keys" "the tornado again"

# a log of the truck with another roll stiffness: the fit finds it
MKLOG=$top_builddir/tests/mklog
if [ -x "$MKLOG" ]; then
	printf 'include = %s\n[vehicle]\nroll_stiffness = 81000 N*m/rad\n' "$A" >"$W/truth.cfg"
	"$MKLOG" "$W/truth.cfg" "$W/log.csv" --duration 120 --noise 1 --seed 3 --input random
	text st ":fit roll_stiffness --measured $W/log.csv"
	key st Enter
	wait_bottom st "the fitted model is the variant" ":fit opens the fitted model as the variant"
	wait_re st "roll_stiffness: 70450 -> 8[01][0-9]{3}" "the view shows the estimate near 81000"
	key st Escape
	key st u   # the fit undone: no variant again
	wait_for st "(no variant)" "u undoes the fit's variant"
	# stopped by its iteration limit: said so, its estimate shown, nothing opened
	text st ":fit roll_stiffness,roll_damping --measured $W/log.csv --max-iterations 1"
	key st Enter
	wait_bottom st "fit: did not converge in 1 iteration (the last estimate shown; nothing opened)" \
		":fit --max-iterations 1 stops unconverged"
	wait_re st "roll_damping: 6440 -> [0-9]" "the view shows the last estimate"
	wait_for st "(no variant)" "an unconverged fit opens no variant"
	key st Escape
	text st ":fit roll_stiffness --measured $W/log.csv --max-iterations x"
	key st Enter
	wait_bottom st ":fit: --max-iterations: expected a whole number from 1 to 100000, got 'x'" \
		":fit with a bad --max-iterations"
fi

# ---- an optimisation opens the optimum as the variant -------------------------
OPT="min:peak_gain_db --free roll_stiffness=40000..150000 --constraint 'roll_freq_hz <= 1.3'"
# shellcheck disable=SC2086
eval "\"\$ZMPTUI\" --batch --load \"\$A\" --optimise $OPT --format json" >"$T/opt.json"
want=$(json "$T/opt.json" "'%.6g' % d['optimisation']['optimum']['roll_stiffness']")
text st ":optimise $OPT"
key st Enter
wait_bottom st "the optimum is the variant" "the optimum opens as the variant"
wait_for st "roll_stiffness: 70450 -> $want" "the view shows the batch's optimum ($want)"
wait_for st "roll_freq_hz<=1.3: 1.3 (active)" "the active constraint"
wait_for st "Variant" "a variant is loaded"
key st Escape
# bad words: the batch's messages
text st ":optimise min:peak_gain --free roll_stiffness=1..2"
key st Enter
wait_bottom st "unknown metric" ":optimise with an unknown metric"
text st ":optimise min:peak_gain_db --free roll_stiffness=9e4..5e4"
key st Enter
wait_bottom st "LO must be below HI" ":optimise with LO >= HI"
text st ":optimise min:peak_gain_db"
key st Enter
wait_bottom st "needs at least one --free" ":optimise without --free"
text st ":sensitivity --fast"
key st Enter
wait_bottom st "is not --simulated" ":sensitivity with a bad word"
text st ":fit roll_stiffness"
key st Enter
wait_bottom st "usage: :fit KEY[,KEY...] --measured LOG.csv [--max-iterations N]" ":fit without its log"
text st ":fit roll_stiffness --measured $W/none.csv"
key st Enter
wait_bottom st "none.csv" ":fit with a log that is not there: the log's message"

# ---- a long analysis: progress, and an edit cancels it ------------------------
text st ":drop"
key st Enter
text st ":load $W/gmc2500-loaded.cfg"
key st Enter
text st ":set model yawroll-mf"
key st Enter
sweep_done st "the saturating model's sweep completes"
text st ":sensitivity --simulated"
key st Enter
wait_re st 'sensitivity of the baseline: [0-9]+/[0-9]+ evaluations' "progress in the view"
text st ":set cg_height 0.75 m"
key st Enter
wait_bottom st "design analysis cancelled" "an edit cancels the running analysis"
text st ":q!"
key st Enter
wait_dead st "the designer quits"
[ "$dead_status" = 0 ] && pass || fail "exit status 0, not $dead_status"
finish
