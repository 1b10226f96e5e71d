#!/bin/sh
# refined.sh - the peak and notch located between grid points through the
# real binary (doc/physics.md §4.10, doc/output.md §1): every reference is a
# dense grid swept here and searched by this script, never a figure of the
# program's pasted in.
#
# - the unladen example's refined notch (30 points) against the grid notch of
#   a 3000-point sweep: 0.005 Hz and 0.05 dB; the same by the integrator;
# - the preview's (|G_lin|) refined notch against a dense grid's lin_gain_db;
# - a peak at the band edge is the edge point's own; a chirp's are null, and
#   so is one whose grid neighbour spun;
# - delta.metrics carries the refined keys as variant - baseline;
# - --sensitivity (analytic and --simulated): roll_stiffness's notch effect
#   non-zero and within 25 % of a finite difference over dense grids, and the
#   headline names the refined keys;
# - --optimise takes the refined keys (and still the grid ones) as objective
#   and constraint, and --band restricts them as it does the grid ones.
#
# Needs: POSIX sh, python3 (JSON; without it the test is skipped).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
L=$EXAMPLES/gmc2500-loaded.cfg
if ! have python3; then
	echo "$me: SKIP: python3 is needed to read the JSON"
	exit 77
fi

# sweep FILE ARGS...: the batch's JSON into $T/FILE (a failure is a check)
sweep() {
	_f=$1
	shift
	if "$ZMPTUI" --batch -j2 --format json "$@" >"$T/$_f" 2>"$T/$_f.err"; then
		pass
	else
		fail "zmptui --batch $* exits 0" "$(cat "$T/$_f.err")"
	fi
}

# the notch's neighbourhood, 1e-4 Hz apart, and the whole band at 3000 points
sweep u30.json --load "$U"
sweep u3000.json --load "$U" --set points=3000
sweep uint.json --load "$U" --set propagation=integrate
sweep chirp.json --load "$U" --set excitation=chirp
sweep var.json --load "$U" --variant "$L"
# yawroll-mf at 8 deg below 1 Hz: the low frequencies spin (left out)
sweep spun.json --load "$EXAMPLES/gmc2500-loaded-mf.cfg" --set steer_amplitude=8 --set points=8 \
	--set f_max=1
for s in -1% +1%; do
	sweep "dense$s.json" --load "$U" --set roll_stiffness=$s --set f_min=1.6 --set f_max=2.0 \
		--set points=4001 --set spacing=linear
	sweep "r30$s.json" --load "$U" --set roll_stiffness=$s
done
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --sensitivity --format json
cp "$T/out" "$T/sens.json"
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --sensitivity --simulated --format json
cp "$T/out" "$T/senssim.json"
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --sensitivity --format tsv
cp "$T/out" "$T/sens.tsv"

cat >"$T/check.py" <<'EOF'
import json, math, sys
T = sys.argv[1]
def load(name):
    return json.load(open(T + "/" + name))
def say(ok, what):
    print(("ok " if ok else "FAIL ") + what)
def grid_min(v, key):
    # the smallest value of KEY over the points, and where
    p = min(v["points"], key=lambda p: p[key])
    return p["freq_hz"], p[key]

u30 = load("u30.json")["baseline"]
m = u30["metrics"]
# 1. against a 3000-point sweep's grid notch
f3, g3 = grid_min(load("u3000.json")["baseline"], "gain_db")
say(abs(m["notch_freq_refined_hz"] - f3) <= 0.005,
    "refined notch %.5f Hz vs 3000-point grid %.5f Hz (0.005 Hz)" % (m["notch_freq_refined_hz"], f3))
say(abs(m["notch_gain_refined_db"] - g3) <= 0.05,
    "refined notch %.4f dB vs 3000-point grid %.4f dB (0.05 dB)" % (m["notch_gain_refined_db"], g3))
