#!/bin/sh
# study_shards.sh - a study's shards (doc/studies.md §4): a torn last
# record, a record that lies (whole line, right checksum, wrong content), a
# mangled one, two writers on one range, a shard of another study (refused,
# named), and the equivalence: split into ranges, or killed with kill -9 at
# random moments and resumed, the collected table is byte for byte an
# uninterrupted run's.  The Slurm chunk lines of doc/studies.md §5 are run
# here too, through study.sbatch with the array's variables set by hand.
#
# Records are forged with python3 (zlib.crc32 is the records' CRC-32, an
# implementation independent of the program's).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

if ! have python3; then
	echo "$me: SKIP: python3 is needed to forge records" >&2
	exit 77
fi
U=$EXAMPLES/gmc2500-unladen.cfg
cat >"$T/s.study" <<EOF
[study]
base = $U
[vary mass]
range = 2400 .. 2700 kg
steps = 20
[vary speed]
values = 20 25 30 m/s
EOF
N=60

# the reference: one uninterrupted run on one worker, its table in every format
R=$T/ref
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$R" -j 1
check "one worker, one shard" [ "$(ls "$R" | grep -c '\.shard$')" -eq 1 ]
for f in tsv csv json; do
	"$ZMPTUI" --collect "$R" --format $f >"$T/ref.$f" 2>"$T/err"
	check "reference $f: collected, no gaps" [ $? -eq 0 ] && [ ! -s "$T/err" ]
done

# same DIR: the tables of DIR equal the reference's, every format; JSON's
# "folder" is the folder's name, so it is compared without that line
same() {
	ok=1
	for f in tsv csv json; do
		"$ZMPTUI" --collect "$1" --format $f 2>"$T/same-err" |
			sed "s|\"folder\": \"$1\"|\"folder\": \"$R\"|" >"$T/got.$f"
		cmp -s "$T/got.$f" "$T/ref.$f" || ok=0
	done
	[ $ok -eq 1 ]
}

# count DIR: how many cases have 0, 1, 2... whole records (a line ending
# in its checksum), as "K:COUNT" words
count() {
	python3 - "$1" <<'EOF'
import glob, sys, zlib, collections
n = collections.Counter()
for f in glob.glob(sys.argv[1] + "/*.shard"):
    for l in open(f, "rb").read().split(b"\n")[1:-1]:
        body, _, crc = l.rpartition(b"\t")
        if b"%08x" % zlib.crc32(body) == crc:
            n[int(l.split(b"\t")[0])] += 1
c = collections.Counter(n[k] for k in range(60))
print(" ".join("%d:%d" % kv for kv in sorted(c.items())))
EOF
}

# forge FILE CASE PYTHON: rewrite case CASE's record in FILE, F being its
# fields (F[0] the case ... F[5] the error), then a right checksum again
forge() {
	python3 - "$@" <<'EOF'
import sys, zlib
path, case, code = sys.argv[1], sys.argv[2], sys.argv[3]
lines = open(path, "rb").read().split(b"\n")
for i, l in enumerate(lines[1:], 1):
    F = [x.decode() for x in l.split(b"\t")[:-1]]
    if F and F[0] == case:
        exec(code)
        body = "\t".join(F).encode()
        lines[i] = body + b"\t" + b"%08x" % zlib.crc32(body)
open(path, "wb").write(b"\n".join(lines))
EOF
}

