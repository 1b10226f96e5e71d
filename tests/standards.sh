#!/bin/sh
# standards.sh - the standards' numbers through the real binary
# (doc/output.md §7.1, doc/physics.md §19): --fmvss126's JSON block in
# exactly its shape, its amplitudes worked out here from a_deg, its
# verdicts from its own runs, the GVWR's limit, one TSV/CSV row a run; the
# iso7401 and fmvss126 blocks of --manoeuvre step / sine-dwell; the
# steady-state metrics and srt_note of a sweep; the usage errors.
#
# Needs: POSIX sh; python3 for the JSON checks (skipped without it).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
L=$EXAMPLES/gmc2500-loaded.cfg
LMF=$EXAMPLES/gmc2500-loaded-mf.cfg

# ---- usage ------------------------------------------------------------------
expect_exit 2 "$ZMPTUI" --batch --load "$U" --fmvss126 --manoeuvre step
expect_quiet_failure "--fmvss126 with --manoeuvre"
grep_err "--manoeuvre does not go with --fmvss126" "--fmvss126 with --manoeuvre"
expect_exit 2 "$ZMPTUI" --batch --load "$U" --fmvss126 --tip-up
expect_exit 2 "$ZMPTUI" --batch --load "$U" --fmvss126 --export "$T/ex"
check "--fmvss126 --export leaves no folder" test ! -e "$T/ex"
expect_exit 2 "$ZMPTUI" --load "$U" --fmvss126
grep_err "--fmvss126 goes with --batch" "--fmvss126 without --batch"
expect_exit 2 "$ZMPTUI" --batch --load "$U" --fmvss126 --check
expect_exit 2 "$ZMPTUI" --batch --load "$U" --set gvwr=-1 --fmvss126
grep_err "gvwr" "a negative gvwr"

# a series whose sis never reaches 0.3 g: exit 1, said, nothing on stdout
expect_exit 1 "$ZMPTUI" --batch --load "$LMF" --set steer_limit=0.5 --fmvss126
expect_quiet_failure "--fmvss126 without delta_03g"
grep_err "--fmvss126: sine-dwell refused: sis: |a_Gy| never reaches 0.3 g below steer_limit 0.5 deg" \
	"--fmvss126 without delta_03g"
expect_exit 2 "$ZMPTUI" --batch --load "$U" --set manoeuvre.sine-dwell.speed=0 --fmvss126
grep_err "manoeuvre.sine-dwell.speed: must be > 0" "the entry speed 0"

# ---- TSV and CSV: one row a run ----------------------------------------------
expect_exit 0 "$ZMPTUI" --batch --load "$U" --variant "$L" --fmvss126
head -1 "$T/out" | tr '\t' '\n' >"$T/cols"
check "TSV: 20 columns (10 a vehicle)" test "$(wc -l <"$T/cols")" -eq 20
check "TSV: the first column" test "$(sed -n 1p "$T/cols")" = handwheel_amplitude_deg
check "TSV: the variant's last" test "$(sed -n 20p "$T/cols")" = variant_pass
cp "$T/out" "$T/fm.tsv"
expect_exit 0 "$ZMPTUI" --batch --load "$U" --fmvss126 --format csv
check "CSV: commas" grep -q '^handwheel_amplitude_deg,t_bos_s,t_cos_s,' "$T/out"
if grep -q -i 'nan\|inf' "$T/fm.tsv" "$T/out"; then fail "a NaN in the table"; else pass; fi

if ! have python3; then
	echo "$me: note: python3 not found, JSON checks skipped"
	finish
fi

