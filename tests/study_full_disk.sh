#!/bin/sh
# study_full_disk.sh - a study run whose disk fills (doc/studies.md §4.1):
# on a 64 KiB tmpfs the run stops with exit 2 naming the shard and "No
# space left on device", every shard still ends in a whole record (a short
# write is cut off again), collect counts the rest missing, and once there
# is room a resume completes the study with the table of a run that never
# ran out.  Needs root and mount(8) (tmpfs); skipped (77) otherwise.

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

M=$T/small
mkdir "$M"
if [ "$(id -u)" -ne 0 ] || ! mount -t tmpfs -o size=64k tmpfs "$M" 2>/dev/null; then
	echo "$me: SKIP: cannot mount a small tmpfs (needs root)" >&2
	exit 77
fi
trap 'umount "$M" 2>/dev/null; rm -rf "$T"' EXIT
trap 'umount "$M" 2>/dev/null; rm -rf "$T"; exit 130' INT

cat >"$T/s.study" <<EOF
[study]
base = $EXAMPLES/gmc2500-unladen.cfg
[vary mass]
range = 2400 .. 2700 kg
steps = 600
EOF
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$T/ref" -j 2
expect_exit 0 "$ZMPTUI" --collect "$T/ref"
cp "$T/out" "$T/ref.tsv"

D=$M/runs
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --output "$D" -j 2
check "a full disk stops the run, naming the shard and the reason" \
	grep -q "^zmptui: case [0-9]*: $D/.*\.shard: cannot write: No space left on device" "$T/err"
whole=1
for f in "$D"/*.shard; do
	[ "$(tail -c 1 "$f" | od -An -c | tr -d ' ')" = '\n' ] || whole=0
done
check "... every shard ends in a whole record" [ "$whole" -eq 1 ]
expect_exit 1 "$ZMPTUI" --collect "$D"
check "... collect counts the rest missing" grep -q 'cases missing: ' "$T/err"
mount -o remount,size=4m "$M"
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$D" -j 2
check "with room again, the resume completes the study" grep -q ' 0 failed' "$T/err"
expect_exit 0 "$ZMPTUI" --collect "$D"
check "... with the table of a run that had room" cmp -s "$T/out" "$T/ref.tsv"
finish