# ---- a torn last record: as a kill in the middle of write(2) leaves it -----
A=$T/torn
cp -r "$R" "$A"
S=$(ls "$A"/*.shard)
python3 -c 'import os, sys; p = sys.argv[1]; os.truncate(p, os.path.getsize(p) - 40)' "$S"
expect_exit 1 "$ZMPTUI" --collect "$A"
check "torn last record: collect counts its case missing" grep -q '1 of 60 cases missing: 59$' "$T/err"
check "... saying why" grep -q "case 59: .*\.shard:61: cut short (no end of line): counted as missing" "$T/err"
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$A"
check "... resume runs that case alone" grep -q '1 run, 59 already complete' "$T/err"
check "... and says why" grep -q 'case 59: its record in .*:61 is broken (cut short (no end of line)): run again' "$T/err"
check "... then the table is the reference's" same "$A"

# ---- a record that lies, a mangled one ------------------------------------
# case 7: a whole line, its checksum right, but a metric that is no number;
# case 8: case 9's settings under case 8's number; case 9: one byte changed
B=$T/lie
cp -r "$R" "$B"
S=$(ls "$B"/*.shard)
forge "$S" 7 'F[4] = F[4].replace(";", ";abc", 1)'
forge "$S" 8 'F[2] = open(path).read().split("\n")[10].split("\t")[2]'
python3 -c '
import sys
p = sys.argv[1]; b = bytearray(open(p, "rb").read())
at = b.index(b"\n9\t") + 8; b[at] ^= 1; open(p, "wb").write(bytes(b))' "$S"
expect_exit 1 "$ZMPTUI" --collect "$B"
check "lying records: collect counts them missing" grep -q '3 of 60 cases missing: 7 8 9$' "$T/err"
check "... a metric that is no number, named" grep -q "case 7: .*: metric 2 'abc.*' is not a number" "$T/err"
check "... settings of another case, named" grep -q "case 8: .*: its settings are not case 8's" "$T/err"
check "... a changed byte: its checksum" grep -q "case 9: .*: its checksum does not match" "$T/err"
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$B"
check "resume agrees: the three are run again" grep -q '3 run, 57 already complete' "$T/err"
check "... and says so" [ "$(grep -c 'is broken (.*): run again' "$T/err")" -eq 3 ]
check "... then the table is the reference's" same "$B"
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$B"
check "... and a resume after it runs nothing" grep -q '0 run, 60 already complete' "$T/err"

# a forged record that tells the truth (the reference's numbers, a new
# checksum) counts: the check is of the record, not of who wrote it
C=$T/fair
cp -r "$R" "$C"
forge "$(ls "$C"/*.shard)" 4 'pass'
check "a rewritten but true record still counts" same "$C"

# a shard whose records are not in case order (written by hand, or
# concatenated): the merge takes each run of increasing cases as it comes
O=$T/order
cp -r "$R" "$O"
S=$(ls "$O"/*.shard)
{ head -1 "$S"; tail -n +2 "$S" | sort -t '	' -k1,1nr; } >"$T/rev" && mv "$T/rev" "$S"
check "records in reverse order: the reference's table" same "$O"
# sixty runs, more than the files a process may hold open here: the merge
# opens a shard for each read instead of one for each run
check "... with ulimit -n 30 too" sh -c "ulimit -n 30 && $(command -v "$ZMPTUI") --collect '$O' | cmp -s - '$T/ref.tsv'"

# ---- a shard of another study is refused, named -----------------------------
sed 's/steps = 20/steps = 21/' "$T/s.study" >"$T/o.study"
expect_exit 0 "$ZMPTUI" --study "$T/o.study" --output "$T/other" --cases 0-1 -j 1
X=$T/mixed
cp -r "$R" "$X"
cp "$(ls "$T/other"/*.shard)" "$X/intruder.shard"
expect_exit 2 "$ZMPTUI" --collect "$X"
check "collect refuses another study's shard, naming it" \
	grep -q "$X/intruder.shard: a shard of another study (its hash [0-9a-f]*, this folder's study.cfg [0-9a-f]*)" "$T/err"
check "... and writes no table" [ ! -s "$T/out" ]
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --output "$X"
check "a run refuses it too, naming it" grep -q "$X/intruder.shard: a shard of another study" "$T/err"

# a shard whose header is not a shard's: left out, said; its cases rerun
Y=$T/badhdr
cp -r "$R" "$Y"
S=$(ls "$Y"/*.shard)
sed -i '1s/^zmptui-study-shard/zmptui-study-shart/' "$S"
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$Y" -j 2
check "a shard with a bad header: left out, said" grep -q "$S: left out: its checksum does not match" "$T/err"
check "... and its cases run again" grep -q '60 run, 0 already complete' "$T/err"
"$ZMPTUI" --collect "$Y" >/dev/null 2>"$T/err"
check "... collect says it too" grep -q "$S: left out" "$T/err"
check "... and the table is the reference's" same "$Y"

# ---- split into ranges, run by separate processes at once --------------------
P=$T/split
"$ZMPTUI" --study "$T/s.study" --output "$P" --cases 0-13 -j 1 2>/dev/null &
p1=$!
"$ZMPTUI" --study "$T/s.study" --output "$P" --cases 14-40 -j 2 2>/dev/null &
p2=$!
"$ZMPTUI" --study "$T/s.study" --output "$P" --cases 41-99 -j 1 2>/dev/null
r3=$?
wait $p1; r1=$?
wait $p2; r2=$?
check "three ranges at once: all exit 0" [ $r1 -eq 0 ] && [ $r2 -eq 0 ] && [ $r3 -eq 0 ]
check "... one record a case" [ "$(count "$P")" = "1:60" ]
check "... the table is the reference's" same "$P"

# ---- two writers on one range ------------------------------------------------
W=$T/two
"$ZMPTUI" --study "$T/s.study" --output "$W" -j 1 2>"$T/w1" &
p1=$!
"$ZMPTUI" --study "$T/s.study" --output "$W" -j 1 2>"$T/w2"
r2=$?
wait $p1; r1=$?
check "two writers on one range: both exit 0" [ $r1 -eq 0 ] && [ $r2 -eq 0 ]
ran=$(cat "$T/w1" "$T/w2" | sed -n 's/.*: \([0-9]*\) run, .*/\1/p' | awk '{ s += $1 } END { print s }')
check "... every case run once between them (run: $ran)" [ "$ran" -eq 60 ]
check "... one record a case" [ "$(count "$W")" = "1:60" ]
check "... the table is the reference's" same "$W"

# ---- kill -9 at random moments, then resume ------------------------------------
K=$T/kill
k=0
while [ $k -lt 6 ]; do
	"$ZMPTUI" --study "$T/s.study" --output "$K" -j 2 >/dev/null 2>&1 &
	pid=$!
	sleep "$(python3 -c 'import random; print(random.uniform(0.01, 0.12))')"
	kill -9 $pid 2>/dev/null
	wait $pid 2>/dev/null
	k=$((k + 1))
done
before=$(count "$K")
expect_exit 0 "$ZMPTUI" --study "$T/s.study" --output "$K" -j 2
check "after six kills ($before): the resume completes the study" grep -q 'cases 0-59: ' "$T/err"
check "... no complete case was redone: one record a case" [ "$(count "$K")" = "1:60" ]
check "... the table is the reference's" same "$K"

# ---- Slurm arrays in chunks: task t runs --cases t*K-(t*K + K - 1) ------------
# what sbatch --array=0-$(((N - 1) / K)) --export=ALL,CHUNK=K study.sbatch S DIR
# runs, task by task (tests/study_slurm.sh runs it on a real Slurm)
SB=$top_srcdir/share/zmptui/study.sbatch
L=$T/slurm
t=0
while [ $t -le $(((N - 1) / 7)) ]; do
	SLURM_ARRAY_TASK_ID=$t CHUNK=7 ZMPTUI=$ZMPTUI sh "$SB" "$T/s.study" "$L" 2>/dev/null ||
		fail "study.sbatch, task $t of chunks of 7"
	t=$((t + 1))
done
check "study.sbatch in 9 chunks of 7 (the last short): the reference's table" same "$L"
check "... one record a case" [ "$(count "$L")" = "1:60" ]
check "... and a handful of files" [ "$(ls "$L" | wc -l)" -le $((2 + 9)) ]

# ---- [study] keep = full; --output naming a file ---------------------------
sed 's/^\[study\]$/[study]\nkeep = full/' "$T/s.study" >"$T/full.study"
expect_exit 0 "$ZMPTUI" --study "$T/full.study" --output "$T/kf" --cases 0-1
check "keep = full: a folder per case" [ -f "$T/kf/case-000001/results.json" ]
cp "$T/kf/study.cfg" "$T/kf.cfg"
cmp -s "$T/kf.cfg" "$R/study.cfg" && pass || fail "keep = full changes the study's hash"
sed 's/^\[study\]$/[study]\nkeep = some/' "$T/s.study" >"$T/bad.study"
expect_exit 2 "$ZMPTUI" --study "$T/bad.study" --list
check "keep = some: refused at its line" grep -q "bad.study:2: keep: 'some' is not one of results, full" "$T/err"
echo x >"$T/afile"
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --output "$T/afile"
check "--output naming a file: says it is not a folder" \
	grep -q "afile exists and is not a folder" "$T/err"
check "... not 'cannot create a temporary file'" sh -c "! grep -q 'temporary' '$T/err'"
expect_exit 2 "$ZMPTUI" --study "$T/s.study" --list --full
expect_exit 2 "$ZMPTUI" --collect "$R" --critical

finish
