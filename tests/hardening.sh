#!/bin/sh
# hardening.sh - the batch binary against nasty inputs and faults.
#
# 1. Parameter sets that look valid but are not kind to an integrator (very
#    stiff, very soft, huge speed, tiny inertias, tight tolerances on big
#    grids, 1 kHz, extreme payloads): each must either succeed with finite
#    numbers only, or fail with exit 1 (naming the frequency) or 2 (naming a
#    key, a mode or the work), a message and nothing on stdout.  Never a
#    signal, never a hang: each runs under `timeout`.
# 2. Command-line misuse: exit 2 and a message.
# 3. Files: --output into a file-size limit (a full disk, as root too) and
#    into a read-only folder leave the old file untouched; an include without
#    read permission is refused (as an unprivileged user when run as root).
#
# HARDENING_TIMEOUT (default 60 s, 240 s in a sanitizer build) bounds each run.

. "${top_srcdir:-.}/tests/lib.sh"

if [ -n "${HARDENING_TIMEOUT:-}" ]; then
	limit=$HARDENING_TIMEOUT
elif [ "${ZMP_SANITIZED:-no}" = yes ]; then
	limit=240
else
	limit=60
fi
if ! have timeout; then
	echo "hardening.sh: SKIP: no timeout(1)" >&2
	exit 77
fi

BASE=$EXAMPLES/gmc2500-unladen.cfg
LOADED=$EXAMPLES/gmc2500-loaded.cfg

# finite_json FILE: no nan/inf anywhere in the output
finite_out() {
	! grep -qiE '(^|[^a-z])(-?nan|-?inf(inity)?)([^a-z]|$)' "$1"
}

# nasty DESC ARGS...: one parameter set through a full sweep.
nasty() {
	_desc=$1
	shift
	_t0=$(date +%s)
	timeout "$limit" "$ZMPTUI" --batch --load "$BASE" --format json -j 2 \
		--set propagation="$PROP" "$@" >"$T/out" 2>"$T/err" </dev/null
	rc=$?
	_dt=$(($(date +%s) - _t0))
	case $rc in
	0)
		if [ -s "$T/out" ] && finite_out "$T/out" && grep -q '"points"' "$T/out"; then
			pass
		else
			fail "$_desc: exit 0 but the output is empty or not finite" "$(head -c 300 "$T/out")"
		fi
		;;
	1)
		# a computation failure names the frequency
		if [ ! -s "$T/out" ] && grep -q 'f = [0-9.e+-]* Hz: ' "$T/err"; then
			pass
		else
			fail "$_desc: exit 1 without 'f = ... Hz:' on stderr, or with stdout" \
				"$(head -c 300 "$T/err")"
		fi
		;;
	2)
		if [ ! -s "$T/out" ] && grep -q '^zmptui: .*: ' "$T/err"; then
			pass
		else
			fail "$_desc: exit 2 without a message, or with stdout" "$(head -c 300 "$T/err")"
		fi
		;;
	124)
		fail "$_desc: still running after $limit s (a hang?)" "$*"
		;;
	*)
		fail "$_desc: exit $rc (a signal?)" "$(head -c 300 "$T/err")"
		;;
	esac
	echo "  $_desc: exit $rc in ${_dt}s: $(head -c 160 "$T/err" | tr '\n' ' ')"
}

# must_refuse DESC PATTERN ARGS...: exit 2 and PATTERN on stderr.
must_refuse() {
	_desc=$1
	_pat=$2
	shift 2
	run timeout "$limit" "$ZMPTUI" --batch --load "$BASE" "$@"
	if [ "$rc" -eq 2 ] && grep -qF -- "$_pat" "$T/err" && [ ! -s "$T/out" ]; then
		pass
	else
		fail "$_desc: want exit 2 and '$_pat', got exit $rc" "$(head -c 300 "$T/err")"
	fi
}

