#!/bin/sh
# tui_defects.sh - what a new user hit in the designer, each driven in tmux
# as they met it (doc/designer.md): an optimum never saved into the file it
# was copied from; numbers saved with their units and a meaningful
# precision; :load checking its file before asking; no nan/inf on screen; no
# worse flag on a delta that shows as zero; Tab completion of word
# arguments; a refused in-place edit kept; / finding from the next row,
# whole words first; views that fit 80x24 and 120x40 without a cut number.
# Needs tmux (else skipped, exit 77).

. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"
. "${top_srcdir:-$(dirname "$0")/..}/tests/tui_lib.sh"

# ---- an optimum has no file of its own: :w never writes it into the baseline's
OPT="min:peak_gain_db --free roll_stiffness=40000..150000 --constraint 'roll_freq_hz <= 1.3'"
EXTRA_ENV="ZMPTUI_GNUPLOT=" start op 120x40 C.UTF-8 --load "$A"
sweep_done op
text op ":optimise $OPT"
key op Enter
wait_bottom op "the optimum is the variant" "the optimum opens as the variant"
key op Escape
text op ":w"
key op Enter
wait_bottom op ":w FILE saves it" ":w of the optimum asks for a file name"
check "the baseline's file keeps its bytes" cmp -s "$A" "$T/pristine.cfg"
key op v   # :w FILE writes the parameters shown: the variant's
text op ":w $W/opt.cfg"
key op Enter
wait_bottom op "wrote $W/opt.cfg" ":w FILE writes the optimum"
# six significant digits, the comment's column kept (the example's line has
# it at column 38: "roll_stiffness = 70450 N*m/rad       # K_phi...")
line=$(grep '^roll_stiffness =' "$W/opt.cfg")
check "the optimum is saved to 6 significant digits ($line)" \
	sh -c "echo '$line' | grep -Eq '^roll_stiffness = [0-9]{5}\.[0-9] N\*m/rad +# K_phi'"
col=$(echo "$line" | awk '{ print index($0, "#") }')
check "... its comment stays in its column ($col)" [ "$col" = 38 ]
check "the baseline's file still keeps its bytes" cmp -s "$A" "$T/pristine.cfg"

# ---- :payload add saves with units ---------------------------------------------
wait_for op "variant: opt.cfg" "the optimum is opt.cfg's from then on"
grab op
if grep -q 'variant: opt.cfg \[+\]' "$T/screen"; then fail "... with nothing unsaved"; else pass; fi
key op v
text op ":drop"
key op Enter
wait_bottom op "variant dropped" ":drop of the saved optimum does not ask"
text op ":payload add toolbox mass=120 x=-1.0 height=1.1"
key op Enter
wait_bottom op "toolbox" ":payload add toolbox"
text op ":w"
key op Enter
wait_bottom op "saved" ":w saves the payload"
check "mass saved with its unit" grep -q '^mass = 120 kg$' "$A"
check "x saved with its unit" grep -q '^x = -1 m$' "$A"
check "height saved with its unit" grep -q '^height = 1.1 m$' "$A"
text op ":q!"
key op Enter
wait_dead op

# ---- an export with every plot renders every script it writes ------------------
# A stand-in gnuplot: it lists png and svg, and writes STEM.FMT for each
# "-e term='FMT' STEM.gp" it is given (what the exporter counts), ending as
# the format must for the exporter's wholeness check (PNG's IEND chunk, SVG's
# closing tag).
cat >"$T/fakegp" <<'SH'
#!/bin/sh
if [ "$2" = "print GPVAL_TERMINALS" ]; then echo "png svg"; exit 0; fi
while [ $# -gt 0 ]; do
	case $1 in
	-e) f=${2#term=\'}; f=${f%\'}
		case $f in
		png) printf '\211PNG\r\n\032\n\0\0\0\0IEND\256\102\140\202' >"${3%.gp}.$f" ;;
		*) printf '<svg>\n</svg>\n' >"${3%.gp}.$f" ;;
		esac
		shift 3 ;;
	*) shift ;;
	esac
