/* draw_study.c - the study view (':study'): one row per case, its index,
 * the settings of each varied key, three headline metrics and its status,
 * the selected case highlighted (doc/designer.md §3).  Reads the rows the
 * workers published (studyjob.h: each row's status is atomic and written
 * after the row), never writes.
 */
#include "tui/tui_int.h"
#include "tui/draw_int.h"
#include "tui/studyjob.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The metrics' column titles over two rows: name, then unit. */
static const char *const metric_head[STUDY_VIEW_NMETRICS][2] = {
	{ "peak", "dB" }, { "f_peak", "Hz" }, { "crit", "deg" }
};
static const char *const status_word[] = {
	"waiting", "running", "ok", "FAILED", "cancelled", "missing"
};

/* One column of the table after the case's: a varied key, a metric or the
 * status, its two title rows and its width. */
typedef struct study_col {
	int kind, idx;            /* 0 key, 1 metric, 2 status; which */
	char head[2][128];
	int w;
} study_col;

/* A key's title: the key's last part ("height" of payload.rack.height, so
 * the columns stay narrow) over the unit of its settings, from the first
 * case that sets it ("50000 N*m/rad"). */
static void
key_label(const tui_study *st, int k, study_col *c)
{
	const char *key = study_key(st->s, k), *dot = strrchr(key, '.');
	char text[128] = "";
	const char *unit;
	for (long i = 0; i < st->n; i++)
		if (study_case_text(st->s, i, k, text, sizeof text) == 1)
			break;
	if ((unit = strchr(text, ' ')) == NULL)
		unit = "";
	snprintf(c->head[0], sizeof c->head[0], "%s", dot ? dot + 1 : key);
	snprintf(c->head[1], sizeof c->head[1], "%s%s%s", *unit ? "(" : "", *unit ? unit + 1 : "",
	         *unit ? ")" : "");
}

/* Case I's setting of key K (its number; the unit is the title's), "-"
 * where the case leaves the key at the base. */
static void
key_cell(const tui_study *st, long i, int k, char *buf, size_t len)
{
	if (study_case_text(st->s, i, k, buf, len) != 1)
		snprintf(buf, len, "-");
	char *sp = strchr(buf, ' ');
	if (sp)
		*sp = '\0';
}

static void
cell(const tui_study *st, long i, const study_col *c, char *buf, size_t len)
{
	const study_row *r = &st->rows[i];
	int status = atomic_load(&r->status);
	buf[0] = '\0';
	if (c->kind == 0)
		key_cell(st, i, c->idx, buf, len);
	else if (c->kind == 1 && status == SC_OK)   /* a view: five digits, the exports keep all */
		snprintf(buf, len, isfinite(r->m[c->idx]) ? "%.5g" : "-", r->m[c->idx]);
	else if (c->kind == 2)
		snprintf(buf, len, "%s", status_word[status]);
}

/* The columns, each as wide as its titles and its widest cell (looked at in
 * the first 512 cases, so a frame stays cheap for a large study; a wider
 * cell after them widens its row rather than being cut). */
static int
columns(const tui_study *st, study_col *col)
{
	int n = 0;
	char text[128];
	for (int k = 0; k < study_nkeys(st->s); k++, n++) {
		col[n].kind = 0;
		col[n].idx = k;
		key_label(st, k, &col[n]);
		col[n].w = 1;
		for (long i = 0; i < st->n && i < 512; i++) {
			key_cell(st, i, k, text, sizeof text);
			if ((int)strlen(text) > col[n].w)
				col[n].w = (int)strlen(text);
		}
	}
	for (int m = 0; m < STUDY_VIEW_NMETRICS; m++, n++) {
		col[n].kind = 1;
		col[n].idx = m;
		snprintf(col[n].head[0], sizeof col[n].head[0], "%s", metric_head[m][0]);
		snprintf(col[n].head[1], sizeof col[n].head[1], "%s", metric_head[m][1]);
		col[n].w = 7;
		for (long i = 0; i < st->n && i < 512; i++) {
			cell(st, i, &col[n], text, sizeof text);
			if ((int)strlen(text) > col[n].w)
				col[n].w = (int)strlen(text);
		}
	}
	col[n].kind = 2;
	col[n].idx = 0;
	snprintf(col[n].head[0], sizeof col[n].head[0], "status");
	col[n].head[1][0] = '\0';
	col[n].w = 9;   /* "cancelled"; a failure's reason is below the table */
	n++;
	for (int c = 0; c < n; c++)
		for (int r = 0; r < 2; r++)
			if ((int)strlen(col[c].head[r]) > col[c].w)
				col[c].w = (int)strlen(col[c].head[r]);
	return n;
}

