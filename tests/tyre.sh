#!/bin/sh
# tyre.sh - the real binary with model yawroll-mf, the [tyre] section, the
# tyre-load keys, --critical and --amplitudes (doc/physics.md §8-§12,
# doc/output.md §5).  Expected values are derived here: the linear estimate
# recomputed from the points' own |G_lin|, the section 2 model's JSON, the
# scan's arithmetic.  Needs python3 for the JSON checks (skipped without).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
L=$EXAMPLES/gmc2500-loaded.cfg
Z() {
	"$ZMPTUI" "$@"
}
if ! have python3; then
	echo "$me: SKIP: python3 not found"
	exit 77
fi

# 1. [tyre] keys with model = yawroll: accepted, validated, unused.
cat >"$T/ty.cfg" <<CFG
include = $U
[tyre]
friction = 0.7
shape_factor = 1.6
CFG
expect_exit 0 Z --batch --load "$U" && cp "$T/out" "$T/plain.tsv"
expect_exit 0 Z --batch --load "$T/ty.cfg"
check "[tyre] keys change nothing with model = yawroll" cmp -s "$T/out" "$T/plain.tsv"
expect_exit 2 Z --batch --load "$T/ty.cfg" --set tyre.friction=0
check "tyre.friction = 0 is blamed on the key" grep -q 'tyre.friction: must be > 0' "$T/err"
expect_exit 2 Z --batch --load "$U" --set shape_factor=3
check "shape_factor = 3: the bare name works and blames tyre.shape_factor" \
	grep -q 'tyre.shape_factor: must be between 1 and 2 (is 3)' "$T/err"
expect_exit 2 Z --batch --load "$U" --set roll_stiffness_front_share=1.2
check "roll_stiffness_front_share = 1.2 refused" \
	grep -q 'roll_stiffness_front_share: must be between 0 and 1 (is 1.2)' "$T/err"
expect_exit 2 Z --batch --load "$U" --set friction_load_sensitivity=-2
check "friction_load_sensitivity = -2 refused" \
	grep -q 'friction_load_sensitivity: must be between -0.25 and 0.25 (is -2)' "$T/err"
expect_exit 2 Z --batch --load "$U" --set model=magic
check "an unknown model is refused with the words" grep -q 'model: must be yawroll or yawroll-mf' "$T/err"

# 2. yawroll-mf: JSON names the model, integrates, carries every new key.
expect_exit 0 Z --batch --load "$U" --set model=yawroll-mf --format json && cp "$T/out" "$T/mf.json"
pycheck "mf JSON" "$T/mf.json" '
b = d["baseline"]
say(b["model"] == "yawroll-mf", "model named")
say(b["propagation"] == "integrate", "integrated: %s" % b["propagation"])
keys = ["cop_gain_db", "cop_phase_deg", "lin_cop_gain_db", "lin_cop_phase_deg", "peak_ltr", "lift", "settled", "settle_residual", "spun"]
say(all(all(k in p for k in keys) for p in b["points"]), "every point has the tyre-load keys")
say(all(p["lift"] is False and p["settled"] is True and p["spun"] is False for p in b["points"]), "1 deg: no lift, settled, not spun")
# the saturating tyres lower the gain at 1 deg, below the preview at low f
say(b["points"][0]["gain_db"] != b["points"][0]["lin_gain_db"], "1 deg differs from the linear preview")
# LTR peak within the correlated cycles of the cop fundamental: at least its share
for p in b["points"]:
    share = 2 * 10 ** (p["cop_gain_db"] / 20) * 0.0174532925199 / 1.7
    if not (p["peak_ltr"] >= 0.97 * share):
        say(False, "peak_ltr %g below the fundamental share %g at %g Hz" % (p["peak_ltr"], share, p["freq_hz"])); break
else:
    say(True, "peak_ltr at least the fundamental y_cop share")
for k in ["cop_dc_gain_db", "cop_peak_gain_db", "points_left_out", "critical_steer_lin_deg"]:
    say(k in b["metrics"], "metric " + k)
'
expect_exit 0 Z --batch --load "$U" --set model=yawroll-mf --format csv
check "CSV with yawroll-mf: the original header first" \
	sh -c "head -1 '$T/out' | grep -q '^freq_hz,gain_db,phase_deg,lin_gain_db,lin_phase_deg,margin,peak_margin,cop_gain_db,'"

