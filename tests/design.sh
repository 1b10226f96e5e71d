#!/bin/sh
# design.sh - the design analyses through the real binary (doc/output.md §8,
# doc/physics.md §17): a sensitivity effect against a central difference
# worked here from two --set runs; the optimiser against a brute-force scan
# of the same one-key problem made here with --set; the variant file loaded
# back; every bad-input path (exit status, message, nothing on stdout,
# nothing written).
#
# Needs: POSIX sh, awk, python3 (JSON; without it the test is skipped).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
if ! have python3; then
	echo "$me: SKIP: python3 is needed to read the JSON"
	exit 77
fi

# json FILE EXPR: print EXPR of the JSON document d in FILE.
json() {
	python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"
}

# metric NAME KEY=VALUE: the baseline's metric NAME after --set KEY=VALUE
# (a metrics key, read with sed: python per run would be most of the test)
metric() {
	"$ZMPTUI" --batch -j1 --load "$U" --set "$2" --format json >"$T/m.json" 2>"$T/m.err" ||
		{ echo nan; return 0; }
	sed -n "s/.*\"$1\": \([^,}]*\).*/\1/p" "$T/m.json" | head -n 1
}

# near A B REL: |A - B| <= REL |B|
near() {
	awk -v a="$1" -v b="$2" -v r="$3" 'BEGIN { d = a - b; if (d < 0) d = -d;
		m = b < 0 ? -b : b; exit !(d <= r * m) }'
}

# ---- sensitivity: the effect is (m(+1 %) - m(-1 %)) / 2 -------------------
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --sensitivity --simulated --format json
cp "$T/out" "$T/sim.json"
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --sensitivity --format json
cp "$T/out" "$T/ana.json"
check "the analytic block says so" \
	[ "$(json "$T/ana.json" "d['sensitivity']['method'], d['sensitivity']['step_percent']")" = "analytic 1" ]
check "the simulated block says so" \
	[ "$(json "$T/sim.json" "d['sensitivity']['method']")" = simulated ]
check "the baseline block is there" \
	[ "$(json "$T/ana.json" "len(d['baseline']['points'])")" = 30 ]

hand() {   # hand KEY VALUE METRIC: central difference from two --set runs
	_p=$(metric "$3" "$1=$(awk -v v="$2" 'BEGIN { printf "%.17g", v * 1.01 }')")
	_n=$(metric "$3" "$1=$(awk -v v="$2" 'BEGIN { printf "%.17g", v * 0.99 }')")
	awk -v p="$_p" -v n="$_n" 'BEGIN { printf "%.12g\n", (p - n) / 2 }'
}
effect() {   # effect FILE KEY METRIC
	json "$1" "[r['effects']['$3'] for r in d['sensitivity']['rows'] if r['key'] == '$2'][0]"
}
for km in "roll_stiffness 70450 peak_gain_refined_db" "cornering_stiffness_rear 150000 peak_gain_refined_db" \
          "cg_height 0.747 critical_steer_deg" "roll_stiffness 70450 roll_freq_hz"; do
	# shellcheck disable=SC2086
	set -- $km
	h=$(hand "$1" "$2" "$3")
	e=$(effect "$T/sim.json" "$1" "$3")
	check "simulated effect of $1 on $3 ($e) = hand difference ($h) within 5 %" near "$e" "$h" 0.05
done
# the linear critical steer and the roll mode are the same in both
h=$(hand roll_stiffness 70450 roll_freq_hz)
e=$(effect "$T/ana.json" roll_stiffness roll_freq_hz)
check "analytic effect on roll_freq_hz ($e) = hand ($h)" near "$e" "$h" 0.05
h=$(hand track_width 1.7 critical_steer_deg)
e=$(effect "$T/ana.json" track_width critical_steer_deg)
check "analytic effect of track_width on critical_steer_deg ($e) = hand ($h)" near "$e" "$h" 0.05
check "product_inertia_xz = 0 is skipped with the reason" \
	[ "$(json "$T/ana.json" "[s['reason'] for s in d['sensitivity']['skipped'] if s['key'] == 'product_inertia_xz'][0]")" = "value 0: a 1 % change is no change" ]
