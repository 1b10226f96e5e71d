/* test_cmdparse.c - the ':' command line cut into words without a
 * terminal: command names, :set and :payload arguments, file arguments,
 * what a word completes to, and display columns of UTF-8 text. */
#include "tui/cmdparse.h"
#include "check.h"

#include <locale.h>
#include <stdio.h>

static void
test_split(void)
{
	char line[128], *name, *args;
	snprintf(line, sizeof line, "  ::set  cg_height  0.8 m  ");
	cmdparse_split(line, &name, &args);
	CHECK(name && strcmp(name, "set") == 0);
	CHECK(cmdparse_lookup(name) == CMD_SET);
	char *key, *val;
	CHECK(cmdparse_set(args, &key, &val) == 0);
	CHECK(strcmp(key, "cg_height") == 0);
	CHECK(strcmp(val, "0.8 m") == 0);   /* inner blank kept, ends trimmed */

	snprintf(line, sizeof line, "   ");
	cmdparse_split(line, &name, &args);
	CHECK(name == NULL);
	snprintf(line, sizeof line, ":q!");
	cmdparse_split(line, &name, &args);
	CHECK(cmdparse_lookup(name) == CMD_Q_FORCE);
	CHECK(cmdparse_lookup("Set") == -1 && cmdparse_lookup("") == -1);
	CHECK(cmdparse_lookup("export!") == CMD_EXPORT_FORCE);

	/* a quoted value loses its quotes: a name with blanks and '#' */
	snprintf(line, sizeof line, "name \"Truck #2\"");
	CHECK(cmdparse_set(line, &key, &val) == 0 && strcmp(val, "Truck #2") == 0);
	snprintf(line, sizeof line, "name 'Truck'");
	CHECK(cmdparse_set(line, &key, &val) == 0 && strcmp(val, "Truck") == 0);
	/* not one pair enclosing it whole: kept as typed */
	snprintf(line, sizeof line, "name \"a\" and \"b\"");
	CHECK(cmdparse_set(line, &key, &val) == 0 && strcmp(val, "\"a\" and \"b\"") == 0);
	snprintf(line, sizeof line, "name \"x'");
	CHECK(cmdparse_set(line, &key, &val) == 0 && strcmp(val, "\"x'") == 0);
	snprintf(line, sizeof line, "\"");
	CHECK(strcmp(cmdparse_unquote(line), "\"") == 0);
	snprintf(line, sizeof line, "\"\"");
	CHECK(strcmp(cmdparse_unquote(line), "") == 0);

	snprintf(line, sizeof line, "mass");
	CHECK(cmdparse_set(line, &key, &val) < 0);   /* no value */
	snprintf(line, sizeof line, "  ");
	CHECK(cmdparse_set(line, &key, &val) < 0);
}

static void
test_names(void)
{
	int n = 0;
	while (cmdparse_name(n))
		n++;
	CHECK(n == CMD_COUNT && n == 26);   /* 20, :fmvss126, the three design commands, :view, :tyre */
	CHECK(cmdparse_lookup("view") == CMD_VIEW);
	CHECK(cmdparse_complete(":view ", 6) == COMP_VIEW);
	CHECK(cmdparse_complete(":view family ", 13) == COMP_NONE);
	CHECK(cmdparse_lookup("measured") == CMD_MEASURED);
	CHECK(cmdparse_lookup("manoeuvre") == CMD_MANOEUVRE);
	CHECK(cmdparse_lookup("fmvss126") == CMD_FMVSS126);
	CHECK(cmdparse_lookup("optimise") == CMD_OPTIMISE);
	CHECK(cmdparse_lookup("study") == CMD_STUDY);
	CHECK(strcmp(cmdparse_name(0), "set") == 0);
	CHECK(strcmp(cmdparse_name(CMD_WQ), "wq") == 0);
	CHECK(cmdparse_name(-1) == NULL);
	for (int i = 0; i < n; i++)
		CHECK(cmdparse_lookup(cmdparse_name(i)) == i);
}

static void
test_payload(void)
{
	char a[128], *name, *assign;
	snprintf(a, sizeof a, " add  box  mass=10kg x=-1 m height=1.2m ");
	CHECK(cmdparse_payload(a, &name, &assign) == PAYLOAD_ADD);
	CHECK(strcmp(name, "box") == 0);
	CHECK(strcmp(assign, "mass=10kg x=-1 m height=1.2m") == 0);
	snprintf(a, sizeof a, "remove rack");
	CHECK(cmdparse_payload(a, &name, &assign) == PAYLOAD_RM);
	CHECK(strcmp(name, "rack") == 0);
	snprintf(a, sizeof a, "rm");
	CHECK(cmdparse_payload(a, &name, &assign) == PAYLOAD_BAD);
	snprintf(a, sizeof a, "drop rack");
	CHECK(cmdparse_payload(a, &name, &assign) == PAYLOAD_BAD);
}

static void
test_arg(void)
{
	char a[128];
	snprintf(a, sizeof a, "   my file.cfg \t");
	CHECK(strcmp(cmdparse_arg(a), "my file.cfg") == 0);
	snprintf(a, sizeof a, "  ");
	CHECK(strcmp(cmdparse_arg(a), "") == 0);
}

#define COMPLETES(line, kind) CHECK(cmdparse_complete(line, strlen(line)) == (kind))