# closer than the grid's own notch, which it keeps
say(abs(m["notch_freq_hz"] - f3) > 0.05, "the grid notch %.4f Hz stays a grid point" % m["notch_freq_hz"])
say(any(p["freq_hz"] == m["notch_freq_hz"] for p in u30["points"]), "notch_freq_hz is a grid frequency")
i = [p["freq_hz"] for p in u30["points"]].index(m["notch_freq_hz"])
lo, hi = u30["points"][i - 1]["freq_hz"], u30["points"][i + 1]["freq_hz"]
say(lo < m["notch_freq_refined_hz"] < hi, "the refined notch within the grid notch's neighbours")
say(m["notch_gain_refined_db"] <= m["notch_gain_db"], "the refined notch no higher than the grid's")
# 2. the integrator's single runs
mi = load("uint.json")["baseline"]["metrics"]
say(abs(mi["notch_freq_refined_hz"] - f3) <= 0.005 and abs(mi["notch_gain_refined_db"] - g3) <= 0.05,
    "integrator: refined notch %.5f Hz %.4f dB" % (mi["notch_freq_refined_hz"], mi["notch_gain_refined_db"]))
# 3. a peak at the band edge: the edge point's own
p0 = u30["points"][0]
say(m["peak_freq_hz"] == p0["freq_hz"] and m["peak_freq_refined_hz"] == p0["freq_hz"]
    and m["peak_gain_refined_db"] == p0["gain_db"], "a peak at the band edge is the edge point's")
# 4. the chirp's estimate has no single-frequency run: null
mc = load("chirp.json")["baseline"]["metrics"]
say(all(mc[k] is None for k in ("notch_freq_refined_hz", "notch_gain_refined_db")),
    "a chirp's refined notch is null")
say(mc["notch_freq_hz"] is not None, "a chirp's grid notch stays")
# 4b. a neighbour left out: null; the notch at the band's top: that point's
b = load("spun.json")["baseline"]
pts, ms = b["points"], b["metrics"]
i = [p["freq_hz"] for p in pts].index(ms["peak_freq_hz"])
say(i > 0 and pts[i - 1]["spun"] and not pts[i]["spun"],
    "the grid peak %.3f Hz has a spun neighbour below" % ms["peak_freq_hz"])
say(ms["peak_freq_refined_hz"] is None and ms["peak_gain_refined_db"] is None,
    "its refined peak is null")
say(ms["notch_freq_hz"] == pts[-1]["freq_hz"] and ms["notch_freq_refined_hz"] == pts[-1]["freq_hz"]
    and ms["notch_gain_refined_db"] == pts[-1]["gain_db"], "a notch at the band's top is that point's")
# 5. keys after the grid ones, in every block; the delta is variant - baseline
keys = ["peak_gain_refined_db", "peak_freq_refined_hz", "notch_gain_refined_db", "notch_freq_refined_hz"]
at = list(m).index("critical_steer_lin_deg") + 1
say(list(m)[at:at + 4] == keys, "the refined keys follow critical_steer_lin_deg in metrics: %s" % list(m)[at:at + 4])
d = load("var.json")
for k in keys:
    want = d["variant"]["metrics"][k] - d["baseline"]["metrics"][k]
    say(abs(d["delta"]["metrics"][k] - want) <= 1e-9 * max(1, abs(want)), "delta %s" % k)
# 6. sensitivity against a dense grid's finite difference, analytic and simulated
for key, sens in (("lin_gain_db", "sens.json"), ("gain_db", "senssim.json")):
    fm, _ = grid_min(load("dense-1%.json")["baseline"], key)
    fp, _ = grid_min(load("dense+1%.json")["baseline"], key)
    ref = (fp - fm) / 2
    rows = {r["key"]: r for r in load(sens)["sensitivity"]["rows"]}
    eff = rows["roll_stiffness"]["effects"]
    e = eff.get("notch_freq_refined_hz")
    say(e is not None and e != 0 and abs(e - ref) <= 0.25 * abs(ref),
        "%s: notch effect of roll_stiffness %r Hz vs dense-grid difference %.5f Hz" % (sens, e, ref))
    say(abs(ref) > 0.003, "%s: the dense-grid difference %.5f Hz is about 0.006 Hz" % (sens, ref))
    say(list(eff) == ["peak_gain_refined_db", "notch_freq_refined_hz", "roll_freq_hz",
                      "critical_steer_deg", "ssf", "cop_peak_gain_db"], "%s: the headline" % sens)
