#!/bin/sh
# batch.sh - drive the real zmptui binary in --batch mode end to end
# (doc/output.md §2).  Expected values are derived here, independently of
# the program: the folding formulas (doc/physics.md §5) worked by hand in
# awk, the characteristic polynomial of M^-1 A (doc/physics.md §2), margins
# and metrics recomputed from the points.  Nothing is compared against
# pasted output.
#
# Needs: POSIX sh, awk.  python3 (for the JSON checks) is optional: without it
# those checks are skipped and said so.

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
L=$EXAMPLES/gmc2500-loaded.cfg
VERSION=$(sed -n 's/^AC_INIT(\[zmptui\], *\[\([^]]*\)\].*/\1/p' "$top_srcdir/configure.ac")
[ -n "$VERSION" ] || VERSION=0.1.0
PY=
if have python3 && python3 -c 'import json' 2>/dev/null; then
	PY=python3
else
	echo "$me: note: python3 not found, JSON checks skipped"
fi


# pyrun DESC ARGS...: run the JSON checker; a traceback is a failure.
pyrun() {
	_d=$1
	shift
	$PY "$T/jcheck.py" "$@" >"$T/chk" 2>"$T/chk.err"
	tally "$_d" "$T/chk"
	if [ -s "$T/chk.err" ]; then
		fail "$_d: the checker failed"
		show "$T/chk.err"
	fi
}

# awkcheck DESC FILE PROGRAM [awk options...]: run an awk checker on FILE.
awkcheck() {
	_d=$1 _f=$2 _p=$3
	shift 3
	awk "$@" "$_p" "$_f" >"$T/chk" 2>"$T/chk.err"
	tally "$_d" "$T/chk"
}

Z() {
	"$ZMPTUI" "$@"
}

# ---------------------------------------------------------------------------
# 1. Exit status, and where the words go.

expect_exit 0 Z --batch --load "$U" && cp "$T/out" "$T/u.tsv"
[ -s "$T/err" ] && fail "unladen example: stderr not empty" "$(head -c 200 "$T/err")"
expect_exit 0 Z --batch --load "$L" && cp "$T/out" "$T/l.tsv"

for args in "--bogus" "--batch --load $U --format xml" "--batch --load $U -j 0" \
	"--batch --load $U -j abc" "--batch" "--batch --format json" \
	"--batch --load $U extra" "--batch --load $U --set mass" \
	"--batch --load $U --set no_such_key=1" "--batch --load $U --set mass=heavy" \
	"--batch --load $U --set mass=-5kg" "--batch --load $U --load" \
	"--batch --load $T/missing.cfg" "--set mass=2600kg --load $U"; do
	# shellcheck disable=SC2086 # word splitting wanted: no path has spaces
	expect_exit 2 Z $args
	expect_quiet_failure "zmptui $args"
done
run Z --batch --load "$U" --set no_such_key=1
grep_err no_such_key "--set unknown key"
run Z --batch --load "$U" --set mas=2600kg
grep_err "zmptui: --set: mas: unknown key (did you mean mass?)" "--set names the key it nearly is"
run Z --batch --load "$U" --set tyre.frction=0.8
grep_err "tyre.frction: unknown key (did you mean tyre.friction?)" "--set: a section's key too"
run Z --batch --load "$U" --set mass=heavy
grep_err mass "--set bad value"
run Z --batch --load "$T/missing.cfg"
grep_err "$T/missing.cfg" "missing file"

# A config error: FILE:LINE: naming the key.
printf '[vehicle]\nname = broken\nmass = 2553 kg\nmass = 12 parsecs\n' >"$T/dup.cfg"
printf '# a comment\n\n[vehicle]\nmass = 2553 kg\nsprung_mass = 2050 lb*ft^2\n' >"$T/unit.cfg"
for f in dup unit; do
	expect_exit 2 Z --batch --load "$T/$f.cfg"
	expect_quiet_failure "config error $f.cfg"
done
run Z --batch --load "$T/dup.cfg"
grep_err "$T/dup.cfg:4:" "duplicate key"
run Z --batch --load "$T/unit.cfg"
grep_err "$T/unit.cfg:5:" "wrong unit in a file"
grep_err "sprung_mass" "wrong unit in a file"

# Unstable: K_phi below m_s g h_s.
expect_exit 2 Z --batch --load "$U" --set roll_stiffness=5000
expect_quiet_failure "unstable vehicle"
grep_err "roll" "unstable vehicle names the roll mode"
# Unsettleable: no roll damping and soft tyres leave a mode decaying so
# slowly that settling to 1e-8 would take hours of simulated time.
expect_exit 2 Z --batch --load "$U" --set roll_damping=0 \
	--set cornering_stiffness_front=1000 --set cornering_stiffness_rear=1000
expect_quiet_failure "unsettleable vehicle"
# A computation failure: 60 deg of steer at 40 m/s tips the truck over.
TIP="--set speed=40 --set steer_amplitude=60 --set f_max=1.1 --set f_min=1 --set points=2"
# shellcheck disable=SC2086
expect_exit 1 Z --batch --load "$U" $TIP
expect_quiet_failure "tip-over"
grep_err "f = 1 Hz" "tip-over names the frequency"

# --help, --version: stdout, exit 0, nothing on stderr.
expect_exit 0 Z --help
check "--help prints a Usage: line on stdout" grep -q '^Usage: zmptui' "$T/out"
check "--help: stderr empty" test ! -s "$T/err"
expect_exit 0 Z --version
check "--version prints 'zmptui $VERSION'" grep -qx "zmptui $VERSION" "$T/out"
check "--version: stderr empty" test ! -s "$T/err"

# ---------------------------------------------------------------------------
# 2. Formats: TSV, CSV, JSON.

PART1="freq_hz gain_db phase_deg lin_gain_db lin_phase_deg margin peak_margin"
# the tyre-load columns, after all of the original ones (doc/output.md §5)
TYRE="cop_gain_db cop_phase_deg lin_cop_gain_db lin_cop_phase_deg peak_ltr lift_time_s settled settle_residual spun lift_by lift_wheel"
HDR="$PART1 $TYRE"
VHDR="$PART1"
for k in $PART1; do VHDR="$VHDR variant_$k"; done
VHDR="$VHDR delta_gain_db delta_phase_deg $TYRE"
for k in $TYRE; do VHDR="$VHDR variant_$k"; done