void
draw_study_view(const tui *t, int y0, int x0, int h, int w)
{
	const tui_study *st = t->study;
	char line[1024], text[128];
	study_col col[STUDY_MAX_KEYS + STUDY_VIEW_NMETRICS + 1];
	int n, y = y0;
	long done = atomic_load(&st->finished);

	n = snprintf(line, sizeof line, "study %s (%s, %ld cases): ", base_name(st->name),
	             study_design_name(study_get_design(st->s)), st->n);
	if (n > 0 && (size_t)n < sizeof line)
		snprintf(line + n, sizeof line - (size_t)n, st->folder ? "%ld/%ld in the folder"
		         : st->ended && done < st->n ? "cancelled at %ld/%ld"
		         : st->ended ? "%ld/%ld done" : "%ld/%ld running", done, st->n);
	y += draw_wrap(t, y, x0 + 1, w - 2, 2, line, A_BOLD);
	/* the columns after the case's, from st->hcol, as many as fit; '<' and
	 * '>' scroll them (never a number cut at 80 columns) */
	int ncol = columns(st, col), first = st->hcol < ncol ? st->hcol : ncol - 1, last = first;
	int x = 5;
	while (last < ncol && x + 2 + col[last].w <= w - 3)
		x += 2 + col[last++].w;
	if (last == first && first < ncol)
		last = first + 1;   /* one column at least */
	int more_left = first > 0, more_right = last < ncol;
	y += draw_wrap(t, y, x0 + 1, w - 2, 2, more_left || more_right
	               ? "j/k select, Enter: case as the variant, </>: more columns, Esc: plots"
	               : "j/k select, Enter: case as the variant, Esc: plots", A_DIM);
	y++;
	for (int r = 0; r < 2; r++) {
		n = snprintf(line, sizeof line, "%5s", r == 0 ? "case" : "");
		for (int c = first; c < last && n > 0 && (size_t)n < sizeof line; c++)
			n += snprintf(line + n, sizeof line - (size_t)n, "  %*s", col[c].w, col[c].head[r]);
		put_str(t, y + r, x0 + 1, w - 1, line, r == 1 ? A_UNDERLINE : A_NORMAL);
		if (r == 0 && more_left)
			put_str(t, y, x0 + 6, 1, "<", A_BOLD);
		if (r == 0 && more_right)
			put_str(t, y, x0 + w - 2, 1, ">", A_BOLD);
	}
	y += 2;
	/* a failed selected case: its reason below the rows, wrapped */
	const char *why = NULL;
	if (st->sel >= 0 && st->sel < st->n
	    && atomic_load(&st->rows[st->sel].status) == SC_FAILED) {
		snprintf(line, sizeof line, "case %ld FAILED: %.900s", st->sel,
		         st->rows[st->sel].error ? st->rows[st->sel].error : "out of memory");
		why = line;
	}
	char whybuf[1024];
	int nwhy = 0;
	if (why) {
		snprintf(whybuf, sizeof whybuf, "%s", why);
		nwhy = draw_wrap_rows(whybuf, w - 2);
		if (nwhy > 3)
			nwhy = 3;
	}
	/* the selection kept in sight: the window follows it (no state) */
	int rows = y0 + h - y - nwhy;
	if (rows < 1)
		return;
	long top = st->sel < rows ? 0 : st->sel - rows + 1;
	for (int r = 0; r < rows && top + r < st->n; r++) {
		long i = top + r;
		n = snprintf(line, sizeof line, "%5ld", i);
		for (int c = first; c < last && n > 0 && (size_t)n < sizeof line; c++) {
			cell(st, i, &col[c], text, sizeof text);
			n += snprintf(line + n, sizeof line - (size_t)n, "  %*s", col[c].w, text);
		}
		/* a failure's reason after the status when it fits whole, else
		 * below the rows when the case is selected */
		const char *err = st->rows[i].error;
		if (last == ncol && atomic_load(&st->rows[i].status) == SC_FAILED && err
		    && n + 2 + (int)strlen(err) <= w - 2 && n > 0 && (size_t)n < sizeof line)
			snprintf(line + n, sizeof line - (size_t)n, ": %s", err);
		attr_t a = i == st->sel ? A_REVERSE : A_NORMAL;
		if (atomic_load(&st->rows[i].status) == SC_FAILED)
			a |= pair_attr(t, PAIR_ERR);
		if (i == st->sel)
			fill(y + r, x0 + 1, w - 1, a);
		put_str(t, y + r, x0 + 1, w - 1, line, a);
	}
	if (nwhy)
		draw_wrap(t, y0 + h - nwhy, x0 + 1, w - 2, nwhy, whybuf, A_BOLD | pair_attr(t, PAIR_ERR));
}
