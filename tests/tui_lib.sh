# tui_lib.sh - what the tmux-driven designer tests share (tests/tui.sh,
# tests/tui_more.sh); source it after lib.sh:
#
#     . "${top_srcdir:-.}/tests/lib.sh"
#     . "${top_srcdir:-.}/tests/tui_lib.sh"
#
# A private tmux server (socket in the test's own folder, no config file),
# fixed window sizes, copies of the examples in $W ($A the unladen baseline,
# $B the loaded variant), and helpers: start NAME COLSxROWS LOCALE ARGS...,
# text/key to type, grab, wait_for/wait_re/wait_bottom/wait_joined/wait_dead, alive,
# pid_of, plots, sweep_done, no_high_bytes, has_braille.  Every wait polls
# the screen against a deadline instead of sleeping a fixed time.  Skips
# (exit 77) without tmux.

if ! have tmux; then
	echo "$me: SKIP: tmux not found"
	exit 77
fi

TM() {
	tmux -S "$T/tmux.sock" -f /dev/null "$@"
}
trap 'TM kill-server >/dev/null 2>&1; rm -rf "$T"' EXIT

W=$T/work
mkdir "$W"
cp "$EXAMPLES/gmc2500-unladen.cfg" "$EXAMPLES/gmc2500-loaded.cfg" "$W/"
cp "$W/gmc2500-unladen.cfg" "$T/pristine.cfg"
A=$W/gmc2500-unladen.cfg
B=$W/gmc2500-loaded.cfg
STATE=$XDG_STATE_HOME/zmptui
DEADLINE=${ZMPTUI_TEST_DEADLINE:-15}

# A server that outlives the designers (a sleeping keeper session), with
# dead panes kept so a crash still shows its last screen and exit status.
TM new-session -d -s keeper -x 80 -y 24 'sleep 100000' || {
	echo "$me: SKIP: cannot start a tmux server"
	exit 77
}
TM set-option -g remain-on-exit on >/dev/null

# The designer runs under a launcher that records its pid (for kill -HUP)
# and its exit status in files: tmux here sometimes leaves an exited pane's
# process unreaped, so #{pane_dead_status} cannot be relied on.
cat >"$T/launch" <<'EOF'
#!/bin/sh
st=$1
shift
sh -c 'echo $$ >"$0"; exec "$@"' "$st.pid" "$@"
echo $? >"$st.status"
EOF

# start NAME COLSxROWS LOCALE ARGS...: the designer in a new session.
start() {
	_n=$1
	_w=${2%x*}
	_h=${2#*x}
	_loc=$3
	shift 3
	_a=
	for _x in "$@"; do
		_a="$_a '$_x'"
	done
	TM kill-session -t "$_n" >/dev/null 2>&1
	rm -f "$T/st.$_n.pid" "$T/st.$_n.status"
	TM new-session -d -s "$_n" -x "$_w" -y "$_h" \
		"exec env HOME='$HOME' XDG_STATE_HOME='$XDG_STATE_HOME' LC_ALL=$_loc \
		LANG=$_loc TERM=screen ZMPTUI_DATADIR='$top_srcdir/share/zmptui' \
		${EXTRA_ENV:-} sh '$T/launch' '$T/st.$_n' '$ZMPTUI' $_a"
}

pid_of() {
	cat "$T/st.$1.pid" 2>/dev/null
}

grab() {
	TM capture-pane -p -t "$1" >"$T/screen" 2>/dev/null
}

# wait_grep GREP_FLAG NAME PATTERN DESC: until grep GREP_FLAG finds PATTERN
# on NAME's screen, polling against the deadline.
wait_grep() {
	_end=$(($(date +%s) + DEADLINE))
	while :; do
		grab "$2"
		if grep "$1" -q -- "$3" "$T/screen"; then
			pass
			return 0
		fi
		if [ "$(date +%s)" -ge "$_end" ]; then
			fail "$4" "(waited ${DEADLINE}s; the screen:)"
			sed 's/^/        |/' "$T/screen"
			return 1
		fi
		sleep 0.1
	done
}

# wait_for NAME TEXT [DESC]: until the screen shows TEXT (fixed string).
wait_for() {
	wait_grep -F "$1" "$2" "${3:-screen shows '$2'}"
}

# wait_re NAME ERE [DESC]: the same with an extended regular expression.
wait_re() {
	wait_grep -E "$1" "$2" "${3:-screen matches /$2/}"
}

# wait_bottom NAME TEXT [DESC]: until the last two rows, read as one line
# (a long message or question takes both), show TEXT.
wait_bottom() {
	_end=$(($(date +%s) + DEADLINE))
	while :; do
		grab "$1"
		if tail -2 "$T/screen" | sed 's/ *$//' | tr '\n' ' ' | grep -F -q -- "$2"; then
			pass
			return 0
		fi
		if [ "$(date +%s)" -ge "$_end" ]; then
			fail "${3:-the bottom rows show '$2'}" "(waited ${DEADLINE}s; the screen:)"
			sed 's/^/        |/' "$T/screen"
			return 1
		fi
		sleep 0.1
	done
}

# wait_joined NAME TEXT [DESC]: like wait_for, with the lines the terminal
# wrapped joined again (what a program printed after the designer ended).
wait_joined() {
	_end=$(($(date +%s) + DEADLINE))
	while :; do
		TM capture-pane -p -J -S -100 -t "$1" >"$T/screen" 2>/dev/null
		if grep -F -q -- "$2" "$T/screen"; then
			pass
			return 0
		fi
		if [ "$(date +%s)" -ge "$_end" ]; then
			fail "${3:-screen shows '$2'}" "(waited ${DEADLINE}s; the screen:)"
			sed 's/^/        |/' "$T/screen"
			return 1
		fi
		sleep 0.1
	done
}

# wait_dead NAME: until the designer has exited; its status in $dead_status.
wait_dead() {
	_end=$(($(date +%s) + DEADLINE))
	while :; do
		if [ -s "$T/st.$1.status" ]; then
			dead_status=$(cat "$T/st.$1.status")
			pass
			return 0
		fi
		if [ "$(date +%s)" -ge "$_end" ]; then
			grab "$1"
			fail "${2:-the designer exits}" "(still running; the screen:)"
			sed 's/^/        |/' "$T/screen"
			return 1
		fi
		sleep 0.1
	done
}

alive() {
	[ ! -e "$T/st.$1.status" ] && kill -0 "$(pid_of "$1")" 2>/dev/null
}

# text NAME STRING: type STRING literally; key NAME KEY...: named keys.
text() {
	TM send-keys -t "$1" -l -- "$2"
}
key() {
	_n=$1
	shift
	TM send-keys -t "$_n" "$@"
}

# The plots' part of a screen: right of the editor's separator.
plots() {
	sed -n '2,27p' "$1" | sed 's/^[^|]*|//; s/^.*│//'
}

# The whole simulated sweep is done (both curves when there is a variant).
sweep_done() {
	wait_re "$1" 'sweep \[#+\] ([0-9]+)/\1 ' "${2:-the sweep completes}"
}

no_high_bytes() {
	[ "$(LC_ALL=C tr -d '\000-\177' <"$1" | wc -c)" -eq 0 ]
}

has_braille() {
	# U+2800..U+28FF is e2 a0 80 .. e2 a3 bf in UTF-8
	LC_ALL=C grep -q "$(printf '\342[\240-\243]')" "$1"
}

