#!/bin/sh
# completion.sh - share/bash-completion/zmptui, sourced into a real bash and
# called as bash calls it (COMP_WORDS, COMP_CWORD), against what it should
# offer: the options of src/main.c's table (read from the source, not from
# --help), .cfg files and folders made here, the keys of the example files.
# Also: "make install" puts it in the bash-completion folder.
. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

if ! have bash; then
	echo "$me: SKIP: bash not found" >&2
	exit 77
fi
SCRIPT=$top_srcdir/share/bash-completion/zmptui
check "the completion script exists" test -s "$SCRIPT"

CW=
# comp WORD...: complete the last WORD of the command line WORD..., the
# first being the program; the offers, sorted, one a line, in $T/got.
# Words are passed as bash splits them: "--set=ma" is "--set" "=" "ma".
cat >"$T/drive.bash" <<'EOF'
set -u
. "$1" || exit 3
shift
COMP_WORDS=("$@")
COMP_CWORD=${CW:-$((${#COMP_WORDS[@]} - 1))}
COMP_LINE="$*"
COMP_POINT=${#COMP_LINE}
COMPREPLY=()
_zmptui "${COMP_WORDS[0]}" "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD - 1]:-}" || exit 4
for w in "${COMPREPLY[@]}"; do printf '%s\n' "$w"; done
EOF
comp() {
	# CW: the index of the word under the cursor (default: the last)
	(cd "$T/w" && CW=$CW bash "$T/drive.bash" "$SCRIPT" "$@") >"$T/got.raw" 2>"$T/got.err"
	_rc=$?
	sort "$T/got.raw" >"$T/got"
	if [ "$_rc" -ne 0 ] || [ -s "$T/got.err" ]; then
		fail "completing '$*': status $_rc" "$(head -3 "$T/got.err")"
	fi
}
# offers DESC WORD...: the offers are exactly the lines of $T/want (sorted)
offers() {
	_d=$1
	shift
	comp "$@"
	sort "$T/want" >"$T/want.s"
	if cmp -s "$T/got" "$T/want.s"; then pass; else
		fail "$_d: completing '$*'" "offered: $(tr '\n' ' ' <"$T/got")" \
			"expected: $(tr '\n' ' ' <"$T/want.s")"
	fi
}
want() {
	: >"$T/want"
	for _w in "$@"; do printf '%s\n' "$_w" >>"$T/want"; done
}

# registered for zmptui
bash -c ". '$SCRIPT' && complete -p zmptui" >"$T/out" 2>&1
check "complete -p zmptui: registered" grep -q -- '-F _zmptui zmptui' "$T/out"

mkdir "$T/w" "$T/w/sub" "$T/w/sub2" "$T/w/my trucks"
: >"$T/w/a.cfg"
: >"$T/w/b.cfg"
: >"$T/w/notes.txt"
: >"$T/w/sub/c.cfg"
cp "$EXAMPLES/gmc2500-unladen.cfg" "$T/w/base.cfg"
printf 'include = base.cfg\n[payload crate]\nmass = 50 kg\nx = 0 m\nheight = 1.2 m\n' \
	>"$T/w/crate.cfg"
cp "$T/w/base.cfg" "$T/w/my trucks/base.cfg"
cp "$T/w/crate.cfg" "$T/w/my trucks/crate.cfg"
cp "$T/w/crate.cfg" "$T/home/crate.cfg"
cp "$T/w/base.cfg" "$T/home/base.cfg"
Z=$ZMPTUI

# ---- options: exactly src/main.c's table ----------------------------------
sed -n 's/^[[:space:]]*\[O_[A-Z0-9_]*\] = { "\([a-z0-9-]*\)",.*/--\1/p' \
	"$top_srcdir/src/main.c" >"$T/want"
check "src/main.c's option table reads" test "$(wc -l <"$T/want")" -ge 15
cp "$T/want" "$T/longs"
offers "every long option" "$Z" --
sed -n "s/^[[:space:]]*\\[O_[A-Z0-9_]*\\] = { \"[a-z0-9-]*\", '\\(.\\)',.*/-\\1/p" \
	"$top_srcdir/src/main.c" >"$T/want"
cat "$T/longs" >>"$T/want"
offers "every option, short ones too" "$Z" -
cp "$T/want" "$T/all"
offers "no operands: an empty word offers the options" "$Z" ""
want --variant --version
offers "a prefix" "$Z" --v
want --export
offers "one match" "$Z" --ex
want
offers "no match" "$Z" --nosuch
offers "not an option, not an argument: nothing" "$Z" --batch foo
want min:peak_freq_hz min:peak_gain_db
offers "--optimise: min: and the metrics" "$Z" --optimise min:pe
want max:ssf max:static_y_zmp_m
offers "--optimise: max:ssf" "$Z" --optimise max:s
want roll_stiffness= roll_stiffness_front_share=
offers "--free: the keys, with =" "$Z" --free roll_sti
cp "$T/all" "$T/want"
offers "after an option without argument: options" "$Z" --batch ""

# ---- files -----------------------------------------------------------------
want "a.cfg" "b.cfg" "base.cfg" "crate.cfg" "sub" "sub2" "my trucks"
offers "--load: .cfg files and folders" "$Z" --load ""
offers "-l: the same" "$Z" -l ""
offers "--variant: the same" "$Z" --batch --load a.cfg --variant ""
offers "--load=: the same" "$Z" --load = ""
want "b.cfg" "base.cfg"
offers "--load b" "$Z" --load b
: >"$T/w/sub2/run.csv"
: >"$T/w/sub2/run.txt"
want "sub2/run.csv"
offers "--measured: .csv files" "$Z" --batch --measured sub2/
rm "$T/w/sub2/run.csv" "$T/w/sub2/run.txt"
want "b.cfg" "base.cfg"
offers "--load=b" "$Z" --load = b
want "sub/c.cfg"
offers "--load sub/" "$Z" --load sub/
want "a.cfg" "b.cfg" "base.cfg" "crate.cfg" "notes.txt" "sub" "sub2" "my trucks"
offers "--output: any file" "$Z" --batch --load a.cfg --output ""
offers "-o: any file" "$Z" --batch --load a.cfg -o ""
want "sub" "sub2" "my trucks"
offers "--export: folders" "$Z" --batch --load a.cfg --export ""
want "sub" "sub2"
offers "--export s" "$Z" --batch --load a.cfg --export s

# ---- words -----------------------------------------------------------------
want csv json tsv
offers "--format" "$Z" --batch --load a.cfg --format ""
offers "-f" "$Z" --batch --load a.cfg -f ""
want json
offers "--format j" "$Z" --format j
offers "--format=j" "$Z" --format = j
want fishhook
offers "--manoeuvre f" "$Z" --batch --manoeuvre f
want fishhook j-turn profile sine-dwell sis step
offers "--manoeuvre: the six" "$Z" --batch --manoeuvre ""
want
offers "-j: a number, nothing to offer" "$Z" -j ""
offers "--jobs" "$Z" --jobs ""
offers "--trace: a frequency, nothing to offer" "$Z" --trace ""

# ---- keys for --set --------------------------------------------------------
# doc/config.md §2 and §6: 21 [vehicle] keys, 6 a payload, 5 [tyre] keys
# (tyre.KEY), 19 [test] keys, 1 [measured] key (measured.KEY); the example
# files write them out but for gvwr, the nine [test] keys and the [measured]
# key they leave to their defaults.  doc/config.md §8: the 23 keys of the
# [manoeuvre NAME] sections (manoeuvre.NAME.KEY), all defaults.
{
	awk '/^\[tyre\]/ { p = "tyre." } /^\[/ && !/^\[tyre\]/ { p = "" }
	     /^[a-z_]+ *=/ { sub(/ *=.*/, ""); print p $0 "=" }' "$EXAMPLES/gmc2500-unladen.cfg"
	printf '%s=\n' gvwr propagation model spin_sideslip steer_limit amplitudes excitation \
		sweep sweep_time estimator measured.ay_kind
	printf '%s=\n' camber_gain_front camber_gain_rear static_camber_front static_camber_rear \
		tyre.file tyre.file_front tyre.file_rear tyre.inflation_pressure
	printf '%s=\n' manoeuvre.sis.speed manoeuvre.sis.rate manoeuvre.sis.lateral_acceleration manoeuvre.sis.max_time manoeuvre.j-turn.rate manoeuvre.j-turn.scale manoeuvre.j-turn.hold manoeuvre.fishhook.rate manoeuvre.fishhook.scale manoeuvre.fishhook.roll_rate manoeuvre.fishhook.dwell manoeuvre.fishhook.hold manoeuvre.fishhook.return_time manoeuvre.fishhook.max_dwell manoeuvre.sine-dwell.frequency manoeuvre.sine-dwell.scale manoeuvre.sine-dwell.dwell manoeuvre.sine-dwell.after manoeuvre.sine-dwell.speed manoeuvre.step.rate manoeuvre.step.amplitude manoeuvre.step.hold manoeuvre.profile.file
} >"$T/common"
check "the example's keys: 25 + 9 + 19 + 1 + 23" test "$(wc -l <"$T/common")" -eq 77
cp "$T/common" "$T/want"
offers "--set without --load: every file's keys" "$Z" --batch --set ""
offers "--set with a file without payloads" "$Z" --batch --load base.cfg --set ""
for k in mass roll_inertia pitch_inertia yaw_inertia x height; do
	echo "payload.crate.$k="
done >"$T/crate"
cat "$T/common" "$T/crate" >"$T/want"
offers "--set: with payload.NAME.KEY" "$Z" --batch --load crate.cfg --set ""
cp "$T/crate" "$T/want"
offers "--set pay" "$Z" --batch --load crate.cfg --set pay
offers "--set=pay" "$Z" --batch --load crate.cfg --set = pay
offers "-s pay" "$Z" --batch --load crate.cfg -s pay
offers "--load=FILE" "$Z" --batch --load = crate.cfg --set pay
offers "-l FILE" "$Z" --batch -l crate.cfg --set pay
CW=3
offers "--load after the cursor" "$Z" --batch --set pay --load crate.cfg
CW=
offers "a quoted name with a space" "$Z" --batch --load "'my trucks/crate.cfg'" --set pay
offers "an escaped space" "$Z" --batch --load 'my\ trucks/crate.cfg' --set pay
offers "~/" "$Z" --batch --load '~/crate.cfg' --set pay
want mass=
offers "--set mas" "$Z" --batch --load crate.cfg --set mas
want "payload.rack.height=" "payload.rack.mass=" "payload.rack.pitch_inertia=" \
	"payload.rack.roll_inertia=" "payload.rack.x=" "payload.rack.yaw_inertia="
offers "a bundled example by name" "$Z" --batch --load gmc2500-loaded.cfg --set payload.
want
offers "the value after KEY=: nothing" "$Z" --batch --load crate.cfg --set mass = ""
offers "the value after --set=KEY=" "$Z" --set = mass = 26
cp "$T/common" "$T/want"
printf '[vehicle]\nmass = 1 kg\nmass = 2 kg\n' >"$T/w/broken.ini"
offers "a file that does not load: every file's keys" "$Z" --batch --load broken.ini --set ""
offers "a file that does not exist: every file's keys" "$Z" --batch --load nosuch.cfg --set ""

# the program found on PATH, as typed
mkdir "$T/bin"
ln -s "$ZMPTUI" "$T/bin/zmptui"
cp "$T/crate" "$T/want"
PATH=$T/bin:$PATH offers "zmptui from PATH" zmptui --batch --load crate.cfg --set pay

# With '=' not a word break (COMP_WORDBREAKS without it), bash passes
# "--set=pay" whole: the offers then carry the "--set=" before them.
for k in mass roll_inertia pitch_inertia yaw_inertia x height; do
	echo "--set=payload.crate.$k="
done >"$T/want"
offers "--set=pay as one word" "$Z" --batch --load crate.cfg --set=pay
want "--load=b.cfg" "--load=base.cfg"
offers "--load=b as one word" "$Z" --load=b

# ---- installed -------------------------------------------------------------
if [ -f "$top_builddir/Makefile" ] && have make; then
	make -s -C "$top_builddir" DESTDIR="$T/inst" install-dist_bashcompletionDATA \
		>"$T/make.out" 2>&1
	f=$(find "$T/inst" -path '*/bash-completion/completions/zmptui' -type f 2>/dev/null)
	if [ -n "$f" ] && cmp -s "$f" "$SCRIPT"; then
		pass
	else
		fail "make install does not put the script in .../bash-completion/completions/zmptui" \
			"$(head -5 "$T/make.out")" "$(find "$T/inst" 2>/dev/null | head -8)"
	fi
else
	echo "$me: note: no Makefile in $top_builddir: the install rule not checked"
fi

finish
