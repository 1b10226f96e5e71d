#!/bin/sh
# full_disk.sh - every writer on a nearly full file system: --export (new, and
# --force over an old one), --output FILE, --write-variant, the designer's :w
# and :export, and a study's output.  For each, at several amounts of free
# space, the result is whole or absent: exit 0 and the same files as on an
# empty disk (every image ending as its format must), or a failure that names
# the file and "No space left on device" and leaves what was there before
# exactly as it was.  A study interrupted by the full disk resumes, once there
# is room, to the same collected table as a run that never ran out.
#
# A small tmpfs is the full disk: it needs root and a private mount
# namespace (unshare -m), else the test is skipped (exit 77).  The mount
# vanishes with the namespace when the test ends.

if [ -z "${ZMP_FULL_DISK_NS:-}" ]; then
	if [ "$(id -u)" -ne 0 ] || ! command -v unshare >/dev/null 2>&1 ||
		! unshare -m true 2>/dev/null; then
		echo "${0##*/}: SKIP: needs root and unshare -m for a small tmpfs" >&2
		exit 77
	fi
	ZMP_FULL_DISK_NS=1 exec unshare -m sh "$0" "$@"
fi

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

U=$EXAMPLES/gmc2500-unladen.cfg
L=$EXAMPLES/gmc2500-loaded.cfg
M=$T/disk
mkdir "$M" "$T/ref"
mount -t tmpfs -o size=16m tmpfs "$M" 2>/dev/null || {
	echo "$me: SKIP: cannot mount a tmpfs" >&2
	exit 77
}
# the mount namespace is ours alone; unmount before lib.sh's trap removes $T
trap 'umount "$M" 2>/dev/null; TM kill-server >/dev/null 2>&1; rm -rf "$T"' EXIT

# a page always in use: a tmpfs resized to size 0 would have no limit at all
head -c 4096 /dev/zero >"$M/.filler"
# squeeze KB: leave KB kilobytes free on $M (tmpfs can be resized in place)
# (in whole pages of what is used, so the size is never below it)
squeeze() {
	set -- "$1" $(stat -f -c '%b %f %S' "$M")
	mount -o remount,size=$((($2 - $3) * $4 / 1024 + $1))k "$M" ||
		fail "cannot resize the tmpfs to leave $1 KiB free"
}
roomy() {
	mount -o remount,size=64m "$M"
}

