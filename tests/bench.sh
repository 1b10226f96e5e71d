#!/bin/sh
# bench.sh BINARY - how fast and how accurate zmptui's batch sweep is.
#
#     make bench                 (builds the helpers in tests/bench/, runs this)
#     BENCH_RUNS=51 make bench   (more runs per case; default 41)
#
# 1. Whole processes, side by side in one run: the bare C + GSL rk8pd
#    yardstick (tests/bench/yardstick.c, the example's 30-point sweep written
#    by hand), zmptui on the same sweep by exact propagation and by the
#    integrator, with -j 1 and -j 2, 300 points, and process start-up.  The
#    runner (tests/bench/runner.c) interleaves the commands, so a change in
#    the machine's load hits all alike: read the ratios, the absolute times
#    drift with the host.  Median wall time, mean CPU time.
#    yawroll-mf at 1 deg beside them (doc/benchmarks.md §1: at most 3x the yawroll
#    sweep), and the critical steer of the loaded example, both models.
# 2. In process (tests/bench/sweep_bench.c): sweep_new + sweep_run, -j 1,
#    by both propagations and for yawroll-mf, with the work per point and
#    the time per evaluation of the model.
# 3. Accuracy: simulated vs analytic at 1e-5 rad, exact vs integrator at
#    1e-12, the integrator's self-convergence.
# Figures only: no pass/fail.  The targets quoted beside them are the
# project's (doc/benchmarks.md §1).

BIN=${1:-${ZMPTUI:-./zmptui}}
RUNS=${BENCH_RUNS:-41}
here=$(cd "$(dirname "$0")" && pwd)
top_srcdir=${top_srcdir:-$here/..}
bindir=$(cd "$(dirname "$BIN")" && pwd)
BENCHDIR=${BENCHDIR:-$bindir/tests/bench}
CFG=$top_srcdir/share/zmptui/examples/gmc2500-unladen.cfg
LC_ALL=C
export LC_ALL

for p in "$BIN" "$BENCHDIR/runner" "$BENCHDIR/yardstick" "$BENCHDIR/sweep_bench"; do
	if [ ! -x "$p" ]; then
		echo "bench.sh: $p is not an executable (make bench builds it)" >&2
		exit 2
	fi
done
if ! "$BIN" --batch --load "$CFG" >/dev/null 2>&1; then
	echo "bench.sh: $BIN --batch --load $CFG fails; nothing to time" >&2
	exit 2
fi
W=$(mktemp -d "${TMPDIR:-/tmp}/zmptui-bench.XXXXXX") || exit 2
trap 'rm -rf "$W"' EXIT
trap 'rm -rf "$W"; exit 130' INT
trap 'rm -rf "$W"; exit 143' TERM

B="$BIN --batch --load $CFG"
set -- \
	"$BENCHDIR/yardstick" \
	"$B -j 1" \
	"$B -j 2" \
	"$B --set propagation=integrate -j 1" \
	"$B --set propagation=integrate -j 2" \
	"$B --set points=300 -j 1" \
	"$B --set points=300 -j 2" \
	"$BIN --version" \
	"$BENCHDIR/empty" \
	"$BENCHDIR/empty_gsl" \
	"$B --set excitation=chirp -j 1" \
	"$B --set excitation=chirp --set estimator=stft -j 1" \
	"$B --set model=yawroll-mf -j 1" \
	"$B --set model=yawroll-mf -j 2"
names="yardstick exact30j1 exact30j2 integ30j1 integ30j2 exact300j1 exact300j2 start empty emptygsl chirp chirpstft mf30j1 mf30j2"
if ! "$BENCHDIR/runner" "$RUNS" "$@" >"$W/times"; then
	echo "bench.sh: a timed run failed" >&2
	exit 2
fi
i=1
for n in $names; do
	set -- $(sed -n "${i}p" "$W/times")
	eval "W_$n=\$1 C_$n=\$2 F_$n=\$3"
	i=$((i + 1))
done

