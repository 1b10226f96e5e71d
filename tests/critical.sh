#!/bin/sh
# critical.sh - --critical through the real binary as doc/physics.md §12
# defines it, on the loaded tyre-model example (yawroll-mf): a spin below a
# lift (the scan goes on), a lift only an extended settle time sees, the
# notes and brackets (doc/output.md §5a).  Expected values come from the
# scan's arithmetic (0.25 x 1.25^k deg), from sweeps of the same binary at
# those amplitudes (a sweep is the definition's run), from the settle rule
# recomputed from the JSON's eigenvalues, and from an independent
# implementation's 4.601 deg at 0.344 Hz.  tests/test_critical.c checks
# every frequency of the band against sweeps, by both criteria.

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

MF=$EXAMPLES/gmc2500-loaded-mf.cfg
Z() {
	"$ZMPTUI" "$@"
}
if ! have python3; then
	echo "$me: SKIP: python3 not found"
	exit 77
fi
# one frequency of the example (the grid's first point is f_min exactly)
at() {
	_f=$1
	shift
	Z --batch --load "$MF" --set f_min="$_f" --set f_max="$(python3 -c "print($_f * 1.01)")" \
		--set points=2 --format json "$@"
}
point() {   # point KEY FILE: the first point's KEY, as JSON
	python3 -c "import json,sys; print(json.dumps(json.load(open(sys.argv[2]))['baseline']['points'][0][sys.argv[1]]))" "$1" "$2"
}

# 1. A spin below a lift, at 0.1 Hz: the scan's runs spin from 2.91 deg
# (0.25 x 1.25^11) on, yet a larger steer unloads a wheel before it spins.
expect_exit 0 at 0.1 --critical && cp "$T/out" "$T/c01.json"
pycheck "0.1 Hz" "$T/c01.json" '
p = d["baseline"]["points"][0]
scan = [0.25 * 1.25 ** k for k in range(40) if 0.25 * 1.25 ** k <= 30]
say(p["critical_spin_deg"] is not None and abs(p["critical_spin_deg"] - scan[11]) < 1e-9,
    "critical_spin_deg %r is the scan amplitude 0.25 x 1.25^11 = %r" % (p["critical_spin_deg"], scan[11]))
L = p["critical_steer_load_deg"]
say(L is not None and L > p["critical_spin_deg"], "a wheel unloads at %r deg, above the spin" % L)
say("critical_load_note" not in p and "critical_note" not in p, "no note where there is a value")
for key, val in (("critical_bracket_deg", p["critical_steer_deg"]), ("critical_load_bracket_deg", L)):
    b = p[key]
    say(b is not None and len(b) == 2 and b[1] == val and 0 < b[1] - b[0] <= 0.01 + 1e-12,
        "%s %r: upper end the value, 0.01 deg wide" % (key, b))
'
spin=$(point critical_spin_deg "$T/c01.json")
load=$(point critical_steer_load_deg "$T/c01.json")
lo=$(python3 -c "import json;print(json.load(open('$T/c01.json'))['baseline']['points'][0]['critical_load_bracket_deg'][0])")
expect_exit 0 at 0.1 --set steer_amplitude="$spin"
pycheck "the sweep at the spin amplitude" "$T/out" '
p = d["baseline"]["points"][0]
say(p["spun"] is True, "a sweep at critical_spin_deg spins")
say(p["lift"] is False or p["lift"]["by"] == "zmp", "and no wheel unloads before it")'
# every scan amplitude below it: no spin
prev=$(python3 -c "print(0.25 * 1.25 ** 10)")
expect_exit 0 at 0.1 --set steer_amplitude="$prev"
pycheck "the scan amplitude below" "$T/out" 'say(d["baseline"]["points"][0]["spun"] is False, "a sweep at 0.25 x 1.25^10 deg does not spin")'
expect_exit 0 at 0.1 --set steer_amplitude="$load"
pycheck "the sweep at the load critical steer" "$T/out" '
p = d["baseline"]["points"][0]
say(p["lift"] is not False, "a sweep at critical_steer_load_deg lifts a wheel: %r" % p["lift"])'