# tablecheck DESC FILE SEP HEADER ROWS: header exactly HEADER (words joined
# by SEP), ROWS data rows, each with as many fields, every field a finite
# number written in the C locale.
TABLE_AWK='
NR == 1 {
	want = hdr; gsub(/ /, sep, want)
	if ($0 != want) print "FAIL header is \"" $0 "\", expected \"" want "\""
	else print "ok header"
	nf = split(hdr, h, " ")
	next
}
{
	rows++
	if (NF != nf) { print "FAIL row " NR - 1 " has " NF " fields, expected " nf; bad++; next }
	for (i = 1; i <= NF; i++)
		if (h[i] ~ /lift_(time_s|by|wheel)$/) {   # empty: no lift; words
			if ($i !~ /^(|-?[0-9]+(\.[0-9]+)?([eE][-+][0-9]+)?|zmp|load|left|right|front-left|front-right|rear-left|rear-right)$/) {
				print "FAIL row " NR - 1 " " h[i] " = \"" $i "\""; bad++
			}
		} else if ($i !~ /^-?[0-9]+(\.[0-9]+)?([eE][-+][0-9]+)?$/) {
			print "FAIL row " NR - 1 " " h[i] " = \"" $i "\" is not a finite C-locale number"
			bad++
		}
}
END {
	if (rows != nrows) print "FAIL " rows + 0 " data rows, expected " nrows
	else print "ok rows"
	if (!bad) print "ok fields"
}'
tablecheck() {
	awkcheck "$1" "$2" "$TABLE_AWK" -F "$3" -v sep="$3" -v hdr="$4" -v nrows="$5"
}

tablecheck "TSV unladen" "$T/u.tsv" "	" "$HDR" 30
expect_exit 0 Z --batch --load "$U" --format tsv
check "--format tsv is the default" cmp -s "$T/out" "$T/u.tsv"
expect_exit 0 Z --batch --load "$U" --format csv && cp "$T/out" "$T/u.csv"
tablecheck "CSV unladen" "$T/u.csv" "," "$HDR" 30
check "CSV and TSV carry the same numbers" sh -c "tr ',' '\t' <'$T/u.csv' | cmp -s - '$T/u.tsv'"
expect_exit 0 Z --batch --load "$U" --variant "$L" && cp "$T/out" "$T/ul.tsv"
tablecheck "TSV with variant" "$T/ul.tsv" "	" "$VHDR" 30
expect_exit 0 Z --batch --load "$U" --variant "$L" --format csv
tablecheck "CSV with variant" "$T/out" "," "$VHDR" 30

# Locale: numbers stay C-locale whatever the environment says.
loc=$(locale -a 2>/dev/null | grep -i -E '^(de_DE|fr_FR|nl_NL|it_IT|es_ES|pt_BR|ru_RU)\.utf-?8$' | head -n 1)
[ -n "$loc" ] || loc=de_DE.UTF-8  # not installed: still must not matter
run env LC_ALL="$loc" LC_NUMERIC="$loc" LANG="$loc" "$ZMPTUI" --batch --load "$U" --variant "$L"
check "LC_ALL=$loc: same table as in the C locale" cmp -s "$T/out" "$T/ul.tsv"
run env LC_ALL="$loc" LC_NUMERIC="$loc" "$ZMPTUI" --batch --load "$U" --format csv
tablecheck "CSV under LC_ALL=$loc" "$T/out" "," "$HDR" 30

expect_exit 0 Z --batch --load "$U" --format json && cp "$T/out" "$T/u.json"
expect_exit 0 Z --batch --load "$U" --variant "$L" --format json -j 2 && cp "$T/out" "$T/ul.json"

# -j 1 and -j 2: identical bytes.
expect_exit 0 Z --batch --load "$U" --variant "$L" --format json -j 1
check "-j 1 and -j 2 give identical JSON" cmp -s "$T/out" "$T/ul.json"
expect_exit 0 Z --batch --load "$U" -j 1
check "-j 1 and the default give identical TSV" cmp -s "$T/out" "$T/u.tsv"

# ---------------------------------------------------------------------------
# 3. Values, against independent computation.

# Payload folding (doc/physics.md §5), worked by hand for the loaded example
# (the example's own numbers, copied from the example file's listing,
# doc/physics.md §6, not from the program).
run Z --batch --check --load "$L"
check "--check on the loaded example exits 0" test "$rc" -eq 0
cp "$T/out" "$T/l.check"
awkcheck "derived, loaded example (doc/physics.md §5)" "$T/l.check" '
BEGIN {
	m = 2553; ms = 2050; a = 1.416; b = 1.924; T = 1.70; h = 0.747
	hR = 0.50; hu = 0.387; Ixx = 1100; Iyy = 4800; Izz = 6400; Ixz = 0
	mk = 784; xk = -1.524; zk = 1.6; Ixxk = 163; Iyyk = 0; Izzk = 300
	mu = m - ms
	zs = (m * h - mu * hu) / ms
	m2 = m + mk; ms2 = ms + mk
	s = mk * xk / m2
	h2 = (m * h + mk * zk) / m2
	xs2 = mk * xk / ms2
	zs2 = (ms * zs + mk * zk) / ms2
	hs2 = zs2 - hR
	Ixx2 = Ixx + ms * (zs2 - zs)^2 + mk * (zk - zs2)^2 + Ixxk
	Ixz2 = Ixz + ms * (0 - xs2) * (zs - zs2) + mk * (xk - xs2) * (zk - zs2)
	Iyy2 = Iyy + m * (s^2 + (h2 - h)^2) + mk * ((xk - s)^2 + (zk - h2)^2) + Iyyk
	Izz2 = Izz + m * s^2 + mk * (xk - s)^2 + Izzk
	e["mass"] = m2;            e["sprung_mass"] = ms2
	e["cg_height"] = h2;       e["h_s"] = hs2
	e["roll_inertia"] = Ixx2;  e["roll_inertia_axis"] = Ixx2 + ms2 * hs2^2
	e["pitch_inertia"] = Iyy2; e["yaw_inertia"] = Izz2
	e["product_inertia_xz"] = Ixz2
	e["cg_to_front_axle"] = a - s; e["cg_to_rear_axle"] = b + s
	e["ssf"] = T / (2 * h2)
	FS = "\t"
}
NR > 1 { got[$1] = $2 }
END {
	for (k in e) {
		if (!(k in got)) { print "FAIL " k " missing from --check"; continue }
		d = got[k] - e[k]; if (d < 0) d = -d
		r = e[k] < 0 ? -e[k] : e[k]
		if (d > 1e-9 * r + 1e-12) printf "FAIL %s = %s, expected %.12g\n", k, got[k], e[k]
		else print "ok " k
	}
	if (got["mass"] != 3337) print "FAIL mass line is " got["mass"] ", expected 3337"
	else print "ok mass 3337"
}'
# --check does not sweep.
check "--check prints no point rows" sh -c "! grep -q '^[0-9]' '$T/l.check'"
check "--check has no freq_hz header" sh -c "! grep -q freq_hz '$T/l.check'"
check "--check prints the mass line" grep -q '^mass	3337$' "$T/l.check"
run Z --batch --check --load "$T/dup.cfg"
check "--check with a bad config exits 2" test "$rc" -eq 2
expect_quiet_failure "--check bad config"
run Z --batch --check --load "$U" --format json
check "--check --format json exits 0" test "$rc" -eq 0
check "--check --format json has no points" sh -c "! grep -q '\"points\": \\[' '$T/out'"