ratio() {
	awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else printf "-" }'
}
row() {
	printf '  %-42s %9.2f ms %9.2f ms   %s\n' "$1" "$2" "$3" "$4"
}

echo "zmptui bench: $("$BIN" --version 2>/dev/null | head -n 1), $BIN"
echo "  example: $CFG, $(getconf _NPROCESSORS_ONLN 2>/dev/null || echo '?') online CPUs"
echo "  whole processes, $RUNS interleaved runs each (start-up and output included):"
printf '  %-42s %12s %12s   %s\n' "case" "wall median" "cpu mean" "ratio"
row "yardstick: bare C + GSL rk8pd, 30 points" "$W_yardstick" "$C_yardstick" ""
row "zmptui 30 points, exact, -j 1" "$W_exact30j1" "$C_exact30j1" \
	"$(ratio "$W_exact30j1" "$W_yardstick")x the yardstick (target <= 0.6)"
row "zmptui 30 points, exact, -j 2" "$W_exact30j2" "$C_exact30j2" \
	"$(ratio "$W_exact30j2" "$W_yardstick")x the yardstick"
row "zmptui 30 points, integrate, -j 1" "$W_integ30j1" "$C_integ30j1" \
	"$(ratio "$W_integ30j1" "$W_yardstick")x the yardstick"
row "zmptui 30 points, integrate, -j 2" "$W_integ30j2" "$C_integ30j2" \
	"$(ratio "$W_integ30j2" "$W_yardstick")x the yardstick"
row "zmptui 300 points, exact, -j 1" "$W_exact300j1" "$C_exact300j1" \
	"$(ratio "$W_exact300j1" "$W_exact30j1")x 30 points (target < 3)"
row "zmptui 300 points, exact, -j 2" "$W_exact300j2" "$C_exact300j2" \
	"$(ratio "$W_exact300j2" "$W_exact30j2")x 30 points"
row "process start (zmptui --version)" "$W_start" "$C_start" \
	"$(ratio "$W_start" "$W_exact30j1")x of the 30-point run"
row "zmptui 30 points, yawroll-mf 1 deg, -j 1" "$W_mf30j1" "$C_mf30j1" \
	"$(ratio "$W_mf30j1" "$W_integ30j1")x integrate, $(ratio "$W_mf30j1" "$W_exact30j1")x exact"
row "zmptui 30 points, yawroll-mf 1 deg, -j 2" "$W_mf30j2" "$C_mf30j2" \
	"$(ratio "$W_mf30j2" "$W_integ30j2")x integrate (target <= 3 at the default -j), $(ratio "$W_mf30j2" "$W_exact30j2")x exact; cpu $(ratio "$C_mf30j2" "$C_integ30j2")x, $(ratio "$C_mf30j2" "$C_exact30j2")x"
row "an empty C program" "$W_empty" "$C_empty" "the floor of any run here"
row "the same, linked against GSL" "$W_emptygsl" "$C_emptygsl" \
	"$(ratio "$W_emptygsl" "$W_yardstick")x of the yardstick is start-up"
# A short run's time beyond its computing is mostly first touches of pages
# (doc/benchmarks.md §1): the faults of each, and what one costs on this machine.
printf '  page faults a run (means): yardstick %s, exact -j 1 %s, --version %s, empty %s, empty + GSL %s\n' \
	"$F_yardstick" "$F_exact30j1" "$F_start" "$F_empty" "$F_emptygsl"
if [ -x "$BENCHDIR/pagefault" ] && pf=$("$BENCHDIR/pagefault" 256); then
	printf '  one page fault here: %s us (the first write to a fresh page: tests/bench/pagefault)\n' "$pf"
fi
# doc/physics.md §14.5: one chirp for the band against the stepped sine
row "chirp, ratio (20 s sweep), -j 1" "$W_chirp" "$C_chirp" \
	"$(ratio "$W_chirp" "$W_integ30j1")x integrate (target <= 0.5), $(ratio "$W_chirp" "$W_exact30j1")x exact"
row "chirp, stft (240 s sweep), -j 1" "$W_chirpstft" "$C_chirpstft" \
	"$(ratio "$W_chirpstft" "$W_integ30j1")x integrate, $(ratio "$W_chirpstft" "$W_exact30j1")x exact"

