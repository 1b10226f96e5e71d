/* draw_status.c - the bottom rows: the sweep status line, the message or
 * command line (readline's buffer, painted here), a y/n question, and the
 * help overlay.
 */
#include "tui/tui_int.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

#include "tui/draw_int.h"
#include "tui/plot.h"

/* A message too long for the bottom line (the engine's explanations often
 * are, at 80 columns) takes the status row too: the byte offset where its
 * second line starts - at a space in the second half of the first W bytes,
 * never inside a UTF-8 character - or 0 when it fits on one line. */
size_t
draw_split(const char *msg, int w)
{
	size_t n = strlen(msg), cut;

	if (w < 20 || n <= (size_t)w - 1)
		return 0;
	cut = (size_t)w - 1;
	while (cut > (size_t)w / 2 && msg[cut] != ' ')
		cut--;
	if (msg[cut] != ' ') {
		cut = (size_t)w - 1;
		while (cut > 0 && (msg[cut] & 0xC0) == 0x80)
			cut--;
	}
	return cut;
}

/* Where the first line of TEXT ends in W columns: after the last space that
 * lets it fit, else at W characters (never inside a UTF-8 character); *NEXT
 * where the next line starts (its leading spaces skipped). */
static size_t
wrap_cut(const char *text, int w, size_t *next)
{
	size_t n = strlen(text), cut = 0, sp = 0;
	int cols = 0;

	while (cut < n) {
		size_t k = cut + 1;
		while (k < n && (text[k] & 0xC0) == 0x80)
			k++;
		if (cols + 1 > w)
			break;
		cols++;
		if (text[cut] == ' ')
			sp = cut;
		cut = k;
	}
	if (cut < n && sp > 0 && text[cut] != ' ')
		cut = sp;
	*next = cut;
	while (text[*next] == ' ')
		(*next)++;
	return cut;
}

int
draw_wrap_rows(const char *text, int w)
{
	int rows = 0;
	size_t next;

	if (w < 1)
		return 0;
	while (*text) {
		wrap_cut(text, w, &next);
		text += next > 0 ? next : 1;
		rows++;
	}
	return rows;
}

int
draw_wrap(const tui *t, int y, int x, int w, int rows, const char *text, attr_t attr)
{
	char line[1024];
	int r = 0;
	size_t next;

	while (*text && r < rows && w > 0) {
		size_t cut = wrap_cut(text, w, &next);
		if (cut >= sizeof line)
			cut = sizeof line - 1;
		memcpy(line, text, cut);
		line[cut] = '\0';
		put_str(t, y + r, x, w, line, attr);
		text += next > 0 ? next : 1;
		r++;
	}
	return r;
}

int
draw_msg_two_lines(const tui *t, int w)
{
	return t->mode != MODE_COMMAND && t->mode != MODE_CONFIRM && t->mode != MODE_FIND &&
	       t->msg[0] && draw_split(t->msg, w) > 0;
}

/* A question too long for the bottom line (a long file name, the recovery
 * question at 80 columns) takes the status row too, like a message: its
 * start must be read as well as the "(y/n)" at its end. */
static int
question_two_lines(const tui *t, int w)
{
	return t->mode == MODE_CONFIRM && draw_split(t->prompt.question, w) > 0;
}

/* ---- status and command line ------------------------------------------ */

static void
curve_state(const ses_curve *c, char *buf, size_t len)
{
	if (c->cfg == NULL)
		snprintf(buf, len, "-");
	else if (!c->have_res)
		snprintf(buf, len, "error");
	else if (c->error[0] && c->res.nfailed)
		snprintf(buf, len, "%d failed", c->res.nfailed);
	else if (c->res.nsimulated == c->res.npoints)
		snprintf(buf, len, "simulated");
	else if (c->cancelled)
		snprintf(buf, len, "analytic (cancelled %d/%d)", c->res.nsimulated, c->res.npoints);
	else
		snprintf(buf, len, "analytic %d/%d", c->res.nsimulated, c->res.npoints);
}

/* The status row by priority, never overdrawn: the sweep's progress
 * first, then what is unsaved or being exported (right-aligned), then each
 * curve's state in as many words as the rest of the row holds. */
