#!/bin/sh
# tir.sh - Magic Formula property files through the real binary (doc/physics.md
# §18, doc/config.md §9, doc/output.md §10): Fy0 of --tyre-curve against
# tests/tir_fy0.py (the published equations, computed apart from the C
# code), [UNITS], TYRESIDE mirroring, the cornering stiffness a file gives
# model yawroll, yawroll-mf at 1e-5 rad against yawroll, camber's sign,
# the built-in tyre's curve, and the option errors.  Needs python3.

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

D=$top_srcdir/tests/data/tir
Z() {
	"$ZMPTUI" "$@"
}
if ! have python3; then
	echo "$me: SKIP: python3 not found"
	exit 77
fi

# A vehicle without tyre keys; $1 the tyre lines, written to $2.
vehicle() {
	cat >"$2" <<CFG
[vehicle]
mass = 2000 kg
sprung_mass = 1700 kg
cg_to_front_axle = 1.2 m
cg_to_rear_axle = 1.5 m
track_width = 1.6 m
cg_height = 0.6 m
roll_axis_height = 0.4 m
unsprung_cg_height = 0.35 m
roll_inertia = 800 kg*m^2
yaw_inertia = 3500 kg*m^2
roll_stiffness = 60000 N*m/rad
roll_damping = 5000 N*m*s/rad
$1
CFG
}
# the static wheel loads of that vehicle (flat road), front and rear
FZF=$(python3 -c 'print(2000*9.80665*1.5/(2*2.7))')
FZR=$(python3 -c 'print(2000*9.80665*1.2/(2*2.7))')

# 1. Fy0 against the published equations, several loads and cambers.
tircheck() {   # DESC TIR JSON [PRESSURE]
	python3 "$top_srcdir/tests/tir_fy0.py" "$2" "$3" $4 >"$T/chk" 2>"$T/chk.err"
	tally "$1" "$T/chk"
}
for f in mf61 pac2002 chrono-mf_185_80R14; do
	vehicle "[tyre]
file = $D/$f.tir" "$T/$f.cfg"
	expect_exit 0 Z --batch --load "$T/$f.cfg" --tyre-curve --fz 1200,3000,4000,6500 \
		--camber -5,-1.5,0,2,6 --format json
	tircheck "$f: Fy0 as the equations give it" "$D/$f.tir" "$T/out"
done
# MF 6.1's pressure terms, with the config's inflation_pressure over INFLPRES
expect_exit 0 Z --batch --load "$T/mf61.cfg" --set tyre.inflation_pressure=2.8bar \
	--tyre-curve --fz 2500,5000 --camber -3,3 --format json
tircheck "mf61 at 2.8 bar: the pressure terms" "$D/mf61.tir" "$T/out" 280000
expect_exit 0 Z --batch --load "$T/mf61.cfg" --tyre-curve --fz 2500 --format json
cp "$T/out" "$T/p-file.json"
expect_exit 0 Z --batch --load "$T/mf61.cfg" --set tyre.inflation_pressure=250kPa \
	--tyre-curve --fz 2500 --format json
check "inflation_pressure = INFLPRES changes nothing" cmp -s "$T/out" "$T/p-file.json"

# 2. [UNITS]: the same tyres in kN and kPa, and in degrees.
for pair in "mf61 mf61-kn-kpa" "pac2002 pac2002-deg"; do
	set -- $pair
	vehicle "[tyre]
file = $D/$2.tir" "$T/$2.cfg"
	Z --batch --load "$T/$1.cfg" --tyre-curve --fz 3000,6000 --camber -4,3 --format json \
		>"$T/a.json"
	expect_exit 0 Z --batch --load "$T/$2.cfg" --tyre-curve --fz 3000,6000 --camber -4,3 \
		--format json
	cp "$T/out" "$T/b.json"
	pycheck "$2 reads as $1" "$T/a.json" '
b = json.load(open(sys.argv[1].replace("a.json", "b.json")))
w = max(abs(p["fy_n"] - q["fy_n"]) / c["fz_n"] for c, e in zip(d["tyre_curve"], b["tyre_curve"])
        for p, q in zip(c["points"], e["points"]))