# 3. --critical with yawroll: at the lowest frequency within 1 % of the
# linear estimate (T/2)/|G_lin| (eq. 3's own nonlinearity), recomputed here.
expect_exit 0 Z --batch --load "$U" --critical --format json && cp "$T/out" "$T/crit.json"
pycheck "critical yawroll" "$T/crit.json" '
b = d["baseline"]; p0 = b["points"][0]; m = b["metrics"]
lin = 0.85 / 10 ** (p0["lin_gain_db"] / 20) * 180 / math.pi
say(abs(p0["critical_steer_deg"] - lin) < 0.01 * lin, "critical %.4f deg vs linear %.4f deg" % (p0["critical_steer_deg"], lin))
say(abs(m["critical_steer_lin_deg"] - min(0.85 / 10 ** (p["lin_gain_db"] / 20) for p in b["points"]) * 180 / math.pi) < 1e-6 * lin, "critical_steer_lin_deg is the estimate")
say(m["critical_steer_deg"] == min(p["critical_steer_deg"] for p in b["points"] if p["critical_steer_deg"] is not None), "metric = minimum over the band")
say(all(p["critical_steer_load_deg"] is not None for p in b["points"]), "yawroll lifts a wheel by load at every frequency below 30 deg")
say(all(p["critical_steer_deg"] <= 30 for p in b["points"]), "within steer_limit")
'
# a run just past the value lifts, one just below does not (the definition)
c=$(python3 -c 'import json;print(json.load(open("'"$T/crit.json"'"))["baseline"]["points"][0]["critical_steer_deg"])')
lo=$(python3 -c "print($c - 0.02)")
expect_exit 0 Z --batch --load "$U" --set steer_amplitude="$c" --set points=2 --set f_max=0.2 --format json
pycheck "at the critical steer" "$T/out" 'say(d["baseline"]["points"][0]["lift"] is not False, "lifts at the critical steer")'
expect_exit 0 Z --batch --load "$U" --set steer_amplitude="$lo" --set points=2 --set f_max=0.2 --format json
pycheck "below the critical steer" "$T/out" 'say(d["baseline"]["points"][0]["lift"] is False, "no lift 0.02 deg below")'

# 4. yawroll-mf on the loaded truck: at low frequency the runs spin before a
# wheel unloads, and a larger steer unloads one before the spin (the spin is
# noted, the scan goes on); nothing lifts at high frequency: null with the
# reason.
expect_exit 0 Z --batch --load "$L" --set model=yawroll-mf --set points=4 --critical --format json
pycheck "critical yawroll-mf" "$T/out" '
pts = d["baseline"]["points"]
notes = [p.get("critical_load_note") for p in pts]
p0 = pts[0]
say(p0["critical_spin_deg"] is not None and p0["critical_steer_load_deg"] is not None
    and p0["critical_spin_deg"] < p0["critical_steer_load_deg"],
    "0.1 Hz: spins from %s deg, unloads a wheel at %s deg" % (p0["critical_spin_deg"], p0["critical_steer_load_deg"]))
say(pts[-1]["critical_steer_deg"] is None and pts[-1]["critical_note"] == "no lift below steer_limit", "3 Hz: no lift below steer_limit")
say(all((p["critical_steer_deg"] is None) == ("critical_note" in p) for p in pts), "a note exactly where null")
'

# all points left out: the metrics of the points are null, not 0
expect_exit 0 Z --batch --load "$EXAMPLES/gmc2500-loaded-mf.cfg" --set steer_amplitude=8 --set points=2 --set f_max=0.15 --format json
pycheck "all spun" "$T/out" '
m = d["baseline"]["metrics"]; pts = d["baseline"]["points"]
say(all(p["spun"] for p in pts), "8 deg at 0.1-0.15 Hz: every point spins")
say(m["points_left_out"] == 2, "both counted")
say(all(m[k] is None for k in ["dc_gain_db", "peak_gain_db", "notch_freq_hz", "cop_dc_gain_db"]), "their metrics null")
say(m["roll_freq_hz"] is not None, "the model metrics stay")
'

# 5. families
expect_exit 0 Z --batch --load "$L" --set model=yawroll-mf --set points=3 --amplitudes 1,4 --format json
pycheck "family" "$T/out" '
f = d["family"]
say([x["amplitude_deg"] for x in f] == [1, 4], "one block per amplitude, amplitude_deg first")
say(list(f[0].keys())[0] == "amplitude_deg", "amplitude_deg is the first key")
say(abs(f[0]["test"]["steer_amplitude"] - math.radians(1)) < 1e-12, "each swept at its amplitude")
say(f[0]["points"][0]["gain_db"] != f[1]["points"][0]["gain_db"], "saturation: the gain depends on the amplitude")
'
expect_exit 2 Z --batch --load "$U" --amplitudes 1,2
check "--amplitudes needs JSON" grep -q 'written as JSON' "$T/err"
expect_exit 2 Z --batch --load "$U" --amplitudes 1,x --format json
check "--amplitudes: a bad number" grep -q 'amplitudes: bad number' "$T/err"
expect_exit 2 Z --batch --load "$U" --amplitudes 0 --format json
check "--amplitudes: 0 deg refused" grep -q 'is not > 0 and < 90 deg' "$T/err"
expect_exit 2 Z --load "$U" --critical
check "--critical goes with --batch" grep -q -e '--critical goes with --batch' "$T/err"

