#!/bin/sh
# study_bench.sh BINARY - what a study costs at scale (doc/studies.md §7):
# cases per second, bytes and files per case, and collect's time and
# memory, for
#   1. N linear cases (default 50000: the example's yawroll, a mass range),
#   2. M yawroll-mf cases with --critical (default 2000; the loaded
#      example with Magic-Formula tyres),
#   3. --collect of R synthetic records (default 1000000, in 4 shards as
#      4 workers would leave them), its wall time and peak memory.
#
#     make bench-study                       (or: sh tests/bench/study_bench.sh ./zmptui)
#     STUDY_N=5000 STUDY_M=200 make bench-study   (smaller, and extrapolate)
#
# Figures only, no pass/fail; the targets are printed beside them.  The
# folders go under $BENCH_TMP (default: $TMPDIR or /tmp) and are removed.
# Needs python3 (the synthetic records) and GNU time (/usr/bin/time) for
# the peak memory; without it that column says "-".

BIN=${1:-${ZMPTUI:-./zmptui}}
N=${STUDY_N:-50000}
M=${STUDY_M:-2000}
R=${STUDY_R:-1000000}
J=${STUDY_J:-2}
here=$(cd "$(dirname "$0")" && pwd)
top_srcdir=${top_srcdir:-$here/../..}
EX=$top_srcdir/share/zmptui/examples
LC_ALL=C
export LC_ALL
W=$(mktemp -d "${BENCH_TMP:-${TMPDIR:-/tmp}}/study-bench.XXXXXX") || exit 2
trap 'rm -rf "$W"' EXIT INT TERM

if [ ! -x "$BIN" ]; then
	echo "study_bench.sh: $BIN is not an executable" >&2
	exit 2
fi
if [ -x /usr/bin/time ] && /usr/bin/time -f %M true >/dev/null 2>&1; then
	timed() { /usr/bin/time -f '%e %U %S %M' -o "$W/time" "$@"; }
else
	timed() {
		t0=$(date +%s.%N)
		"$@"
		rc=$?
		echo "$(echo "$(date +%s.%N) - $t0" | bc) - - -" >"$W/time"
		return $rc
	}
fi
# wall user sys maxrss_kb of the last timed command
read_time() { read -r wall user sys rss <"$W/time"; }

# run LABEL STUDY CASES [OPTIONS]: the run, then its folder, then collect
run() {
	label=$1 study=$2 n=$3
	shift 3
	rm -rf "$W/d"
	timed "$BIN" --study "$study" --output "$W/d" -j "$J" "$@" 2>"$W/err"
	read_time
	files=$(find "$W/d" -type f | wc -l)
	bytes=$(du -sb "$W/d" | cut -f1)
	disk=$(du -sk "$W/d" | cut -f1)
	awk -v l="$label" -v n="$n" -v w="$wall" -v u="$user" -v s="$sys" -v f="$files" \
		-v b="$bytes" -v k="$disk" 'BEGIN {
		printf "%s: %d cases in %.2f s wall (%.0f cases/s), %.2f s CPU (%.3f ms a case, %.0f cases/s per core)\n",
			l, n, w, n / w, u + s, 1000 * (u + s) / n, n / (u + s)
		printf "    %d files (%.4f a case), %d bytes (%.0f a case), %d KiB on disk\n",
			f, f / n, b, b / n, k }'
	tail -1 "$W/err" | sed 's/^/    /'
	timed "$BIN" --collect "$W/d" >"$W/table" 2>"$W/err"
	read_time
	echo "    --collect: $wall s, $rss KiB peak, $(($(wc -l <"$W/table") - 1)) rows"
}

echo "study_bench: $(nproc) processors, load $(cut -d' ' -f1-3 /proc/loadavg), -j $J"

# ---- 1. linear cases -----------------------------------------------------------
cat >"$W/lin.study" <<EOF
[study]
base = $EX/gmc2500-unladen.cfg
[vary mass]
range = 2400 .. 2700 kg
steps = $N
EOF
echo "targets: 50,000 cases in at most 500 files and 200 MB, at least ~1,600 cases/s"
run "linear (yawroll)" "$W/lin.study" "$N"

# ---- 2. yawroll-mf with --critical -----------------------------------------------
cat >"$W/mf.study" <<EOF
[study]
base = $EX/gmc2500-loaded-mf.cfg
[vary roll_stiffness]
range = 60000 .. 90000 N*m/rad
steps = $M
EOF
run "yawroll-mf --critical" "$W/mf.study" "$M" --critical
rm -rf "$W/d"

# ---- 3. collect of synthetic records -----------------------------------------------
# a 1000 x (R / 1000) full factorial; the settings come from --list (the
# program's own case texts: what a record must carry), the metrics are made
# up, the checksum is zlib's CRC-32
rows=$((R / 1000))
python3 - "$W/big.study" "$EX/gmc2500-unladen.cfg" "$rows" <<'EOF'
import sys
path, base, rows = sys.argv[1], sys.argv[2], int(sys.argv[3])
with open(path, "w") as f:
    f.write("[study]\nbase = %s\n[vary mass]\nvalues = %s kg\n[vary roll_stiffness]\nvalues = %s N*m/rad\n"
            % (base, " ".join(str(2100 + k) for k in range(1000)),
               " ".join(str(60000 + k) for k in range(rows))))
EOF
mkdir "$W/big"
"$BIN" --study "$W/big.study" --output "$W/big" --case 0 2>/dev/null
rm -f "$W/big"/*.shard
"$BIN" --study "$W/big.study" --list >"$W/list"
t0=$(date +%s.%N)
python3 - "$W/big" "$W/list" <<'EOF'
import sys, zlib, random
d, lst = sys.argv[1], sys.argv[2]
h = open(d + "/study.cfg").readline().split()[2]
names = "dc_gain_db;peak_gain_db;peak_freq_hz;notch_gain_db;notch_freq_hz;roll_freq_hz;" \
        "roll_damping_ratio;static_y_zmp_m;critical_steer_deg;critical_freq_hz;cop_dc_gain_db;" \
        "cop_peak_gain_db;points_left_out;critical_steer_lin_deg"
def line(body):
    return body + "\t%08x\n" % zlib.crc32(body.encode())
out = []
for w in range(4):
    f = open("%s/bench-%d-%016x.shard" % (d, w, random.getrandbits(64)), "w")
    f.write(line("zmptui-study-shard\t1\tstudy\t%s\thost\tbench\tpid\t%d\tcreated\t%d\tcritical\t0\tmetrics\t%s"
                 % (h, w, 1000 + w, names)))
    out.append(f)
rnd = random.Random(1)
for i, l in enumerate(open(lst)):
    k = l.rstrip("\n").split("\t")
    s = ";".join(k[1:])
    m = ";".join("%.12g" % rnd.uniform(-50, 50) for _ in range(14))
    # workers take the next case: case i to worker i mod 4
    out[i % 4].write(line("%s\tok\t%s\t%s\t%s\t" % (k[0], s, s, m)))
for f in out:
    f.close()
EOF
t1=$(date +%s.%N)
echo "collect of $R synthetic records ($(du -sb "$W/big" | cut -f1) bytes in 4 shards, made in $(echo "$t1 - $t0" | bc) s):"
echo "targets: under 30 s and 50 MB"
for f in tsv json; do
	timed "$BIN" --collect "$W/big" --format $f >"$W/table" 2>"$W/err"
	read_time
	echo "    --format $f: $wall s wall, $user s user, $rss KiB peak, $(wc -c <"$W/table") bytes of table"
done