# The critical steer (doc/physics.md §12): the loaded example's 30 points
# to 0.01 deg, with its tyres linear and saturating; fewer runs, they are long.
LOADED=$top_srcdir/share/zmptui/examples/gmc2500-loaded
CRUNS=${BENCH_CRIT_RUNS:-5}
if "$BENCHDIR/runner" "$CRUNS" "$BIN --batch --load $LOADED.cfg --critical -j 2" \
	"$BIN --batch --load $LOADED-mf.cfg --critical -j 2" >"$W/crit"; then
	set -- $(sed -n 1p "$W/crit")
	row "--critical, loaded example, yawroll, -j 2" "$1" "$2" "target <= 2000 ms ($CRUNS runs)"
	set -- $(sed -n 2p "$W/crit")
	row "--critical, loaded example, yawroll-mf, -j 2" "$1" "$2" "target <= 2000 ms ($CRUNS runs)"
else
	echo "  (the critical-steer runs failed)"
fi

echo
"$BENCHDIR/sweep_bench" "$CFG" 101 || echo "  (sweep_bench failed)"
echo
"$BENCHDIR/design_bench" "$CFG" 11 || echo "  (design_bench failed)"
echo
echo "  the peak and notch between grid points (in process, -j 1, medians; doc/physics.md §4.10):"
"$BENCHDIR/refine_bench" "$CFG" 21 || echo "  (refine_bench failed)"
"$BENCHDIR/refine_bench" "$CFG" 5 propagation=integrate || echo "  (refine_bench failed)"
"$BENCHDIR/refine_bench" "$LOADED-mf.cfg" 3 || echo "  (refine_bench failed)"

# A measured log of 180 s at 100 Hz (tests/mklog, random steer with noise):
# in process, and the whole process against the same run without it.
MKLOG=$bindir/tests/mklog
if [ -x "$MKLOG" ] && [ -x "$BENCHDIR/measured_bench" ] &&
	"$MKLOG" "$CFG" "$W/log.csv" --input random --noise 1 --duration 180; then
	echo
	"$BENCHDIR/measured_bench" "$CFG" "$W/log.csv" 41 || echo "  (measured_bench failed)"
	if "$BENCHDIR/runner" "$RUNS" "$B -j 1" "$B -j 1 --measured $W/log.csv" >"$W/mtimes"; then
		set -- $(sed -n 1p "$W/mtimes")
		w0=$1
		set -- $(sed -n 2p "$W/mtimes")
		printf '    whole process, -j 1: %.2f ms without the log, %.2f ms with it (%sx)\n' \
			"$w0" "$1" "$(ratio "$1" "$w0")"
	fi
fi

# Manoeuvres (doc/physics.md §16): whole processes, interleaved as above.
EX=$top_srcdir/share/zmptui/examples
set -- \
	"$BIN --batch --load $EX/gmc2500-loaded-mf.cfg --manoeuvre fishhook --format json" \
	"$BIN --batch --load $CFG --set model=yawroll-mf --variant $EX/gmc2500-loaded-mf.cfg --tip-up" \
	"$BIN --batch --load $CFG --variant $EX/gmc2500-loaded.cfg --tip-up" \
	"$BIN --version"
if "$BENCHDIR/runner" "$RUNS" "$@" >"$W/mtimes"; then
	set -- $(sed -n 1p "$W/mtimes"); M_fish=$1 MC_fish=$2
	set -- $(sed -n 2p "$W/mtimes"); M_tipmf=$1 MC_tipmf=$2
	set -- $(sed -n 3p "$W/mtimes"); M_tiplin=$1 MC_tiplin=$2
	set -- $(sed -n 4p "$W/mtimes"); M_start=$1 MC_start=$2
	echo
	echo "  manoeuvres, whole processes, $RUNS interleaved runs each:"
	row "fishhook, loaded example, yawroll-mf" "$M_fish" "$MC_fish" \
		"$(ratio "$M_fish" 50)x the 50 ms target"
	row "--tip-up, unladen + loaded, yawroll-mf" "$M_tipmf" "$MC_tipmf" \
		"$(ratio "$M_tipmf" 500)x the 500 ms target"
	row "--tip-up, unladen + loaded, yawroll" "$M_tiplin" "$MC_tiplin" ""
	row "process start (zmptui --version)" "$M_start" "$MC_start" \
		"$(ratio "$M_start" "$M_fish")x of the fishhook"