# 6. [test] amplitudes: the family from the file, --amplitudes over it
cat >"$T/fam.cfg" <<CFG
include = $U
[test]
points = 2
amplitudes = 0.5, 2 deg
CFG
expect_exit 0 Z --batch --load "$T/fam.cfg" --format json
pycheck "[test] amplitudes" "$T/out" '
f = d["family"]
say([x["amplitude_deg"] for x in f] == [0.5, 2], "the file says 0.5 and 2 deg")
say(abs(f[1]["test"]["steer_amplitude"] - math.radians(2)) < 1e-12, "2 deg swept at 2 deg")
say(abs(d["baseline"]["test"]["steer_amplitude"] - math.radians(1)) < 1e-12, "the baseline at steer_amplitude")
'
expect_exit 0 Z --batch --load "$T/fam.cfg" --format json --amplitudes 3
pycheck "--amplitudes over [test] amplitudes" "$T/out" '
say([x["amplitude_deg"] for x in d["family"]] == [3], "the command line wins")
'
expect_exit 0 Z --batch --load "$T/fam.cfg"
check "TSV: one table, no family" test "$(grep -c . "$T/out")" -eq 3
expect_exit 0 Z --batch --load "$T/fam.cfg" --format json --set 'amplitudes=0.02 rad'
pycheck "--set amplitudes" "$T/out" '
say(len(d["family"]) == 1 and abs(d["family"][0]["amplitude_deg"] - math.degrees(0.02)) < 1e-9, "0.02 rad")
'
printf 'include = %s\n[test]\n\namplitudes = 1 2 90\n' "$U" >"$T/fam.cfg"
expect_exit 2 Z --batch --load "$T/fam.cfg" --format json
check "a bad amplitude: FILE:LINE: key, the number named" \
	grep -q 'fam.cfg:4: amplitudes: number 3 of 3: must be > 0 and < 90 deg (is 90 deg)' "$T/err"

# 7. the export's tyre-load and amplitude plots, and the summary's model and tyre
cat >"$T/exp.cfg" <<CFG
include = $L
[test]
model = yawroll-mf
points = 4
amplitudes = 1 3
[tyre]
friction = 0.9
CFG
rm -rf "$T/ex"
expect_exit 0 Z --batch --load "$T/exp.cfg" --variant "$L" --critical --export "$T/ex" --format json
for f in cop.gp cop.dat family.gp family.dat critical.gp critical.dat; do
	[ -s "$T/ex/$f" ] && pass || fail "the export writes $f"
done
grep -q '^  model *yawroll-mf$' "$T/ex/summary.txt" && pass || fail "summary.txt names the baseline's model"
grep -q '^  tyre *friction 0.9, friction_load_sensitivity -0.1, shape_factor 1.3' "$T/ex/summary.txt" &&
	pass || fail "summary.txt gives the tyre's values (friction 0.9 from the file)"
grep -q 'stiffness_peak_load 2 (unused by this model)' "$T/ex/summary.txt" && pass ||
	fail "summary.txt: the variant's yawroll does not read its tyre"
grep -q 'model' "$T/ex/summary.md" && pass || fail "summary.md names the model too"
# the data against the JSON the same run printed: every number where it belongs
pycheck "export data" "$T/out" '
import os
ex = os.path.join(os.path.dirname(sys.argv[1]), "ex")
def blocks(name):
    out, cur = [], []
    for line in open(os.path.join(ex, name)):
        if line.startswith("#"):
            continue
        if not line.strip():
            if cur: out.append(cur); cur = []
            continue
        cur.append([float(v) for v in line.split()])
    if cur: out.append(cur)
    return out
def same(a, b):
    return (a is None and math.isnan(b)) or (a is not None and abs(a - b) <= 1e-9 * max(1, abs(a)))
fam = blocks("family.dat")
say(len(fam) == 2 and len(fam[0]) == 4, "family.dat: a block per [test] amplitudes steer, 4 points each")
say(all(same(p["gain_db"] if p["settled"] and not p["spun"] else None, row[1])
        for p, row in zip(d["family"][1]["points"], fam[1])), "family.dat: the 3 deg gains")
cop = blocks("cop.dat")
say(all(same(p["cop_gain_db"], row[3]) and same(p["cop_phase_deg"], row[4])
        for p, row in zip(d["baseline"]["points"], cop[0])), "cop.dat: y_cop of the baseline")
say(len(cop) == 2 and all(same(p["gain_db"], row[1]) for p, row in zip(d["variant"]["points"], cop[1])),
    "cop.dat: the variant block")
cr = blocks("critical.dat")
say(all(same(p["critical_steer_deg"], row[1]) and same(p["critical_steer_load_deg"], row[2])
        for p, row in zip(d["baseline"]["points"], cr[0])), "critical.dat: both criteria")
'
grep -q "no lift below 30 deg\|spins from" "$T/ex/critical.gp" && pass ||
	fail "critical.gp says where no wheel lifts"
if have gnuplot; then
	[ -s "$T/ex/family.png" ] && [ -s "$T/ex/critical.png" ] && [ -s "$T/ex/cop.png" ] && pass ||
		fail "gnuplot renders family, critical and cop"
fi

finish
