#!/bin/sh
# options.sh - `zmptui --help` lists exactly the options src/main.c parses,
# each with its short form and its argument as the option table says, and
# zmptui.1 and doc/cli.md name every one, so neither can drift from the code.
# The table is read from src/main.c itself (longopts and getopt's option
# string), not from the binary, so a new option without help fails here.
# --list-keys (what the completion reads) is checked against doc/config.md
# §2's key tables by count and by the example files' own keys.
. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

MAIN=$top_srcdir/src/main.c

# The option table, opts[]: "NAME ARG VAL" per row (ARG: 1 = it takes an
# argument; VAL: 'c' for a short form -c, else -).
sed -n "s/^[[:space:]]*\[O_[A-Z0-9_]*\] = { \"\([a-z0-9-]*\)\", \([^,]*\), \(\"[^\"]*\"\|NULL\),.*/\1 \3 \2/p" "$MAIN" |
	sed 's/ NULL / 0 /; s/ "[^"]*" / 1 /; s/ 0$/ -/' >"$T/table"
n=$(wc -l <"$T/table")
check "src/main.c: the option table reads ($n entries)" test "$n" -ge 15
if grep -v -E "^[a-z0-9-]+ [01] ('.'|-)\$" "$T/table" >"$T/odd"; then
	fail "src/main.c: option entries not understood" "$(cat "$T/odd")"
fi
# getopt's short options, as main.c makes them from the table
short=:$(awk '$3 != "-" { c = $3; gsub("\047", "", c); printf "%s%s", c, ($2 == 1 ? ":" : "") }' "$T/table")
check "src/main.c: short options read ('$short')" test "$short" != ":"

run "$ZMPTUI" --help
check "--help exits 0" test "$rc" -eq 0
check "--help writes nothing on stderr" test ! -s "$T/err"
cp "$T/out" "$T/help"
wide=$(awk 'length > 79 { print NR ": " $0 }' "$T/help")
check "--help fits 79 columns (wider: $wide)" test -z "$wide"

# every entry: an option line in --help, with its short form and argument
while read -r name arg val; do
	line=$(grep -E -- "^  (-[A-Za-z0-9], )?--$name( |\$)|^      --$name( |\$)" "$T/help")
	if [ -z "$line" ]; then
		fail "--help has no option line for --$name"
		continue
	fi
	pass
	if [ "$arg" = 1 ]; then
		case $line in
		*"--$name "[A-Z]*) pass ;;
		*) fail "--help: --$name takes an argument but shows none" "$line" ;;
		esac
	else
		case $line in
		*"--$name "[A-Z]*) fail "--help: --$name takes no argument but shows one" "$line" ;;
		*) pass ;;
		esac
	fi
	case $val in
	\'?\')
		c=${val#\'}
		c=${c%\'}
		case $line in
		"  -$c, --$name"*) pass ;;
		*) fail "--help: --$name is also -$c (src/main.c) but its line does not say so" "$line" ;;
		esac
		# getopt knows it, with ':' exactly when it takes an argument
		case $short in
		*"$c:"*) [ "$arg" = 1 ] && pass || fail "getopt: -$c takes an argument, --$name none" ;;
		*"$c"*) [ "$arg" = 0 ] && pass || fail "getopt: -$c takes no argument, --$name one" ;;
		*) fail "getopt's option string lacks -$c (--$name)" ;;
		esac
		;;
	*)
		case $line in
		"  -"?", --$name"*) fail "--help shows a short form of --$name that src/main.c lacks" "$line" ;;
		*) pass ;;
		esac
		;;
	esac
done <"$T/table"

# every short option getopt takes belongs to an entry
for c in $(printf '%s' "$short" | tr -d ':' | sed 's/./& /g'); do
	if grep -q " '$c'\$" "$T/table"; then pass; else
		fail "getopt takes -$c, which no long option has"
	fi
done

# nothing in --help that the table lacks (a removed option, a typo)
for o in $(grep -o -E -- '--[a-z][a-z0-9-]*' "$T/help" | sort -u); do
	if grep -q "^${o#--} " "$T/table"; then pass; else
		fail "--help mentions $o, which src/main.c does not parse"
	fi
