#!/bin/sh
# chirp.sh - the real binary with [test] excitation = chirp (doc/physics.md
# §14, doc/output.md §2, §3): the JSON test block's chirp keys and the
# defaults by estimator, coherence in JSON and as the last TSV/CSV column
# (and never in a sine run), ratio against the analytic columns at 1e-5 rad
# on both examples, the record by --trace chirp (its length from the sample
# rate and the record's time, the input against the law written out here),
# the refusals (--trace chirp on a sine test, with --export, bad keys by
# FILE:LINE).  Needs python3 for the JSON checks (skipped without).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
L=$EXAMPLES/gmc2500-loaded.cfg
if ! have python3; then
	echo "$me: SKIP: python3 not found"
	exit 77
fi

# ---- JSON: the test block, coherence, accuracy ---------------------------
for cfg in "$U" "$L"; do
	n=${cfg##*/}
	run "$ZMPTUI" --batch --load "$cfg" --set excitation=chirp --set steer_amplitude=1e-5rad \
		--format json
	check "$n chirp: exit 0" test "$rc" -eq 0
	cp "$T/out" "$T/c.json"
	pycheck "$n chirp ratio" "$T/c.json" '
b = d["baseline"]; t = b["test"]
say(t["excitation"] == "chirp" and t["sweep"] == "log" and t["estimator"] == "ratio",
    "the test block names the chirp")
say(t["sweep_time"] == 20, "sweep_time defaults to 20 s for ratio (%r)" % t["sweep_time"])
say(b["propagation"] == "integrate" and "chirp" in b.get("propagation_note", ""),
    "a chirp integrates, and says why")
wg = max(abs(p["gain_db"] - p["lin_gain_db"]) for p in b["points"])
wp = max(abs(p["phase_deg"] - p["lin_phase_deg"]) for p in b["points"])
say(wg < 0.01 and wp < 0.1, "ratio within 0.01 dB / 0.1 deg of the analytic (%.2g dB, %.2g deg)" % (wg, wp))
say(all(p["coherence"] == 1 for p in b["points"]), "ratio coherence is 1 at every point")
say(all(p["settled"] for p in b["points"]), "the record ends at rest")
say(len(b["points"]) == 30, "30 points")'
done

run "$ZMPTUI" --batch --load "$U" --set excitation=chirp --set estimator=stft --format json
cp "$T/out" "$T/s.json"
pycheck "stft" "$T/s.json" '
b = d["baseline"]; t = b["test"]
say(t["estimator"] == "stft" and t["sweep_time"] == 240, "stft defaults to 240 s")
say(all(0 < p["coherence"] <= 1 for p in b["points"]), "stft coherence in (0, 1]")'
run "$ZMPTUI" --batch --load "$U" --set excitation=chirp --set estimator=h1 --set sweep=linear \
	--set sweep_time=1.5min --format json
cp "$T/out" "$T/h.json"
pycheck "h1, linear, 1.5 min" "$T/h.json" '
b = d["baseline"]; t = b["test"]
say(t["estimator"] == "h1" and t["sweep"] == "linear" and t["sweep_time"] == 90,
    "h1, linear law, sweep_time 1.5 min = 90 s")
say(all(0 <= p["coherence"] <= 1 for p in b["points"]), "h1 coherence in [0, 1]")'
run "$ZMPTUI" --batch --load "$U" --set excitation=chirp --set estimator=h1 --format json
cp "$T/out" "$T/h2.json"
pycheck "h1 default" "$T/h2.json" 'say(d["baseline"]["test"]["sweep_time"] == 60, "h1 defaults to 60 s")'

# ---- a sine run has none of it ---------------------------------------------
run "$ZMPTUI" --batch --load "$U" --format json
check "sine JSON: no coherence" test "$(grep -c coherence "$T/out")" -eq 0
check "sine JSON: no excitation" test "$(grep -c excitation "$T/out")" -eq 0
run "$ZMPTUI" --batch --load "$U"
check "sine TSV: no coherence column" test "$(head -1 "$T/out" | grep -c coherence)" -eq 0

# ---- TSV / CSV: coherence last, and the variant's -------------------------
run "$ZMPTUI" --batch --load "$U" --set excitation=chirp --format csv
check "chirp CSV: coherence is the last column" sh -c "head -1 '$T/out' | grep -q ',coherence\$'"
check "chirp CSV: every row has a value there" \
	sh -c "awk -F, 'NR > 1 && \$NF != 1 { bad = 1 } END { exit bad }' '$T/out'"
printf 'include = %s\n[test]\nexcitation = chirp\n' "$U" >"$T/var.cfg"
sed 's/^\[test\]$/[test]\nexcitation = chirp/' "$U" >"$T/base.cfg"
run "$ZMPTUI" --batch --load "$T/base.cfg" --variant "$T/var.cfg"
check "chirp TSV with a chirp variant: coherence, variant_coherence last" \
	sh -c "head -1 '$T/out' | grep -q '	coherence	variant_coherence\$'"

# ---- --trace chirp -----------------------------------------------------------
run "$ZMPTUI" --batch --load "$U" --set excitation=chirp --trace chirp --format json
check "--trace chirp: exit 0" test "$rc" -eq 0
cp "$T/out" "$T/t.json"
pycheck "--trace chirp" "$T/t.json" '
tr = d["trace"]["baseline"]; t = tr["t"]; u = tr["steer"]
# the record: 20 s of sweep, then the tail in whole periods of 2 f_max of at
# least ln(1/1e-8) / sigma_min (sigma_min = 2.86957 from --check), 8 samples a
# cycle of 6 Hz
tail = math.ceil(math.log(1e8) / 2.86956832764 * 6 - 1e-9) / 6
say(abs(tr["t_end"] - (20 + tail)) < 1e-9, "the record ends after the tail (%r)" % tr["t_end"])
say(tr["samples"] == len(t) == round((20 + tail) * 48) + 1, "48 samples a second")
say(d["trace"]["freq_hz"] == 0 and t[0] == 0 and u[0] == 0, "from rest at t = 0")
f0, f1, T, A = 0.05, 6.0, 20.0, math.radians(1)
k = math.log(f1 / f0)
def law(x):
    th = 2 * math.pi * f0 * T / k * math.expm1(k * x / T)
    the = 2 * math.pi * f0 * T / k * (f1 / f0 - 1)
    # the first taper ends where f reaches f_min / sqrt 2 (doc/physics.md
    # 14.1): its phase 2 pi T (f - f0) / ln k; the last is a whole cycle
    ta = min(2 * math.pi, 2 * math.pi * T * (0.1 / math.sqrt(2) - f0) / k)
    w = 1.0
    if th < ta: w = 0.5 * (1 - math.cos(math.pi * th / ta))
    elif the - th < 2 * math.pi: w = 0.5 * (1 - math.cos((the - th) / 2))
    return A * w * math.sin(th) if 0 < x < T else 0.0
err = max(abs(u[i] - law(t[i])) for i in range(len(t)))
# t is printed to 12 digits (5e-11 s near 20 s): at 6 Hz up to 2e-9 rad of phase
say(err < 4e-9 * A, "steer is the chirp law written out here (%.2g rad)" % err)
say(max(abs(v) for v in tr["y_zmp"][-10:]) < 1e-6, "y_zmp back at rest at the end")'
run "$ZMPTUI" --batch --load "$U" --trace chirp
check "--trace chirp on a sine test: exit 2" test "$rc" -eq 2
check "... saying so" grep -q "trace chirp: the test's excitation is sine" "$T/err"
run "$ZMPTUI" --batch --load "$U" --set excitation=chirp --trace chirp --export "$T/ex"
check "--trace chirp with --export: exit 2" test "$rc" -eq 2
check "... saying so" grep -q "does not go with --export" "$T/err"
check "... and no folder" test ! -e "$T/ex"
run "$ZMPTUI" --batch --load "$U" --trace nope
check "--trace nope: names both forms" grep -q "nor 'chirp'" "$T/err"

# ---- --set errors name the key -------------------------------------------------
run "$ZMPTUI" --batch --load "$U" --set excitation=sweep
check "--set excitation=sweep: exit 2" test "$rc" -eq 2
check "... the words" grep -q "excitation: must be sine or chirp" "$T/err"
run "$ZMPTUI" --batch --load "$U" --set excitation=chirp --set sweep_time=2s
check "--set sweep_time=2s on a chirp: too short" grep -q "sweep_time: too short" "$T/err"
run "$ZMPTUI" --batch --load "$U" --set sweep_time=2s
check "--set sweep_time=2s on a sine test: accepted (unused)" test "$rc" -eq 0

# ---- a spin ends a chirp of a model that is not linear (exit 1) ---------------
run "$ZMPTUI" --batch --load "$EXAMPLES/gmc2500-loaded-mf.cfg" --set excitation=chirp \
	--set steer_amplitude=8
check "yawroll-mf at 8 deg: the chirp spins, exit 1" test "$rc" -eq 1
check "... saying when and at what frequency" grep -q "chirp: spun at t = .* s, the input at .* Hz" "$T/err"
check "... and nothing on stdout" test ! -s "$T/out"

finish