done
SH
chmod +x "$T/fakegp"
EXTRA_ENV="ZMPTUI_GNUPLOT=$T/fakegp" start ex 120x40 C.UTF-8 --load "$A" --variant "$B"
sweep_done ex
text ex ":set points 12"
key ex Enter
sweep_done ex
key ex a
wait_for ex "(a: next view)" "the family is computed"
key ex a
wait_for ex "critical steer (deg to lift a wheel)" "the critical-steer view"
wait_for ex "(a: next view)" "the critical steer is computed"
text ex ":manoeuvre fishhook"
key ex Enter
wait_re ex "base +lift zmp" "the manoeuvre is run"
text ex ":sensitivity"
key ex Enter
wait_bottom ex "keys in" "the tornado is computed"
text ex ":export $W/all"
key ex Enter
wait_bottom ex "exported to" "the export with every plot"
ngp=$(ls "$W/all" | grep -c '\.gp$')
npng=$(ls "$W/all" | grep -c '\.png$')
nsvg=$(ls "$W/all" | grep -c '\.svg$')
check "the export writes 9 or more scripts ($ngp)" [ "$ngp" -ge 9 ]
check "every script is rendered to PNG ($npng of $ngp)" [ "$npng" = "$ngp" ]
check "... and to SVG ($nsvg of $ngp)" [ "$nsvg" = "$ngp" ]
check "the tornado is among them" [ -s "$W/all/tornado.png" ]
grab ex
if grep -q "gnuplot" "$T/screen"; then fail "the export reports no gnuplot failure"; else pass; fi
text ex ":q!"
key ex Enter
wait_dead ex

# ---- a delta that shows as zero is no worsening; no nan on screen ---------------
# 6439 against 6440 N*m*s/rad: the roll damping ratio falls by about 0.016 %
# (0.41 * 1.6e-4 = 7e-5), the peak rises as little: every delta is 0 at the
# shown precision, so none is marked worse.
printf 'include = gmc2500-unladen.cfg\n[vehicle]\nroll_damping = 6439 N*m*s/rad\n' >"$W/damp.cfg"
start dz 120x40 C.UTF-8 --load "$A" --variant "$W/damp.cfg"
sweep_done dz
wait_re dz "roll zeta +0\.[0-9]{3} +0\.[0-9]{3} +[-+]0\.000" "the zeta delta shows as zero at 3 decimals"
grab dz
if sed -n '/ base  *var  *delta/,/SSF/p' "$T/screen" | grep -q '!'; then
	fail "no delta that shows as zero is marked worse:"
	sed -n '/ base  *var  *delta/,/SSF/p' "$T/screen" | sed 's/^/        |/'
else
	pass
fi

# ---- :load checks the file before asking about unsaved edits ----------------------
text dz ":set mass 2600"
key dz Enter
wait_bottom dz "mass = 2600 kg" "an unsaved edit"
text dz ":load $W/none.cfg"
key dz Enter
wait_bottom dz "none.cfg" ":load of a missing file says so"
grab dz
if tail -2 "$T/screen" | grep -q "(y/n)"; then fail ":load of a missing file does not ask"; else pass; fi
printf '[vehicle]\nmass = heavy\n' >"$W/bad.cfg"
text dz ":load $W/bad.cfg"
key dz Enter
wait_bottom dz "bad.cfg:2" ":load of a bad file names its line"
grab dz
if tail -2 "$T/screen" | grep -q "(y/n)"; then fail ":load of a bad file does not ask"; else pass; fi
text dz ":load $B"
key dz Enter
wait_bottom dz "Drop them and load gmc2500-loaded.cfg? (y/n)" ":load of a good file asks"
text dz n
wait_bottom dz "not loaded (your edits are kept)" "n keeps the edits"
wait_for dz "2600 kg" "the edit is still there"
text dz ":q!"
key dz Enter
wait_dead dz

# ---- Tab completes word arguments from the parser's tables -----------------------
start tc 100x30 C.UTF-8 --load "$A"
sweep_done tc
text tc ":manoeuvre fi"
key tc Tab
wait_bottom tc ":manoeuvre fishhook" ":manoeuvre fi<Tab> completes fishhook"
key tc C-u
text tc ":set model "
key tc Tab
wait_bottom tc ":set model yawroll" ":set model <Tab> completes the models' common part"
key tc Tab
key tc Tab
wait_bottom tc "yawroll  yawroll-mf" "... and Tab again lists both models"
key tc C-u
text tc ":set spacing li"
key tc Tab
wait_bottom tc ":set spacing linear" ":set spacing li<Tab> completes linear"
key tc C-u
text tc ":optimise min:roll_d"
key tc Tab
wait_bottom tc ":optimise min:roll_damping_ratio" ":optimise completes the metric"
text tc "--f"
key tc Tab
wait_bottom tc "min:roll_damping_ratio --free " "... and its options"
text tc "roll_stiffness_f"
key tc Tab
wait_bottom tc "--free roll_stiffness_front_share=" "... and the key after --free, with its ="
key tc C-u
text tc ":measured of"
key tc Tab
wait_bottom tc ":measured off" ":measured o<Tab> completes off"
key tc C-u
text tc ":sensitivity --s"
key tc Tab
wait_bottom tc ":sensitivity --simulated" ":sensitivity completes --simulated"
key tc C-u
key tc Escape
text tc ":q!"
key tc Enter
wait_dead tc