check "ranked: the first row is not a zero row" \
	[ "$(json "$T/ana.json" "max(abs(v) for v in d['sensitivity']['rows'][0]['effects'].values()) > 0")" = True ]
# the table: a header and one row per key
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --sensitivity --format csv
check "CSV header" [ "$(head -n 1 "$T/out")" = \
	"key,value,unit,difference,peak_gain_refined_db,notch_freq_refined_hz,roll_freq_hz,critical_steer_deg,ssf,cop_peak_gain_db" ]
check "CSV rows = JSON rows" [ "$(($(wc -l <"$T/out") - 1))" = \
	"$(json "$T/ana.json" "len(d['sensitivity']['rows'])")" ]

# ---- optimisation against a brute-force scan ------------------------------
# min peak_gain_db over roll_stiffness 40000..150000 with roll_freq_hz <= 1.3
# (the roll frequency rises with the stiffness, the gain falls: the optimum
# is where the constraint binds)
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --optimise min:peak_gain_db \
	--free roll_stiffness=40000..150000 --constraint 'roll_freq_hz <= 1.3' \
	--format json --write-variant "$T/opt.cfg"
cp "$T/out" "$T/opt.json"
opt=$(json "$T/opt.json" "d['optimisation']['objective_value']")
best=1e9
k=40000
while [ "$k" -le 150000 ]; do
	g=$(metric peak_gain_db roll_stiffness=$k)
	f=$(sed -n 's/.*"roll_freq_hz": \([^,}]*\).*/\1/p' "$T/m.json" | head -n 1)
	best=$(awk -v a="$best" -v g="$g" -v f="$f" 'BEGIN { print (f <= 1.3 && g < a) ? g : a }')
	k=$((k + 2500))
done
check "optimum $opt at least as low as the scan's $best (within 0.01 dB)" \
	awk -v o="$opt" -v b="$best" 'BEGIN { exit !(o <= b + 0.01) }'
check "the constraint is active and met" \
	[ "$(json "$T/opt.json" "d['optimisation']['constraints'][0]['active'] and d['optimisation']['constraints'][0]['value'] <= 1.3 + 1e-9 and d['optimisation']['constraints'][0]['expr']")" = "roll_freq_hz<=1.3" ]
check "converged, counted, named the variant" \
	[ "$(json "$T/opt.json" "*[d['optimisation'][k] for k in ('converged', 'variant_file', 'band_hz')], d['optimisation']['evaluations'] > 5, d['optimisation']['start']['roll_stiffness']")" = "True $T/opt.cfg None True 70450" ]
# the variant: includes the baseline, sets the changed key only, says how
# written as the baseline's real path (no ".." of a VPATH build's)
Ureal=$(cd "$(dirname "$U")" && pwd -P)/$(basename "$U")
check "variant includes the baseline" grep -q "^include = \"$Ureal\"" "$T/opt.cfg"
check "variant says how it was made" grep -q '^# .*--optimise min:peak_gain_db' "$T/opt.cfg"
check "variant sets roll_stiffness and the name only" \
	[ "$(grep -c '^[a-z_]* = ' "$T/opt.cfg")" = 3 ]
"$ZMPTUI" --batch -j1 --load "$T/opt.cfg" --format json >"$T/v.json"
check "the variant reproduces the optimum" near \
	"$(json "$T/v.json" "d['baseline']['metrics']['peak_gain_db']")" "$opt" 1e-9

# unconstrained and monotone: the optimum is on the bound
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --optimise max:critical_steer_deg \
	--free roll_stiffness=40000..150000 --format json
check "a monotone objective ends on its bound" near \
	"$(json "$T/out" "d['optimisation']['optimum']['roll_stiffness']")" 150000 1e-6
