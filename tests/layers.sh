#!/bin/sh
# layers.sh - the dependency rule of doc/architecture.md §1, read from the
# #include lines: no folder under src/ includes a folder that includes it
# back (directly or round a longer loop); src/core includes nothing outside
# core; src/report nothing from batch, export or tui.  The checker is run
# on src/ (must pass) and on small trees with a planted fault (must fail),
# so it is seen to be able to fail.
. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

# edges SRC: "FROM TO" for every #include "TO/..." in SRC/FROM/*.[ch]
# (src/main.c is the folder "main"), FROM != TO, one line each.
edges() {
	for f in "$1"/*/*.[ch] "$1"/*.[ch]; do
		[ -f "$f" ] || continue
		d=${f#"$1"/}
		case $d in */*) from=${d%%/*} ;; *) from=main ;; esac
		sed -n 's/^[ 	]*#[ 	]*include[ 	]*"\([^/"]*\)\/.*/\1/p' "$f" |
			while read -r to; do
				[ "$to" = "$from" ] || echo "$from $to"
			done
	done | sort -u
}

# layers SRC: print each breach of the rule; exit status 1 if any.
layers() {
	edges "$1" >"$T/edges"
	awk '
	{ e[$1, $2] = 1; n[$1] = 1; n[$2] = 1 }
	$1 == "core" { print "core includes " $2; bad = 1 }
	$1 == "report" && ($2 == "batch" || $2 == "export" || $2 == "tui") {
		print "report includes " $2; bad = 1 }
	END {
		# reachability (Warshall); a folder that reaches itself is in a cycle
		for (k in n) for (i in n) if ((i, k) in e) for (j in n) if ((k, j) in e)
			e[i, j] = 1
		for (i in n) if ((i, i) in e) { print "include cycle through " i; bad = 1 }
		exit bad
	}' "$T/edges"
}

check "the folders of src/ follow the dependency rule" layers "$top_srcdir/src"
check "src/ has the folders it is checked for" \
	grep -q "^export report$" "$T/edges"

# planted faults: each must be found
plant() {
	rm -rf "$T/p"
	mkdir -p "$T/p/core" "$T/p/report" "$T/p/batch" "$T/p/export"
	echo '#include "core/a.h"' >"$T/p/report/r.c"
	echo '#include "report/r.h"' >"$T/p/export/e.c"
	echo '#include "export/e.h"' >"$T/p/batch/b.c"
}
plant
check "a clean planted tree passes" layers "$T/p"
plant; echo '#include "batch/b.h"' >>"$T/p/export/e.h"
if layers "$T/p" >"$T/o"; then fail "a two-folder cycle is found"; else
	check "... and named" grep -q "cycle through" "$T/o"; fi
plant; echo '#include "batch/b.h"' >>"$T/p/report/r.h"
if layers "$T/p" >"$T/o"; then fail "report including batch is found"; else
	check "... and named" grep -q "report includes batch" "$T/o"; fi
plant; echo '  #  include "tui/x.h"' >>"$T/p/core/a.c"
if layers "$T/p" >"$T/o"; then fail "core including tui is found"; else
	check "... and named" grep -q "core includes tui" "$T/o"; fi
plant; mkdir "$T/p/x"; echo '#include "export/e.h"' >"$T/p/x/x.c"
echo '#include "x/x.h"' >>"$T/p/report/r.c"
if layers "$T/p" >"$T/o"; then fail "a three-folder cycle is found"; else
	check "... and named" grep -q "cycle through" "$T/o"; fi
# The fuzzers build the core from its sources (Makefile.am's FUZZ_CORE, no
# libzmp.a under clang): that list must hold every .c the library has, or
# make fuzz stops linking when a module is added.
AM=${top_srcdir:-$(dirname "$0")/..}/Makefile.am
srcs_of() {   # srcs_of VAR: the src/core/*.c named in VAR's block
	awk -v v="$1" '
	$1 == v && $2 == "=" { on = 1 }
	on { for (i = 1; i <= NF; i++) if ($i ~ /src\/core\/[a-z_]+\.c$/) { sub(/.*src\/core\//, "", $i); print $i } }
	on && !/\\$/ { on = 0 }' "$AM" | sort -u
}
srcs_of src_core_libzmp_a_SOURCES >"$T/lib.c"
srcs_of FUZZ_CORE >"$T/fuzz.c"
check "FUZZ_CORE lists every source of libzmp.a ($(wc -l <"$T/lib.c") files)" \
	cmp -s "$T/lib.c" "$T/fuzz.c"
[ -s "$T/lib.c" ] || fail "Makefile.am's core sources are read"
finish