# ---- a refused in-place edit keeps the typed text -------------------------------
start ed 100x30 C.UTF-8 --load "$A"
sweep_done ed
key ed Down
key ed Enter
key ed C-u
text ed "26OO kg"
key ed Enter
wait_bottom ed "unknown unit 'OO kg'" "the refused edit's message"
wait_re ed '^>mass +26OO kg' "the typed text stays in the field"
key ed BSpace BSpace BSpace BSpace BSpace   # "OO kg"
text ed "00 kg"
key ed Enter
wait_bottom ed "mass = 2600 kg" "corrected in the same field, the edit goes through"
key ed Enter
key ed C-u
text ed "-5"
key ed Enter
wait_re ed '^>mass +\*-5 ' "refused again: the text is kept"
key ed Escape
wait_bottom ed "mass: unchanged" "Esc leaves the field as before"
wait_re ed '^>mass +\*2600 kg' "... with the value that was accepted"
text ed ":q!"
key ed Enter
wait_dead ed

# ---- / finds from the next row, whole words first ------------------------------
start fd 100x30 C.UTF-8 --load "$A" --variant "$B"
sweep_done fd
key fd v
wait_for fd "[Variant]" "v shows the variant's keys"
text fd "/track_width"
key fd Enter
wait_re fd '^>track_width ' "/track_width selects it"
text fd "/track_width"
key fd Enter
wait_bottom fd "/track_width (n: next)" "a find from the selection itself wraps round to it"
text fd "/rack"
key fd Enter
wait_re fd '^>[ *]*(payload\.)?rack\.mass|^>[ *]*mass .*784' "/rack goes to the rack's keys, not t-rack_width"
grab fd
if grep -q '^>track_width' "$T/screen"; then fail "/rack leaves track_width"; else pass; fi
text fd ":q!"
key fd Enter
wait_dead fd