# a band limits the gain metric; units on the bounds
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --optimise min:peak_gain_db \
	--free 'cg_height=70cm..0.8 m' --band 1..3Hz --format json
check "band and units" [ "$(json "$T/out" "d['optimisation']['band_hz'], d['optimisation']['optimum']['cg_height'] >= 0.7 - 1e-12")" = "[1, 3] True" ]
# TSV
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --optimise min:peak_gain_db \
	--free roll_stiffness=40000..150000 --constraint 'roll_freq_hz<=1.3'
check "TSV of the optimisation" [ "$(cut -f1 "$T/out" | tr '\n' ' ')" = \
	"item min:peak_gain_db roll_stiffness roll_freq_hz<=1.3 evaluations converged " ]

# ---- exports: the tornado, the history (scripts and data; no rendering) ----
ZMPTUI_GNUPLOT= "$ZMPTUI" --batch -j1 --load "$U" --sensitivity --export "$T/ex1" \
	>"$T/out" 2>"$T/err"
check "--sensitivity --export: exit 0" [ $? = 0 ]
check "tornado.gp and tornado.dat written" [ -s "$T/ex1/tornado.gp" -a -s "$T/ex1/tornado.dat" ]
check "tornado.dat has a row per key" [ "$(grep -vc '^#' "$T/ex1/tornado.dat")" = \
	"$(json "$T/ana.json" "len(d['sensitivity']['rows'])")" ]
check "tornado.dat's first key is the top of the ranking" [ "$(grep -v '^#' "$T/ex1/tornado.dat" | head -n 1 | cut -f1)" = \
	"$(json "$T/ana.json" "d['sensitivity']['rows'][0]['key']")" ]
check "results.json in the export carries the block" \
	[ "$(json "$T/ex1/results.json" "d['sensitivity']['method']")" = analytic ]
ZMPTUI_GNUPLOT= "$ZMPTUI" --batch -j1 --load "$U" --optimise min:peak_gain_db \
	--free roll_stiffness=40000..150000 --constraint 'roll_freq_hz<=1.3' --format json \
	--export "$T/ex2" >"$T/out" 2>"$T/err"
check "history.dat has a row per evaluation" [ "$(grep -vc '^#' "$T/ex2/history.dat")" = \
	"$(json "$T/out" "d['optimisation']['evaluations']")" ]
check "history.gp written" [ -s "$T/ex2/history.gp" ]
# the least objective in the history is the optimum
check "the history's least value is the optimum" near \
	"$(grep -v '^#' "$T/ex2/history.dat" | awk '$2 != "NaN" && (m == "" || $2 < m) { m = $2 } END { print m }')" \
	"$(json "$T/out" "d['optimisation']['objective_value']")" 1e-9
mkdir "$T/full" && : >"$T/full/x"
expect_exit 2 "$ZMPTUI" --batch -j1 --load "$U" --sensitivity --export "$T/full" &&
	expect_quiet_failure "--export into a folder that is not empty"

