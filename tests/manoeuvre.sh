#!/bin/sh
# manoeuvre.sh - --manoeuvre NAME and --tip-up through the real binary
# (doc/output.md §7): the refusals and usage errors with their exit codes,
# the history's columns and sampling, the steer's ramp against its rate
# worked out here, the JSON shape of doc/physics.md §16 and its
# consistency (lift = the earlier criterion, lowest_speed_mph = the first
# run that lifts), bad manoeuvre keys with FILE:LINE.
#
# Needs: POSIX sh, awk; python3 for the JSON checks (skipped without it).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
L=$EXAMPLES/gmc2500-loaded.cfg
LMF=$EXAMPLES/gmc2500-loaded-mf.cfg
PY=
if have python3 && python3 -c 'import json' 2>/dev/null; then
	PY=python3
else
	echo "$me: note: python3 not found, JSON checks skipped"
fi

# ---- usage ------------------------------------------------------------------
expect_exit 2 "$ZMPTUI" --batch --load "$U" --manoeuvre bogus && expect_quiet_failure "bogus name"
grep_err "--manoeuvre: 'bogus' is not one of sis, j-turn, fishhook, sine-dwell, step" "bogus name"
expect_exit 2 "$ZMPTUI" --load "$U" --manoeuvre fishhook && expect_quiet_failure "no --batch"
grep_err "--manoeuvre goes with --batch" "no --batch"
expect_exit 2 "$ZMPTUI" --batch --load "$U" --manoeuvre fishhook --check
expect_exit 2 "$ZMPTUI" --batch --load "$U" --tip-up --trace 1
expect_exit 2 "$ZMPTUI" --batch --load "$U" --manoeuvre sis --critical
expect_exit 2 "$ZMPTUI" --batch --load "$U" --manoeuvre
expect_exit 2 "$ZMPTUI" --batch --load "$U" --manoeuvre profile
grep_err "profile: no file: give [manoeuvre profile] file = PATH" "profile without a file"

# ---- bad keys ---------------------------------------------------------------
expect_exit 2 "$ZMPTUI" --batch --load "$U" --manoeuvre fishhook --set manoeuvre.fishhook.rate=0
grep_err "--set: manoeuvre.fishhook.rate: must be > 0" "--set rate 0"
expect_exit 2 "$ZMPTUI" --batch --load "$U" --manoeuvre fishhook --set manoeuvre.fishhook.scale=25
grep_err "manoeuvre.fishhook.scale: must be > 0 and at most 20" "--set scale 25"
printf 'include = %s\n[manoeuvre j-turn]\nhold = 11 min\n' "$U" >"$T/bad.cfg"
expect_exit 2 "$ZMPTUI" --batch --load "$T/bad.cfg" --manoeuvre j-turn
grep_err "$T/bad.cfg:3: manoeuvre.j-turn.hold: must be between 0 and 600" "hold 11 min"
printf 'include = %s\n[manoeuvre sis]\nrate = 0 deg/s\n' "$U" >"$T/bad2.cfg"
expect_exit 2 "$ZMPTUI" --batch --load "$T/bad2.cfg" --manoeuvre sis
grep_err "$T/bad2.cfg:3: manoeuvre.sis.rate: must be > 0" "sis rate 0"

# ---- profile: a CSV of time and steer, linear between samples ---------------
mkdir "$T/pr"
printf 'include = %s\n[manoeuvre profile]\nfile = dlc.csv\n' "$L" >"$T/pr/p.cfg"
printf 'time [s], handwheel [deg]\n0, 0\n0.5, 90\n1.5, 90\n2.0, -90\n4, 0\n' >"$T/pr/dlc.csv"
expect_exit 0 "$ZMPTUI" --batch --load "$T/pr/p.cfg" --manoeuvre profile
# the handwheel over the ratio 17, linear between the samples, to the last one
awk -F '\t' '
function want(t) { if (t <= 0.5) return 180 * t / 17; if (t <= 1.5) return 90 / 17
                   if (t <= 2) return (90 - 360 * (t - 1.5)) / 17; return -90 / 17 + 45 * (t - 2) / 17 }