# ---- every view at 80x24 and 120x40, UTF-8, --ascii and NO_COLOR -----------------
# no nan or inf on any screen; the numbers that were cut are there whole
# (each value checked is a number the view prints, matched as a pattern).
# (the patterns hold UTF-8: read the screens as UTF-8)
LC_ALL=C.UTF-8
export LC_ALL
cp "$T/pristine.cfg" "$A"   # the example as shipped, for the numbers below
view() {   # right of the editor's separator
	sed 's/^[^│|]*[│|]//' "$T/screen"
}
joined() {   # the view's rows as one line (a wrapped text read across rows)
	view | sed 's/ *$//' | tr '\n' ' ' | tr -s ' '
}
no_nan() {
	grab "$1"
	if grep -E -q -i '(^|[^a-z_])(nan|inf)([^a-z_]|$)' "$T/screen"; then
		fail "$2: no nan or inf on screen:"
		sed 's/^/        |/' "$T/screen"
	else
		pass
	fi
}
sweep_views() {   # NAME SIZE LOCALE ARGS...: every view once
	_n=$1
	_sz=$2
	_loc=$3
	shift 3
	start "$_n" "$_sz" "$_loc" "$@" --load "$A" --variant "$B"
	sweep_done "$_n"
	no_nan "$_n" "$_n: the plots"
	# the y_cop overlay: both curves named, the markers kept, the readout
	key "$_n" c
	wait_for "$_n" "y_cop base" "$_n: c names the baseline's y_cop"
	wait_for "$_n" "y_cop var" "$_n: ... and the variant's"
	wait_re "$_n" "y_cop base -?[0-9]+\.[0-9]+ dB" "$_n: the cursor readout gives y_cop"
	grab "$_n"
	if [ "$_loc" = C ]; then
		view | sed -n '3,20p' | grep -q 'v' && pass || fail "$_n: c keeps the peak marks"
		view | sed -n '4,20p' | grep -q 'C' && pass || fail "$_n: the variant's y_cop is drawn (C)"
	else
		view | grep -q '▼' && pass || fail "$_n: c keeps the peak marks"
		view | grep -q '▲' && pass || fail "$_n: c keeps the notch marks"
		view | sed -n '4,20p' | grep -q '•' && pass || fail "$_n: the baseline's y_cop is drawn (•)"
		view | sed -n '4,20p' | grep -q '×' && pass || fail "$_n: the variant's y_cop is drawn (×)"
	fi
	no_nan "$_n" "$_n: y_cop"
	key "$_n" c
	# family: every amplitude in the readout
	key "$_n" a
	wait_for "$_n" "(a: next" "$_n: the family is computed"
	wait_re "$_n" "" "$_n: family"
	grab "$_n"
	joined | grep -E -q '8 deg -?[0-9]+\.[0-9]+ dB' && pass ||
		fail "$_n: the family readout reaches 8 deg: $(joined | grep -o 'Hz: .*' | cut -c1-120)"
	case ${EXTRA_ENV:-} in *NO_COLOR*|'')
		if [ -n "${EXTRA_ENV:-}" ] || [ "$_loc" = C ]; then
			# no colour: each curve after the first is its digit
			view | grep -q '2=2 deg' && pass || fail "$_n: no colour: the family's legend gives glyphs"
			view | sed -n '4,12p' | grep -q '[234]' && pass ||
				fail "$_n: no colour: the family's curves are drawn as digits"
		fi ;;
	esac
	no_nan "$_n" "$_n: family"
	# critical steer: both vehicles read at the cursor
	key "$_n" a
	wait_for "$_n" "critical steer" "$_n: the critical-steer view"
	wait_re "$_n" "var [0-9.]+ Hz: ZMP [0-9.]+ deg, load [0-9.]+ deg" \
		"$_n: the variant's readout whole"
	no_nan "$_n" "$_n: critical"
	key "$_n" a
	# sensitivity: titles with a legend where abbreviated, the effects whole
	text "$_n" ":sensitivity"
	key "$_n" Enter
	wait_bottom "$_n" "keys in" "$_n: the tornado"
	grab "$_n"
	joined | grep -E -q 'cop_peak_gain_db [-+][0-9.e-]+ ' && pass ||
		fail "$_n: the selected row's last effect is whole"
	if view | grep -E -q ' pk +nt +rl +cr +ss +cp'; then
		joined | grep -q 'pk peak_gain_refined_db, nt notch_freq_refined_hz' && pass ||
			fail "$_n: abbreviated titles have a legend"
	else
		view | grep -q 'peak dB' && pass || fail "$_n: whole titles"
	fi
	no_nan "$_n" "$_n: sensitivity"
	key "$_n" Escape
	# the optimisation's history: a labelled objective axis, the evaluations
	text "$_n" ":optimise min:peak_gain_db --free roll_stiffness=60000..90000"
	key "$_n" Enter
	wait_bottom "$_n" "evaluations" "$_n: the optimisation"
	grab "$_n"
	view | grep -E -q '^ *1[0-9]\.[0-9]+(┤|\+)' && pass || fail "$_n: the objective axis has values"
	view | grep -E -q '^ +1 +evaluation +[0-9]+ *$' && pass ||
		fail "$_n: the evaluations axis runs from 1 to N"
	no_nan "$_n" "$_n: optimisation"
	key "$_n" Escape
	key "$_n" u
	# manoeuvres: delta_03g n/a where it does not apply; the error whole
	text "$_n" ":manoeuvre step"
	key "$_n" Enter
	wait_for "$_n" "delta_03g n/a" "$_n: step: delta_03g n/a"
	grab "$_n"
	joined | grep -E -q "min margin -?[0-9]+\.[0-9]+ at [0-9.]+ s" && pass ||
		fail "$_n: step: the margin whole"
	no_nan "$_n" "$_n: manoeuvre step"
	text "$_n" ":manoeuvre profile"
	key "$_n" Enter
	wait_for "$_n" "baseline: profile: no file" "$_n: profile without a file"
	grab "$_n"
	joined | grep -q 'a CSV of time and steer or handwheel)' && pass ||
		fail "$_n: the profile's message whole"
	no_nan "$_n" "$_n: manoeuvre profile"
	key "$_n" Escape
	# the study: every column reachable with >, numbers whole
	text "$_n" ":study $EXAMPLES/gmc2500.study"
	key "$_n" Enter
	wait_for "$_n" "15/15" "$_n: the study"
	key "$_n" G '>' '>' '>' '>' '>'
	wait_for "$_n" "status" "$_n: > scrolls to the status column"
	grab "$_n"
	view | grep -E -q '^ +14 .* ok *$' && pass || fail "$_n: case 14's status shown"
	key "$_n" g '<' '<' '<' '<' '<'
	wait_re "$_n" '(│|\|) +0 +50000 +1\.2 ' "$_n: < scrolls back to the settings"
	no_nan "$_n" "$_n: study"
	text "$_n" ":q!"
	key "$_n" Enter
	wait_dead "$_n"
}
sweep_views u80 80x24 C.UTF-8
sweep_views a80 80x24 C --ascii
EXTRA_ENV="NO_COLOR=1" sweep_views n80 80x24 C.UTF-8
sweep_views u120 120x40 C.UTF-8
EXTRA_ENV="NO_COLOR=1" sweep_views n120 120x40 C --ascii

finish