# Every set twice: by the closed form and by the integrator (doc/physics.md
# §7): they fail differently (the integrator on stiffness and settle work,
# the closed form only on its own work bound and eq. 3's denominator).
nasty_sets() {
echo "# nasty but valid-looking parameter sets, propagation $PROP (timeout $limit s each)"
nasty "very stiff tyres" --set cornering_stiffness_front=1e9 --set cornering_stiffness_rear=1e9
nasty "soft tyres" --set cornering_stiffness_front=1 --set cornering_stiffness_rear=1
nasty "very stiff roll" --set roll_stiffness=1e9
nasty "no roll damping" --set roll_damping=0
nasty "huge roll damping" --set roll_damping=1e7
nasty "huge speed" --set speed=1000
nasty "crawling" --set speed=0.05
nasty "tiny yaw inertia" --set yaw_inertia=1e-6
nasty "tiny roll inertia" --set roll_inertia=1e-6
nasty "tiny inertias" --set roll_inertia=1e-3 --set yaw_inertia=1e-3 --set pitch_inertia=0
nasty "huge inertias" --set roll_inertia=1e12 --set yaw_inertia=1e12
nasty "tolerance 1e-14, 10000 points" --set tolerance=1e-14 --set points=10000
nasty "endless grid" --set points=10000 --set settle=1000 --set cycles=1000
nasty "1 kHz" --set f_max=1000
nasty "1 kHz at 1e-14" --set f_min=100 --set f_max=1000 --set tolerance=1e-14 --set points=10
nasty "very low frequency at 1e-14" --set f_min=0.001 --set tolerance=1e-14 --set points=5
nasty "lightly damped, slowly settling" --set roll_damping=10
nasty "large steer: tips over" --set steer_amplitude=89
nasty "steep bank" --set bank_angle=85
nasty "bank and steer" --set bank_angle=60 --set steer_amplitude=30
nasty "I_xz near singular" --set product_inertia_xz=2000
nasty "heavy high payload" --load "$LOADED" --set payload.rack.mass=1e6 --set payload.rack.height=3
nasty "mass 1e12 kg" --set mass=1e12 --set sprung_mass=1e12
nasty "tiny vehicle" --set mass=1e-3 --set sprung_mass=1e-3 --set roll_inertia=1e-6 \
	--set yaw_inertia=1e-6
nasty "tiny track" --set track_width=1e-6
nasty "tall roll axis" --set roll_axis_height=0.69
nasty "tolerance 1e-2, 2 points" --set tolerance=1e-2 --set points=2
nasty "one cycle, no settling" --set cycles=1 --set settle=0
# the loaded variant: an extreme payload through a variant file
printf 'include = %s\n[payload anvil]\nmass = 1e9 kg\nx = 0 m\nheight = 0.9 m\n' "$BASE" \
	>"$T/anvil.cfg"
nasty "a 1e9 kg payload" --variant "$T/anvil.cfg"
printf 'include = %s\n[payload tower]\nmass = 5000 kg\nx = 0 m\nheight = 1e4 m\nroll_inertia = 1e12\n' \
	"$BASE" >"$T/tower.cfg"
nasty "a payload 10 km up" --variant "$T/tower.cfg"
{
	echo "include = $BASE"
	for i in $(seq 1 64); do
		printf '[payload p%d]\nmass = 10 kg\nx = %s m\nheight = 1.%d m\n' "$i" "0.0$((i % 10))" "$i"
	done
} >"$T/p64.cfg"
nasty "64 payloads" --variant "$T/p64.cfg"
}
PROP=exact nasty_sets
PROP=integrate nasty_sets

echo "# refused with a reason"
must_refuse "tiny yaw inertia, integrated" "too stiff" --set yaw_inertia=1e-6 \
	--set propagation=integrate
must_refuse "endless grid" "points: too much work" --set points=10000 --set settle=1000 \
	--set cycles=1000
must_refuse "endless grid, integrated" "points: too much work" --set points=10000 \
	--set settle=1000 --set cycles=1000 --set propagation=integrate
