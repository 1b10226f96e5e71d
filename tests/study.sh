#!/bin/sh
# study.sh - the study front end end to end (doc/studies.md §3-§6): the
# listing of a 2 x 3 full factorial worked out by hand, every case's results
# equal to a plain --batch --set run of the same settings, collect's rows
# equal to the cases' results JSON (--full), resume (a complete case is
# never redone), --force, a case held by another process, a failed case
# that does not stop the study, a folder of another study refused, kill -9,
# the exports, and the usage errors.  The shard format's own cases (torn
# and lying records, two writers, another study's shard, split and
# interrupted runs) are tests/study_shards.sh.
#
# Needs: POSIX sh, awk, python3 (JSON, and fcntl for the claim check).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
if ! have python3; then
	echo "$me: SKIP: python3 is needed for the JSON checks" >&2
	exit 77
fi
export ZMPTUI_GNUPLOT=   # rendering is tested once, below


# A 2 x 3 full factorial: mass 2500, 2600 kg; speed 20, 25, 30 m/s.
cat >"$T/s.study" <<EOF
[study]
base = $U
design = full
[vary mass]
values = 2500 2600 kg     # two levels
[vary speed]
range = 20 .. 30 m/s
steps = 3
EOF

# ---- --list: case k = 3 i + j has mass[i], speed[j] (last key fastest) ----
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --list
awk 'BEGIN { split("2500 2600", m, " "); split("20 25 30", s, " ")
	for (k = 0; k < 6; k++)
		printf "%d\tmass=%s kg\tspeed=%s m/s\n", k, m[int(k / 3) + 1], s[k % 3 + 1] }' >"$T/want"
check "--list: six cases, last key fastest" cmp -s "$T/out" "$T/want"

# ---- run every case -------------------------------------------------------
D=$T/runs
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$D" -j 2
check "the run says what it did" grep -q 'cases 0-5: 6 run, 0 already complete, 0 failed' "$T/err"
check "no progress bar when stderr is not a terminal" sh -c "! grep -q 'study \\[' '$T/err'"
check "a few files, not a folder per case: study.cfg, claims, a shard per worker" \
	[ "$(ls "$D" | grep -c -v '\.shard$')" -eq 2 ] && [ "$(ls "$D" | grep -c '\.shard$')" -le 2 ] &&
	[ -f "$D/study.cfg" ] && [ -f "$D/claims" ]