# 2. The notes where nothing lifts: with the limit at 10 deg nothing unloads
# a wheel at 0.1 Hz, and some scan run spun; at 3 Hz nothing lifts or spins.
expect_exit 0 at 0.1 --critical --set steer_limit=10
pycheck "steer_limit 10" "$T/out" '
p = d["baseline"]["points"][0]
say(p["critical_steer_load_deg"] is None and p["critical_load_bracket_deg"] is None, "no load value, no bracket")
say(p.get("critical_load_note") == "no lift below steer_limit; spins from 2.91 deg", "note: %r" % p.get("critical_load_note"))
say(p["critical_steer_deg"] is not None and "critical_note" not in p, "the ZMP criterion still has its value")'
expect_exit 0 at 3 --critical
pycheck "3 Hz" "$T/out" '
p = d["baseline"]["points"][0]
say(p["critical_steer_deg"] is None and p["critical_steer_load_deg"] is None, "nothing lifts at 3 Hz")
say(p.get("critical_note") == "no lift below steer_limit" and p.get("critical_load_note") == "no lift below steer_limit", "both notes: %r, %r" % (p.get("critical_note"), p.get("critical_load_note")))
say(p["critical_spin_deg"] is None and p["critical_bracket_deg"] is None, "no spin, no bracket")
say(d["baseline"]["metrics"]["critical_steer_deg"] is None, "the metric is null")'

# 3. A lift after the settle time, at 0.344 Hz: the ZMP reaches T/2 only in
# the run whose settle time was extended (the response had not settled at
# the end of the first window).  An independent implementation of §12 finds
# 4.601 deg here; the search once stopped at the first window and said 4.627.
expect_exit 0 at 0.344 --critical && cp "$T/out" "$T/c344.json"
pycheck "0.344 Hz" "$T/c344.json" '
p = d["baseline"]["points"][0]
c = p["critical_steer_deg"]
say(c is not None and abs(c - 4.601) <= 0.01, "critical_steer_deg %r within 0.01 deg of 4.601" % c)'
crit=$(point critical_steer_deg "$T/c344.json")
lo=$(python3 -c "import json;print(json.load(open('$T/c344.json'))['baseline']['points'][0]['critical_bracket_deg'][0])")
expect_exit 0 at 0.344 --set steer_amplitude="$crit" && cp "$T/out" "$T/s344.json"
pycheck "the sweep at the critical steer" "$T/s344.json" '
b = d["baseline"]; p = b["points"][0]; t = b["test"]
# the first window of the settle rule (doc/physics.md §4.2), from the eigenvalues
sig = min(-e[0] for e in b["eigenvalues"])
f = p["freq_hz"]
ts = math.ceil(max(t["settle"] / f, math.log(1 / t["tolerance"]) / sig) * f - 1e-9) / f
te = ts + t["cycles"] / f
lift = p["lift"]
say(lift is not False and lift["by"] == "zmp", "the sweep at %r deg lifts by the ZMP: %r" % (p["freq_hz"], lift))
say(lift is not False and lift["time_s"] > te, "after the first window ends (%.3f s > %.3f s)" % (lift["time_s"] if lift else -1, te))'
expect_exit 0 at 0.344 --set steer_amplitude="$lo"
pycheck "the sweep at the lower end" "$T/out" 'say(d["baseline"]["points"][0]["lift"] is False, "no lift at the bracket lower end")'

# 4. The trace is the same run: at the critical steer its y_zmp reaches T/2
# (within the samples' resolution) after the first window, so its window
# was extended as the sweep's was.
expect_exit 0 Z --batch --load "$MF" --trace 0.344 --set steer_amplitude="$crit" --format json
pycheck "trace at the critical steer" "$T/out" '
tr = d["trace"]["baseline"]
half = tr["half_track"]
m = max(abs(y) for y in tr["y_zmp"])
say(m > 0.999 * half, "max |y_zmp| %.6f m reaches T/2 = %.3f m" % (m, half))
say(tr["t_end"] > 21, "the window extended past the first one: t_end %.2f s" % tr["t_end"])'

# 5. TSV keeps its two critical columns
expect_exit 0 at 0.1 --critical --format tsv
check "TSV: the critical columns as they were" sh -c "head -1 '$T/out' | grep -q 'critical_steer_deg	critical_steer_load_deg\$'"

finish