refused() {   # refused CODE PATTERN ARGS...
	_c=$1 _p=$2
	shift 2
	rm -f "$T/bad.cfg"
	expect_exit "$_c" "$ZMPTUI" "$@" && {
		expect_quiet_failure "$*"
		grep_err "$_p" "$*"
	}
	check "no variant file after: $*" [ ! -e "$T/bad.cfg" ]
}
# ---- the fit: a noisy log of a truck with known keys, recovered -------------
MKLOG=$top_builddir/tests/mklog
if [ -x "$MKLOG" ]; then
	printf 'include = %s\n[vehicle]\nroll_stiffness = 81000 N*m/rad\nroll_damping = 5200 N*m*s/rad\ncornering_stiffness_rear = 168000 N/rad\n' \
		"$U" >"$T/truth.cfg"
	"$MKLOG" "$T/truth.cfg" "$T/log.csv" --duration 120 --noise 1 --seed 3 --input random
	expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --measured "$T/log.csv" --format json \
		--fit roll_stiffness,roll_damping,cornering_stiffness_rear --write-variant "$T/fit.cfg"
	cp "$T/out" "$T/fit.json"
	for kv in roll_stiffness=81000 roll_damping=5200 cornering_stiffness_rear=168000; do
		k=${kv%=*} v=${kv#*=}
		e=$(json "$T/fit.json" "d['fit']['estimates']['$k']['value']")
		s=$(json "$T/fit.json" "d['fit']['estimates']['$k']['stderr']")
		check "fit: $k = $e within 2 % of $v" near "$e" "$v" 0.02
		check "fit: $k's standard error $s covers the truth (2 sigma)" \
			awk -v e="$e" -v s="$s" -v v="$v" 'BEGIN { d = e - v; if (d < 0) d = -d; exit !(s > 0 && d <= 2 * s) }'
	done
	check "fit: converged, started from the baseline" [ "$(json "$T/fit.json" "d['fit']['converged'], d['fit']['start']['roll_damping']")" = "True 6440" ]
	check "fit: the variant sets the three keys" [ "$(grep -c '^[a-z_]* = ' "$T/fit.cfg")" = 5 ]
	expect_exit 0 "$ZMPTUI" --batch --load "$T/fit.cfg" --check
	check "fit: the variant's roll_stiffness is the estimate" near \
		"$(awk '$1 == "roll_stiffness" { print $3 }' "$T/fit.cfg")" \
		"$(json "$T/fit.json" "d['fit']['estimates']['roll_stiffness']['value']")" 1e-12
	ZMPTUI_GNUPLOT= "$ZMPTUI" --batch -j1 --load "$U" --measured "$T/log.csv" \
		--fit roll_stiffness --export "$T/ex3" >/dev/null 2>&1
	check "fit --export: fit.gp, and fit.dat a row per estimated point" \
		[ -s "$T/ex3/fit.gp" -a "$(grep -vc '^#' "$T/ex3/fit.dat")" -ge 20 ]
	expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --measured "$T/log.csv" --fit roll_stiffness
	check "fit TSV: header" [ "$(head -n 1 "$T/out")" = "$(printf 'key\tstart\tvalue\tstderr')" ]
	# shellcheck disable=SC2086
	{
	refused 2 "steering_ratio does not change" --batch --load "$U" --measured "$T/log.csv" --fit roll_stiffness,steering_ratio --write-variant "$T/bad.cfg"
	refused 2 "given twice" --batch --load "$U" --measured "$T/log.csv" --fit mass,mass --write-variant "$T/bad.cfg"
	refused 2 "unknown key" --batch --load "$U" --measured "$T/log.csv" --fit mas --write-variant "$T/bad.cfg"
	refused 2 "is 0 in the config" --batch --load "$U" --measured "$T/log.csv" --fit product_inertia_xz --write-variant "$T/bad.cfg"
	# stopped by its iteration limit: exit 1 with the last estimate, nothing written
	refused 1 "--fit: did not converge in 1 iteration; the last estimate: roll_stiffness=" \
		--batch -j1 --load "$U" --measured "$T/log.csv" --fit roll_stiffness,roll_damping --max-iterations 1 --write-variant "$T/bad.cfg"
	check "the last estimate names both keys with numbers" \
		grep -Eq 'estimate: roll_stiffness=[0-9][0-9.e+]*, roll_damping=[0-9][0-9.e+]*$' "$T/err"
	refused 2 "--max-iterations: expected a whole number from 1 to 100000, got '0'" --batch --load "$U" --measured "$T/log.csv" --fit roll_stiffness --max-iterations 0 --write-variant "$T/bad.cfg"
	refused 2 "got '2x'" --batch --load "$U" --measured "$T/log.csv" --fit roll_stiffness --max-iterations 2x --write-variant "$T/bad.cfg"
	refused 2 "got '-3'" --batch --load "$U" --measured "$T/log.csv" --fit roll_stiffness --max-iterations -3 --write-variant "$T/bad.cfg"
	refused 2 "got '100001'" --batch --load "$U" --measured "$T/log.csv" --fit roll_stiffness --max-iterations 100001 --write-variant "$T/bad.cfg"
	refused 2 "--max-iterations goes with --fit" --batch --load "$U" --max-iterations 3 --optimise min:peak_gain_db --free roll_stiffness=40000..150000 --write-variant "$T/bad.cfg"
	expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --measured "$T/log.csv" --format json --fit roll_stiffness --max-iterations 100
	check "fit --max-iterations 100: converged in fewer" [ "$(json "$T/out" "d['fit']['converged'], d['fit']['iterations'] <= 100")" = "True True" ]
	printf 'time [s], steer [deg]\n0, 1\n' >"$T/short.csv"
	refused 2 "short.csv" --batch --load "$U" --measured "$T/short.csv" --fit roll_stiffness --write-variant "$T/bad.cfg"
	}
else
	echo "$me: note: tests/mklog not built, the fit's CLI checks skipped"
fi

# ---- bad input: exit status, message, nothing on stdout, nothing written ---
O="--batch -j1 --load $U --write-variant $T/bad.cfg --optimise"
# shellcheck disable=SC2086
{
refused 2 "roll_stifness: unknown key (did you mean roll_stiffness?)" $O min:peak_gain_db --free roll_stifness=1..2
refused 2 "unknown metric" $O min:peak_gain --free roll_stiffness=1..2
refused 2 "min:METRIC or max:METRIC" $O peak_gain_db --free roll_stiffness=1..2
refused 2 "LO must be below HI" $O min:peak_gain_db --free roll_stiffness=9e4..5e4
refused 2 "LO must be below HI" $O min:peak_gain_db --free roll_stiffness=5e4..5e4
refused 2 "KEY=LO..HI" $O min:peak_gain_db --free roll_stiffness=5e4
refused 2 "outside the bounds" $O min:peak_gain_db --free roll_stiffness=8e4..9e4
refused 2 "expected METRIC>=X" $O min:peak_gain_db --free roll_stiffness=5e4..9e4 --constraint 'roll_freq_hz=1'
refused 2 "unknown metric 'rol_freq_hz'" $O min:peak_gain_db --free roll_stiffness=5e4..9e4 --constraint 'rol_freq_hz>=1'
refused 2 "--band" $O min:peak_gain_db --free roll_stiffness=5e4..9e4 --band 3..1
refused 2 "not a real-valued key" $O min:peak_gain_db --free name=1..2
refused 2 "needs at least one --free" $O min:peak_gain_db
refused 1 "infeasible" $O min:peak_gain_db --free roll_stiffness=5e4..9e4 --constraint 'roll_freq_hz>=3'
refused 2 "--free goes with --optimise, not with --sensitivity" --batch --load "$U" --sensitivity --free roll_stiffness=1..2
refused 2 "--simulated goes with --sensitivity" $O min:peak_gain_db --free roll_stiffness=5e4..9e4 --simulated
refused 2 "--optimise does not go with --sensitivity" --batch --load "$U" --sensitivity --optimise min:ssf --free track_width=1..2
refused 2 "--sensitivity goes with --batch" --load "$U" --sensitivity
refused 2 "--variant does not go with --sensitivity" --batch --load "$U" --variant "$U" --sensitivity
refused 2 "--write-variant does not go with --sensitivity" --batch --load "$U" --sensitivity --write-variant "$T/bad.cfg"
refused 2 "--fit needs --measured" --batch --load "$U" --fit roll_stiffness
refused 2 "--measured does not go with --sensitivity" --batch --load "$U" --sensitivity --measured "$T/none.csv"
refused 2 "--set" --batch --load "$U" --set roll_stiffness=-1 --sensitivity
}
# a folder that does not exist: nothing printed
expect_exit 2 "$ZMPTUI" --batch -j1 --load "$U" --optimise min:ssf --free track_width=1.6..1.8 \
	--write-variant "$T/no/such/v.cfg" && expect_quiet_failure "variant into a missing folder"
finish