# 7. the preview's refinement is |G_lin|'s: the analytic notch effect above
# used it; the 30-point runs at +-1 % agree with the sensitivity's effect
mp = load("r30+1%.json")["baseline"]["metrics"]["notch_freq_refined_hz"]
mm = load("r30-1%.json")["baseline"]["metrics"]["notch_freq_refined_hz"]
rows = {r["key"]: r for r in load("senssim.json")["sensitivity"]["rows"]}
say(abs(rows["roll_stiffness"]["effects"]["notch_freq_refined_hz"] - (mp - mm) / 2) <= 1e-9,
    "--simulated's effect is the difference of --set runs' refined notches")
EOF
python3 "$T/check.py" "$T" >"$T/checks" 2>&1
sed -n "s/^ok /  /p" "$T/checks"
tally "the refined metrics against dense grids" "$T/checks"
check "the sensitivity table's header names the refined keys" \
	grep -q "^key	value	unit	difference	peak_gain_refined_db	notch_freq_refined_hz	" "$T/sens.tsv"

# ---- --optimise: refined keys as objective and constraint; --band ---------
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --optimise max:notch_freq_refined_hz \
	--free roll_stiffness=60000..80000 --constraint 'notch_gain_refined_db>=3' --format json
cp "$T/out" "$T/opt.json"
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --optimise min:notch_gain_db \
	--free roll_stiffness=60000..80000 --format json
# a band below the notch: its smallest gain is at the band's top grid point
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --optimise min:notch_gain_refined_db \
	--free roll_stiffness=60000..80000 --band 0.5..1.5 --format json
cp "$T/out" "$T/optband.json"
expect_exit 0 "$ZMPTUI" --batch -j1 --load "$U" --optimise min:notch_gain_refined_db \
	--free roll_stiffness=60000..80000 --band 1..2.5 --format json
cp "$T/out" "$T/optband2.json"
cat >"$T/opt.py" <<'EOF'
import json, sys
T = sys.argv[1]
def say(ok, what):
    print(("ok " if ok else "FAIL ") + what)
u = json.load(open(T + "/u30.json"))["baseline"]
o = json.load(open(T + "/opt.json"))["optimisation"]
say(o["objective"] == "max:notch_freq_refined_hz", "objective named as given")
say(o["optimum"]["roll_stiffness"] > 79000,
    "the refined notch rises with roll stiffness: optimum at %r" % o["optimum"]["roll_stiffness"])
say(abs(o["objective_start"] - u["metrics"]["notch_freq_refined_hz"]) <= 1e-9,
    "the objective at the start is the batch's refined notch")
ob = json.load(open(T + "/optband.json"))["optimisation"]
inband = [p for p in u["points"] if 0.5 <= p["freq_hz"] <= 1.5]
top = max(inband, key=lambda p: p["freq_hz"])
say(abs(ob["objective_start"] - min(p["gain_db"] for p in inband)) <= 1e-9
    and min(inband, key=lambda p: p["gain_db"]) is top,
    "--band 0.5..1.5: the band's notch is its top grid point's gain %r" % ob["objective_start"])
ob2 = json.load(open(T + "/optband2.json"))["optimisation"]
say(abs(ob2["objective_start"] - u["metrics"]["notch_gain_refined_db"]) <= 1e-9,
    "--band 1..2.5 holds the notch: the whole grid's refined value")
EOF
python3 "$T/opt.py" "$T" >"$T/optchecks" 2>&1
tally "--optimise with the refined metrics" "$T/optchecks"

finish
