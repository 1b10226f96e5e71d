#!/bin/sh
# tui_study_folder.sh - ':study DIR' in the designer (doc/designer.md §3.1):
# a folder a batch run wrote is read from its shards, not run again - its
# ok, failed and missing cases listed as --collect DIR lists them, case 2's
# numbers those of its record (peak_gain_db to five digits), a case opened
# as the variant; a folder that is not a study folder is refused.  Needs
# tmux (else skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

# K_phi = 5000 N*m/rad < m_s g h_s (2050 * 9.80665 * 0.3353 = 6741): unstable
cat >"$W/f.study" <<EOF
[study]
base = $EXAMPLES/gmc2500-unladen.cfg
[vary roll_stiffness]
values = 5000 60000 70450 80000 N*m/rad
EOF
D=$W/runs
"$ZMPTUI" --study "$W/f.study" --output "$D" --cases 0-2 >/dev/null 2>&1
# case 2's peak_gain_db as its record holds it (the shard's 5th field,
# second metric), to five digits as the view shows it
want=$(awk -F'\t' '$1 == "2" { split($5, m, ";"); printf "%.5g\n", m[2] }' "$D"/*.shard)
mkdir "$W/plain"

start st 160x40 C.UTF-8 --load "$A"
sweep_done st

text st ":study $W/plain"
key st Enter
wait_bottom st "$W/plain: a folder, but not a study folder (no study.cfg)" \
	"a folder without study.cfg is refused"

text st ":study $D"
key st Enter
wait_bottom st "study folder $D: 4 cases, 1 failed, 1 missing" \
	"the folder's cases: read, not run"
wait_for st "(full, 4 cases): 3/4 in the folder" "the view's header says where they come from"
wait_re st '│ +0 +5000 .*FAILED' "case 0: FAILED"
wait_re st 'case 0 FAILED: .*unstable' "... with its recorded error below the rows (it is selected)"
wait_re st "│ +2 +70450 +$want +[0-9.]+ +[0-9.]+ +ok" "case 2: its record's peak gain ($want dB)"
wait_re st '│ +3 +80000 +missing' "case 3: missing (never run)"

key st j
key st j
key st Enter
wait_bottom st "case 2 of $D is the variant" "Enter opens case 2 as the variant"
key st v
text st "/roll_stiffness"
key st Enter
wait_re st 'roll_stiffness +70450 N\*m/rad' "the variant's roll_stiffness is case 2's"
text st ":q!"
key st Enter
wait_dead st "the designer quits"
finish
