#!/bin/sh
# bench.sh BINARY - how fast and how accurate zmptui's batch sweep is.
#
#     sh tests/bench.sh ./zmptui          (make bench runs it)
#
# Times the whole process (start-up, sweep, output) on the bundled example:
# the default 30-point sweep with -j 1 and -j 2, and a 300-point sweep, each
# the median of BENCH_RUNS runs (default 21), with the mean CPU time (user +
# sys) beside it.  Then the accuracy reached: simulated vs analytic at 1e-5
# rad, and the self-convergence of the gain from tolerance 1e-8 to 1e-11.
# Reports figures only: no pass/fail.  Uses hyperfine when installed
# (BENCH_NO_HYPERFINE=1 forces the plain loop).

BIN=${1:-${ZMPTUI:-./zmptui}}
RUNS=${BENCH_RUNS:-21}
[ "$RUNS" -ge 21 ] 2>/dev/null || RUNS=21
here=$(cd "$(dirname "$0")" && pwd)
top_srcdir=${top_srcdir:-$here/..}
CFG=$top_srcdir/share/zmptui/examples/gmc2500-unladen.cfg
LC_ALL=C
export LC_ALL

if [ ! -x "$BIN" ]; then
	echo "bench.sh: $BIN is not an executable (usage: bench.sh BINARY)" >&2
	exit 2
fi
if ! "$BIN" --batch --load "$CFG" >/dev/null 2>&1; then
	echo "bench.sh: $BIN --batch --load $CFG fails; nothing to time" >&2
	exit 2
fi
W=$(mktemp -d "${TMPDIR:-/tmp}/zmptui-bench.XXXXXX") || exit 2
trap 'rm -rf "$W"' EXIT
trap 'rm -rf "$W"; exit 130' INT
trap 'rm -rf "$W"; exit 143' TERM

TIMER=loop
if [ -z "$BENCH_NO_HYPERFINE" ] && command -v hyperfine >/dev/null 2>&1 &&
	hyperfine -N --runs 2 --export-json "$W/probe.json" true >/dev/null 2>&1; then
	TIMER="hyperfine $(hyperfine --version | awk '{print $2}')"
fi
case $(date +%N) in
*N* | "") [ "$TIMER" = loop ] && { echo "bench.sh: neither hyperfine nor date +%N: cannot time" >&2; exit 2; } ;;
esac

# median FILE: the median of the numbers in FILE, one a line.
median() {
	sort -g "$1" | awk '{ v[NR] = $1 } END { if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

# cpu_total: the shell's children's user+sys seconds so far (POSIX `times`,
# run in this shell: in a $(...) subshell it would see no children).
cpu_total() {
	times >"$W/times"
	awk 'NR == 2 {
		n = split($0, f, " ")
		for (i = 1; i <= n; i++) { split(f[i], p, "m"); sub(/s$/, "", p[2]); t += p[1] * 60 + p[2] }
		print t
	}' "$W/times"
}

# The overhead of taking two date timestamps, subtracted from every loop run.
OVERHEAD=0 OVHCPU=0
if [ "$TIMER" = loop ]; then
	: >"$W/ovh"
	cpu_total >"$W/c0"
	i=0
	while [ $i -lt "$RUNS" ]; do
		t0=$(date +%s%N)
		t1=$(date +%s%N)
		echo $((t1 - t0)) >>"$W/ovh"
		i=$((i + 1))
	done
	cpu_total >"$W/c1"
	OVERHEAD=$(median "$W/ovh")
	OVHCPU=$(awk -v a="$(cat "$W/c0")" -v b="$(cat "$W/c1")" -v n="$RUNS" 'BEGIN { printf "%.6f", (b - a) / n }')
fi

# bench NAME ARGS...: sets WALL and CPU (milliseconds: median wall, mean cpu).
bench() {
	_name=$1
	shift
	if [ "$TIMER" != loop ]; then
		hyperfine -N --warmup 2 --runs "$RUNS" --export-json "$W/$_name.json" \
			"$(printf "'%s' " "$BIN" "$@")" >/dev/null 2>&1 ||
			{ WALL=nan; CPU=nan; return; }
		set -- $(tr -d ' \n' <"$W/$_name.json" | awk '{
			m = $0; sub(/.*"median":/, "", m); sub(/[,}].*/, "", m)
			u = $0; sub(/.*"user":/, "", u); sub(/[,}].*/, "", u)
			s = $0; sub(/.*"system":/, "", s); sub(/[,}].*/, "", s)
			printf "%.6f %.6f\n", m * 1000, (u + s) * 1000 }')
		WALL=$1 CPU=$2
		return
	fi
	"$BIN" "$@" >/dev/null 2>&1   # warm the caches
	"$BIN" "$@" >/dev/null 2>&1
	: >"$W/$_name.t"
	cpu_total >"$W/c0"
	i=0
	while [ $i -lt "$RUNS" ]; do
		t0=$(date +%s%N)
		"$BIN" "$@" >/dev/null 2>&1
		t1=$(date +%s%N)
		echo $((t1 - t0 - OVERHEAD)) >>"$W/$_name.t"
		i=$((i + 1))
	done
	cpu_total >"$W/c1"
	c0=$(cat "$W/c0") c1=$(cat "$W/c1")
	WALL=$(median "$W/$_name.t" | awk '{ printf "%.6f", $1 / 1e6 }')
	# less the date processes' own cpu, measured above (10 ms clock ticks:
	# a mean over the runs, not a median)
	CPU=$(awk -v a="$c0" -v b="$c1" -v n="$RUNS" -v o="$OVHCPU" 'BEGIN { printf "%.6f", ((b - a) / n - o) * 1000 }')
}

