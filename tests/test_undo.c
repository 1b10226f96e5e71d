/* test_undo.c - the designer's undo history keeps edits, not copies of
 * the configs (doc/designer.md §4): 200 edits hold a bounded heap, and
 * every state undone or redone to is the state that was there, key for key
 * (set, payload add and remove, swap, a load; across checkpoints; past the
 * history's 200-step limit).  The states compared against are the
 * session's own values read right after each edit was made, not after a
 * replay; the heap is glibc's count of bytes in use (mallinfo2), so the
 * bound is on what is really held whatever a config's size. */
#include "tui/session.h"
#include "check.h"

#include <malloc.h>
#include <stdlib.h>
#include <string.h>

#ifndef ZMP_SRCDIR
#define ZMP_SRCDIR "."
#endif
#define EXAMPLES ZMP_SRCDIR "/share/zmptui/examples/"
#define BASE EXAMPLES "gmc2500-unladen.cfg"
#define VAR EXAMPLES "gmc2500-loaded.cfg"

/* Every key's value as it would be written, both configs, and whether each
 * has unsaved edits: a state, as text (malloc'ed). */
static char *
state_text(const session *s)
{
	size_t cap = 1 << 16, n = 0;
	char *out = malloc(cap);
	if (out == NULL)
		exit(99);
	out[0] = '\0';
	for (int w = 0; w < 2; w++) {
		const zmp_config *c = s->c[w].cfg;
		char line[1024], val[512];
		if (c == NULL) {
			snprintf(line, sizeof line, "[%d none]\n", w);
		} else {
			snprintf(line, sizeof line, "[%d %s dirty=%d]\n", w, config_path(c),
			         config_dirty(c));
		}
		for (int k = 0; c == NULL || k <= config_nkeys(c); k++) {
			if (n + sizeof line + 2 > cap && (out = realloc(out, cap *= 2)) == NULL)
				exit(99);
			n += (size_t)snprintf(out + n, cap - n, "%s", line);
			if (c == NULL || k == config_nkeys(c))
				break;
			zmp_keyinfo ki;
			if (config_key_at(c, k, &ki) < 0 || config_get_text(c, ki.key, val, sizeof val) < 0)
				snprintf(val, sizeof val, "?");
			snprintf(line, sizeof line, "%s=%s set=%d\n", ki.key, val, ki.is_set);
		}
	}
	return out;
}

static size_t
heap_used(void)
{
	struct mallinfo2 mi = mallinfo2();
	return mi.uordblks + mi.hblkhd;
}

static void
open_examples(session *s)
{
	zmp_err e;
	if (session_init(s, 1, &e) < 0 || session_open(s, BASE, VAR, &e) < 0) {
		fprintf(stderr, "test_undo: %s\n", e.msg);
		exit(99);
	}
}

/* 200 edits (the history's limit), alternating vehicles: a bounded heap,
 * bounded edit bytes and few checkpoints; all undone, back to the file. */
static void
test_200_edits(void)
{
	session s;
	zmp_err e;
	open_examples(&s);
	char *start = state_text(&s);
	size_t before = heap_used();
	for (int i = 0; i < SES_UNDO_MAX; i++) {
		char v[64];
		if (i % 2 == 0) {
			snprintf(v, sizeof v, "%d kg", 2600 + i);
			CHECK(session_set(&s, SES_BASE, "mass", v, &e) == 0);
		} else {
			snprintf(v, sizeof v, "%.3f m", 0.70 + 0.0001 * i);
			CHECK(session_set(&s, SES_VAR, "cg_height", v, &e) == 0);
		}
	}
	size_t grown = heap_used() - before;
	int ncp = -1;
	size_t ebytes = session_undo_bytes(&s, &ncp);
	printf("200 edits: heap +%zu bytes, edits %zu bytes, %d checkpoints\n", grown, ebytes, ncp);
	/* whole copies of both configs at every step were 175 MB here */
	CHECK(grown < 30u * 1024 * 1024);
	CHECK(ebytes < 100u * 1024);
	CHECK(ncp >= 1 && ncp <= SES_UNDO_MAX / SES_CHECKPOINT_EVERY + 2);
	CHECK(s.nundo == SES_UNDO_MAX && s.nredo == 0);
	char v[512];
	CHECK(config_get_text(s.c[SES_BASE].cfg, "mass", v, sizeof v) == 0);
	CHECK(strcmp(v, "2798 kg") == 0);
	/* one undo: the last variant edit gone, the baseline's stays */
	char what[128];
	CHECK(session_undo(&s, what, sizeof what) == 0);
	CHECK(strcmp(what, "cg_height") == 0);
	CHECK(config_get_text(s.c[SES_VAR].cfg, "cg_height", v, sizeof v) == 0);
	CHECK(strcmp(v, "0.720 m") == 0 || strcmp(v, "0.72 m") == 0);
	while (session_undo(&s, NULL, 0) == 0)
		;
	CHECK(s.nundo == 0 && s.nredo == SES_UNDO_MAX);
	char *end = state_text(&s);
	CHECK(strcmp(start, end) == 0);
	CHECK(!session_dirty(&s));
	free(end);
	/* and all redone */
	while (session_redo(&s, NULL, 0) == 0)
		;
	CHECK(config_get_text(s.c[SES_BASE].cfg, "mass", v, sizeof v) == 0);
	CHECK(strcmp(v, "2798 kg") == 0);
	CHECK(session_dirty(&s));
	free(start);
	session_fini(&s);
}