# margin = 2 |G| delta0 / T, delta0 = 1 deg, T = 1.70 m.
awkcheck "margin from gain_db" "$T/u.tsv" '
NR > 1 {
	want = 2 * exp($2 / 20 * log(10)) * (atan2(0, -1) / 180) / 1.70
	d = $6 - want; if (d < 0) d = -d
	if (d > 1e-9 * want) { printf "FAIL f = %s Hz: margin %s, expected %.12g\n", $1, $6, want; bad++ }
	if ($7 < 0.78 * $6) { printf "FAIL f = %s Hz: peak_margin %s below pi/4 margin\n", $1, $7; bad++ }
}
END { if (!bad) print "ok margin" }' -F '	'
awkcheck "margin from gain_db, loaded" "$T/l.tsv" '
NR > 1 {
	want = 2 * exp($2 / 20 * log(10)) * (atan2(0, -1) / 180) / 1.70
	d = $6 - want; if (d < 0) d = -d
	if (d > 1e-9 * want) { printf "FAIL f = %s Hz: margin %s, expected %.12g\n", $1, $6, want; bad++ }
}
END { if (!bad) print "ok margin" }' -F '	'

# The grid: 30 points log-spaced from 0.1 to 3 Hz, both ends included.
awkcheck "frequency grid" "$T/u.tsv" '
NR > 1 {
	i = NR - 2; want = 0.1 * exp(i / 29 * log(30))
	d = $1 - want; if (d < 0) d = -d
	if (d > 1e-10 * want) { printf "FAIL point %d: %s Hz, expected %.12g\n", i, $1, want; bad++ }
}
END { if (!bad) print "ok grid" }' -F '	'

# Variant minus baseline at equal grids; the loaded truck vs doc/physics.md §6.
awkcheck "delta columns" "$T/ul.tsv" '
NR > 1 {
	if ($8 != $1) { print "FAIL row " NR - 1 ": variant_freq_hz " $8 " != freq_hz " $1; bad++ }
	d = $15 - ($9 - $2); if (d < 0) d = -d
	if (d > 1e-8) { printf "FAIL f = %s: delta_gain_db %s, expected %.12g\n", $1, $15, $9 - $2; bad++ }
	w = $10 - $3
	while (w > 180) w -= 360
	while (w <= -180) w += 360
	d = $16 - w; if (d < 0) d = -d
	if (d > 1e-8) { printf "FAIL f = %s: delta_phase_deg %s, expected %.12g\n", $1, $16, w; bad++ }
	if ($16 <= -180 || $16 > 180) { print "FAIL delta_phase_deg " $16 " outside (-180, 180]"; bad++ }
	if (NR == 2) { bdc = $2; vdc = $9 }
	if (NR == 2 || $2 < bmin) { bmin = $2; bnotch = $1 }
	if (NR == 2 || $9 < vmin) { vmin = $9; vnotch = $1 }
}
END {
	if (!bad) print "ok delta"
	if (vdc - bdc > 3) print "ok dc gain up"
	else printf "FAIL loaded dc gain %s dB not > 3 dB above unladen %s dB\n", vdc, bdc
	if (vnotch < bnotch) print "ok notch lower"
	else printf "FAIL loaded notch at %s Hz not below unladen notch at %s Hz\n", vnotch, bnotch
}' -F '	'

# Small amplitude: simulated = analytic (doc/physics.md §4.6), for both
# examples.
# 1e-5 rad in degrees.
SMALL_PROG='
NR > 1 {
	d = $2 - $4; if (d < 0) d = -d
	if (d > 0.001) { printf "FAIL f = %s Hz: gain %s vs analytic %s dB\n", $1, $2, $4; bad++ }
	p = $3 - $5
	while (p > 180) p -= 360
	while (p <= -180) p += 360
	if (p < 0) p = -p
	if (p > 0.01) { printf "FAIL f = %s Hz: phase %s vs analytic %s deg\n", $1, $3, $5; bad++ }
	r = ($7 - $6) / $6; if (r < 0) r = -r
	if (r > 1e-3) { printf "FAIL f = %s Hz: peak_margin %s vs margin %s (pure sine)\n", $1, $7, $6; bad++ }
}
END { if (!bad) print "ok small amplitude" }'
expect_exit 0 Z --batch --load "$U" --set steer_amplitude=0.00057295779513 && cp "$T/out" "$T/small.tsv"
tablecheck "TSV at 1e-5 rad" "$T/small.tsv" "	" "$HDR" 30
awkcheck "simulated vs analytic at 1e-5 rad" "$T/small.tsv" "$SMALL_PROG" -F '	'
expect_exit 0 Z --batch --load "$L" --set steer_amplitude=0.00057295779513 && cp "$T/out" "$T/small-l.tsv"
awkcheck "simulated vs analytic at 1e-5 rad, loaded" "$T/small-l.tsv" "$SMALL_PROG" -F '	'
# ... and the analytic columns do not depend on the amplitude.
cut -f1,4,5 "$T/u.tsv" >"$T/u.tsv.lin"
cut -f1,4,5 "$T/small.tsv" >"$T/small.tsv.lin"
awk -F '	' '
FNR == NR { a[FNR] = $0; next }
FNR > 1 {
	split(a[FNR], x, "\t")
	if (x[1] != $1) { print "FAIL grids differ"; bad++; next }
	for (i = 2; i <= 3; i++) {
		d = x[i] - $i; if (d < 0) d = -d
		if (d > 1e-9) { printf "FAIL f = %s: lin column %d %s vs %s\n", $1, i, x[i], $i; bad++ }
	}
}
END { if (!bad) print "ok lin unchanged" }' "$T/u.tsv.lin" "$T/small.tsv.lin" >"$T/chk" 2>"$T/chk.err"
tally "analytic columns vs amplitude" "$T/chk"