void
draw_status(const tui *t, int y, int w)
{
	const session *s = &t->ses;
	char sweep[64], sb[64], sv[64], right[256] = "", st[200] = "", st2[200] = "";
	int done, total;
	session_progress(s, &done, &total);
	char bar[32];
	int bw = 16, k = total ? done * bw / total : 0;
	for (int i = 0; i < bw; i++)
		bar[i] = i < k ? '#' : '.';
	bar[bw] = '\0';
	snprintf(sweep, sizeof sweep, " sweep [%s] %d/%d", bar, done, total);
	curve_state(&s->c[SES_BASE], sb, sizeof sb);
	curve_state(&s->c[SES_VAR], sv, sizeof sv);
	if (s->c[SES_VAR].cfg) {
		snprintf(st, sizeof st, "  baseline %s, variant %s", sb, sv);
		snprintf(st2, sizeof st2, "  %s / %s", sb, sv);
	} else {
		snprintf(st, sizeof st, "  baseline %s", sb);
		snprintf(st2, sizeof st2, "  %s", sb);
	}
	long sdone, stotal;
	if (studyjob_progress(t, &sdone, &stotal))
		snprintf(right, sizeof right, "study %ld/%ld... ", sdone, stotal);
	else if (jobs_exporting(t) && jobs_queued(t))
		snprintf(right, sizeof right, "exporting (%d waiting)... ", jobs_queued(t));
	else if (jobs_exporting(t))
		snprintf(right, sizeof right, "exporting... ");
	else if (session_dirty(s))
		snprintf(right, sizeof right, "edited: %s (unsaved) ", s->last_edit[0] ?
		         s->last_edit : "undone");
	if (question_two_lines(t, w)) {
		char head[sizeof t->prompt.question];
		size_t cut = draw_split(t->prompt.question, w);
		memcpy(head, t->prompt.question, cut);
		head[cut] = '\0';
		fill(y, 0, w, A_NORMAL);
		put_str(t, y, 0, w, head, A_BOLD);
		return;
	}
	if (draw_msg_two_lines(t, w)) {
		char head[sizeof t->msg];
		size_t cut = draw_split(t->msg, w);
		memcpy(head, t->msg, cut);
		head[cut] = '\0';
		fill(y, 0, w, A_NORMAL);
		put_str(t, y, 0, w, head,
		        t->msg_err ? A_BOLD | pair_attr(t, PAIR_ERR) : A_NORMAL);
		return;
	}
	fill(y, 0, w, A_REVERSE);
	if ((t->mode == MODE_COMMAND || t->mode == MODE_FIND) && t->msg[0]) {
		/* completions and hints while the command line is in use */
		put_str(t, y, 0, w, t->msg, A_REVERSE | (t->msg_err ? A_BOLD : 0));
		return;
	}
	int used = put_str(t, y, 0, w, sweep, A_REVERSE);
	int rl = (int)strlen(right);
	if (rl && used + 1 + rl > w) {
		snprintf(right, sizeof right, session_dirty(s) ? "(unsaved) " :
		         studyjob_running(t) ? "(study) " : "(exporting) ");
		rl = (int)strlen(right);
	}
	if (rl && used + 1 + rl > w)
		rl = 0;
	int room = w - used - (rl ? rl + 1 : 0);
	if ((int)strlen(st) <= room)
		put_str(t, y, used, room, st, A_REVERSE);
	else if ((int)strlen(st2) <= room)
		put_str(t, y, used, room, st2, A_REVERSE);
	if (rl)
		put_str(t, y, w - rl, rl, right, A_REVERSE | A_BOLD);
}

/* Draw PROMPT + the readline buffer in W columns at (y, x), scrolled so the
 * cursor stays visible; returns the cursor's column. */
int
draw_field(const tui *t, int y, int x, int w, const char *prompt, attr_t attr)
{
	const char *buf = cmdline_buffer();
	int pl = put_str(t, y, x, w, prompt, attr);
	int room = w - pl - 1, pc = cmdline_point();
	if (room < 1)
		return x + pl;
	fill(y, x + pl, w - pl, attr);
	/* skip whole characters until the cursor fits */
	int skip = pc > room ? pc - room : 0, col = 0;
	const char *p = buf;
	mbstate_t st;
	memset(&st, 0, sizeof st);
	while (*p && col < skip) {
		wchar_t wc;
		size_t k = mbrtowc(&wc, p, strlen(p), &st);
		if (k == (size_t)-1 || k == (size_t)-2 || k == 0) {
			memset(&st, 0, sizeof st);
			k = 1;
			wc = '?';
		}
		int cw = wcwidth(wc);
		col += cw > 0 ? cw : 1;
		p += k;
	}
	put_str(t, y, x + pl, room + 1, p, attr);
	return x + pl + (pc - col);
}