must_refuse "mass 1e308" "mass: out of range" --set mass=1e308
must_refuse "unit overflow" "mass: number out of range" --set "mass=1e308 t"
must_refuse "denormal" "number out of range" --set mass=1e-310
must_refuse "NaN" "bad number 'nan'" --set mass=nan
must_refuse "inf" "bad number" --set mass=inf
must_refuse "hex" "hexadecimal" --set mass=0x10
must_refuse "1e400" "number out of range" --set speed=1e400
must_refuse "points 10001" "points: must be between 2 and 10000" --set points=10001
must_refuse "tolerance 1e-15" "tolerance: must be between" --set tolerance=1e-15
must_refuse "f_max 1001 Hz" "f_max: must be at most 1000 Hz" --set f_max=1001
must_refuse "control character in a name" "control character" --set "name=a$(printf '\033')[2Jb"
must_refuse "invalid UTF-8 in a name" "invalid UTF-8" --set "name=a$(printf '\347')b"
# 64 payloads load (above); the 65th is refused
{ cat "$T/p64.cfg"; printf '[payload p65]\nmass = 1 kg\nx = 0 m\nheight = 1 m\n'; } >"$T/p65.cfg"
run timeout "$limit" "$ZMPTUI" --batch --check --load "$T/p65.cfg"
check "65 payloads refused" [ "$rc" -eq 2 ]
grep_err "[payload p65]: more than 64 payloads" "65 payloads"

echo "# the command line"
opt() {
	_desc=$1
	shift
	run timeout "$limit" "$ZMPTUI" "$@"
	if [ "$rc" -eq 2 ] && [ -s "$T/err" ] && [ ! -s "$T/out" ]; then
		pass
	else
		fail "$_desc: want exit 2, a message and no stdout; got exit $rc" "$(head -c 200 "$T/err")"
	fi
}
opt "unknown option" --batch --load "$BASE" --frobnicate
opt "missing argument" --batch --load
opt "-j 0" --batch --load "$BASE" -j 0
opt "-j abc" --batch --load "$BASE" -j abc
opt "-j huge" --batch --load "$BASE" -j 99999999999999999999
opt "bad format" --batch --load "$BASE" --format xml
opt "--set without =" --batch --load "$BASE" --set mass
opt "--set empty key" --batch --load "$BASE" --set =5
opt "--set unknown key" --batch --load "$BASE" --set wheels=6
opt "--set bad value" --batch --load "$BASE" --set "mass=heavy"
opt "--set empty value" --batch --load "$BASE" --set "mass="
opt "--set no such payload" --batch --load "$BASE" --set payload.none.mass=1
opt "--batch without --load" --batch
opt "missing file" --batch --load "$T/nope.cfg"
opt "a folder" --batch --load "$T"
opt "a device" --batch --load /dev/zero
opt "stray argument" --batch --load "$BASE" extra
opt "output into a folder" --batch --load "$BASE" --output "$T"
opt "output into a missing folder" --batch --load "$BASE" --output "$T/no/such/out.tsv"
opt "set without batch" --load "$BASE" --set mass=1
# an endless pipe is cut at the size limit, not read until memory runs out
if [ -r /dev/zero ]; then
	run timeout "$limit" sh -c "tr '\\000' '#' </dev/zero | \"\$ZMPTUI\" --batch --check --load /dev/stdin"
	check "an endless comment pipe ends in exit 2, not a hang ($rc)" [ "$rc" -eq 2 ]
	grep_err "larger than 16 MiB" "endless pipe"
fi

echo "# files: a full disk, a read-only folder, no permission"
echo "old results" >"$T/res.tsv"
# SIGXFSZ ignored (inherited), so write() returns EFBIG instead of a kill.
(
	trap '' XFSZ
	ulimit -f 1 2>/dev/null || exit 3   # 1 block of 512 bytes: the JSON is far longer
	exec "$ZMPTUI" --batch --load "$BASE" --format json --output "$T/res.tsv"
) >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -eq 3 ]; then
	echo "  (ulimit -f not available: file-size test skipped)"
