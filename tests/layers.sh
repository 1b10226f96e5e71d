#!/bin/sh
# layers.sh - the dependency rule of doc/architecture.md §1, read from the
# #include lines: no folder under src/ includes a folder that includes it
# back (directly or round a longer loop); src/core includes nothing outside
# core; src/report nothing from batch, export or tui.  The checker is run
# on src/ (must pass) and on small trees with a planted fault (must fail),
# so it is seen to be able to fail.
. "${top_srcdir:-$(dirname "$0")/..}/tests/lib.sh"

# edges SRC: "FROM TO" for every #include "TO/..." in SRC/FROM/ (any depth;
# src/main.c is the folder "main"), FROM != TO, one line each.
edges() {
	find "$1" -type f -name '*.[ch]' | while read -r f; do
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
# The core's sub-folders (doc/architecture.md §2.1) in their dependency
# order, lowest first: a file in one includes only its own folder and those
# before it, so no sub-folder includes one that includes it back.  Every
# core file sits in a sub-folder and names core headers as core/SUB/FILE.
CORE_ORDER="base model response config measured analysis study"

# subedges CORE: "FROM TO" for every #include "core/TO/..." in CORE/FROM/*;
# "FLAT FILE" for a file directly in CORE and "SPELT FILE" for an include
# of core/FILE without a sub-folder.
subedges() {
	find "$1" -type f -name '*.[ch]' | while read -r f; do
		d=${f#"$1"/}
		case $d in */*) from=${d%%/*} ;; *) echo "FLAT $d"; continue ;; esac
		sed -n 's/^[ 	]*#[ 	]*include[ 	]*"core\/\([^"]*\)".*/\1/p' "$f" |
			while read -r to; do
				case $to in
				*/*) [ "${to%%/*}" = "$from" ] || echo "$from ${to%%/*}" ;;
				*) echo "SPELT $d:core/$to" ;;
				esac
			done
	done | sort -u
}

# sublayers CORE: print each breach of the order; exit status 1 if any.
sublayers() {
	subedges "$1" >"$T/subedges"
	awk -v order="$CORE_ORDER" '
	BEGIN { n = split(order, o, " "); for (i = 1; i <= n; i++) rank[o[i]] = i }
	$1 == "FLAT" { print "core/" $2 " is in no sub-folder"; bad = 1; next }
	$1 == "SPELT" { print $2 " names no sub-folder"; bad = 1; next }
	{
		e[$1, $2] = 1; nd[$1] = 1; nd[$2] = 1
		if (!($1 in rank)) { print "core/" $1 " is not in the order"; bad = 1 }
		else if (!($2 in rank)) { print "core/" $2 " is not in the order"; bad = 1 }
		else if (rank[$2] > rank[$1]) {
			print "core/" $1 " includes core/" $2 ", which comes after it"; bad = 1 }
	}
	END {
		for (k in nd) for (i in nd) if ((i, k) in e) for (j in nd) if ((k, j) in e)
			e[i, j] = 1
		for (i in nd) if ((i, i) in e) { print "include cycle through core/" i; bad = 1 }
		exit bad
	}' "$T/subedges"
}

check "the core's sub-folders follow their order" sublayers "$top_srcdir/src/core"
check "src/core has the sub-folders it is checked for" \
	grep -q "^analysis response$" "$T/subedges"

# planted faults in a small core: each must be found
subplant() {
	rm -rf "$T/c"
	mkdir -p "$T/c/base" "$T/c/model" "$T/c/analysis"
	echo '#include "core/base/b.h"' >"$T/c/model/m.c"
	echo '#include "core/model/m.h"' >"$T/c/analysis/a.c"
	echo '#include "core/analysis/a.h"' >>"$T/c/analysis/a.c"
	echo '#include "report/r.h"' >"$T/c/base/b.c"
}
subplant
check "a clean planted core passes" sublayers "$T/c"
subplant; echo '#include "core/analysis/a.h"' >>"$T/c/model/m.h"
if sublayers "$T/c" >"$T/o"; then fail "a two-folder circle in the core is found"; else
	check "... and named" grep -q "cycle through core/model" "$T/o"; fi
subplant; echo ' # include "core/model/m.h"' >>"$T/c/base/b.h"
if sublayers "$T/c" >"$T/o"; then fail "base including model is found"; else
	check "... and named" grep -q "core/base includes core/model, which comes after" "$T/o"; fi
subplant; mkdir "$T/c/extra"; echo '#include "core/base/b.h"' >"$T/c/extra/x.c"
if sublayers "$T/c" >"$T/o"; then fail "a sub-folder outside the order is found"; else
	check "... and named" grep -q "core/extra is not in the order" "$T/o"; fi
subplant; echo '#include "core/b.h"' >>"$T/c/model/m.c"
if sublayers "$T/c" >"$T/o"; then fail "an include without its sub-folder is found"; else
	check "... and named" grep -q "model/m.c:core/b.h names no sub-folder" "$T/o"; fi
subplant; echo '/* flat */' >"$T/c/loose.c"
if sublayers "$T/c" >"$T/o"; then fail "a file directly in the core is found"; else
	check "... and named" grep -q "core/loose.c is in no sub-folder" "$T/o"; fi

# The fuzzers build the core from its sources (Makefile.am's FUZZ_CORE, no
# libzmp.a under clang): that list must hold every .c the library has, or
# make fuzz stops linking when a module is added.
AM=${top_srcdir:-$(dirname "$0")/..}/Makefile.am
srcs_of() {   # srcs_of VAR: the src/core/SUB/*.c named in VAR's block
	awk -v v="$1" '
	$1 == v && $2 == "=" { on = 1 }
	on { for (i = 1; i <= NF; i++) if ($i ~ /src\/core\/[a-z_]+\/[a-z_]+\.c$/) { sub(/.*src\/core\//, "", $i); print $i } }
	on && !/\\$/ { on = 0 }' "$AM" | sort -u
}
srcs_of src_core_libzmp_a_SOURCES >"$T/lib.c"
srcs_of FUZZ_CORE >"$T/fuzz.c"
check "FUZZ_CORE lists every source of libzmp.a ($(wc -l <"$T/lib.c") files)" \
	cmp -s "$T/lib.c" "$T/fuzz.c"
[ -s "$T/lib.c" ] || fail "Makefile.am's core sources are read"
finish