void
draw_cmdline(const tui *t, int y, int w, draw_cursor *cur)
{
	fill(y, 0, w, A_NORMAL);
	switch (t->mode) {
	case MODE_COMMAND:
	case MODE_FIND:
		cur->y = y;
		cur->x = draw_field(t, y, 0, w, cmdline_prompt(), A_NORMAL);
		break;
	case MODE_CONFIRM: {
		/* the rest of a question too long for one line (its start is on
		 * the status row), cut at the front if even two are not enough:
		 * the "(y/n)" at the end is what must stay */
		const char *q = t->prompt.question + draw_split(t->prompt.question, w);
		size_t n;
		char buf[sizeof t->prompt.question + 8];
		while (*q == ' ')
			q++;
		n = strlen(q);
		if (w > 8 && n > (size_t)w - 1) {
			const char *tail = q + n - ((size_t)w - 4);
			while ((*tail & 0xC0) == 0x80)   /* not inside a UTF-8 character */
				tail++;
			snprintf(buf, sizeof buf, "...%s", tail);
			q = buf;
		}
		put_str(t, y, 0, w, q, A_BOLD);
		cur->y = y;
		cur->x = (int)strlen(q) < w ? (int)strlen(q) : w - 1;
		break;
	}
	default:
		if (t->msg[0]) {
			/* the rest of a two-line message (see draw_split), cut with
			 * "..." if even two lines are not enough */
			const char *rest = t->msg + draw_split(t->msg, w);
			char buf[sizeof t->msg + 4];
			while (*rest == ' ')
				rest++;
			if (strlen(rest) > (size_t)w - 1 && w > 8) {
				size_t k = (size_t)w - 4;
				while (k > 0 && (rest[k] & 0xC0) == 0x80)
					k--;
				snprintf(buf, sizeof buf, "%.*s...", (int)k, rest);
				rest = buf;
			}
			put_str(t, y, 0, w, rest,
			        t->msg_err ? A_BOLD | pair_attr(t, PAIR_ERR) : A_NORMAL);
		}
		else
			/* 78 columns: whole at 80 */
			put_str(t, y, 0, w, "? help  : command  / find  Enter edit  +/- nudge  "
			        "v base/variant  u undo  q quit", A_DIM);
		break;
	}
}

/* The help box: its size at ROWS x COLS, and the width its lines wrap to. */
static void
help_box(int rows, int cols, int n, int *x0, int *y0, int *w, int *h)
{
	*w = cols - 4 < 82 ? cols - 4 : 82;
	*h = rows - 2 < n + 3 ? rows - 2 : n + 3;
	*x0 = (cols - *w) / 2;
	*y0 = (rows - *h) / 2;
}

int
draw_help_top(const tui *t, int rows, int cols)
{
	int n, x0, y0, w, h;
	int cw = (cols - 4 < 82 ? cols - 4 : 82) - 4;
	char **lines = help_build(cw, t->ascii, &n);
	help_free(lines, n);
	help_box(rows, cols, n, &x0, &y0, &w, &h);
	int top = t->help_top, body = h - 3;
	if (top > n - body)
		top = n - body;
	return top < 0 ? 0 : top;
}

void
draw_help(const tui *t, int rows, int cols)
{
	int n, x0, y0, w, h;
	int cw = (cols - 4 < 82 ? cols - 4 : 82) - 4;
	char **lines = help_build(cw, t->ascii, &n);
	help_box(rows, cols, n, &x0, &y0, &w, &h);
	int body = h - 3, top = t->help_top;
	for (int y = y0; y < y0 + h; y++)
		fill(y, x0, w, A_NORMAL);
	for (int x = x0; x < x0 + w; x++) {
		put_cp(t, y0, x, box_glyph(t, 0x2500, '-'), A_NORMAL, 0);
		put_cp(t, y0 + h - 1, x, box_glyph(t, 0x2500, '-'), A_NORMAL, 0);
	}
	for (int y = y0; y < y0 + h; y++) {
		put_cp(t, y, x0, box_glyph(t, 0x2502, '|'), A_NORMAL, 0);
		put_cp(t, y, x0 + w - 1, box_glyph(t, 0x2502, '|'), A_NORMAL, 0);
	}
	put_cp(t, y0, x0, box_glyph(t, 0x250c, '+'), A_NORMAL, 0);
	put_cp(t, y0, x0 + w - 1, box_glyph(t, 0x2510, '+'), A_NORMAL, 0);
	put_cp(t, y0 + h - 1, x0, box_glyph(t, 0x2514, '+'), A_NORMAL, 0);
	put_cp(t, y0 + h - 1, x0 + w - 1, box_glyph(t, 0x2518, '+'), A_NORMAL, 0);
	for (int i = 0; i < body && top + i < n; i++)
		put_str(t, y0 + 1 + i, x0 + 2, w - 4, lines[top + i],
		        top + i == 0 ? A_BOLD : A_NORMAL);
	char more[80];
	snprintf(more, sizeof more, n > body ? "j/k scroll (%d-%d of %d), any other key closes"
	         : "any key closes", top + 1, top + body < n ? top + body : n, n);
	put_str(t, y0 + h - 2, x0 + 2, w - 4, more, A_DIM);
	help_free(lines, n);
}