static void
test_complete(void)
{
	COMPLETES("", COMP_COMMAND);
	COMPLETES("  ", COMP_COMMAND);
	COMPLETES("set ", COMP_KEY);
	COMPLETES(":set ", COMP_KEY);
	COMPLETES("set mass ", COMP_VALUE);
	COMPLETES("set mass 2 ", COMP_NONE);
	COMPLETES("manoeuvre ", COMP_MANOEUVRE);
	COMPLETES("manoeuvre fishhook ", COMP_NONE);
	COMPLETES("sensitivity ", COMP_SENS_OPTION);
	COMPLETES("optimise ", COMP_OBJECTIVE);
	COMPLETES("optimise min:peak_gain_db ", COMP_OPT_OPTION);
	COMPLETES("optimise min:peak_gain_db --free ", COMP_FREE_KEY);
	COMPLETES("optimise min:peak_gain_db --free mass=", COMP_NONE);
	COMPLETES("optimise min:peak_gain_db --free mass=1..2 --band 1..2 --write-variant ",
	          COMP_FILE);
	COMPLETES("optimise min:peak_gain_db --constraint ", COMP_NONE);
	COMPLETES("fit ", COMP_FIT_KEY);
	COMPLETES("fit mass ", COMP_FIT_OPTION);
	COMPLETES("fit mass --measured ", COMP_FILE);
	COMPLETES("fit mass --measured a.csv --max-iterations ", COMP_NONE);
	COMPLETES("load ", COMP_FILE);
	COMPLETES("variant ", COMP_FILE);
	COMPLETES("w ", COMP_FILE);
	COMPLETES("study ", COMP_FILE);
	COMPLETES("measured ", COMP_MEASURED);
	COMPLETES("export ", COMP_DIR);
	COMPLETES("export! ", COMP_DIR);
	COMPLETES("payload ", COMP_PAYLOAD_VERB);
	COMPLETES("payload rm ", COMP_PAYLOAD_NAME);
	COMPLETES("payload add box ", COMP_PAYLOAD_ASSIGN);
	COMPLETES("payload add box mass=1kg ", COMP_PAYLOAD_ASSIGN);
	COMPLETES("payload add ", COMP_NONE);
	COMPLETES("swap ", COMP_NONE);
	COMPLETES("bogus ", COMP_NONE);
	/* only the first START bytes count: the word under the cursor is not */
	CHECK(cmdparse_complete("set mass", 4) == COMP_KEY);
	CHECK(cmdparse_complete("se", 0) == COMP_COMMAND);
	char word[64];
	cmdparse_word("set model yawr", 10, 1, word, sizeof word);
	CHECK(strcmp(word, "model") == 0);
	cmdparse_word("set model yawr", 10, 2, word, sizeof word);
	CHECK(strcmp(word, "") == 0);
	int n = 0;
	while (cmdparse_payload_key(n))
		n++;
	CHECK(n == 6 && strcmp(cmdparse_payload_key(0), "mass=") == 0);
}

static void
test_columns(void)
{
	CHECK(cmdparse_columns("abc", 2) == 2);
	CHECK(cmdparse_columns("abc", 0) == 0);
	if (setlocale(LC_CTYPE, "C.UTF-8") == NULL)
		return;
	/* "h", "é" (2 bytes), "l": byte 3 is column 2 */
	CHECK(cmdparse_columns("h\xc3\xa9llo", 3) == 2);
	CHECK(cmdparse_columns("h\xc3\xa9llo", 4) == 3);
	/* a stray byte counts one column */
	CHECK(cmdparse_columns("a\xff" "b", 3) == 3);
	/* a wide CJK character takes two */
	CHECK(cmdparse_columns("\xe6\xbc\xa2x", 4) == 3);
}

#define NUDGES(val, integer, dir, want) do { char o_[64] = ""; \
	CHECK(cmdparse_nudge(val, integer, dir, o_, sizeof o_) == 0); \
	if (strcmp(o_, want) != 0) { check_failures++; \
		fprintf(stderr, "%s:%d: nudge %s -> \"%s\", want \"%s\"\n", \
		        __FILE__, __LINE__, val, o_, want); } } while (0)

/* Steps worked out by hand: 1 % of 2553 is 25.5, whose nearest power of
 * ten (10^round(log10 25.5) = 10^1) is 10; 1 % of 0.747 is 0.00747 -> 0.01;
 * 1 % of 60000 is 600 -> 1000 (log10 600 = 2.78 rounds up).  The result is
 * snapped to a multiple of the step: 2553 + 10 = 2563 -> 2560. */
static void
test_nudge(void)
{
	NUDGES("2553 kg", 0, 1, "2560 kg");
	NUDGES("2553 kg", 0, -1, "2540 kg");
	NUDGES("2560 kg", 0, 1, "2570 kg");
	NUDGES("0.747 m", 0, 1, "0.76 m");
	NUDGES("0.747 m", 0, -1, "0.74 m");
	NUDGES("0.9 m", 0, 1, "0.91 m");
	NUDGES("60000 N*m/rad", 0, 1, "61000 N*m/rad");
	NUDGES("0 deg", 0, 1, "1 deg");     /* zero: a step of 1 */
	NUDGES("20", 1, 1, "21");          /* integers by one */
	NUDGES("20", 1, -1, "19");
	NUDGES("-1.524 m", 0, 1, "-1.51 m");
	char o[64];
	CHECK(cmdparse_nudge("log", 0, 1, o, sizeof o) < 0);
	CHECK(cmdparse_nudge("", 0, 1, o, sizeof o) < 0);
}

int
main(void)
{
	test_split();
	test_names();
	test_payload();
	test_arg();
	test_complete();
	test_columns();
	test_nudge();
	return check_done("test_cmdparse");
}