else
	check "output into a file-size limit: exit 2 (is $rc)" [ "$rc" -eq 2 ]
	grep_err "res.tsv" "full disk message names the file"
	# (the reason, "File too large", is the batch front end's to add)
	check "full disk: old results untouched" [ "$(cat "$T/res.tsv")" = "old results" ]
	check "full disk: no temporary file left" [ -z "$(ls -a "$T" | grep '\.tmp')" ]
	# the program ignores SIGXFSZ itself: the same without the trap
	(
		ulimit -f 1 2>/dev/null || exit 3
		exec "$ZMPTUI" --batch --load "$BASE" --format json --output "$T/res.tsv"
	) >"$T/out" 2>"$T/err"
	rc=$?
	check "file-size limit without trap '' XFSZ: exit 2, not a kill (is $rc)" [ "$rc" -eq 2 ]
	check "file-size limit without trap: old results untouched" \
		[ "$(cat "$T/res.tsv")" = "old results" ]
	check "file-size limit without trap: no temporary file left" \
		[ -z "$(ls -a "$T" | grep '\.tmp')" ]
fi

# As root, permissions do not stop reading or writing: run those checks as
# an unprivileged user (setpriv), or skip them.
unpriv=
if [ "$(id -u)" -ne 0 ]; then
	unpriv=" "
elif have setpriv && setpriv --reuid=nobody --regid=nogroup --clear-groups true 2>/dev/null; then
	unpriv="setpriv --reuid=nobody --regid=nogroup --clear-groups"
elif have setpriv && setpriv --reuid=65534 --regid=65534 --clear-groups true 2>/dev/null; then
	unpriv="setpriv --reuid=65534 --regid=65534 --clear-groups"
fi
if [ -z "$unpriv" ]; then
	echo "  (root without setpriv: permission checks skipped)"
else
	P=$T/perm
	mkdir "$P" "$P/ro"
	cp "$BASE" "$P/base.cfg"
	printf 'include = secret.cfg\n' >"$P/inc.cfg"
	cp "$BASE" "$P/secret.cfg"
	chmod 000 "$P/secret.cfg"
	echo "old" >"$P/ro/res.tsv"
	chmod 755 "$T" "$P"
	chmod 555 "$P/ro"
	chmod 644 "$P/base.cfg" "$P/inc.cfg" "$P/ro/res.tsv"
	# the unprivileged user must reach the binary and the examples
	if $unpriv test -x "$ZMPTUI" && $unpriv test -r "$BASE"; then
		run $unpriv timeout "$limit" "$ZMPTUI" --batch --check --load "$P/inc.cfg"
		check "include without read permission: exit 2 (is $rc)" [ "$rc" -eq 2 ]
		grep_err "inc.cfg:1: include: " "no-permission include names the include line"
		grep_err "Permission denied" "no-permission include says why"
		run $unpriv timeout "$limit" "$ZMPTUI" --batch --check --load "$P/secret.cfg"
		check "a file without read permission: exit 2 (is $rc)" [ "$rc" -eq 2 ]
		grep_err "Permission denied" "no-permission file"
		run $unpriv timeout "$limit" "$ZMPTUI" --batch --load "$P/base.cfg" --output "$P/ro/res.tsv"
		check "output into a read-only folder: exit 2 (is $rc)" [ "$rc" -eq 2 ]
		grep_err "Permission denied" "read-only folder"
		check "read-only folder: old file untouched" [ "$(cat "$P/ro/res.tsv")" = "old" ]
	else
		echo "  (the unprivileged user cannot reach $ZMPTUI: permission checks skipped)"
	fi
	chmod 755 "$P/ro"
	chmod 644 "$P/secret.cfg"
fi

finish
