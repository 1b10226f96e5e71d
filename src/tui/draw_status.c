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
static size_t
msg_split(const char *msg, int w)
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

int
draw_msg_two_lines(const tui *t, int w)
{
	return t->mode != MODE_COMMAND && t->mode != MODE_CONFIRM && t->msg[0] &&
	       msg_split(t->msg, w) > 0;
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

void
draw_status(tui *t, int y, int w)
{
	const session *s = &t->ses;
	char left[512], sb[64], sv[64], right[256] = "";
	int done, total;
	session_progress(s, &done, &total);
	char bar[32];
	int bw = 16, k = total ? done * bw / total : 0;
	for (int i = 0; i < bw; i++)
		bar[i] = i < k ? '#' : '.';
	bar[bw] = '\0';
	curve_state(&s->c[SES_BASE], sb, sizeof sb);
	curve_state(&s->c[SES_VAR], sv, sizeof sv);
	if (s->c[SES_VAR].cfg)
		snprintf(left, sizeof left, " sweep [%s] %d/%d  baseline %s, variant %s", bar,
		         done, total, sb, sv);
	else
		snprintf(left, sizeof left, " sweep [%s] %d/%d  baseline %s", bar, done, total, sb);
	if (jobs_exporting(t))
		/* the export's own words: it is what the user waits for */
		snprintf(right, sizeof right, "exporting... ");
	else if (session_dirty(s))
		snprintf(right, sizeof right, "edited: %s (unsaved) ", s->last_edit);
	if (draw_msg_two_lines(t, w)) {
		char head[sizeof t->msg];
		size_t cut = msg_split(t->msg, w);
		memcpy(head, t->msg, cut);
		head[cut] = '\0';
		fill(y, 0, w, A_NORMAL);
		put_str(t, y, 0, w, head,
		        t->msg_err ? A_BOLD | pair_attr(t, PAIR_ERR) : A_NORMAL);
		return;
	}
	fill(y, 0, w, A_REVERSE);
	if (t->mode == MODE_COMMAND && t->msg[0]) {
		/* completions and hints while the command line is in use */
		put_str(t, y, 0, w, t->msg, A_REVERSE | (t->msg_err ? A_BOLD : 0));
		return;
	}
	int used = put_str(t, y, 0, w, left, A_REVERSE);
	int rl = (int)strlen(right);
	if (rl && used + 2 + rl <= w)
		put_str(t, y, w - rl, rl, right, A_REVERSE | A_BOLD);
	else if (rl)
		put_str(t, y, w - 10, 10, " unsaved ", A_REVERSE | A_BOLD);
}

/* Draw PROMPT + the readline buffer in W columns at (y, x), scrolled so the
 * cursor stays visible; returns the cursor's column. */
int
draw_field(tui *t, int y, int x, int w, const char *prompt, attr_t attr)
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
draw_cmdline(tui *t, int y, int w)
{
	fill(y, 0, w, A_NORMAL);
	switch (t->mode) {
	case MODE_COMMAND:
		t->cur_y = y;
		t->cur_x = draw_field(t, y, 0, w, cmdline_prompt(), A_NORMAL);
		break;
	case MODE_CONFIRM: {
		/* Too long for the line (a long file name, a narrow terminal): keep
		 * the end, where the "(y/n)" is, rather than the start. */
		const char *q = t->question;
		size_t n = strlen(q);
		char buf[sizeof t->question + 8];
		if (w > 8 && n > (size_t)w - 1) {
			const char *tail = q + n - ((size_t)w - 4);
			while ((*tail & 0xC0) == 0x80)   /* not inside a UTF-8 character */
				tail++;
			snprintf(buf, sizeof buf, "...%s", tail);
			q = buf;
		}
		put_str(t, y, 0, w, q, A_BOLD);
		t->cur_y = y;
		t->cur_x = (int)strlen(q) < w ? (int)strlen(q) : w - 1;
		break;
	}
	default:
		if (t->msg[0]) {
			/* the rest of a two-line message (see msg_split), cut with
			 * "..." if even two lines are not enough */
			const char *rest = t->msg + msg_split(t->msg, w);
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
			put_str(t, y, 0, w, "? help  : command  Enter edit  +/- nudge  "
			        "v baseline/variant  u undo  q quit", A_DIM);
		break;
	}
}

void
draw_help(tui *t, int rows, int cols)
{
	int n;
	const char *const *lines = help_lines(&n);
	int w = cols - 4 < 82 ? cols - 4 : 82, h = rows - 2 < n + 3 ? rows - 2 : n + 3;
	int x0 = (cols - w) / 2, y0 = (rows - h) / 2;
	int body = h - 3;
	if (t->help_top > n - body)
		t->help_top = n - body;
	if (t->help_top < 0)
		t->help_top = 0;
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
	for (int i = 0; i < body && t->help_top + i < n; i++)
		put_str(t, y0 + 1 + i, x0 + 2, w - 4, lines[t->help_top + i],
		        t->help_top + i == 0 ? A_BOLD : A_NORMAL);
	put_str(t, y0 + h - 2, x0 + 2, w - 4,
	        n > body ? "j/k scroll, any other key closes" : "any key closes", A_DIM);
}