# whole FOLDER: every image ends as its format must
whole() {
	for _f in "$1"/*.png; do
		[ -e "$_f" ] || continue
		[ "$(tail -c 12 "$_f" | od -An -tx1 | tr -d ' \n')" = 0000000049454e44ae426082 ] ||
			return 1
	done
	for _f in "$1"/*.pdf; do
		[ -e "$_f" ] || continue
		tail -c 32 "$_f" | grep -q '%%EOF' || return 1
	done
	for _f in "$1"/*.svg; do
		[ -e "$_f" ] || continue
		tail -c 32 "$_f" | grep -q '</svg>' || return 1
	done
	return 0
}

# failed_cleanly DESC WHAT: the run failed (exit 1 or 2) naming WHAT and the
# full disk
failed_cleanly() {
	if [ "$rc" -ne 0 ] && grep -F -q -- "$2" "$T/err" &&
		grep -F -q "No space left on device" "$T/err"; then
		pass
	else
		fail "$1: exit $rc; stderr should name $2 and the full disk" "$(head -c 300 "$T/err")"
	fi
}

FREE="0 4 16 64 160 320 640 900 1100"

# ---- 1. --export into a new folder -------------------------------------------
run "$ZMPTUI" --batch --load "$U" --variant "$L" --export "$T/ref/rev"
[ "$rc" -eq 0 ] || { fail "the reference export" "$(cat "$T/err")"; finish; }
(cd "$T/ref/rev" && ls) >"$T/ref.list"
for kb in $FREE; do
	squeeze "$kb"
	run "$ZMPTUI" --batch --load "$U" --variant "$L" --export "$M/rev$kb"
	if [ "$rc" -eq 0 ]; then
		(cd "$M/rev$kb" && ls) >"$T/got.list"
		check "--export with $kb KiB free: done, so complete" cmp -s "$T/ref.list" "$T/got.list"
		check "--export with $kb KiB free: done, so every image whole" whole "$M/rev$kb"
	else
		check "--export with $kb KiB free: failed with exit 1" [ "$rc" -eq 1 ]
		failed_cleanly "--export with $kb KiB free" "$M/rev$kb/"
		check "--export with $kb KiB free: no folder" [ ! -e "$M/rev$kb" ]
		check "--export with $kb KiB free: no temporary folder left" \
			sh -c "! ls -d '$M/rev$kb'.tmp* 2>/dev/null"
		check "--export with $kb KiB free: the temporary path is not named" \
			sh -c "! grep -q 'tmp[A-Za-z0-9]\{6\}' '$T/err'"
	fi
	rm -rf "$M/rev$kb"
	roomy
done

# ---- 2. --export --force over an old export ------------------------------------
roomy
run "$ZMPTUI" --batch --load "$U" --export "$M/old"
(cd "$M/old" && cksum ./*) >"$T/old.sum"
for kb in 0 64 640 1100; do
	squeeze "$kb"
	run "$ZMPTUI" --batch --load "$U" --variant "$L" --export "$M/old" --force
	if [ "$rc" -eq 0 ]; then
		check "--force with $kb KiB free: done, so every image whole" whole "$M/old"
		roomy
		run "$ZMPTUI" --batch --load "$U" --export "$M/old" --force
		(cd "$M/old" && cksum ./*) >"$T/old.sum"
	else
		failed_cleanly "--export --force with $kb KiB free" "$M/old/"
		(cd "$M/old" && cksum ./*) >"$T/now.sum"
		check "--force with $kb KiB free: the old export is exactly as it was" \
			cmp -s "$T/old.sum" "$T/now.sum"
	fi
	roomy
done

# ---- 3. --output FILE over an old file ------------------------------------------
roomy
"$ZMPTUI" --batch --load "$U" --format json --output "$M/old.json" 2>"$T/err"
cp "$M/old.json" "$T/old.json"
for kb in 0 8 24; do
	squeeze "$kb"
	run "$ZMPTUI" --batch --load "$U" --variant "$L" --format json --output "$M/old.json"
	if [ "$rc" -eq 0 ]; then
		check "--output with $kb KiB free: done, so a whole JSON" grep -q '}}$' "$M/old.json"
		cp "$M/old.json" "$T/old.json"
	else
		failed_cleanly "--output with $kb KiB free" "$M/old.json"
		check "--output with $kb KiB free: the old file is as it was" cmp -s "$T/old.json" "$M/old.json"
		check "--output with $kb KiB free: no temporary file left" \
			sh -c "[ \$(ls -a '$M' | grep -c 'old.json.') -eq 0 ]"
	fi
	roomy
done

# ---- 4. --write-variant over an old variant file --------------------------------
cp "$U" "$M/base.cfg"
printf '# an old variant\ninclude = base.cfg\n' >"$M/opt.cfg"
cp "$M/opt.cfg" "$T/opt.cfg"
squeeze 0
run "$ZMPTUI" --batch --load "$M/base.cfg" --optimise min:peak_gain_db \
	--free roll_stiffness=50000..150000 --write-variant "$M/opt.cfg"
failed_cleanly "--write-variant on a full disk" "$M/opt.cfg"
check "--write-variant on a full disk: the old file is as it was" cmp -s "$T/opt.cfg" "$M/opt.cfg"
roomy

# ---- 5. a study interrupted by the full disk resumes to the same table ----------
S=$T/s.study
sed "s|^base = .*|base = $L|" "$EXAMPLES/gmc2500.study" >"$S"
run "$ZMPTUI" --study "$S" --output "$T/ref/study" -j 2
run "$ZMPTUI" --collect "$T/ref/study"
cp "$T/out" "$T/ref.table"
squeeze 0
run "$ZMPTUI" --study "$S" --output "$M/study" -j 2
check "a study on a full disk stops with an error" [ "$rc" -ne 0 ]
grep_err "No space left on device" "a study on a full disk says why"
roomy
run "$ZMPTUI" --study "$S" --output "$M/study" -j 2
check "the study resumes once there is room" [ "$rc" -eq 0 ]
run "$ZMPTUI" --collect "$M/study"
check "the resumed study's table is the uninterrupted one's" cmp -s "$T/ref.table" "$T/out"

# ---- 6. the designer: :w and :export --------------------------------------------
if ! have tmux; then
	finish
fi
. "$top_srcdir/tests/tui_lib.sh"
trap 'TM kill-server >/dev/null 2>&1; umount "$M" 2>/dev/null; rm -rf "$T"' EXIT
cp "$U" "$M/mine.cfg"
cp "$M/mine.cfg" "$T/mine.cfg"
EXTRA_ENV="ZMPTUI_GNUPLOT=" start fd 100x30 C.UTF-8 --load "$M/mine.cfg"
sweep_done fd
text fd ":set mass 2600 kg"
key fd Enter
wait_for fd "(unsaved)" "an edit before the full disk"
squeeze 0
text fd ":w"
key fd Enter
wait_for fd "No space left on device" ":w on a full disk says the disk is full"
check ":w on a full disk: the file is as it was" cmp -s "$T/mine.cfg" "$M/mine.cfg"
check ":w on a full disk: no temporary file left" \
	sh -c "[ \$(ls -a '$M' | grep -c 'mine.cfg.') -eq 0 ]"
text fd ":export $M/tuirev"
key fd Enter
wait_for fd "No space left on device" ":export on a full disk says the disk is full"
check ":export on a full disk: no folder" [ ! -e "$M/tuirev" ]
roomy
text fd ":w"
key fd Enter
wait_for fd "saved mine.cfg" ":w once there is room saves"
check ":w once there is room: the edit is in the file" grep -q '^mass *= *2600' "$M/mine.cfg"
finish
