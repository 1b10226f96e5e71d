#!/bin/sh
# study_parallel.sh - the GNU parallel launch lines of doc/studies.md §5,
# run for real: one process per case, then --collect; the table must equal
# the one an in-process run of the same study gives (the cases' results do
# not depend on who ran them).  Skipped (77) when GNU parallel is not
# installed (tools/setup-debian.sh installs it).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

if ! have parallel || ! parallel --version 2>/dev/null | grep -q 'GNU parallel'; then
	echo "$me: SKIP: GNU parallel is not installed" >&2
	exit 77
fi
cat >"$T/s.study" <<EOF2
[study]
base = $EXAMPLES/gmc2500-loaded.cfg
[vary roll_stiffness]
values = 50000 70450 90000 N*m/rad
[vary payload.rack.height]
range = 1.2 .. 2.0 m
steps = 4
EOF2
N=12

# in process: the reference table
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$T/ref" -j 2
expect_exit 0 "$ZMPTUI" --collect "$T/ref"
cp "$T/out" "$T/ref.tsv"

# 1. the case number as the argument: seq 0 N-1
run parallel -j 2 "$ZMPTUI" --study "$T/s.study" --case {} --output "$T/p1" ::: $(seq 0 $((N - 1)))
check "parallel ::: \$(seq 0 N-1): exit 0" [ "$rc" -eq 0 ]
expect_exit 0 "$ZMPTUI" --collect "$T/p1"
check "parallel ::: seq: the same table as in process" cmp -s "$T/out" "$T/ref.tsv"

# 2. {#}, the job's sequence number, counts from 1: case = {#} - 1
run parallel -j 2 "$ZMPTUI" --study "$T/s.study" --case '{= $_ = $job->seq() - 1 =}' \
	--output "$T/p2" ::: $(seq 1 $N)
check "parallel with {#} - 1: exit 0" [ "$rc" -eq 0 ]
expect_exit 0 "$ZMPTUI" --collect "$T/p2"
check "parallel {#} - 1: the same table as in process" cmp -s "$T/out" "$T/ref.tsv"

# 3. chunks of 5 (--cases A-B), the last one short: doc/studies.md §5's line
# with C = 5, one core each
run parallel -j 2 "$ZMPTUI" --study "$T/s.study" --cases {}-'{= $_ += 4 =}' \
	--output "$T/p3" -j 1 ::: $(seq 0 5 $((N - 1)))
check "parallel over chunks: exit 0" [ "$rc" -eq 0 ]
expect_exit 0 "$ZMPTUI" --collect "$T/p3"
check "parallel chunks: the same table as in process" cmp -s "$T/out" "$T/ref.tsv"
check "... one shard per chunk" [ "$(ls "$T/p3" | grep -c '\.shard$')" -eq 3 ]

# 4. the same case four times at once: one runs it, the others skip it
# (held, or complete by the time they look); one record, whole
run parallel -j 4 -N0 "$ZMPTUI" --study "$T/s.study" --case 3 --output "$T/p4" ::: a b c d
check "four processes on one case: all exit 0" [ "$rc" -eq 0 ]
check "... and the case has one record, ok" \
	[ "$(cat "$T/p4"/*.shard | grep -c '^3	ok	')" -eq 1 ]
check "... and nothing else in the folder" [ "$(ls "$T/p4" | grep -c -v '\.shard$')" -eq 2 ]

finish