done
for o in $(grep -o -E -- '(^|[ [])-[A-Za-z0-9]( |,)' "$T/help" | tr -d ' [,' | sort -u); do
	c=${o#-}
	if grep -q " '$c'\$" "$T/table"; then pass; else
		fail "--help mentions $o, which src/main.c does not parse"
	fi
done
# each option line once
dups=$(grep -o -E -- '^  (-[A-Za-z0-9], )?--[a-z0-9-]+|^      --[a-z0-9-]+' "$T/help" |
	sed 's/.*--/--/' | sort | uniq -d)
check "--help lists each option once (twice: $dups)" test -z "$dups"

# doc/cli.md (the batch reference) and zmptui.1 name every option
while read -r name arg val; do
	if grep -q -e "--$name\\b" "$top_srcdir/doc/cli.md"; then pass; else
		fail "doc/cli.md does not mention --$name"
	fi
done <"$T/table"
if have groff; then
	groff -man -t -Tascii -rHY=0 -rLL=300n -P-c -P-b -P-u "$top_srcdir/man/zmptui.1" \
		2>/dev/null >"$T/z1.txt"
	while read -r name arg val; do
		if grep -q -e "--$name\\b" "$T/z1.txt"; then pass; else
			fail "zmptui.1 does not document --$name"
		fi
	done <"$T/table"
	# and names no option the table lacks (sbatch's --array is Slurm's)
	for o in $(grep -o -E -- '--[a-z][a-z0-9-]*' "$T/z1.txt" | sort -u); do
		[ "$o" = --array ] && continue
		if grep -q "^${o#--} " "$T/table"; then pass; else
			fail "zmptui.1 documents $o, which src/main.c does not parse"
		fi
	done
else
	echo "$me: note: groff not found, zmptui.1 not checked here"
fi

# ---------------------------------------------------------------------------
# --list-keys: the keys --set takes, one a line.  doc/config.md §2 and §6:
# 20 [vehicle] keys, 6 per payload, 5 [tyre] keys (named tyre.KEY), 14
# [test] keys; §8: 22 manoeuvre keys (manoeuvre.NAME.KEY).

run "$ZMPTUI" --list-keys --load "$EXAMPLES/gmc2500-loaded.cfg"
check "--list-keys --load loaded: exit 0" test "$rc" -eq 0
cp "$T/out" "$T/keys-loaded"
check "--list-keys --load loaded: 25 + 6 + 9 + 19 + 1 + 23 keys" test "$(wc -l <"$T/keys-loaded")" -eq 83
check "--list-keys: one key a line, no blanks" test "$(grep -c -v -E '^[a-z_.A-Za-z0-9-]+$' "$T/keys-loaded")" -eq 0
dups=$(sort "$T/keys-loaded" | uniq -d)
check "--list-keys: no key twice ($dups)" test -z "$dups"
# every key the example files write is listed; payload keys with their prefix
# (example_keys: every key the file writes, [tyre]'s as tyre.KEY)
example_keys() {
	awk '/^\[tyre\]/ { p = "tyre." } /^\[/ && !/^\[tyre\]/ { p = "" }
	     /^[a-z_]+ *=/ { sub(/ *=.*/, ""); print p $0 }' "$1"
}
for k in $(example_keys "$EXAMPLES/gmc2500-unladen.cfg"); do
	check "--list-keys lists $k" grep -qx "$k" "$T/keys-loaded"
done
for k in $(sed -n '/^\[payload rack\]/,$s/^\([a-z_]*\) *=.*/\1/p' "$EXAMPLES/gmc2500-loaded.cfg"); do
	check "--list-keys lists payload.rack.$k" grep -qx "payload.rack.$k" "$T/keys-loaded"
done
for k in propagation model spin_sideslip steer_limit excitation sweep sweep_time estimator; do
	check "--list-keys lists the defaulted [test] key $k" grep -qx "$k" "$T/keys-loaded"
done
check "--list-keys lists the defaulted [measured] key" grep -qx "measured.ay_kind" "$T/keys-loaded"
# every key listed is one --set takes: a bad value is refused naming it,
# never as an unknown key
bad=0
while read -r k; do
	"$ZMPTUI" --batch --check --load "$EXAMPLES/gmc2500-loaded.cfg" --set "$k=" \
		>/dev/null 2>"$T/kerr"
	if ! grep -q -e "--set: $k: " "$T/kerr" || grep -q 'unknown key' "$T/kerr"; then
		fail "--list-keys lists $k, which --set does not take" "$(cat "$T/kerr")"
		bad=1
	fi
done <"$T/keys-loaded"
[ "$bad" = 0 ] && pass

run "$ZMPTUI" --list-keys
check "--list-keys without --load: exit 0" test "$rc" -eq 0
check "--list-keys without --load: 25 + 9 + 19 + 1 + 23 keys, no payload" \
	test "$(wc -l <"$T/out")" -eq 77 -a "$(grep -c '^payload\.' "$T/out")" -eq 0
grep -v '^payload\.' "$T/keys-loaded" >"$T/keys-common"
check "--list-keys without --load: the same keys in the same order" cmp -s "$T/out" "$T/keys-common"
# a bundled example by its bare name, from another folder
(cd "$T" && "$ZMPTUI" --list-keys --load gmc2500-loaded.cfg) >"$T/out" 2>"$T/err"
check "--list-keys --load gmc2500-loaded.cfg by name" cmp -s "$T/out" "$T/keys-loaded"

# errors: exit 2, nothing on stdout, a message
printf '[vehicle]\nmass = 2553 kg\nmass = 1 kg\n' >"$T/dup.cfg"
expect_exit 2 "$ZMPTUI" --list-keys --load "$T/dup.cfg"
expect_quiet_failure "--list-keys on a file that does not load"
grep_err "$T/dup.cfg:3:" "--list-keys on a bad file names FILE:LINE"
expect_exit 2 "$ZMPTUI" --list-keys --load "$T/missing.cfg"
expect_quiet_failure "--list-keys on a missing file"
for extra in --batch --check "--variant $EXAMPLES/gmc2500-loaded.cfg" "--set mass=1" \
	"--format json" "--output $T/o" "--trace 1" "--export $T/e" --ascii "-j 2"; do
	# shellcheck disable=SC2086 # word splitting wanted: no path has spaces
	expect_exit 2 "$ZMPTUI" --list-keys $extra
	expect_quiet_failure "--list-keys $extra"
	grep_err "does not go with --list-keys" "--list-keys $extra: says why"
done
# nor any option --list-keys does not use (each named with it)
for extra in --critical "--measured $T/m.csv" "--manoeuvre fishhook" --tip-up \
	"--amplitudes 1,2" --sensitivity "--fit mass" "--study $T/s" "--collect $T/c" --force; do
	# shellcheck disable=SC2086
	expect_exit 2 "$ZMPTUI" --list-keys --load "$EXAMPLES/gmc2500-loaded.cfg" $extra
	expect_quiet_failure "--list-keys $extra"
	o=${extra%% *}
	grep_err "$o does not go with --list-keys" "--list-keys $extra: names both"
done

finish
