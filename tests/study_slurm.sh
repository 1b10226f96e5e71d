#!/bin/sh
# study_slurm.sh - the Slurm launch line of doc/studies.md §5 against a real
# single-node Slurm that this test starts and stops: munged, slurmctld and
# slurmd with a configuration in the test's own folder (its own ports,
# state and sockets; the machine's Slurm, if any, is not touched), then a
# 20-case job array through share/zmptui/study.sbatch, once per case and
# once in chunks of 8, each collected.
#
# About a minute (mostly sbatch --wait polling).  Skipped (77) unless
# slurm-wlm and munge are installed and we are root (slurmd must be).  CI
# installs them (.ci/run); the user's setup (tools/setup-debian.sh) does not.

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

for p in slurmctld slurmd munged sbatch sinfo; do
	if ! have $p; then
		echo "$me: SKIP: $p not found (slurm-wlm and munge are not installed)" >&2
		exit 77
	fi
done
if [ "$(id -u)" -ne 0 ]; then
	echo "$me: SKIP: slurmd needs root" >&2
	exit 77
fi

host=$(hostname -s)
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/log"
chmod 711 "$T/munge"   # munged wants its socket folder searchable
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$T/munge/munge.key"
# ports from the pid, so two runs on one machine do not meet
port=$((20000 + $$ % 20000))
cat >"$T/slurm.conf" <<EOF2
ClusterName=zmptuitest
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$T/munge/sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF2
export SLURM_CONF="$T/slurm.conf"

pids=
stop() {
	for p in $pids; do kill "$p" 2>/dev/null; done
	sleep 1
	for p in $pids; do kill -9 "$p" 2>/dev/null; done
	rm -rf "$T"
}
trap stop EXIT
munged -f -F --key-file="$T/munge/munge.key" --socket="$T/munge/sock" \
	--pid-file="$T/munge/pid" --log-file="$T/munge/log" --seed-file="$T/munge/seed" \
	>"$T/log/munged.out" 2>&1 &
pids="$pids $!"
sleep 1
slurmctld -D -f "$T/slurm.conf" >"$T/log/ctld.out" 2>&1 &
pids="$pids $!"
slurmd -D -f "$T/slurm.conf" >"$T/log/d.out" 2>&1 &
pids="$pids $!"
up=0
for i in $(seq 1 60); do
	if sinfo -h -o '%T' 2>/dev/null | grep -q idle; then up=1; break; fi
	sleep 0.5
done
if [ "$up" -ne 1 ]; then
	fail "the test's Slurm did not come up"
	show "$T/log/slurmctld.log"
	show "$T/log/slurmd.log"
	finish
fi

cat >"$T/s.study" <<EOF2
[study]
base = $EXAMPLES/gmc2500-unladen.cfg
[vary roll_stiffness]
values = 50000 60000 70450 80000 90000 N*m/rad
[vary cg_height]
range = 0.70 .. 0.85 m
steps = 4
EOF2
SB=$top_srcdir/share/zmptui/study.sbatch
export ZMPTUI
cd "$T"
run sbatch --wait --array=0-19%4 "$SB" "$T/s.study" "$T/a"
check "sbatch --array=0-19: the array succeeded" [ "$rc" -eq 0 ]
expect_exit 0 "$ZMPTUI" --collect "$T/a"
check "all 20 cases collected as ok" [ "$(grep -c '	ok$' "$T/out")" -eq 20 ]
cp "$T/out" "$T/a.tsv"
run sbatch --wait --array=0-2 --export=ALL,CHUNK=8 "$SB" "$T/s.study" "$T/b"
check "chunks of 8 (the last one short): the array succeeded" [ "$rc" -eq 0 ]
expect_exit 0 "$ZMPTUI" --collect "$T/b"
check "chunked: the same table" cmp -s "$T/out" "$T/a.tsv"
finish
