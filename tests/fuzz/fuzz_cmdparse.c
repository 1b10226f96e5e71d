/* fuzz_cmdparse.c - libFuzzer harness for the designer's command-line
 * parser (src/tui/cmdparse.h): what is typed after ':' cut into a command
 * and its arguments, completion, display columns and the +/- nudge.
 *
 * Input: the bytes of one typed line (up to the first NUL; at most 4 KiB,
 * the command line's own limit).  Besides "no crash, no UB, no read past
 * the buffer", the harness abort()s when a promise is broken:
 *  - every word returned lies inside the caller's buffer and is
 *    NUL-terminated there; a command name found is one of the table's;
 *  - completion answers one of its kinds for every cursor position;
 *  - display columns never decrease as the cursor moves right from one
 *    character to the next, and never pass the byte count;
 *  - a nudge of a value either refuses or gives a finite number strictly on
 *    the side asked, never "inf" or "nan" and never the value itself.
 *
 * Built by "make fuzz" (clang -fsanitize=fuzzer,address,undefined) with
 * src/tui/cmdparse.c and the core; the same file is linked into
 * tests/test_fuzz_cmdparse (gcc, make check), which replays
 * tests/fuzz/regress-cmdparse and tests/fuzz/seeds-cmdparse.
 */
#define _POSIX_C_SOURCE 200809L
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/units.h"
#include "tui/cmdparse.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define LINE_MAX_BYTES 4096

static void
die(const char *what, const char *detail)
{
	fprintf(stderr, "fuzz_cmdparse: BROKEN PROMISE: %s%s%s\n", what, detail ? ": " : "",
	        detail ? detail : "");
	abort();
}

/* P is NULL or a NUL-terminated string inside BUF (LEN bytes + NUL). */
static void
inside(const char *p, const char *buf, size_t len, const char *what)
{
	if (p == NULL)
		return;
	if (p < buf || p > buf + len)
		die("a word outside the buffer", what);
	if (memchr(p, '\0', (size_t)(buf + len + 1 - p)) == NULL)
		die("a word not NUL-terminated in the buffer", what);
}

static void
check_nudge(const char *val)
{
	char out[256];
	double v, nv;
	int dir, integer;

	if (units_strtod(val, &v) < 0 || !isfinite(v))
		return;
	for (integer = 0; integer < 2; integer++)
		for (dir = -1; dir <= 1; dir += 2) {
			if (cmdparse_nudge(val, integer, dir, out, sizeof out) != 0)
				continue;
			if (strstr(out, "inf") != NULL || strstr(out, "nan") != NULL)
				die("a nudge to a value that is not finite", out);
			if (units_strtod(out, &nv) < 0 || !isfinite(nv))
				die("a nudge that does not give a number", out);
			/* a nudge moves the value, the way it was asked */
			if (dir > 0 ? !(nv > v) : !(nv < v))
				die("a nudge that does not move the value the way asked", out);
		}
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static int ready;
	char line[LINE_MAX_BYTES + 1], buf[LINE_MAX_BYTES + 1];
	char *name, *args, *key, *value, *pname, *assign;
	size_t len, i;
	int cmd, prev;

	if (!ready) {
		setlocale(LC_CTYPE, "C.UTF-8");   /* columns of UTF-8 text */
		ready = 1;
	}
	len = size < LINE_MAX_BYTES ? size : LINE_MAX_BYTES;
	memcpy(line, data, len);
	line[len] = '\0';
	len = strlen(line);

	/* completion and columns on the line as typed */
	for (i = 0; i <= len; i++) {
		comp_kind k = cmdparse_complete(line, i);
		if (k < COMP_NONE || k >= COMP_KINDS)
			die("a completion kind out of range", NULL);
	}
	for (prev = 0, i = 0; i <= len; i++) {
		int c;
		/* the cursor sits between characters, never inside one */
		if (i < len && ((unsigned char)line[i] & 0xC0) == 0x80)
			continue;
		c = cmdparse_columns(line, (int)i);
		if (c < prev || c > (int)i)
			die("display columns that go back or pass the bytes", NULL);
		prev = c;
	}

	/* the command and each argument parser, each on its own copy */
	memcpy(buf, line, len + 1);
	cmdparse_split(buf, &name, &args);
	inside(name, buf, len, "name");
	inside(args, buf, len, "args");
	if (name == NULL)
		return 0;
	cmd = cmdparse_lookup(name);
	if (cmd >= 0 && (cmd >= CMD_COUNT || strcmp(cmdparse_name(cmd), name) != 0))
		die("a command found that is not the table's", name);
	if (args == NULL)
		return 0;
	{
		char a[LINE_MAX_BYTES + 1];
		size_t al = strlen(args);
		memcpy(a, args, al + 1);
		if (cmdparse_set(a, &key, &value) == 0) {
			inside(key, a, al, "set key");
			inside(value, a, al, "set value");
			check_nudge(value);
		}
		memcpy(a, args, al + 1);
		if (cmdparse_payload(a, &pname, &assign) != PAYLOAD_BAD) {
			inside(pname, a, al, "payload name");
			inside(assign, a, al, "payload assignments");
		}
		memcpy(a, args, al + 1);
		inside(cmdparse_arg(a), a, al, "arg");
		memcpy(a, args, al + 1);
		inside(cmdparse_unquote(a), a, al, "unquote");
	}
	return 0;
}