NR == 1 { next }
{ n++; d = $2 - want($1); if (d * d > 1e-18) bad = bad " " $1 }
END { if (n != 401) print "FAIL " n " samples, not 401"; else if (bad != "") print "FAIL at" substr(bad, 1, 200); else print "ok" }
' "$T/out" >"$T/chk"
tally "profile: steer = the CSV's handwheel / 17, interpolated" "$T/chk"
# bad CSVs (the shared reader's errors, FILE:LINE:COLUMN), exit 2
bad_profile() {
	printf "$1" >"$T/pr/dlc.csv"
	expect_exit 2 "$ZMPTUI" --batch --load "$T/pr/p.cfg" --manoeuvre profile
	expect_quiet_failure "profile: $3"
	grep_err "$2" "profile: $3"
}
bad_profile 'time [s], steer [deg], speed [m/s]\n0, 0, 1\n1, 1, 1\n' \
	"dlc.csv:1:3: unknown column 'speed'" "an unknown column"
bad_profile 'time [s], steer [kg]\n0, 0\n1, 1\n' \
	"dlc.csv:1:2: steer: unit 'kg' is a mass, expected an angle" "a bad unit"
bad_profile 'time [s], steer [deg]\n0, 0\n1, nan\n' \
	"dlc.csv:3:2: steer: not a finite number 'nan'" "a NaN"
bad_profile 'time [s], steer [deg]\n0, 0\n1, 1\n0.5, 2\n' \
	"dlc.csv:4:1: time: not increasing (0.5 s after 1 s)" "non-monotonic time"
bad_profile 'time [s], steer [deg], handwheel [deg]\n0, 0, 0\n1, 1, 17\n' \
	"dlc.csv:1: needs one steer column: steer (road wheel) or handwheel, not both" "both steers"
bad_profile 'time [s]\n0\n1\n' "neither is there" "no steer"
bad_profile 'time [s], steer [deg]\n0, 0\n601, 1\n' "601 s long, more than 600 s" "too long"
rm -f "$T/pr/dlc.csv"
expect_exit 2 "$ZMPTUI" --batch --load "$T/pr/p.cfg" --manoeuvre profile
grep_err "dlc.csv" "profile: a missing file is named"

# ---- the history as columns -------------------------------------------------
expect_exit 0 "$ZMPTUI" --batch --load "$U" --manoeuvre fishhook
cp "$T/out" "$T/fish.tsv"
check "TSV header: the documented columns" test "$(head -n 1 "$T/fish.tsv")" = \
"$(printf 'time_s\tsteer_deg\ty_zmp_m\ty_cop_m\tltr\troll_deg\troll_rate_deg_s\tyaw_rate_deg_s\ta_y_m_s2\tfz_front_left_n\tfz_front_right_n\tfz_rear_left_n\tfz_rear_right_n')"
# 100 Hz from 0; the first ramp: 720 deg/s handwheel over the ratio 17; the
# loads sum to the weight m g (2553 kg) while the road is flat
awk -F '\t' -v g=9.80665 '
NR == 1 { next }
{ n++; t = $1
  if (t + 0 != (n - 1) / 100 && (t - (n - 1) / 100) ^ 2 > 1e-18) bad = bad " t" n
  if (t <= 0.02 && ($2 - 720 / 17 * t) ^ 2 > 1e-18) bad = bad " steer" n
  w = $10 + $11 + $12 + $13
  if ((w - 2553 * g) ^ 2 > 1e-6) bad = bad " load" n
  if (($5 + 2 * $4 / 1.70) ^ 2 > 1e-18) bad = bad " ltr" n }
END { if (n < 300) print "FAIL only " n " samples"; else if (bad != "") print "FAIL" substr(bad, 1, 200); else print "ok" }
' "$T/fish.tsv" >"$T/chk"
tally "fishhook TSV: sampling, ramp, loads, LTR" "$T/chk"