# ---------------------------------------------------------------------------
# 4. --set

run Z --batch --check --load "$U" --set mass=2600kg
check "--set mass=2600kg exits 0" test "$rc" -eq 0
check "--set mass=2600kg: derived mass 2600" grep -q '^mass	2600$' "$T/out"
run Z --batch --check --load "$U" --set "mass=2600 kg"
check "--set 'mass=2600 kg' (space before the unit)" grep -q '^mass	2600$' "$T/out"
run Z --batch --check --load "$L" --set mass=2600kg
check "--set mass=2600kg on loaded: 2600 + 784" grep -q '^mass	3384$' "$T/out"
run Z --batch --check --load "$L" --set payload.rack.mass=800kg
check "--set payload.rack.mass=800kg exits 0" test "$rc" -eq 0
check "--set payload.rack.mass=800kg: derived mass 3353" grep -q '^mass	3353$' "$T/out"
run Z --batch --check --load "$U" --set mass=5700lb
check "--set mass=5700lb: 2585.48 kg" grep -q '^mass	2585\.4' "$T/out"
for kv in mass=2m speed=3kg track_width=1.7deg payload.rack.height=1.6Hz; do
	f=$U
	case $kv in payload.*) f=$L ;; esac
	expect_exit 2 Z --batch --load "$f" --set "$kv"
	expect_quiet_failure "--set $kv"
	grep_err "${kv%%=*}" "--set $kv (wrong kind of unit) names the key"
done
expect_exit 2 Z --batch --load "$U" --set payload.nosuch.mass=800kg
expect_quiet_failure "--set on a payload that does not exist"

# Relative edits: in the unit the line uses.  Hand products: 2553 * 1.1,
# 2553 * 0.95, 70450 * 0.9; the speed 22.35 m/s * 1.025 in JSON below.
run Z --batch --check --load "$U" --set mass=+10%
check "--set mass=+10%: 2808.3" grep -q '^mass	2808\.3	*$' "$T/out"
run Z --batch --check --load "$U" --set "mass=-5 %"
check "--set 'mass=-5 %': 2425.35" grep -q '^mass	2425\.35$' "$T/out"
run Z --batch --check --load "$U" --set mass=2600kg --set mass=+10%
check "--set mass=2600kg --set mass=+10%: in order, 2860" grep -q '^mass	2860$' "$T/out"
for kv in mass=10% "mass=+10% kg" name=+10% spacing=+10% bank_angle=+10% mass=-100% \
	cg_height=+0.1m; do
	expect_exit 2 Z --batch --load "$U" --set "$kv"
	expect_quiet_failure "--set $kv"
	grep_err "--set: ${kv%%=*}: " "--set $kv names the key"
done
run Z --batch --load "$U" --set mass=10%
grep_err "needs its sign: +10% or -10%" "--set mass=10%: says why"
run Z --batch --load "$U" --set cg_height=+0.1m
grep_err "'+0.1m' is ambiguous: write 0.1m to set the value" "--set cg_height=+0.1m: says why"

# Spellings of the units (each one's factor in tests/test_units.c): the
# derived values do not show stiffness, so the JSON check below reads the
# roll stiffness back through the eigenvalues' route: same run, same output.
run Z --batch --load "$U" --format json --set "roll_stiffness=1229.6 N*m/deg"
cp "$T/out" "$T/k-table.json"
for u in Nm/deg N.m/deg N-m/deg "N m/deg" "N·m/deg" "Nm/°"; do
	run Z --batch --load "$U" --format json --set "roll_stiffness=1229.6 $u"
	check "--set roll_stiffness=1229.6 $u = 1229.6 N*m/deg" cmp -s "$T/out" "$T/k-table.json"
done
run Z --batch --load "$U" --format json --set speed=90km/h
cp "$T/out" "$T/v-table.json"
for u in kph kmh km/hr; do
	run Z --batch --load "$U" --format json --set "speed=90$u"
	check "--set speed=90$u = 90 km/h" cmp -s "$T/out" "$T/v-table.json"
done
run Z --batch --check --load "$U" --set "speed=90 KPH"
grep_err "units are case-sensitive: 'kph'?" "--set speed=90 KPH: the case hint"