expect_exit 0 "$ZMPTUI" --batch --load "$U" --variant "$L" --fmvss126 --format json
cp "$T/out" "$T/fm.json"
pycheck "--fmvss126 JSON" "$T/fm.json" '
rows = open(sys.argv[1].replace("fm.json", "fm.tsv")).read().splitlines()
for who in ("baseline", "variant"):
    f = d[who]["fmvss126"]
    say(list(f) == ["a_deg", "runs", "pass_stability", "pass_responsiveness", "pass", "note"],
        who + ": the block keys " + str(list(f)))
    say("no ESC" in f["note"], who + ": the note says the model has no ESC")
    A = f["a_deg"]
    final = max(6.5 * A, 270) if 6.5 * A <= 300 else 300
    want, k = [], 0
    while (1.5 + 0.5 * k) * A < final * (1 - 1e-12):
        want.append((1.5 + 0.5 * k) * A); k += 1
    want.append(final)
    got = [r["handwheel_amplitude_deg"] for r in f["runs"]]
    say(len(got) == len(want) and all(abs(g - w) < 1e-9 * w for g, w in zip(got, want)),
        who + ": amplitudes 1.5 A .. final by 0.5 A (%d runs)" % len(want))
    keys = ["handwheel_amplitude_deg", "t_bos_s", "t_cos_s", "peak_yaw_rate_deg_s",
            "yaw_rate_ratio_1s", "yaw_rate_ratio_1_75s", "lateral_displacement_m",
            "pass_stability", "pass"]
    say(all(list(r) == keys for r in f["runs"]), who + ": the run keys")
    lim = 1.83
    stab = all(r["pass_stability"] for r in f["runs"])
    judged = [r for r in f["runs"] if r["handwheel_amplitude_deg"] >= 5 * A * (1 - 1e-12)]
    resp = len(judged) > 0 and all(r["lateral_displacement_m"] >= lim for r in judged)
    say(f["pass_stability"] == stab, who + ": pass_stability from the runs")
    say(f["pass_responsiveness"] == resp, who + ": pass_responsiveness from the runs at 5 A or more")
    say(f["pass"] == (stab and resp), who + ": the verdict")
    for r in f["runs"]:
        st = r["yaw_rate_ratio_1s"] <= 0.35 and r["yaw_rate_ratio_1_75s"] <= 0.20
        ok = st and (r["handwheel_amplitude_deg"] < 5 * A * (1 - 1e-12) or r["lateral_displacement_m"] >= lim)
        if r["pass_stability"] != st or r["pass"] != ok:
            say(False, who + ": run at %g deg" % r["handwheel_amplitude_deg"]); break
    else:
        say(True, who + ": each run'"'"'s pass from its ratios and displacement")
say(len(rows) == 1 + max(len(d["baseline"]["fmvss126"]["runs"]), len(d["variant"]["fmvss126"]["runs"])),
    "TSV: one row a run")
'

# the GVWR over 3500 kg: the 1.52 m limit; A and the runs are the same
expect_exit 0 "$ZMPTUI" --batch --load "$U" --set gvwr=4000 --fmvss126 --format json
pycheck "gvwr 4000 kg" "$T/out" '
f = d["baseline"]["fmvss126"]
A = f["a_deg"]
judged = [r for r in f["runs"] if r["handwheel_amplitude_deg"] >= 5 * A * (1 - 1e-12)]
say(f["pass_responsiveness"] == all(r["lateral_displacement_m"] >= 1.52 for r in judged),
    "the 1.52 m limit")
say(abs(A - json.load(open(sys.argv[1].replace("out", "fm.json")))["baseline"]["fmvss126"]["a_deg"]) < 1e-12,
    "the same A")
'
# a GVWR that fails the loaded linear truck at 1.83 m but passes at 1.52 m
# is not guessed here: the limit is checked through pass_responsiveness above

# ---- the manoeuvres' blocks -------------------------------------------------
expect_exit 0 "$ZMPTUI" --batch --load "$L" --manoeuvre step --format json
pycheck "step: iso7401" "$T/out" '
m = d["baseline"]["manoeuvre"]
i = m["iso7401"]
say(i["valid"] is True, "valid")
say(abs(i["t50_s"] - 0.5 * 17 / 500) < 1e-12, "t50: half of 17 deg handwheel at 500 deg/s")
say(abs(i["steady_window_s"][1] - m["end_s"]) < 1e-12 and abs(i["steady_window_s"][1] - i["steady_window_s"][0] - 0.5) < 1e-12,
    "the last 0.5 s")
for q, u in (("yaw_rate", "deg_s"), ("lateral_acceleration", "m_s2"), ("roll_angle", "deg")):
    for k in ("_steady_" + u, "_gain_" + u + "_per_deg", "_gain_" + u + "_per_handwheel_deg",
              "_response_time_s", "_peak_response_time_s", "_overshoot"):
        say(q + k in i, q + k)
    say(abs(i[q + "_gain_" + u + "_per_deg"] - 17 * i[q + "_gain_" + u + "_per_handwheel_deg"]) < 1e-9 * abs(i[q + "_gain_" + u + "_per_deg"]),
        q + ": per handwheel degree = per road-wheel degree / 17")
h = m["history"]
n = len(h["time_s"])
sel = [j for j in range(1, n) if h["time_s"][j - 1] >= i["steady_window_s"][0] - 1e-9]
span = sum(h["time_s"][j] - h["time_s"][j - 1] for j in sel)
st = sum(0.5 * (h["time_s"][j] - h["time_s"][j - 1]) * (h["yaw_rate_deg_s"][j] + h["yaw_rate_deg_s"][j - 1]) for j in sel) / span
say(abs(i["yaw_rate_steady_deg_s"] - st) < 1e-9 * abs(st), "yaw rate steady: the mean of the history over the window")
'
expect_exit 0 "$ZMPTUI" --batch --load "$L" --format json --set points=2
pycheck "the steady yaw-rate gain is the step's steady state" "$T/out" '
g = d["baseline"]["metrics"]["yaw_rate_gain_1_s"]
say(abs(g - 6.4798136835) < 1e-4 * g, "yaw_rate_gain_1_s %g (1/s) = the step 6.47981 deg/s per deg" % g)
'
expect_exit 0 "$ZMPTUI" --batch --load "$U" --manoeuvre sine-dwell --format json
pycheck "sine-dwell: fmvss126" "$T/out" '
f = d["baseline"]["manoeuvre"]["fmvss126"]
say(abs(f["t_cos_s"] - (1 / 0.7 + 0.5)) < 1e-9, "COS: 1/f + dwell")
say(abs(f["handwheel_amplitude_deg"] - 1.5 * f["a_deg"]) < 1e-9 * f["a_deg"], "1.5 A")
say(f["pass_responsiveness"] is None, "responsiveness not judged below 5 A")
say("no ESC" in f["note"], "the note")
say(f["peak_yaw_rate_deg_s"] < 0, "the peak of the second lobe is negative (left first)")
'
# a hold shorter than the averaging window: no ISO 7401 numbers, all null
expect_exit 0 "$ZMPTUI" --batch --load "$L" --manoeuvre step --set manoeuvre.step.hold=0.2 --format json
pycheck "step: a short hold" "$T/out" '
i = d["baseline"]["manoeuvre"]["iso7401"]
say(i["valid"] is False and i["steady_window_s"] is None, "not valid, no window")
say(all(v is None for k, v in i.items() if k.startswith(("yaw_rate", "lateral", "roll"))), "every number null")
'
# the entry speed is the sine-dwell key: at 80 km/h the run says so
expect_exit 0 "$ZMPTUI" --batch --load "$U" --manoeuvre sine-dwell --set manoeuvre.sine-dwell.speed=80km/h --format json
pycheck "sine-dwell: its own speed" "$T/out" '
say(abs(d["baseline"]["manoeuvre"]["speed_mph"] - 80 / 1.609344) < 1e-9, "80 km/h")
'
expect_exit 0 "$ZMPTUI" --batch --load "$U" --manoeuvre fishhook --format json
pycheck "fishhook: neither block" "$T/out" '
m = d["baseline"]["manoeuvre"]
say("iso7401" not in m and "fmvss126" not in m, "no standards block")
'

# ---- the steady-state metrics -------------------------------------------------
expect_exit 0 "$ZMPTUI" --batch --load "$U" --variant "$LMF" --format json --set points=2
pycheck "steady-state metrics" "$T/out" '
b, v = d["baseline"]["metrics"], d["variant"]["metrics"]
for k in ("understeer_gradient_deg_per_g", "roll_gradient_deg_per_g", "sideslip_gradient_deg_per_g",
          "yaw_rate_gain_1_s", "characteristic_speed_m_s", "critical_speed_m_s", "srt_g", "srt_load_g"):
    say(k in b and k in v and k in d["delta"]["metrics"], k)
say(b["critical_speed_m_s"] is None and b["characteristic_speed_m_s"] > 0, "understeer: the characteristic speed")
say(b["srt_g"] < d["baseline"]["derived"]["ssf"], "srt_g below SSF")
say("srt_note" not in b, "no note where the threshold is found")
say(v["srt_g"] is None and v["srt_load_g"] is None, "yawroll-mf: null")
say(v["srt_note"].startswith("slides at ") and v["srt_note"].endswith(" g"), "yawroll-mf: " + v["srt_note"])
say(float(v["srt_note"].split()[2]) < 0.85, "slides below the friction")
'
finish