say(w < 1e-9 and len(d["tyre_curve"]) == len(b["tyre_curve"]) == 8, "same curves, worst %g of Fz" % w)'
done

# 3. The cornering stiffness a file gives model yawroll: 2 x -Kya at the static
# wheel load (4.E25 at gamma = 0, the file's INFLPRES), and a value given wins.
vehicle "[tyre]
file = $D/mf61-noshift.tir" "$T/ns.cfg"
expect_exit 0 Z --batch --load "$T/ns.cfg" --check --format json
cp "$T/out" "$T/ns-check.json"
pycheck "derived cornering stiffness = 2 Kya at the static load" "$T/ns-check.json" "
p = {}
for l in open('$D/mf61-noshift.tir'):
    if '=' in l and l[0] not in '!\$[':
        k, v = l.split('=', 1)
        v = v.split('\$')[0].strip().strip(\"'\")
        try: p[k.strip()] = float(v)
        except ValueError: pass
def kya(fz):
    fz0 = p['FNOMIN'] * p['LFZO']; dpi = (p['INFLPRES'] - p['NOMPRES']) / p['NOMPRES']
    return p['PKY1'] * fz0 * (1 + p['PPY1'] * dpi) * math.sin(p['PKY4'] * math.atan(fz / fz0 / (p['PKY2'] * (1 + p['PPY2'] * dpi)))) * p['LKY']
dv = d['baseline']['derived']
for k, fz in (('cornering_stiffness_front', $FZF), ('cornering_stiffness_rear', $FZR)):
    want = -2 * kya(fz)
    say(abs(dv[k] - want) <= 1e-6 * want, '%s %.10g, want %.10g' % (k, dv[k], want))
"
expect_exit 0 Z --batch --load "$T/ns.cfg" --check --set cornering_stiffness_front=99000
check "a cornering_stiffness_front given wins" grep -q '^cornering_stiffness_front	99000$' "$T/out"
expect_exit 0 Z --batch --load "$D/../../../share/zmptui/examples/gmc2500-unladen.cfg" --check
check "without a tyre file the derived values are as before" \
	sh -c "! grep -q cornering_stiffness '$T/out'"

# 4. yawroll-mf at 1e-5 rad on a file without shifts = yawroll with the
# file's stiffnesses at the static loads (set by hand from the equations).
CF=$(python3 -c "import json; d = json.load(open('$T/ns-check.json'))['baseline']['derived']; print(repr(d['cornering_stiffness_front']))")
CR=$(python3 -c "import json; d = json.load(open('$T/ns-check.json'))['baseline']['derived']; print(repr(d['cornering_stiffness_rear']))")
vehicle "cornering_stiffness_front = $CF
cornering_stiffness_rear = $CR
[test]
steer_amplitude = 1e-5 rad
points = 12" "$T/lin.cfg"
vehicle "[tyre]
file = $D/mf61-noshift.tir
[test]
model = yawroll-mf
steer_amplitude = 1e-5 rad
points = 12" "$T/mf.cfg"
expect_exit 0 Z --batch --load "$T/lin.cfg" --format json
cp "$T/out" "$T/lin.json"
expect_exit 0 Z --batch --load "$T/mf.cfg" --format json
cp "$T/out" "$T/mf.json"
pycheck "yawroll-mf on the file = yawroll at 1e-5 rad" "$T/mf.json" "
l = json.load(open('$T/lin.json'))['baseline']['points']
m = d['baseline']['points']
say(d['baseline']['model'] == 'yawroll-mf', 'the file run is yawroll-mf')
w = max(abs(a['gain_db'] - b['gain_db']) for a, b in zip(l, m))
say(len(l) == len(m) == 12 and w <= 0.01, 'gain within 0.01 dB (worst %.3g dB)' % w)
wp = max(abs(a['phase_deg'] - b['phase_deg']) for a, b in zip(l, m))
say(wp <= 0.1, 'phase within 0.1 deg (worst %.3g deg)' % wp)
"

# 5. TYRESIDE mirroring: a file with shifts (ply steer, conicity) on a
# symmetric vehicle runs straight at zero steer, measured on either side.
sed "s/^TYRESIDE .*/TYRESIDE = 'RIGHT'/" "$D/mf61.tir" >"$T/right.tir"
for f in "$D/mf61.tir" "$T/right.tir" "$D/pac2002.tir"; do
	vehicle "[tyre]
file = $f
[test]
model = yawroll-mf" "$T/side.cfg"
	expect_exit 0 Z --batch --load "$T/side.cfg" --check
	check "$(basename "$f"): straight at zero steer (trim_steer 0)" grep -q '^trim_steer	0$' "$T/out"
done
# without the mirroring the shifts would add up: the curve at zero slip is not 0
expect_exit 0 Z --batch --load "$T/mf61.cfg" --tyre-curve --fz 4000 --format json
pycheck "mf61 has a force at zero slip (the shifts the mirroring cancels)" "$T/out" '
p = [q for q in d["tyre_curve"][0]["points"] if q["slip_deg"] == 0][0]
say(abs(p["fy_n"]) > 10, "Fy(0) = %g N" % p["fy_n"])'

# 6. Camber's sign: front wheels that lean with the body (camber_gain > 0)
# gain positive camber on the outside of a turn and lose cornering force:
# less lateral acceleration, so a lower dc gain.  A negative gain, more.
for g in 0 0.8 -0.8; do
	vehicle "camber_gain_front = $g
[tyre]
file = $D/mf61-noshift.tir
[test]
model = yawroll-mf
steer_amplitude = 1e-5 rad
points = 2" "$T/cg.cfg"
	expect_exit 0 Z --batch --load "$T/cg.cfg" --format json
	cp "$T/out" "$T/cg$g.json"
done
pycheck "camber gain lowers the gain, its opposite raises it" "$T/cg0.json" "
a = d['baseline']['metrics']['dc_gain_db']
b = json.load(open('$T/cg0.8.json'))['baseline']['metrics']['dc_gain_db']
c = json.load(open('$T/cg-0.8.json'))['baseline']['metrics']['dc_gain_db']
say(b < a - 0.01 and c > a + 0.01, 'dc gain %.4f (0.8) < %.4f (0) < %.4f (-0.8)' % (b, a, c))
"
expect_exit 2 Z --batch --load "$T/cg.cfg" --check --set static_camber_front=20
check "static camber beyond 15 deg refused" grep -q 'static_camber_front: must lie between -15 and 15 deg' "$T/err"

# 7. The built-in tyre's curve (doc/physics.md §8.1) in ISO-W, left side.
vehicle "cornering_stiffness_front = 130000 N/rad
cornering_stiffness_rear = 150000 N/rad" "$T/bi.cfg"
expect_exit 0 Z --batch --load "$T/bi.cfg" --tyre-curve --format json
pycheck "built-in tyre: the formula, in ISO-W, at 0.5, 1, 1.5 x the static load" "$T/out" "
fzn = {'front': $FZF, 'rear': $FZR}   # no payloads: nominal = static
C = {'front': 130000, 'rear': 150000}
c = d['tyre_curve']
say(len(c) == 6 and [x['axle'] for x in c] == ['front'] * 3 + ['rear'] * 3, '6 curves, front first')
say(all(x['file'] is None for x in c), 'file null')
worst = 0
for x in c:
    fz = x['fz_n']; rho = fz / fzn[x['axle']]
    if abs(rho - [0.5, 1, 1.5][c.index(x) % 3]) > 1e-9: say(False, 'load %g' % fz)
    ky = C[x['axle']] / 2 * math.sin(2 * math.atan(rho / 2)) / math.sin(2 * math.atan(0.5))
    D = 0.85 * (1 - 0.1 * (rho - 1)) * fz; B = ky / (1.3 * D)
    for q in x['points']:
        a = -math.radians(q['slip_deg'])
        f = D * math.sin(1.3 * math.atan(B * a + (B * a - math.atan(B * a))))
        worst = max(worst, abs(q['fy_n'] - f) / fz)
say(worst < 1e-9, 'worst %g of Fz' % worst)
"

# 8. TSV and CSV: one row a point, the header of doc/output.md §10.
expect_exit 0 Z --batch --load "$T/mf61.cfg" --tyre-curve --fz 3000 --camber 1
check "TSV header" sh -c "head -1 '$T/out' | grep -qx 'axle	file	fz_n	camber_deg	slip_deg	fy_n'"
check "TSV: 2 x 81 rows" test "$(wc -l <"$T/out")" -eq 163
check "TSV: first row" grep -q "^front	$D/mf61.tir	3000	1	-20	" "$T/out"
expect_exit 0 Z --batch --load "$T/bi.cfg" --tyre-curve --format csv --fz 3000
check "CSV: built-in has an empty file cell" grep -q '^rear,,3000,0,20,' "$T/out"

# 9. Option errors.
expect_exit 2 Z --batch --load "$T/mf61.cfg" --fz 3000
check "--fz without --tyre-curve" grep -q -- '--fz goes with --tyre-curve' "$T/err"
expect_exit 2 Z --batch --load "$T/mf61.cfg" --tyre-curve --fz 0
check "--fz 0 refused" grep -q -- "--fz: '0' is not a load" "$T/err"
expect_exit 2 Z --batch --load "$T/mf61.cfg" --tyre-curve --camber 45
check "--camber 45 refused" grep -q -- "--camber: '45' is not a camber from -30 to 30 deg" "$T/err"
expect_exit 2 Z --batch --load "$T/mf61.cfg" --tyre-curve --camber 1,
check "--camber 1, refused" grep -q -- "ends with a comma" "$T/err"
expect_exit 2 Z --batch --load "$T/mf61.cfg" --tyre-curve --check
check "--tyre-curve with --check refused" grep -q -- '--check does not go with --tyre-curve' "$T/err"
expect_exit 2 Z --load "$T/mf61.cfg" --tyre-curve
check "--tyre-curve without --batch refused" grep -q -- '--tyre-curve goes with --batch' "$T/err"
expect_exit 0 Z --batch --load "$T/mf61.cfg" --tyre-curve --fz 1kN,2000N --format json
pycheck "--fz takes units" "$T/out" 'say([c["fz_n"] for c in d["tyre_curve"]] == [1000, 2000, 1000, 2000], "loads")'

# 10. The shipped example: loads, runs, and its derived values are the file's.
expect_exit 0 Z --batch --load "$EXAMPLES/gmc2500-tir.cfg" --check
check "the example's front stiffness is derived" grep -q '^cornering_stiffness_front	' "$T/out"
expect_exit 0 Z --batch --load "$EXAMPLES/gmc2500-tir.cfg" --tyre-curve --format json
pycheck "the example's curves" "$T/out" '
c = d["tyre_curve"]
say(len(c) == 6 and c[0]["file"].endswith("lt245-75r16.tir"), "6 curves of the example file")'

# 11. --export: tyre.gp and tyre.dat with a tyre file, the static-load curves of
# --tyre-curve; none without one.
expect_exit 0 env ZMPTUI_GNUPLOT= "$ZMPTUI" --batch --load "$T/ns.cfg" --export "$T/ex"
check "the export has tyre.gp" test -s "$T/ex/tyre.gp"
check "tyre.gp plots tyre.dat's four blocks" sh -c "grep -c \"'tyre.dat' index\" '$T/ex/tyre.gp' | grep -qx 2"
expect_exit 0 Z --batch --load "$T/ns.cfg" --tyre-curve --fz "$FZF,$FZR" --format json
cp "$T/out" "$T/static.json"
pycheck "tyre.dat holds the curves at the static loads" "$T/static.json" "
blocks = [b for b in open('$T/ex/tyre.dat').read().split('\n\n\n')]
rows = [[tuple(map(float, l.split('\t'))) for l in b.splitlines() if l and l[0] != '#'] for b in blocks]
c = d['tyre_curve']
want = [c[0], c[3]]   # front at FZF, rear at FZR
say(len(rows) == 2 and all(len(r) == 81 for r in rows), 'two blocks of 81 (no variant)')
w = max(abs(r[1] - q['fy_n']) for rr, cc in zip(rows, want) for r, q in zip(rr, cc['points']))
say(w < 1e-6, 'same forces (worst %g N)' % w)
"
expect_exit 0 env ZMPTUI_GNUPLOT= "$ZMPTUI" --batch --load "$T/bi.cfg" --export "$T/ex2"
check "no tyre.gp without a tyre file" test ! -e "$T/ex2/tyre.gp"

finish