# --set reaches a variant that includes the baseline's file, for the keys it
# does not set itself (as in the designer).  Folding by hand
# (doc/physics.md §5): m' = 2553 + 784, h' = (m h + m_k z_k) / m', the
# sprung CG z_s = (m h - m_u h_u) / m_s, z_s' = (m_s z_s + m_k z_k) / m_s'.
fold() {
	awk -v h="$1" 'BEGIN { m = 2553; ms = 2050; mu = m - ms; hu = 0.387; mk = 784; zk = 1.6
		zs = (m * h - mu * hu) / ms
		printf "%.12g %.12g %.12g\n", h, (m * h + mk * zk) / (m + mk), (ms * zs + mk * zk) / (ms + mk) }'
}
derived_of() {   # KEY COLUMN: a --check row's value, to 9 significant digits
	awk -v k="$1" -v c="$2" -F '	' '$1 == k { printf "%.9g\n", $c }' "$T/out"
}
for case in "0.85:cg_height=0.85m" "0.8217:cg_height=+10%" "0.747:"; do
	h=${case%%:*} kv=${case#*:}
	set -- ${kv:+--set "$kv"}
	run Z --batch --check --load "$U" --variant "$L" "$@"
	check "--set ${kv:-(none)} with the loaded variant exits 0" test "$rc" -eq 0
	# shellcheck disable=SC2046
	set -- $(fold "$h")
	for kc in "cg_height 2 $1" "cg_height 3 $2" "sprung_cg_height 3 $3"; do
		# shellcheck disable=SC2086
		set -- $kc
		got=$(derived_of "$1" "$2")
		want=$(awk -v x="$3" 'BEGIN { printf "%.9g\n", x }')
		if [ "$got" = "$want" ]; then pass; else
			fail "--set ${kv:-(none)}: $1 of column $2 is $got, folding by hand gives $want"
		fi
	done
done
# The same comparison from the shell and the variant alone agree.
run Z --batch --load "$U" --variant "$L" --set cg_height=0.85m --format csv
cut -d, -f8-14 "$T/out" | sed 1d >"$T/var-follow.csv"
run Z --batch --load "$L" --set cg_height=0.85m --format csv
cut -d, -f1-7 "$T/out" | sed 1d >"$T/var-alone.csv"
check "variant following --set = the variant with that --set" cmp -s "$T/var-follow.csv" "$T/var-alone.csv"
# A variant that does not include the baseline, and a key the variant sets
# itself, keep their own values.
run Z --batch --check --load "$L" --variant "$U" --set cg_height=0.85m
check "unrelated variant: its own cg_height 0.747" test "$(derived_of cg_height 3)" = 0.747
printf 'include = %s\n[vehicle]\ncg_height = 0.8 m\n' "$U" >"$T/own-h.cfg"
run Z --batch --check --load "$U" --variant "$T/own-h.cfg" --set cg_height=0.85m --set mass=2600kg
check "variant setting cg_height itself keeps 0.8" test "$(derived_of cg_height 3)" = 0.8
check "... and follows the baseline's mass=2600kg" test "$(derived_of mass 3)" = 2600
# A --set the variant cannot take: refused, naming the variant.
expect_exit 2 Z --batch --load "$U" --variant "$L" --set roll_stiffness=14000
expect_quiet_failure "--set that makes the following variant unstable"
grep_err "$L with the baseline's --set: unstable roll mode" "unstable variant: says why"
expect_exit 2 Z --batch --check --load "$U" --variant "$L" --set cg_to_rear_axle=0.2m
expect_quiet_failure "--set that moves the variant's CG behind its rear axle"
grep_err "$L with the baseline's --set: payload.rack.x: the laden CG must lie between the axles" \
	"variant CG behind the axle: says why"

# ---------------------------------------------------------------------------
# 5. --output

mkdir "$T/o"
expect_exit 0 Z --batch --load "$U" --output "$T/o/res.tsv"
check "--output: stdout empty" test ! -s "$T/out"
check "--output: file = what stdout gets" cmp -s "$T/o/res.tsv" "$T/u.tsv"
expect_exit 0 Z --batch --load "$U" --variant "$L" --format json -o "$T/o/res.json"
check "--output json: file = what stdout gets" cmp -s "$T/o/res.json" "$T/ul.json"
rm -f "$T/o/res.json"
echo old >"$T/o/res.tsv"
# shellcheck disable=SC2086
expect_exit 1 Z --batch --load "$U" $TIP --output "$T/o/res.tsv"
check "exit 1: stdout empty" test ! -s "$T/out"
check "exit 1: existing output file untouched" grep -qx old "$T/o/res.tsv"
expect_exit 2 Z --batch --load "$U" --set roll_stiffness=5000 --output "$T/o/res.tsv"
check "exit 2: existing output file untouched" grep -qx old "$T/o/res.tsv"
expect_exit 2 Z --batch --load "$T/dup.cfg" --output "$T/o/res.tsv"
check "exit 2 (config): existing output file untouched" grep -qx old "$T/o/res.tsv"
left=$(ls -A "$T/o")
check "failed runs leave no temporary files (saw: $left)" test "$left" = res.tsv
expect_exit 2 Z --batch --load "$U" --output "$T/nope/res.tsv"
expect_quiet_failure "--output into a missing folder"
check "--output into a missing folder creates nothing" test ! -e "$T/nope"
chmod 640 "$T/o/res.tsv"
expect_exit 0 Z --batch --load "$U" --output "$T/o/res.tsv"
check "--output replaces the old file" cmp -s "$T/o/res.tsv" "$T/u.tsv"
perm=$(ls -l "$T/o/res.tsv" | cut -c1-10)
check "--output keeps the file's permissions (saw $perm)" test "$perm" = "-rw-r-----"
left=$(ls -A "$T/o")
check "no temporary files after success (saw: $left)" test "$left" = res.tsv

# ---------------------------------------------------------------------------
# 6. A variant with its own band: delta only in the overlap.

printf '# variant with its own band\ninclude = %s\n\n[test]\nf_min = 0.5 Hz\nf_max = 2 Hz\npoints = 7\n' "$U" >"$T/band.cfg"
expect_exit 0 Z --batch --load "$U" --variant "$T/band.cfg" && cp "$T/out" "$T/band.tsv"
awkcheck "variant band 0.5..2 Hz (TSV)" "$T/band.tsv" '
NR > 1 {
	inb = ($1 >= 0.5 * (1 - 1e-12) && $1 <= 2 * (1 + 1e-12))
	has = ($15 != "" && $16 != "")
	if (inb && !has) { print "FAIL f = " $1 " Hz (inside the overlap) has no delta"; bad++ }
	if (!inb && has) { print "FAIL f = " $1 " Hz (outside the overlap) has a delta " $15; bad++ }
	# the variant columns describe the variant at this row'"'"'s frequency
	if (inb && ($8 == "" || ($8 - $1) > 1e-9 * $1 || ($1 - $8) > 1e-9 * $1)) {
		print "FAIL f = " $1 " Hz: variant_freq_hz is " $8; bad++ }
	if (inb && (($9 - $2) - $15 > 1e-9 || $15 - ($9 - $2) > 1e-9)) {
		print "FAIL f = " $1 " Hz: delta_gain_db " $15 " is not variant_gain_db - gain_db"; bad++ }
	if (!inb && $8 != "") { print "FAIL f = " $1 " Hz (outside the variant band) has variant values"; bad++ }
	n += has
}
END {
	if (n != 12) print "FAIL " n + 0 " delta rows, expected 12 (baseline points in 0.5..2 Hz)"
	if (!bad) print "ok band"
}' -F '	'
expect_exit 0 Z --batch --load "$U" --variant "$T/band.cfg" --format json && cp "$T/out" "$T/band.json"

# A bare example name is looked up among the bundled examples.
(cd "$T" && ZMPTUI_DATADIR=$top_srcdir/share/zmptui "$ZMPTUI" --batch --check \
	--load gmc2500-loaded.cfg >"$T/out" 2>"$T/err")
check "--load gmc2500-loaded.cfg (bare example name)" grep -q '^mass	3337$' "$T/out"

# Names go into JSON escaped.
printf 'include = %s\n[vehicle]\nname = "Truck \\"2\\" \\\\ #x\tTab"\n' "$U" >"$T/quote.cfg"
run Z --batch --check --load "$T/quote.cfg" --format json
check "quoted name: --check exits 0" test "$rc" -eq 0
cp "$T/out" "$T/quote.json"

# ---------------------------------------------------------------------------
# 7. JSON, with python3.

if [ -n "$PY" ]; then
	run Z --batch --load "$U" --set speed=30m/s --format json
	cp "$T/out" "$T/speed.json"
	cat >"$T/jcheck.py" <<'EOF'
import json, math, sys, re

def say(ok, what):
    print(("ok " if ok else "FAIL ") + what)

def load(path):
    def bad_const(c):
        raise ValueError("non-finite number " + c)
    with open(path) as f:
        text = f.read()
    try:
        return text, json.loads(text, parse_constant=bad_const)
    except ValueError as e:
        say(False, "%s does not parse: %s" % (path, e))
        return text, None

POINT = ["freq_hz", "gain_db", "phase_deg", "lin_gain_db", "lin_phase_deg",
         "margin", "peak_margin"]
DERIVED = ["mass", "sprung_mass", "cg_height", "h_s", "roll_inertia",
           "roll_inertia_axis", "pitch_inertia", "yaw_inertia",
           "product_inertia_xz", "cg_to_front_axle", "cg_to_rear_axle", "ssf"]
METRICS = ["dc_gain_db", "peak_gain_db", "peak_freq_hz", "notch_gain_db",
           "notch_freq_hz", "roll_freq_hz", "roll_damping_ratio",
           "static_y_zmp_m", "critical_steer_deg", "critical_freq_hz"]
TEST = ["speed", "steer_amplitude", "bank_angle", "f_min", "f_max", "points",
        "settle", "cycles", "tolerance"]
G = 9.80665
# The example's own values that the folding leaves alone (doc/physics.md §6).
EX = dict(T=1.70, Cf=130000.0, Cr=150000.0, Kphi=70450.0, Cphi=6440.0, U=22.35)

def close(a, b, rel=1e-9, ab=1e-12):
    return abs(a - b) <= rel * abs(b) + ab

def solve(Am, bv):
    """Gaussian elimination with partial pivoting, real or complex."""
    n = len(bv)
    a = [list(r) + [bv[i]] for i, r in enumerate(Am)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        a[c], a[p] = a[p], a[c]
        for r in range(c + 1, n):
            f = a[r][c] / a[c][c]
            for k in range(c, n + 1):
                a[r][k] -= f * a[c][k]
    x = [0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (a[r][n] - sum(a[r][k] * x[k] for k in range(r + 1, n))) / a[r][r]
    return x

def matrices(d):
    m, ms, hs = d["mass"], d["sprung_mass"], d["h_s"]
    a, b = d["cg_to_front_axle"], d["cg_to_rear_axle"]
    Izz, Ixz, IxxR = d["yaw_inertia"], d["product_inertia_xz"], d["roll_inertia_axis"]
    Cf, Cr, K, C, U = EX["Cf"], EX["Cr"], EX["Kphi"], EX["Cphi"], EX["U"]
    M = [[m, 0, 0, -ms * hs], [0, Izz, 0, -Ixz], [0, 0, 1, 0], [-ms * hs, -Ixz, 0, IxxR]]
    A = [[-(Cf + Cr) / U, -(a * Cf - b * Cr) / U - m * U, 0, 0],
         [-(a * Cf - b * Cr) / U, -(a * a * Cf + b * b * Cr) / U, 0, 0],
         [0, 0, 0, 1],
         [0, ms * hs * U, ms * G * hs - K, -C]]
    return M, A

def charpoly(N):
    """Faddeev-LeVerrier: coefficients c[0..n] of det(sI - N), c[n] = 1."""
    n = len(N)
    c = [0.0] * (n + 1)
    c[n] = 1.0
    Mk = [[0.0] * n for _ in range(n)]
    for k in range(1, n + 1):
        Mk = [[sum(N[i][j] * Mk[j][l] for j in range(n)) + (c[n - k + 1] if i == l else 0)
               for l in range(n)] for i in range(n)]
        NM = [[sum(N[i][j] * Mk[j][l] for j in range(n)) for l in range(n)] for i in range(n)]
        c[n - k] = -sum(NM[i][i] for i in range(n)) / k
    return c

def vehicle(v, who, version_file, expect_npoints, check_physics):
    if v is None:
        say(False, who + " missing")
        return
    for k in ["name", "file", "test", "derived", "eigenvalues", "metrics", "points"]:
        say(k in v, "%s.%s present" % (who, k))
    say(isinstance(v.get("name"), str) and v.get("name") != "", who + ".name a string")
    say(v.get("file") == version_file, "%s.file = %r (expected %r)" % (who, v.get("file"), version_file))
    t, d, mt, pts = v.get("test", {}), v.get("derived", {}), v.get("metrics", {}), v.get("points", [])
    for k in TEST:
        say(k in t, "%s.test.%s present" % (who, k))
    for k in DERIVED:
        say(k in d, "%s.derived.%s present" % (who, k))
    for k in METRICS:
        say(k in mt, "%s.metrics.%s present" % (who, k))
    if expect_npoints is not None:
        say(len(pts) == expect_npoints, "%s: %d points (expected %d)" % (who, len(pts), expect_npoints))
    for i, p in enumerate(pts):
        keys = list(p.keys())[:len(POINT)]
        if keys != POINT:
            say(False, "%s.points[%d] keys %s, expected %s first" % (who, i, keys, POINT))
            break
    else:
        say(True, who + " point keys")
    if not pts or any(k not in d for k in DERIVED) or any(k not in mt for k in METRICS):
        return
    # ssf
    T = EX["T"]
    say(close(d["ssf"], T / (2 * d["cg_height"])), "%s ssf = T/(2h)" % who)
    # eigenvalues: pairs, order
    ev = v["eigenvalues"]
    say(len(ev) == 4 and all(len(e) == 2 for e in ev), who + " 4 eigenvalues as [re, im]")
    order = all(ev[i][0] > ev[i + 1][0] + 1e-9 * abs(ev[i][0]) or
                (close(ev[i][0], ev[i + 1][0]) and ev[i][1] >= ev[i + 1][1])
                for i in range(len(ev) - 1))
    say(order, "%s eigenvalues sorted by re desc then im desc: %s" % (who, ev))
    lam = [complex(e[0], e[1]) for e in ev]
    say(all(any(close(l.conjugate().real, o.real) and close(l.conjugate().imag, o.imag, ab=1e-9)
                for o in lam) for l in lam), who + " eigenvalues closed under conjugation")
    if check_physics:
        M, A = matrices(d)
        N = [solve(M, [A[r][c] for r in range(4)]) for c in range(4)]   # columns
        N = [[N[c][r] for c in range(4)] for r in range(4)]
        c = charpoly(N)
        p = [1 + 0j]
        for l in lam:
            q = [0j] * (len(p) + 1)
            for i, a in enumerate(p):
                q[i + 1] += a
                q[i] -= a * l
            p = q
        ok = all(abs(p[k] - c[k]) <= 1e-7 * abs(c[k]) + 1e-12 for k in range(5))
        say(ok, "%s eigenvalues are the roots of det(sI - M^-1 A) (doc/physics.md §2): poly %s vs %s"
            % (who, [round(x.real, 6) for x in p], [round(x, 6) for x in c]))
        # roll mode: largest |phi|/||x|| of the eigenvector
        share = []
        for l in lam:
            lp = l * (1 + 1e-9) + 1e-12
            x = [1, 1, 1, 1]
            for _ in range(3):
                rhs = [sum(M[r][k] * x[k] for k in range(4)) for r in range(4)]
                x = solve([[lp * M[r][k] - A[r][k] for k in range(4)] for r in range(4)], rhs)
                nx = math.sqrt(sum(abs(z) ** 2 for z in x))
                x = [z / nx for z in x]
            share.append(abs(x[2]))
        lr = lam[max(range(4), key=lambda i: share[i])]
        say(close(mt["roll_freq_hz"], abs(lr) / (2 * math.pi), 1e-8),
            "%s roll_freq_hz %r = |lambda_roll|/2pi = %r" % (who, mt["roll_freq_hz"], abs(lr) / (2 * math.pi)))
        say(close(mt["roll_damping_ratio"], -lr.real / abs(lr), 1e-8),
            "%s roll_damping_ratio %r = %r" % (who, mt["roll_damping_ratio"], -lr.real / abs(lr)))
    # metrics from points
    g = [q["gain_db"] for q in pts]
    f = [q["freq_hz"] for q in pts]
    say(close(mt["dc_gain_db"], g[0]), "%s dc_gain_db = first gain" % who)
    i = max(range(len(g)), key=lambda k: g[k])
    say(close(mt["peak_gain_db"], g[i]) and close(mt["peak_freq_hz"], f[i]),
        "%s peak %r dB at %r Hz (expected %r at %r)" % (who, mt["peak_gain_db"], mt["peak_freq_hz"], g[i], f[i]))
    i = min(range(len(g)), key=lambda k: g[k])
    say(close(mt["notch_gain_db"], g[i]) and close(mt["notch_freq_hz"], f[i]),
        "%s notch %r dB at %r Hz (expected %r at %r)" % (who, mt["notch_gain_db"], mt["notch_freq_hz"], g[i], f[i]))
    lin = [10 ** (q["lin_gain_db"] / 20) for q in pts]
    i = max(range(len(lin)), key=lambda k: lin[k])
    y0 = abs(mt["static_y_zmp_m"])
    want = math.degrees((T / 2 - y0) / lin[i])
    say(close(mt["critical_steer_deg"], want, 1e-8) and close(mt["critical_freq_hz"], f[i]),
        "%s critical steer %r deg at %r Hz (expected %r at %r)"
        % (who, mt["critical_steer_deg"], mt["critical_freq_hz"], want, f[i]))
    d0 = t["steer_amplitude"]
    say(all(close(q["margin"], 2 * 10 ** (q["gain_db"] / 20) * d0 / T) for q in pts),
        who + " margin = 2|G| delta0/T")
    say(-180 < pts[0]["phase_deg"] <= 180, "%s phase at the lowest frequency in (-180, 180]" % who)
    say(all(abs(pts[k + 1]["phase_deg"] - pts[k]["phase_deg"]) < 180 for k in range(len(pts) - 1)),
        who + " phase unwrapped (no 180+ deg jumps)")

def digits(text, who):
    # Numbers outside strings; count significant digits of each.
    body = re.sub(r'"(?:[^"\\]|\\.)*"', '""', text)
    nums = re.findall(r'-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?', body)
    short = []
    for n in nums:
        mant = re.split('[eE]', n.lstrip('-'))[0].replace('.', '').lstrip('0')
        if 5 <= len(mant.rstrip('0')) <= 9:
            short.append(n)
    say(len(short) <= len(nums) // 100 + 1,
        "%s: %d of %d numbers have 5-9 significant digits (expected >= 10 where not round): %s"
        % (who, len(short), len(nums), short[:8]))
    say(not re.search(r'(?i)\b(nan|inf|infinity)\b', body), who + ": no NaN/Infinity")

mode = sys.argv[1]
if mode == "plain":
    path, version, ufile = sys.argv[2:5]
    text, j = load(path)
    if j is not None:
        say(j.get("zmptui", {}).get("version") == version, "zmptui.version = %r" % j.get("zmptui"))
        say("variant" not in j and "delta" not in j, "no variant/delta without --variant")
        vehicle(j.get("baseline"), "baseline", ufile, 30, True)
        digits(text, path)
elif mode == "variant":
    path, version, ufile, lfile = sys.argv[2:6]
    text, j = load(path)
    if j is not None:
        say(j.get("zmptui", {}).get("version") == version, "zmptui.version")
        say("variant" in j and "delta" in j, "variant and delta present with --variant")
        b, v, dl = j.get("baseline"), j.get("variant"), j.get("delta", {})
        vehicle(b, "baseline", ufile, 30, True)
        vehicle(v, "variant", lfile, 30, True)
        digits(text, path)
        if b and v and "points" in dl and "metrics" in dl:
            bp, vp, dp = b["points"], v["points"], dl["points"]
            say([q["freq_hz"] for q in dp] == [q["freq_hz"] for q in bp],
                "delta.points at the baseline's frequencies")
            say(all(list(q.keys())[:3] == ["freq_hz", "delta_gain_db", "delta_phase_deg"] for q in dp),
                "delta point keys")
            say(all(close(q["delta_gain_db"], w["gain_db"] - u["gain_db"], 0, 1e-9)
                    for q, u, w in zip(dp, bp, vp)), "delta_gain_db = variant - baseline")
            def wrap(x):
                while x > 180: x -= 360
                while x <= -180: x += 360
                return x
            say(all(close(q["delta_phase_deg"], wrap(w["phase_deg"] - u["phase_deg"]), 0, 1e-9)
                    and -180 < q["delta_phase_deg"] <= 180
                    for q, u, w in zip(dp, bp, vp)), "delta_phase_deg = wrapped variant - baseline")
            for k in METRICS:
                ok = k in dl["metrics"] and close(dl["metrics"][k],
                        v["metrics"][k] - b["metrics"][k], 0, 1e-9)
                say(ok, "delta.metrics.%s = variant - baseline" % k)
            say(v["metrics"]["dc_gain_db"] - b["metrics"]["dc_gain_db"] > 3,
                "loaded dc gain > 3 dB above unladen (doc/physics.md §6)")
            say(v["metrics"]["notch_freq_hz"] < b["metrics"]["notch_freq_hz"],
                "loaded notch at a lower frequency (doc/physics.md §6)")
            say(b["test"] == v["test"], "variant inherits the baseline's [test]")
elif mode == "band":
    path = sys.argv[2]
    text, j = load(path)
    if j is not None:
        bp = j["baseline"]["points"]
        dp = j.get("delta", {}).get("points", [])
        want = [q["freq_hz"] for q in bp if 0.5 * (1 - 1e-12) <= q["freq_hz"] <= 2 * (1 + 1e-12)]
        got = [q["freq_hz"] for q in dp]
        say(got == want, "band variant: delta at the baseline's frequencies in 0.5..2 Hz: %s" % got)
        vt = j["variant"]["test"]
        say(vt["f_min"] == 0.5 and vt["f_max"] == 2 and vt["points"] == 7,
            "band variant swept under its own [test]: %r" % vt)
        say(len(j["variant"]["points"]) == 7, "band variant has 7 points")
        # the variant's own grid, interpolated linearly in log-frequency
        vp = j["variant"]["points"]
        lf = [math.log(q["freq_hz"]) for q in vp]
        ok = True
        for q in dp:
            u = [b for b in bp if b["freq_hz"] == q["freq_hz"]][0]
            x = math.log(q["freq_hz"])
            k = max(i for i in range(len(vp) - 1) if lf[i] <= x + 1e-12) if x < lf[-1] else len(vp) - 2
            w = (x - lf[k]) / (lf[k + 1] - lf[k])
            g = vp[k]["gain_db"] * (1 - w) + vp[k + 1]["gain_db"] * w
            ph = vp[k]["phase_deg"] * (1 - w) + vp[k + 1]["phase_deg"] * w
            dph = (ph - u["phase_deg"] + 180) % 360 - 180
            if dph == -180: dph = 180
            if not (close(q["delta_gain_db"], g - u["gain_db"], 0, 1e-8) and
                    close(q["delta_phase_deg"], dph, 0, 1e-8)):
                ok = False
                say(False, "band variant at %r Hz: delta %r dB %r deg, expected %r dB %r deg"
                    % (q["freq_hz"], q["delta_gain_db"], q["delta_phase_deg"], g - u["gain_db"], dph))
        say(ok, "band variant: delta = variant interpolated in log f - baseline")
        say(all(abs(q["delta_gain_db"]) < 1 for q in dp), "same truck: |delta_gain_db| < 1 dB")
elif mode == "name":
    text, j = load(sys.argv[2])
    if j is not None:
        n = j["baseline"]["name"]
        say(n == 'Truck "2" \\ #x\tTab', "name with quotes, backslash, tab round-trips: %r" % n)
elif mode == "speed":
    path = sys.argv[2]
    text, j = load(path)
    if j is not None:
        say(j["baseline"]["test"]["speed"] == 30, "--set speed=30m/s: test.speed = %r" % j["baseline"]["test"]["speed"])
EOF
	pyrun "JSON baseline" plain "$T/u.json" "$VERSION" "$U"
	pyrun "JSON variant" variant "$T/ul.json" "$VERSION" "$U" "$L"
	pyrun "JSON band" band "$T/band.json"
	pyrun "JSON --set speed" speed "$T/speed.json"
	pyrun "JSON name escaping" name "$T/quote.json"
else
	# Without python: at least the shape and the --set speed value.
	check "JSON has the version" grep -q "\"zmptui\": {\"version\": \"$VERSION\"}" "$T/u.json"
	check "JSON without --variant has no variant" sh -c "! grep -q '\"variant\"' '$T/u.json'"
	check "JSON with --variant has delta" grep -q '"delta"' "$T/ul.json"
fi

finish