# records (lines after a header) per case, over every shard of folder $1
records() { cat "$1"/*.shard | awk -F'\t' '!/^zmptui-study-shard/ { n[$1]++ }
	END { for (k = 0; k < '"${2:-6}"'; k++) printf "%d ", n[k] + 0; print "" }'; }
check "six records in the shards" [ "$(cat "$D"/*.shard | grep -c -v '^zmptui-study-shard')" -eq 6 ]

# --full: the same cases with a folder each (config.cfg, results.json)
DF=$T/full-runs
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$DF" -j 2 --full
n=0
for k in 0 1 2 3 4 5; do
	c=$DF/case-00000$k
	[ -f "$c/results.json" ] && [ -f "$c/config.cfg" ] && n=$((n + 1))
done
check "--full: every case folder has config.cfg and results.json" [ "$n" -eq 6 ]

# Case 4 (mass 2600 kg, speed 25 m/s) against a plain batch run of those
# settings; its resolved config loads and gives the same again.  --case 4
# --full on the folder without case folders rebuilds case 4's alone.
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$D" --case 4 --full
check "--case 4 --full rebuilds case 4's folder only" \
	[ -f "$D/case-000004/results.json" ] && [ "$(ls -d "$D"/case-* | wc -l)" -eq 1 ]
"$ZMPTUI" --batch --load "$U" --set mass=2600kg --set speed=25m/s --format json >"$T/b4.json"
"$ZMPTUI" --batch --load "$D/case-000004/config.cfg" --format json >"$T/c4.json"
python3 - "$T/b4.json" "$D/case-000004/results.json" "$T/c4.json" >"$T/chk" 2>&1 <<'EOF'
import json, sys
b, r, c = (json.load(open(f))["baseline"] for f in sys.argv[1:4])
print("ok" if b["metrics"] == r["metrics"] and b["points"] == r["points"] else "FAIL case 4 != --set run")
print("ok" if c["metrics"] == r["metrics"] else "FAIL case 4's config.cfg gives other results")
print("ok" if r["derived"]["mass"] == 2600 and r["test"]["speed"] == 25 else "FAIL case 4's settings")
EOF
tally "case 4" "$T/chk"
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$D" --case 4 --full
check "... and not again once it is there" [ "$(records "$D")" = "1 1 1 1 2 1 " ]

# ---- collect: rows equal the cases' results JSON --------------------------
expect_exit 0 "$ZMPTUI" --collect "$D"
cp "$T/out" "$T/table.tsv"
expect_exit 0 "$ZMPTUI" --collect "$D" --format json --output "$T/table.json"
expect_exit 0 "$ZMPTUI" --collect "$D" --format csv
cp "$T/out" "$T/table.csv"
python3 - "$DF" "$T/table.tsv" "$T/table.json" "$T/table.csv" >"$T/chk" 2>&1 <<'EOF'
import json, sys, csv
d, tsv, js, cs = sys.argv[1:5]
rows = [l.rstrip("\n").split("\t") for l in open(tsv)]
hdr = rows[0]
# the metric columns: every metric key of a case's own results, in order
# (doc/output.md §1, §5), the table's settings and status around them
names = list(json.load(open(d + "/case-000000/results.json"))["baseline"]["metrics"])
print("ok" if hdr == ["case", "mass", "speed"] + names + ["status"] else "FAIL header %s" % hdr)
mass, speed = [2500, 2600], [20, 25, 30]
J = json.load(open(js))
for k in range(6):
    m = json.load(open("%s/case-%06d/results.json" % (d, k)))["baseline"]["metrics"]
    r = dict(zip(hdr, rows[k + 1]))
    good = r["case"] == str(k) and r["status"] == "ok" and \
        float(r["mass"]) == mass[k // 3] and float(r["speed"]) == speed[k % 3] and \
        all((r[n] == "" and m[n] is None) or (r[n] != "" and float(r[n]) == m[n]) for n in names)
    print("ok" if good else "FAIL tsv row %d: %s" % (k, rows[k + 1]))
    c = J["cases"][k]
    good = c["case"] == k and c["status"] == "ok" and c["metrics"] == m and \
        c["settings"] == {"mass": mass[k // 3], "speed": speed[k % 3]}
    print("ok" if good else "FAIL json case %d: %s" % (k, c))
print("ok" if J["missing"] == [] and J["failed"] == [] and J["study"]["cases"] == 6 else "FAIL json lists")
c = list(csv.reader(open(cs)))
print("ok" if c == rows else "FAIL csv differs from tsv")
EOF
tally "collect" "$T/chk"

# ---- resume: complete cases stay ---------------------------------------------
check "one record a case (two for the rebuilt case 4)" [ "$(records "$D")" = "1 1 1 1 2 1 " ]
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$D"
check "resume of a complete folder: nothing run" grep -q '0 run, 6 already complete' "$T/err"
check "... and nothing written" [ "$(records "$D")" = "1 1 1 1 2 1 " ]
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$D" --case 1 --force
check "--force reruns a complete case" [ "$(records "$D")" = "1 2 1 1 2 1 " ]
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$D" --cases 4-5
check "--cases 4-5 on a complete folder: both skipped" grep -q '0 run, 2 already complete' "$T/err"
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$D" --cases 3-99
check "--cases past the last case stops at it" grep -q 'cases 3-5' "$T/err"
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --output "$D" --case 6
check "--case past the end: says the range" grep -q 'the study has cases 0-5' "$T/err"
expect_exit 0 "$ZMPTUI" --collect "$D"
check "collect after --force and a rebuild: the same table" cmp -s "$T/out" "$T/table.tsv"

# ---- a case another process holds is skipped, nothing written -------------
# the claim is a write lock on byte N of DIR/claims (doc/studies.md §4)
M=$T/held
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$M" --cases 0-4
python3 - "$M/claims" "$ZMPTUI" --study "$T/s.study" --output "$M" --case 5 \
	>"$T/out" 2>"$T/err" <<'EOF'
import fcntl, os, subprocess, sys
fd = os.open(sys.argv[1], os.O_RDWR)
fcntl.lockf(fd, fcntl.LOCK_EX | fcntl.LOCK_NB, 1, 5, os.SEEK_SET)
sys.exit(subprocess.call(sys.argv[2:]))
EOF
check "a claimed case is left to its holder (exit 0)" [ $? -eq 0 ]
check "... and says so" grep -q '1 left to another process' "$T/err"
check "... and writes no record" [ "$(records "$M")" = "1 1 1 1 1 0 " ]
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$M" --case 5
check "once released, the case runs" [ "$(records "$M")" = "1 1 1 1 1 1 " ]

# ---- collect names missing cases -----------------------------------------
G=$T/gap
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$G" --cases 0-1
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$G" --cases 3-5
expect_exit 1 "$ZMPTUI" --collect "$G"
check "collect: a missing case is named" grep -q '1 of 6 cases missing: 2$' "$T/err"
check "collect: its row says missing" grep -q '^2	2500	30	.*	missing$' "$T/out"

# ---- a folder of another study is refused --------------------------------
sed 's/2500 2600/2500 2700/' "$T/s.study" >"$T/other.study"
expect_exit 2 "$ZMPTUI" --study "$T/other.study" --output "$D" --case 0
check "another study's folder is refused" grep -q "holds another study's cases" "$T/err"
mkdir "$T/full"; echo x >"$T/full/notes.txt"
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --output "$T/full"
check "a folder with other files is refused" grep -q 'not empty and not a study folder' "$T/err"

# ---- a failed case writes its error; the study goes on -------------------
# K_phi = 5000 N*m/rad < m_s g h_s (2050 * 9.80665 * 0.3353 = 6741): unstable
cat >"$T/f.study" <<EOF
[study]
base = $U
[vary roll_stiffness]
values = 5000 70450 N*m/rad
EOF
F=$T/fail
expect_exit 1 "$ZMPTUI" --study "$T/f.study" --output "$F" --full
check "the unstable case's error is written" grep -qi 'unstable' "$F/case-000000/error.txt"
check "... and no results.json" [ ! -f "$F/case-000000/results.json" ]
check "... and a record saying failed, with the error" grep -q '^0	failed	.*unstable' "$F"/*.shard
check "the other case ran" grep -q '^1	ok	' "$F"/*.shard
check "the failure is on stderr" grep -q 'case 0: .*unstable' "$T/err"
expect_exit 1 "$ZMPTUI" --study "$T/f.study" --output "$F"
check "a failed case is not rerun (it is complete), exit still 1" grep -q '0 run, 2 already complete, 1 failed' "$T/err"
expect_exit 1 "$ZMPTUI" --collect "$F" --format json
check "collect names the failed case" grep -q 'case 0 failed: .*unstable' "$T/err"
python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
c = j["cases"][0]
print("ok" if c["status"] == "failed" and "unstable" in c["error"] and j["failed"] == [0]
      and "metrics" not in c else "FAIL failed case in json: %s" % c)' "$T/out" >"$T/chk" 2>&1
tally "collect json, failed" "$T/chk"

# ---- kill -9 in the middle, then resume ------------------------------------
cat >"$T/k.study" <<EOF
[study]
base = $U
[vary mass]
range = 2400 .. 2700 kg
steps = 400
EOF
K=$T/kill
"$ZMPTUI" --study "$T/k.study" --output "$K" -j 2 >/dev/null 2>&1 &
pid=$!
sleep 0.5
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
nb=$(cat "$K"/*.shard 2>/dev/null | grep -v '^zmptui-study-shard' | grep -c '	[0-9a-f]\{8\}$')
expect_exit 0 "$ZMPTUI" --study "$T/k.study" --output "$K" -j 2
check "after kill -9: the rerun ran the rest ($nb were done)" grep -q "$((400 - nb)) run, $nb already complete" "$T/err"
expect_exit 0 "$ZMPTUI" --collect "$K"
check "after kill -9: all 400 cases collect as ok" [ "$(grep -c '	ok$' "$T/out")" -eq 400 ]
check "after kill -9: no finished case was redone (one record each)" \
	[ "$(records "$K" 400 | tr ' ' '\n' | grep -c '^1$')" -eq 400 ]

# ---- exports: effects and the carpet ----------------------------------------
expect_exit 0 "$ZMPTUI" --collect "$D" --export "$T/ex" --metric notch_freq_hz
check "export: effects.tsv, carpet.dat and carpet.gp" \
	[ -f "$T/ex/effects.tsv" ] && [ -f "$T/ex/carpet.dat" ] && [ -f "$T/ex/carpet.gp" ]
check "export without gnuplot says how to render" grep -q 'gnuplot carpet.gp' "$T/err"
python3 - "$DF" "$T/ex" >"$T/chk" 2>&1 <<'EOF'
import json, sys
d, ex = sys.argv[1:3]
m = [json.load(open("%s/case-%06d/results.json" % (d, k)))["baseline"]["metrics"] for k in range(6)]
# a null metric (critical_speed_m_s of an understeering truck) has no effect
mean = lambda ks, n: None if any(m[k][n] is None for k in ks) else sum(m[k][n] for k in ks) / len(ks)
sub = lambda a, b: None if a is None or b is None else a - b
eff = {"mass": lambda n: sub(mean([3, 4, 5], n), mean([0, 1, 2], n)),
       "speed": lambda n: sub(mean([2, 5], n), mean([0, 3], n))}
rows = [l.rstrip("\n").split("\t") for l in open(ex + "/effects.tsv")]
hdr = rows[0]
keys = [r[1] for r in rows[1:]]
want = sorted(eff, key=lambda k: -abs(eff[k]("notch_freq_hz")))
print("ok" if keys == want else "FAIL ranking %s, want %s" % (keys, want))
for r in rows[1:]:
    for n, v in zip(hdr[2:], r[2:]):
        w = eff[r[1]](n)
        good = (v == "" and w is None) or (w is not None and v != "" and abs(float(v) - w) <= 1e-9 * (1 + abs(w)))
        if not good:
            print("FAIL effect of %s on %s: %s, want %r" % (r[1], n, v, w))
print("ok effects")
# the carpet: one case per grid cell, x = mass, y = speed
cells = [l.split() for l in open(ex + "/carpet.dat") if l.strip() and not l.startswith("#")]
good = len(cells) == 6
for k, c in enumerate(cells):
    good = good and float(c[0]) == [2500, 2600][k // 3] and float(c[1]) == [20, 25, 30][k % 3] \
        and abs(float(c[2]) - m[k]["notch_freq_hz"]) <= 1e-9
print("ok" if good else "FAIL carpet cells %s" % cells)
EOF
tally "exports" "$T/chk"
if have gnuplot; then
	ZMPTUI_GNUPLOT=gnuplot "$ZMPTUI" --collect "$D" --export "$T/ex2" >"$T/out" 2>"$T/err"
	check "export with gnuplot: exit 0" [ $? -eq 0 ]
	check "export with gnuplot: carpet.png rendered" [ -s "$T/ex2/carpet.png" ]
	check "export with gnuplot: carpet.svg rendered" [ -s "$T/ex2/carpet.svg" ]
fi
expect_exit 2 "$ZMPTUI" --collect "$D" --export "$T/ex"
check "export into a full folder is refused" grep -q 'not empty' "$T/err"
expect_exit 1 "$ZMPTUI" --collect "$F" --export "$T/ex3"
check "one varied key: effects only, said so" grep -q 'one varied key: effects.tsv only' "$T/err"
check "... effects.tsv holds its one key" grep -q '^1	roll_stiffness	' "$T/ex3/effects.tsv"
expect_exit 2 "$ZMPTUI" --collect "$D" --export "$T/ex4" --metric nope
expect_exit 2 "$ZMPTUI" --collect "$D" --export "$T/ex4" --over mass
expect_exit 2 "$ZMPTUI" --collect "$D" --export "$T/ex4" --over mass,mass

# ---- lhs: each key one case per stratum, from the listing ------------------
cat >"$T/l.study" <<EOF
[study]
base = $U
design = lhs
samples = 20
seed = 1
[vary mass]
range = 2400 .. 2800 kg
[vary cg_height]
range = 0.7 .. 0.8 m
EOF
expect_exit 0 "$ZMPTUI" --study "$T/l.study" --list
awk -F'\t' '{ sub(/^mass=/, "", $2); sub(/^cg_height=/, "", $3)
	a[int(($2 + 0 - 2400) / 400 * 20)]++; b[int(($3 + 0 - 0.7) / 0.1 * 20)]++ }
	END { bad = NR != 20
	      for (k = 0; k < 20; k++) if (a[k] != 1 || b[k] != 1) bad = 1
	      print bad ? "FAIL strata" : "ok" }' "$T/out" >"$T/chk"
tally "lhs strata" "$T/chk"
"$ZMPTUI" --study "$T/l.study" --list >"$T/l2"
check "lhs: the same listing every time" cmp -s "$T/out" "$T/l2"
expect_exit 0 "$ZMPTUI" --study "$T/l.study" --output "$T/lhs"
expect_exit 0 "$ZMPTUI" --collect "$T/lhs" --export "$T/lex"
check "lhs carpet: the samples as they are, 20 rows" \
	[ "$(grep -c -v '^#' "$T/lex/carpet.dat")" -eq 20 ]
check "lhs carpet: gridded with widths per axis" grep -q '^set dgrid3d 40,40 gauss ' "$T/lex/carpet.gp"
if have gnuplot; then
	ZMPTUI_GNUPLOT=gnuplot "$ZMPTUI" --collect "$T/lhs" --export "$T/lex2" >"$T/out" 2>"$T/err"
	check "lhs carpet renders" [ -s "$T/lex2/carpet.png" ]
fi

# ---- the progress bar, when stderr is a terminal ----------------------------
if have script; then
	script -qec "'$ZMPTUI' --study '$T/s.study' --output '$T/bar' -j 2" /dev/null >"$T/tty" 2>&1
	check "on a terminal: a progress bar" grep -q 'study \[##############################\] 6/6 cases, 0 failed' "$T/tty"
else
	echo "$me: note: script(1) not found, the progress bar is not checked"
fi

# ---- the bundled example: a relative base, run from elsewhere --------------
E=$T/example
(cd "$T" && "$ZMPTUI" --study "$EXAMPLES/gmc2500.study" --output example --case 3 --full) \
	>"$T/out" 2>"$T/err"
check "example study, case 3: exit 0" [ $? -eq 0 ]
"$ZMPTUI" --batch --load "$EXAMPLES/gmc2500-loaded.cfg" --set roll_stiffness=50000N*m/rad \
	--set payload.rack.height=1.8m --format json >"$T/e3.json"
(cd / && "$ZMPTUI" --batch --load "$E/case-000003/config.cfg" --format json) >"$T/c3.json"
python3 - "$T/e3.json" "$E/case-000003/results.json" "$T/c3.json" >"$T/chk" 2>&1 <<'EOF2'
import json, sys
b, r, c = (json.load(open(f))["baseline"] for f in sys.argv[1:4])
print("ok" if b["points"] == r["points"] == c["points"] else "FAIL example case 3 differs")
EOF2
tally "example case 3" "$T/chk"

# ---- bad input and usage ---------------------------------------------------
printf '[study]\nbase = %s\n[vary mass]\nvalues =\n' "$U" >"$T/bad.study"
expect_exit 2 "$ZMPTUI" --study "$T/bad.study" --list
check "a bad study: FILE:LINE: key" grep -q "bad.study:4: mass: values: empty" "$T/err"
printf '[study]\nbase = nowhere.cfg\n[vary mass]\nvalues = 1\n' >"$T/nobase.study"
expect_exit 2 "$ZMPTUI" --study "$T/nobase.study" --list
check "a missing base is named" grep -q 'nobase.study: base: .*nowhere.cfg' "$T/err"
expect_exit 2 "$ZMPTUI" --study "$T/s.study"
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --list --output "$T/x"
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --collect "$D"
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --output "$T/x" --case 1x
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --output "$T/x" --cases 3-1
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --output "$T/x" --case 1 --case 2
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --output "$T/x" --format json
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --batch --list
expect_exit 2 "$ZMPTUI" --collect "$D" --list
expect_exit 2 "$ZMPTUI" --collect "$D" --metric peak_gain_db
expect_exit 2 "$ZMPTUI" --collect "$T/nothing"
check "collect of a non-study folder says so" grep -q 'not a study folder' "$T/err"

finish