/* Each kind of edit, across checkpoints (every SES_CHECKPOINT_EVERY-th
 * state and a load), undone and redone state by state. */
static void
test_each_kind(void)
{
	enum { N = 40 };
	session s;
	zmp_err e;
	char *st[N + 1];
	int n = 0;
	open_examples(&s);
	st[n++] = state_text(&s);
	for (int i = 0; n <= N; i++) {
		int rc;
		char v[64];
		switch (i % 8) {
		case 0:
			rc = session_payload_add(&s, SES_BASE, "toolbox", "mass=120kg x=-1.0m height=1.1m",
			                         &e);
			break;
		case 1:
			snprintf(v, sizeof v, "%d kg", 100 + i);
			rc = session_set(&s, SES_BASE, "payload.toolbox.mass", v, &e);
			break;
		case 2:
			rc = session_swap(&s, &e);
			break;
		case 3:
			snprintf(v, sizeof v, "%d", 50000 + 100 * i);   /* in the line's unit */
			rc = session_set(&s, SES_VAR, "roll_stiffness", v, &e);
			break;
		case 4:
			rc = session_swap(&s, &e);
			break;
		case 5:
			rc = session_payload_rm(&s, SES_BASE, "toolbox", &e);
			break;
		case 6:
			rc = i == 6 ? session_load(&s, SES_VAR, VAR, &e)
			            : session_set(&s, SES_VAR, "name", "edited", &e);
			break;
		default:
			snprintf(v, sizeof v, "%.2f m", 0.70 + 0.01 * (i % 5));
			rc = session_set(&s, SES_BASE, "cg_height", v, &e);
			break;
		}
		if (rc != 0)
			fprintf(stderr, "edit %d: %s\n", i, e.msg);
		CHECK(rc == 0);
		if (rc == 0)
			st[n++] = state_text(&s);
	}
	/* a refused edit leaves the history as it was */
	CHECK(session_set(&s, SES_BASE, "mass", "-5 kg", &e) < 0);
	CHECK(s.nundo == N && s.nredo == 0);
	for (int k = N - 1; k >= 0; k--) {
		CHECK(session_undo(&s, NULL, 0) == 0);
		char *now = state_text(&s);
		if (strcmp(now, st[k]) != 0)
			fprintf(stderr, "undo to state %d differs\n", k);
		CHECK(strcmp(now, st[k]) == 0);
		free(now);
	}
	CHECK(session_undo(&s, NULL, 0) < 0);
	for (int k = 1; k <= N; k++) {
		CHECK(session_redo(&s, NULL, 0) == 0);
		char *now = state_text(&s);
		if (strcmp(now, st[k]) != 0)
			fprintf(stderr, "redo to state %d differs\n", k);
		CHECK(strcmp(now, st[k]) == 0);
		free(now);
	}
	CHECK(session_redo(&s, NULL, 0) < 0);
	/* a new edit after undos drops the redo steps */
	CHECK(session_undo(&s, NULL, 0) == 0 && session_undo(&s, NULL, 0) == 0);
	CHECK(session_set(&s, SES_BASE, "mass", "2700 kg", &e) == 0);
	CHECK(s.nundo == N - 1 && s.nredo == 0);
	CHECK(session_undo(&s, NULL, 0) == 0);
	char *now = state_text(&s);
	CHECK(strcmp(now, st[N - 2]) == 0);
	free(now);
	for (int k = 0; k <= N; k++)
		free(st[k]);
	session_fini(&s);
}

/* Past the limit the oldest edits are forgotten: 210 edits undo back to
 * the state after the 10th, no further. */
static void
test_limit(void)
{
	session s;
	zmp_err e;
	char *after10 = NULL;
	open_examples(&s);
	for (int i = 1; i <= SES_UNDO_MAX + 10; i++) {
		char v[64];
		snprintf(v, sizeof v, "%d kg", 2500 + i);
		CHECK(session_set(&s, SES_BASE, "mass", v, &e) == 0);
		if (i == 10)
			after10 = state_text(&s);
	}
	int n = 0;
	while (session_undo(&s, NULL, 0) == 0)
		n++;
	CHECK(n == SES_UNDO_MAX);
	char *now = state_text(&s);
	CHECK(after10 && strcmp(now, after10) == 0);
	free(now);
	free(after10);
	session_fini(&s);
}

int
main(void)
{
	unsetenv("ZMPTUI_DEBUG_LOG");
	test_200_edits();
	test_each_kind();
	test_limit();
	return check_done("test_undo");
}