expect_exit 0 "$ZMPTUI" --batch --load "$U" --variant "$L" --manoeuvre j-turn --format csv
check "CSV with a variant: variant_ columns" test "$(head -n 1 "$T/out" | tr ',' '\n' | grep -c '^variant_')" -eq 13
check "CSV: 26 columns a row" test "$(awk -F, 'NR > 1 && NF != 26' "$T/out" | wc -l)" -eq 0

# ---- refusals ---------------------------------------------------------------
expect_exit 1 "$ZMPTUI" --batch --load "$U" --manoeuvre fishhook --set steer_limit=0.5
expect_quiet_failure "fishhook refused"
grep_err "fishhook: refused: sis:" "fishhook refused"
expect_exit 1 "$ZMPTUI" --batch --load "$U" --tip-up --set steer_limit=0.5
grep_err "refused" "tip-up refused"
expect_exit 0 "$ZMPTUI" --batch --load "$U" --manoeuvre sis --set steer_limit=0.5 --format json
cp "$T/out" "$T/sis-refused.json"
grep_err "beyond steer_limit" "sis refused: said on stderr"

# ---- JSON ---------------------------------------------------------------------
if [ -n "$PY" ]; then
	expect_exit 0 "$ZMPTUI" --batch --load "$U" --variant "$LMF" --manoeuvre fishhook --format json
	cp "$T/out" "$T/fish.json"
	expect_exit 0 "$ZMPTUI" --batch --load "$L" --variant "$LMF" --tip-up --format json
	cp "$T/out" "$T/tip.json"
	cat >"$T/jcheck.py" <<'PYEOF'
import json, sys
def ok(c, what):
    print(("ok " if c else "FAIL ") + what)
def lift_ok(l):
    return l is False or (set(l) == {"time_s", "by", "wheel"} and l["by"] in ("zmp", "load"))
def earlier(m):
    c = [l for l in (m["lift_zmp"], m["lift_load"]) if l is not False]
    if not c:
        return m["lift"] is False
    return m["lift"] == min(c, key=lambda l: l["time_s"])
kind = sys.argv[1]
d = json.load(open(sys.argv[2]))
if kind == "fish":
    for who in ("baseline", "variant"):
        m = d[who]["manoeuvre"]
        ok(m["name"] == "fishhook", who + " name")
        for k in ("delta_03g_deg", "min_zmp_margin", "min_zmp_margin_time_s", "dwell_end_s"):
            ok(isinstance(m[k], (int, float)), who + " " + k)
        ok(all(lift_ok(m[k]) for k in ("lift", "lift_zmp", "lift_load")), who + " lift shapes")
        ok(earlier(m), who + " lift is the earlier criterion")
        h = m["history"]
        ok(len(h) == 13 and all(len(v) == m["samples"] for v in h.values()), who + " history lengths")
        ok(abs(m["amplitude_deg"] - 6.5 * m["delta_03g_deg"]) < 1e-9 * m["amplitude_deg"], who + " 6.5 x delta_03g")
        ymax = max(abs(y) for y in h["y_zmp_m"])
        ok(m["min_zmp_margin"] <= 1 - ymax / 0.85 + 1e-12, who + " margin <= the samples'")
    ok(d["baseline"]["manoeuvre"]["note"].startswith("linear tyres never saturate"), "yawroll: the note")
    ok("note" not in d["variant"]["manoeuvre"], "yawroll-mf: no note")
    ok(d["variant"]["model"] == "yawroll-mf", "variant model")
elif kind == "tip":
    for who in ("baseline", "variant"):
        t = d[who]["tip_up"]
        ok([r["speed_mph"] for r in t["runs"]] == [35, 40, 45, 47.5, 50], who + " speeds")
        first = [r["speed_mph"] for r in t["runs"] if r["lift"] is not False]
        ok(t["lowest_speed_mph"] == (first[0] if first else None), who + " lowest = first lifting run")
        ok(all(lift_ok(r["lift"]) for r in t["runs"]), who + " lift shapes")
        ok(all((r["lift"] is False) == (r["min_zmp_margin"] > 0) or r["lift"] is not False
               for r in t["runs"]), who + " no lift has a positive margin")
    ok("note" in d["baseline"]["tip_up"] and "note" not in d["variant"]["tip_up"], "tip-up note for yawroll only")
