#!/bin/sh
# export.sh - design-review exports and time traces end to end through the
# batch binary (--export, --force, --trace): the folder's files, rendering
# with the real gnuplot (PNG/SVG/PDF checked by their magic), the path
# without gnuplot, hostile vehicle names, the refusal of a full folder and
# --force, a missing parent, and the trace's columns and amplitude.
#
# Needs: POSIX sh, awk, od.  gnuplot for the rendering checks (without it
# those are skipped and the test exits 77 after the rest has run).
# python3 (JSON and SVG parsing) is optional.

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
L=$EXAMPLES/gmc2500-loaded.cfg
GNUPLOT=
have gnuplot && GNUPLOT=$(command -v gnuplot)
PY=
have python3 && python3 -c 'import json, xml.dom.minidom' 2>/dev/null && PY=python3

Z() {
	"$ZMPTUI" "$@"
}

# magic FILE HEX: the file starts with those bytes
magic() {
	_n=$(( ${#2} / 2 ))
	[ "$(od -An -tx1 -N"$_n" "$1" 2>/dev/null | tr -d ' \n')" = "$2" ]
}

# ---------------------------------------------------------------------------
# 1. Without gnuplot (ZMPTUI_GNUPLOT names nothing): scripts and data, and a
#    message saying how to render.

cd "$T" || exit 99
ZMPTUI_GNUPLOT=$T/no-such-gnuplot expect_exit 0 Z --batch --load "$U" --variant "$L" --export plain
for f in gain.gp phase.gp delta.gp trace.gp baseline.dat variant.dat delta.dat trace.dat \
	summary.txt summary.md results.csv results.json; do
	check "no gnuplot: $f written" [ -s plain/$f ]
done
check "no gnuplot: no images" [ -z "$(ls plain | grep -E '\.(png|svg|pdf)$')" ]
grep_err "gnuplot not found" "no gnuplot"
grep_err "gnuplot gain.gp" "no gnuplot: how to render"
check "no gnuplot: stdout has the usual table" grep -q '^freq_hz' "$T/out"
check "no temporary folder left" [ -z "$(ls -d plain.tmp* plain.old* 2>/dev/null)" ]
# rendering switched off by an empty ZMPTUI_GNUPLOT, and gnuplot not in PATH
ZMPTUI_GNUPLOT= expect_exit 0 Z --batch --load "$U" --export off
grep_err "rendering is off" "ZMPTUI_GNUPLOT empty"
PATH=/nonexistent expect_exit 0 "$ZMPTUI" --batch --load "$U" --export nopath
grep_err "gnuplot not found" "no gnuplot in PATH"
check "single vehicle: no delta.gp" [ ! -e off/delta.gp ] && check "single vehicle: no variant.dat" [ ! -e off/variant.dat ]

# the scripts refer to their data by relative path only, and carry the
# terminal switch
check "scripts: no absolute data paths" sh -c "! grep -n \"plot '/\" plain/*.gp"
check "scripts: term chosen on the command line" grep -q "exists('term')" plain/gain.gp
# gain.gp reads on a two-decade band: 2 and 5 ticks and the band's end
# (0.1 .. 3 Hz), room above the peak ring, the trace's label up its line
# (horizontal at the bottom it ran into the notch's label)
check "gain.gp: ticks at 1, 2, 5 per decade and the band's ends" \
	grep -q "^set xtics (0.2, 0.5, 1, 2, 0.1, 3)" plain/gain.gp
check "gain.gp: headroom for the peak marker" grep -q "^set offsets graph 0, graph 0, graph 0.15" plain/gain.gp
check "gain.gp: the trace label runs up its line" grep -q "^set label 20 .* rotate by 90" plain/gain.gp
if grep -q "graph 0.04" plain/gain.gp; then fail "gain.gp: no label left at the bottom edge"; else pass; fi
# self-describing: the parameters used, every key, flat; unsaved (--set)
# edits marked; each file alone reproduces its curve to the last digit
ZMPTUI_GNUPLOT= expect_exit 0 Z --batch --load "$U" --variant "$L" --set mass=2600 --export params
check "export: baseline.cfg written" [ -s params/baseline.cfg ]
check "export: variant.cfg written" [ -s params/variant.cfg ]
check "baseline.cfg: the edited value, marked" grep -q '^mass = 2600 kg   # unsaved edit$' params/baseline.cfg
check "baseline.cfg: every key, roll_stiffness among them" grep -q '^roll_stiffness = ' params/baseline.cfg
check "baseline.cfg: both cornering stiffnesses" grep -q '^cornering_stiffness_rear = ' params/baseline.cfg
check "baseline.cfg: no include" sh -c "! grep -q '^include' params/baseline.cfg"
check "variant.cfg: its payload" grep -q '^\[payload rack\]' params/variant.cfg
check "summary.txt: unsaved edits said" grep -q 'UNSAVED EDITS' params/summary.txt
check "summary.txt: the parameters listed" grep -q '^  roll_damping ' params/summary.txt
check "summary.md: the parameters table" grep -q '^| unsprung_cg_height |' params/summary.md
Z --batch --load params/baseline.cfg >"$T/p1.tsv"
Z --batch --load "$U" --set mass=2600 >"$T/p2.tsv"
check "baseline.cfg alone reproduces the edited baseline" cmp -s "$T/p1.tsv" "$T/p2.tsv"
Z --batch --load params/variant.cfg >"$T/p3.tsv"
# the variant includes the baseline, so it follows the baseline's --set
# (doc/output.md §2): its mass is the edited 2600 kg too
Z --batch --load "$L" --set mass=2600 >"$T/p4.tsv"
check "variant.cfg alone reproduces the variant" cmp -s "$T/p3.tsv" "$T/p4.tsv"
check "variant.cfg: the inherited edit, as used" grep -q '^mass = 2600 kg' params/variant.cfg
ZMPTUI_GNUPLOT= expect_exit 0 Z --batch --load "$U" --export clean
if grep -q 'UNSAVED' clean/summary.txt clean/baseline.cfg; then
	fail "no unsaved mark without edits"
else
	pass
fi

check "delta.gp: the same ticks" grep -q "^set xtics (0.2, 0.5, 1, 2, 0.1, 3)" plain/delta.gp

# summaries: both vehicles, metrics, deltas, conditions, version
VERSION=$(sed -n 's/^AC_INIT(\[zmptui\], *\[\([^]]*\)\].*/\1/p' "$top_srcdir/configure.ac")
for f in summary.txt summary.md; do
	check "$f: version" grep -q "zmptui $VERSION" plain/$f
	check "$f: baseline name" grep -q "GMC 2500 pickup, unladen" plain/$f
	check "$f: variant name" grep -q "784 kg rack" plain/$f
	for k in dc_gain_db notch_freq_hz critical_freq_hz roll_damping_ratio ssf h_s speed \
		steer_amplitude; do
		check "$f: $k" grep -q "$k" plain/$f
	done
done
# the delta column of the summary is variant - baseline
check "summary.txt: dc_gain_db delta = variant - baseline, about +7.3 dB" awk '
	$1 == "dc_gain_db" { d = $5 - ($4 - $3); ok = $5 > 7 && $5 < 8 && d < 1e-4 && d > -1e-4 }
	END { exit !ok }' plain/summary.txt

# results.csv is exactly what --format csv prints; CSV opens cleanly:
# one header, '.' decimals, the same number of fields on every line
Z --batch --load "$U" --variant "$L" --format csv >"$T/direct.csv"
check "results.csv = --format csv" cmp -s plain/results.csv "$T/direct.csv"
check "CSV: rectangular, no quotes, no decimal commas" awk -F, '
	NR == 1 { n = NF; if ($1 != "freq_hz") exit 1; next }
	NF != n || /"/ || /[0-9],[0-9]{13}/ { exit 1 }' plain/results.csv
if [ -n "$PY" ]; then
	check "results.json validates (no NaN/Infinity)" $PY -c '
import json, sys
def bad(x): raise ValueError(x)
d = json.load(open(sys.argv[1]), parse_constant=bad)
assert d["baseline"]["points"] and d["variant"]["points"] and d["delta"]["points"]' plain/results.json
fi

# ---------------------------------------------------------------------------
# 2. A full folder is refused (exit 2, untouched); --force replaces it.

mkdir full && echo keep >full/mine.txt
expect_exit 2 Z --batch --load "$U" --export full
grep_err "not empty" "full folder"
check "full folder untouched" [ "$(ls full)" = mine.txt ]
check "refused: nothing on stdout" [ ! -s "$T/out" ]
expect_exit 0 Z --batch --load "$U" --export full --force
check "--force: old content gone" [ ! -e full/mine.txt ]
check "--force: new export in place" [ -s full/gain.gp ]
check "--force: nothing left beside it" [ -z "$(ls -d full.* 2>/dev/null)" ]
mkdir empty
expect_exit 0 Z --batch --load "$U" --export empty
check "an empty folder is used without --force" [ -s empty/gain.gp ]
echo data >afile
expect_exit 2 Z --batch --load "$U" --export afile --force
check "a file is never replaced" [ "$(cat afile)" = data ]
expect_exit 2 Z --batch --load "$U" --export "$T/missing/parent/dir"
grep_err "does not exist" "missing parent"
check "missing parent: nothing created" [ ! -e "$T/missing" ]
expect_exit 2 Z --batch --load "$U" --force
expect_exit 2 Z --load "$U" --export x
expect_exit 2 Z --batch --check --load "$U" --export x
expect_exit 2 Z --batch --load "$U" --trace 0
expect_exit 2 Z --batch --load "$U" --trace 2kg
expect_exit 2 Z --batch --load "$U" --trace abc

# ---------------------------------------------------------------------------
# 3. Hostile names: nothing may run through gnuplot (checked with the real
#    gnuplot when there is one).

mkdir hostile
cat >hostile/evil.cfg <<CFG
include = $U
[vehicle]
name = "x' ; system('touch PWNED') ; ' \`touch PWNED2\` \"; system(\"touch PWNED3\") \\\\"
CFG
cat >hostile/evil2.cfg <<CFG
include = $L
[vehicle]
name = "'.system('touch PWNED4').'"
CFG
cat >"hostile/it's \`touch PWNED5\`.cfg" <<CFG
include = $U
CFG
(cd hostile && "$ZMPTUI" --batch --load evil.cfg --variant evil2.cfg --export out >/dev/null 2>"$T/herr")
check "hostile names: export written" [ -s hostile/out/gain.gp ]
(cd hostile && "$ZMPTUI" --batch --load "it's \`touch PWNED5\`.cfg" --export out2 >/dev/null 2>>"$T/herr")
check "hostile file name: export written" [ -s hostile/out2/gain.gp ]
if [ -n "$GNUPLOT" ]; then
	# and run every script by hand as a reviewer would, every terminal
	for d in out out2; do
		for s in hostile/$d/*.gp; do
			(cd hostile/$d && for t in png svg dumb; do
				gnuplot -e "term='$t'" "${s##*/}" >/dev/null 2>&1
			done)
		done
	done
fi
pwned=$(find "$T" / -xdev -name 'PWNED*' 2>/dev/null | head -3)
if [ -z "$pwned" ]; then pass; else fail "a hostile name ran a command" "$pwned"; fi
check "hostile names: no quote in script strings" sh -c "! grep -n \"system('touch\" hostile/out/*.gp"

# ---------------------------------------------------------------------------
# 4. The trace: columns, units, amplitude against the analytic response.

# small amplitude, so eq. 3 is linear to well within the band checked
SMALL="--set steer_amplitude=0.05"
Z --batch --load "$U" $SMALL >"$T/sweep.tsv"
# a grid frequency near the notch and its analytic gain, as printed
row=$(awk -F'\t' 'NR > 1 && $1 > 1.5 { print $1, $4; exit }' "$T/sweep.tsv")
f=${row% *}
lin=${row#* }
expect_exit 0 Z --batch --load "$U" $SMALL --trace "$f"
check "trace TSV header" [ "$(head -1 "$T/out")" = "$(printf 't\tsteer\ty_zmp\troll\ta_y')" ]
check "trace: 5 columns, starts at t = 0" awk -F'\t' 'NR == 1 { next } NF != 5 { exit 1 } NR == 2 && $1 != 0 { exit 1 }' "$T/out"
check "trace: many samples" [ "$(wc -l <"$T/out")" -gt 500 ]
# steer amplitude in rad; y_zmp over the last 4 periods within
# |G_lin| delta0 (1 +- 1 %); steer and |y_zmp| below the amplitude band
cp "$T/out" "$T/trace.tsv"
check "trace: y_zmp within the analytic amplitude band" awk -F'\t' -v f="$f" -v lin="$lin" '
	NR == 1 { next }
	{ t[NR] = $1; y[NR] = $3; s[NR] = $2; n = NR }
	END {
		d0 = 0.05 * 3.14159265358979 / 180
		A = 10 ^ (lin / 20) * d0
		t0 = t[n] - 4 / f
		for (i = 2; i <= n; i++) {
			if (s[i] > d0 * (1 + 1e-9) || -s[i] > d0 * (1 + 1e-9)) exit 1
			if (t[i] < t0) continue
			a = y[i] < 0 ? -y[i] : y[i]
			if (a > m) m = a
		}
		if (!(m < A * 1.01 && m > A * 0.99)) { print "max", m, "analytic", A > "/dev/stderr"; exit 1 }
	}' "$T/trace.tsv"
expect_exit 0 Z --batch --load "$U" --variant "$L" --trace 1.2Hz --format csv
check "trace CSV with a variant: header" [ "$(head -1 "$T/out")" = "t,steer,y_zmp,roll,a_y,variant_steer,variant_y_zmp,variant_roll,variant_a_y" ]
check "trace CSV: every row 9 fields" awk -F, 'NF != 9 { exit 1 }' "$T/out"
expect_exit 0 Z --batch --load "$U" --trace "7.5 rad/s" --format json
if [ -n "$PY" ]; then
	check "trace JSON validates, window and T/2 present" $PY -c '
import json, sys, math
def bad(x): raise ValueError(x)
d = json.load(open(sys.argv[1]), parse_constant=bad)["trace"]
assert abs(d["freq_hz"] - 7.5 / (2 * math.pi)) < 1e-9
b = d["baseline"]
assert b["half_track"] == 0.85 and 0 < b["t_start"] < b["t_end"]
assert b["samples"] == len(b["t"]) == len(b["y_zmp"]) == len(b["roll"]) == len(b["a_y"]) == len(b["steer"])
assert max(abs(y) for y in b["y_zmp"]) < b["half_track"]' "$T/out"
fi
# with --export, --trace goes into the folder (and is printed)
ZMPTUI_GNUPLOT= expect_exit 0 Z --batch --load "$U" --trace 1.2 --export tr
check "--trace --export: trace.dat at 1.2 Hz" grep -q '^# f = 1.2 Hz' tr/trace.dat
check "--trace --export: stdout is the trace" [ "$(head -1 "$T/out" | cut -f1)" = t ]
# without --trace, the export's trace is at the baseline's critical_freq_hz
crit=$(awk '$1 == "critical_freq_hz" { print $3 }' plain/summary.txt)
check "default trace at critical_freq_hz ($crit Hz)" grep -q "^# f = $crit Hz" plain/trace.dat

# ---------------------------------------------------------------------------
# 5. With the real gnuplot: every script rendered, and the images are what
#    they say they are.

if [ -z "$GNUPLOT" ]; then
	echo "$me: SKIP: gnuplot not found, rendering checks skipped" >&2
	echo "$me: $nchecks checks, $nfailed failed (rendering skipped)"
	[ "$nfailed" -eq 0 ] || exit 1
	exit 77
fi
expect_exit 0 Z --batch --load "$U" --variant "$L" --export review
pdf=0
gnuplot -e 'print GPVAL_TERMINALS' 2>&1 | grep -q pdf && pdf=1
for s in gain phase delta trace; do
	check "$s.png is a PNG" magic review/$s.png 89504e470d0a1a0a
	check "$s.svg is SVG" grep -q '<svg' review/$s.svg
	if [ -n "$PY" ]; then
		check "$s.svg parses as XML" $PY -c 'import sys, xml.dom.minidom as m; m.parse(sys.argv[1])' review/$s.svg
	fi
	if [ "$pdf" = 1 ]; then
		check "$s.pdf is a PDF" magic review/$s.pdf 25504446
	fi
done
check "rendered: no temporary folder left" [ -z "$(ls -d review.* 2>/dev/null)" ]
# a reviewer reproduces a figure from a copy of the folder, elsewhere
cp -R review "$T/copy"
rm -f "$T/copy/gain.png"
(cd "$T/copy" && gnuplot gain.gp) >"$T/gp.err" 2>&1
check "copied folder: gnuplot gain.gp reproduces gain.png" magic "$T/copy/gain.png" 89504e470d0a1a0a
(cd "$T/copy" && gnuplot -e "term='svg'" trace.gp) >>"$T/gp.err" 2>&1
check "copied folder: term='svg' renders trace.svg" grep -q '<svg' "$T/copy/trace.svg"

# gnuplot's own errors are reported: a gnuplot that fails
cat >"$T/badgp" <<'SH'
#!/bin/sh
echo "line 1: this gnuplot is broken" >&2
exit 1
SH
chmod +x "$T/badgp"
ZMPTUI_GNUPLOT=$T/badgp expect_exit 1 Z --batch --load "$U" --export broken
grep_err "this gnuplot is broken" "gnuplot's stderr reported"
grep_err "broken: rendering failed, nothing written" "the message names the folder"
check "broken gnuplot: the folder appears whole or not at all (not at all)" [ ! -e broken ]
check "broken gnuplot: no temporary folder left" sh -c '! ls -d broken.tmp* 2>/dev/null'
check "broken gnuplot: nothing on stdout" [ ! -s "$T/out" ]
# ... and over an existing export with --force, the old one stays as it was
ZMPTUI_GNUPLOT= expect_exit 0 Z --batch --load "$U" --export keep
cksum keep/* >"$T/keep.before"
ZMPTUI_GNUPLOT=$T/badgp expect_exit 1 Z --batch --load "$U" --variant "$L" --export keep --force
cksum keep/* >"$T/keep.after"
check "broken gnuplot with --force: the old export is untouched" cmp -s "$T/keep.before" "$T/keep.after"

# a temporary folder a killed export left behind (no process holds its lock)
# is removed by the next export of the same folder; a live one's is not
mkdir stale.tmpAAAAAA && : >stale.tmpAAAAAA/.lock && : >stale.tmpAAAAAA/gain.gp
mkdir stale.tmpBBBBBB && : >stale.tmpBBBBBB/.lock
(exec 9>stale.tmpBBBBBB/.lock; flock 9; sleep 30) &
holder=$!
sleep 0.3
ZMPTUI_GNUPLOT= expect_exit 0 Z --batch --load "$U" --export stale
check "a killed export's temporary folder is removed by the next export" [ ! -e stale.tmpAAAAAA ]
check "a running export's temporary folder is left alone" [ -d stale.tmpBBBBBB ]
check "the export itself holds no lock file" [ ! -e stale/.lock ]
kill "$holder" 2>/dev/null
wait "$holder" 2>/dev/null

finish