else
	echo "  (a manoeuvre run failed)"
fi

# Accuracy.
acc() {
	"$BIN" --batch --load "$CFG" "$@" 2>"$W/acc.err"
}
echo
echo "  accuracy (30-point default band):"
maxdiff='
	function abs(x) { return x < 0 ? -x : x }
	function wrap(p) { while (p > 180) p -= 360; while (p <= -180) p += 360; return p }'
for prop in exact integrate; do
	if acc --set steer_amplitude=0.00057295779513 --set propagation=$prop >"$W/small.tsv"; then
		awk -F '\t' -v prop=$prop "$maxdiff"'
		NR > 1 { d = abs($2 - $4); if (d > g) g = d; p = abs(wrap($3 - $5)); if (p > ph) ph = p }
		END { printf "    %-9s simulated vs analytic at 1e-5 rad: max %.3g dB, %.3g deg (limit 0.001 dB, 0.01 deg)\n", prop, g, ph }' "$W/small.tsv"
	else
		echo "    $prop at 1e-5 rad: run failed: $(head -c 200 "$W/acc.err")"
	fi
done
for est in ratio stft h1; do
	if acc --set steer_amplitude=0.00057295779513 --set excitation=chirp --set estimator=$est \
		>"$W/small.tsv"; then
		awk -F '\t' -v est=$est "$maxdiff"'
		NR > 1 { d = abs($2 - $4); if (d > g) g = d; p = abs(wrap($3 - $5)); if (p > ph) ph = p }
		END { printf "    chirp, %-5s  vs analytic at 1e-5 rad: max %.3g dB, %.3g deg\n", est, g, ph }' "$W/small.tsv"
	else
		echo "    chirp $est at 1e-5 rad: run failed: $(head -c 200 "$W/acc.err")"
	fi
done
if acc --set tolerance=1e-12 >"$W/e12.tsv" &&
	acc --set tolerance=1e-12 --set propagation=integrate >"$W/i12.tsv"; then
	awk -F '\t' "$maxdiff"'
	FNR == NR { g[FNR] = $2; p[FNR] = $3; m[FNR] = $7; next }
	FNR > 1 { d = abs($2 - g[FNR]); if (d > dg) dg = d; e = abs($3 - p[FNR]); if (e > dp) dp = e
	          r = abs($7 / m[FNR] - 1); if (r > dm) dm = r }
	END { printf "    exact vs integrate at tolerance 1e-12: max %.3g dB, %.3g deg, peak_margin %.3g relative\n", dg, dp, dm }' \
		"$W/e12.tsv" "$W/i12.tsv"
else
	echo "    exact vs integrate: run failed: $(head -c 200 "$W/acc.err")"
fi
if acc --set propagation=integrate >"$W/t8.tsv" &&
	acc --set propagation=integrate --set tolerance=1e-11 >"$W/t11.tsv"; then
	awk -F '\t' "$maxdiff"'
	FNR == NR { g[FNR] = $2; p[FNR] = $3; next }
	FNR > 1 { d = abs($2 - g[FNR]); if (d > dg) dg = d; e = abs($3 - p[FNR]); if (e > dp) dp = e }
	END { printf "    integrator self-convergence, tolerance 1e-8 -> 1e-11: max %.3g dB, %.3g deg\n", dg, dp }' \
		"$W/t8.tsv" "$W/t11.tsv"
fi
echo
echo "  for scale (the peers' times on this kind of machine, not measured here):"
echo "    SciPy ~2.9 s    Octave lsim ~1.15 s    for the same 30-point sweep"
exit 0