ratio() {
	awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else printf "-" }'
}

row() {
	printf '  %-30s %10.2f ms %10.2f ms   %s\n' "$1" "$2" "$3" "$4"
}

NCPU=$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo '?')
echo "zmptui bench: $("$BIN" --version 2>/dev/null | head -n 1), $BIN"
echo "  example: $CFG"
echo "  $RUNS runs per case, whole process (start-up and output included), timer: $TIMER, $NCPU online CPUs"
echo
printf '  %-30s %13s %13s   %s\n' "case" "wall median" "cpu mean" "ratio"

B="--batch --load $CFG"
# shellcheck disable=SC2086 # B is split on purpose (no spaces in the path)
bench s30j1 $B -j 1
W30J1=$WALL C30J1=$CPU
row "30 points, -j 1" "$WALL" "$CPU" ""
# shellcheck disable=SC2086
bench s30j2 $B -j 2
W30J2=$WALL C30J2=$CPU
row "30 points, -j 2" "$WALL" "$CPU" "speed-up -j1/-j2 $(ratio "$W30J1" "$W30J2")x"
# shellcheck disable=SC2086
bench s300j1 $B --set points=300 -j 1
W300J1=$WALL C300J1=$CPU
row "300 points, -j 1" "$WALL" "$CPU" "vs 30 points $(ratio "$W300J1" "$W30J1")x"
# shellcheck disable=SC2086
bench s300j2 $B --set points=300 -j 2
W300J2=$WALL C300J2=$CPU
row "300 points, -j 2" "$WALL" "$CPU" "vs 30 points $(ratio "$W300J2" "$W30J2")x, speed-up $(ratio "$W300J1" "$W300J2")x"
awk -v a="$W30J1" -v b="$W300J1" -v c="$W30J2" -v d="$W300J2" -v e="$C30J1" -v f="$C300J1" 'BEGIN {
	printf "  %-30s %10.3f ms %10.3f ms   (300 - 30 points) / 270, -j 1\n", "marginal cost per point", (b - a) / 270, (f - e) / 270
	printf "  %-30s %10.3f ms %13s   (300 - 30 points) / 270, -j 2\n", "", (d - c) / 270, ""
}'
# shellcheck disable=SC2086
bench tol11 $B --set tolerance=1e-11 -j 1
row "30 points, tol 1e-11, -j 1" "$WALL" "$CPU" "vs tol 1e-8 $(ratio "$WALL" "$W30J1")x"
# shellcheck disable=SC2086
bench ver "--version"
row "process start (--version)" "$WALL" "$CPU" ""

# Accuracy.
acc() {
	"$BIN" --batch --load "$CFG" "$@" 2>"$W/acc.err"
}
echo
echo "  accuracy (30-point default band):"
# shellcheck disable=SC2086
if acc --set steer_amplitude=0.00057295779513 >"$W/small.tsv"; then
	awk -F '\t' 'NR > 1 {
		d = $2 - $4; if (d < 0) d = -d; if (d > g) { g = d; fg = $1 }
		p = $3 - $5; while (p > 180) p -= 360; while (p <= -180) p += 360
		if (p < 0) p = -p; if (p > ph) { ph = p; fp = $1 }
	} END {
		printf "    simulated vs analytic at 1e-5 rad: max |gain - lin_gain| %.3g dB (at %.4g Hz), max |phase - lin_phase| %.3g deg (at %.4g Hz)\n", g, fg, ph, fp
		printf "      (doc/physics.md §4.6 asks for 0.001 dB and 0.01 deg)\n"
	}' "$W/small.tsv"
else
	echo "    simulated vs analytic at 1e-5 rad: run failed: $(head -c 200 "$W/acc.err")"
fi
if acc >"$W/t8.tsv" && acc --set tolerance=1e-11 >"$W/t11.tsv"; then
	awk -F '\t' 'FNR == NR { g[FNR] = $2; p[FNR] = $3; next } FNR > 1 {
		d = $2 - g[FNR]; if (d < 0) d = -d; if (d > dg) { dg = d; fg = $1 }
		e = $3 - p[FNR]; if (e < 0) e = -e; if (e > dp) dp = e
	} END {
		printf "    self-convergence at 1 deg, tolerance 1e-8 -> 1e-11: max |change in gain| %.3g dB (at %.4g Hz), in phase %.3g deg\n", dg, fg, dp
	}' "$W/t8.tsv" "$W/t11.tsv"
else
	echo "    self-convergence: run failed: $(head -c 200 "$W/acc.err")"
fi

echo
echo "  reference, not measured here (figures reported for the same 30-point sweep):"
echo "    SciPy ~3 s    Octave lsim ~1 s    bare C + GSL ~9 ms"
exit 0