elif kind == "sis":
    m = d["baseline"]["manoeuvre"]
    ok(m["delta_03g_deg"] is None, "refused sis: delta_03g_deg null")
    ok("beyond steer_limit" in m["refused"], "refused sis: the reason")
PYEOF
	for k in fish:fish.json tip:tip.json sis:sis-refused.json; do
		$PY "$T/jcheck.py" "${k%%:*}" "$T/${k#*:}" >"$T/chk" 2>"$T/chk.err"
		tally "JSON ${k%%:*}" "$T/chk"
		[ -s "$T/chk.err" ] && fail "JSON ${k%%:*}: the checker failed" "$(head -c 300 "$T/chk.err")"
	done
fi

# ---- --export: the manoeuvre's plot, data and event table ---------------------
ZMPTUI_GNUPLOT= expect_exit 0 "$ZMPTUI" --batch --load "$U" --variant "$L" --manoeuvre fishhook \
	--export "$T/ex" --format json
cp "$T/out" "$T/ex.json"
check "--export: manoeuvre.gp and manoeuvre.dat" test -s "$T/ex/manoeuvre.gp" -a -s "$T/ex/manoeuvre.dat"
check "--export: the sweep's files too" test -s "$T/ex/gain.gp" -a -s "$T/ex/results.json"
check "manoeuvre.dat: two indexes of 13 columns" \
	test "$(awk '!/^#/ && NF { print NF }' "$T/ex/manoeuvre.dat" | sort -u)" = 13
grep -A3 '^Manoeuvre: fishhook' "$T/ex/summary.txt" >"$T/evt"
check "summary.txt: the event table, both vehicles" \
	test "$(grep -c -E '^  (baseline|variant) ' "$T/evt")" -eq 2
if [ -n "$PY" ]; then
	# the table's first lift is the JSON's, rounded to 0.1 ms
	$PY -c '
import json, sys
d = json.load(open(sys.argv[1]))
rows = [l.split() for l in open(sys.argv[2]) if l.startswith("  baseline") or l.startswith("  variant")]
for who, row in zip(("baseline", "variant"), rows):
    l = d[who]["manoeuvre"]["lift"]
    want = "none" if l is False else "%.4f" % l["time_s"]
    print(("ok " if row[2] == want else "FAIL ") + who + " first lift " + row[2] + " vs " + want)
' "$T/ex.json" "$T/evt" >"$T/chk" 2>"$T/chk.err"
	tally "summary event table against the JSON" "$T/chk"
	$PY -c '
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
for who in ("baseline", "variant"):
    ok = a[who]["manoeuvre"] == b[who]["manoeuvre"] and "points" in b[who]
    print(("ok " if ok else "FAIL ") + who + ": results.json carries the printed manoeuvre block")
' "$T/ex.json" "$T/ex/results.json" >"$T/chk" 2>"$T/chk.err"
	tally "the export results.json" "$T/chk"
fi
# baseline.cfg alone reproduces the manoeuvre (an unset dwell stays unset)
ZMPTUI_GNUPLOT= expect_exit 0 "$ZMPTUI" --batch --load "$U" --set manoeuvre.fishhook.rate=700 \
	--manoeuvre fishhook --export "$T/ex3"
cp "$T/out" "$T/ex3.tsv"
expect_exit 0 "$ZMPTUI" --batch --load "$T/ex3/baseline.cfg" --manoeuvre fishhook
check "the export's baseline.cfg reproduces the manoeuvre" cmp -s "$T/out" "$T/ex3.tsv"
expect_exit 2 "$ZMPTUI" --batch --load "$U" --tip-up --export "$T/ex2"
grep_err "--export with --manoeuvre only" "--tip-up --export"

# ---- --output ----------------------------------------------------------------
expect_exit 0 "$ZMPTUI" --batch --load "$U" --tip-up --output "$T/tip.tsv"
check "--tip-up --output: 6 lines (header + 5 speeds)" test "$(wc -l <"$T/tip.tsv")" -eq 6
check "--tip-up --output: nothing on stdout" test ! -s "$T/out"

finish
