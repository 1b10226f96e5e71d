#!/bin/sh
# study.sbatch - a zmptui study as a Slurm job array (doc/studies.md §5).
#
# With CHUNK=C each task runs C cases: task t runs --cases t*C to t*C+C-1
# (the last chunk may be short), so n cases take (n - 1) / C + 1 tasks,
# under the site's MaxArraySize (often 1001) - 50,000 cases in chunks of
# 100 are 500 tasks, each writing one shard per core into DIR:
#
#   n=$(zmptui --study S --list | wc -l)
#   sbatch --array=0-$(( (n - 1) / 100 ))%50 --export=ALL,CHUNK=100 study.sbatch S DIR
#   zmptui --collect DIR > table.tsv                       # when they are done
#
# Without CHUNK, one task per case, the task's index being the case number
# (both count from 0), for small studies:
#
#   sbatch --array=0-$((n - 1))%50 study.sbatch S DIR     # at most 50 at once
#
# A task that is killed or preempted leaves its cases incomplete: submit the
# array again and only the incomplete cases run (complete ones are skipped).
#SBATCH --job-name=zmptui-study
#SBATCH --cpus-per-task=1
#SBATCH --output=zmptui-study-%A_%a.log
set -eu
S=${1:?usage: sbatch --array=0-N study.sbatch STUDY DIR}
D=${2:?usage: sbatch --array=0-N study.sbatch STUDY DIR}
Z=${ZMPTUI:-zmptui}
i=${SLURM_ARRAY_TASK_ID:?not a Slurm array task}
j=${SLURM_CPUS_PER_TASK:-1}
if [ -n "${CHUNK:-}" ]; then
	exec "$Z" --study "$S" --cases "$((i * CHUNK))-$((i * CHUNK + CHUNK - 1))" --output "$D" -j "$j"
fi
exec "$Z" --study "$S" --case "$i" --output "$D" -j "$j"
