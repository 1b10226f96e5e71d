#!/bin/sh
# names.sh - every name of the hostile-name catalogue (tests/data/hostile-names.txt:
# quotes, backslashes, '#' and ';', blanks at the ends, a tab, shell and
# gnuplot metacharacters, UTF-8) reads back as itself through every writer
# of config files: an export's baseline.cfg and variant.cfg (--export),
# --write-variant, and a save (:w, config_save; tests/test_config_store.c
# saves the same catalogue through the library, tests/tui_names.sh three of
# them through the designer's :w).  doc/config.md §1 gives the quoting rule the
# writers and the parser share.
#
# Each name is put in a config file here with the rule written out again in
# sed (quotes around, '"' and '\' escaped), independently of the program's
# writer; what the program reports as the name (--check --format json) must
# be the catalogue's line exactly.
. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

if ! have python3; then
	echo "$me: SKIP: python3 is needed to read the names back from JSON" >&2
	exit 77
fi
U=$EXAMPLES/gmc2500-unladen.cfg
CAT=$top_srcdir/tests/data/hostile-names.txt
check "the catalogue reads" test -s "$CAT"

# same DESC FILE WANT: FILE's name is to be WANT, byte for byte: its --check
# JSON is kept, with WANT and DESC, for one python run at the end (python
# starts slowly)
n=0
same() {
	n=$((n + 1))
	"$ZMPTUI" --check --format json --load "$2" >"$T/c$n.json" 2>"$T/c$n.err"
	printf '%s' "$3" >"$T/c$n.want"
	printf '%s' "$1" >"$T/c$n.desc"
}

i=0
while IFS= read -r name; do
	i=$((i + 1))
	d=$T/n$i
	mkdir "$d"
	q=$(printf '%s\n' "$name" | sed 's/\\/\\\\/g; s/"/\\"/g; s/^/"/; s/$/"/')
	printf 'include = "%s"\n[vehicle]\nname = %s\n[test]\npoints = 3\n' "$U" "$q" >"$d/base.cfg"
	same "name $i as written by hand" "$d/base.cfg" "$name"

	# --export: baseline.cfg and variant.cfg (the same file as variant)
	ZMPTUI_GNUPLOT=$T/no-gnuplot "$ZMPTUI" --batch --load "$d/base.cfg" \
		--variant "$d/base.cfg" --export "$d/ex" >/dev/null 2>"$T/err"
	check "name $i: --export writes" test -s "$d/ex/baseline.cfg"
	same "name $i: --export's baseline.cfg" "$d/ex/baseline.cfg" "$name"
	same "name $i: --export's variant.cfg" "$d/ex/variant.cfg" "$name"

	# --write-variant: the optimum's file, named "NAME (variant)"
	"$ZMPTUI" --batch --load "$d/base.cfg" --optimise min:peak_gain_db \
		--free roll_stiffness=60000..80000 --write-variant "$d/v.cfg" >/dev/null 2>"$T/err"
	check "name $i: --write-variant writes ($(head -c 200 "$T/err"))" test -s "$d/v.cfg"
	same "name $i: --write-variant" "$d/v.cfg" "$name (variant)"

	# --set name=... (an edit: blanks at the ends are trimmed there, as
	# doc/config.md §2.1 says), through the export again
	case $name in
	" "* | *" " | "	"*) ;;
	*)
		ZMPTUI_GNUPLOT=$T/no-gnuplot "$ZMPTUI" --batch --load "$U" --set points=3 \
			--set "name=$name" --export "$d/ex2" >/dev/null 2>"$T/err"
		same "name $i: --set name=, then --export" "$d/ex2/baseline.cfg" "$name"
		;;
	esac
done <"$CAT"
check "the catalogue has its names ($i)" test "$i" -ge 12

python3 - "$T" "$n" >"$T/chk" 2>"$T/chk.err" <<'PYEOF'
import json, sys
t, n = sys.argv[1], int(sys.argv[2])
for k in range(1, n + 1):
    desc = open("%s/c%d.desc" % (t, k), encoding="utf-8").read()
    want = open("%s/c%d.want" % (t, k), encoding="utf-8").read()
    try:
        got = json.load(open("%s/c%d.json" % (t, k), encoding="utf-8"))["baseline"]["name"]
    except Exception:
        err = open("%s/c%d.err" % (t, k), encoding="utf-8", errors="replace").read().strip()
        print("FAIL %s: does not load: %s" % (desc, err))
        continue
    print(("ok " if got == want else "FAIL ") + "%s: reads back as %r, want %r" % (desc, got, want))
PYEOF
tally "names read back" "$T/chk"
check "every name checked ($n)" test "$(grep -c '' "$T/chk")" -eq "$n"

# nothing a name holds was run by a shell or gnuplot
check "no PWNED file anywhere" test -z "$(find "$T" / -maxdepth 1 -name 'PWNED*' 2>/dev/null)"

finish
