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

static const char *const metric_head[STUDY_VIEW_NMETRICS] = {
	"peak dB", "f_peak Hz", "crit deg"
};
static const char *const status_word[] = {
	"waiting", "running", "ok", "FAILED", "cancelled", "missing"
};

#define COLW_MIN 9

/* A key's column label: the key's last part ("height" of
 * payload.rack.height, so the columns stay narrow) and the unit of its
 * settings, from case 0's text ("50000 N*m/rad"). */
static void
key_label(const tui_study *st, int k, char *buf, size_t len)
{
	const char *key = study_key(st->s, k), *dot = strrchr(key, '.');
	char text[128] = "";
	const char *unit = "";
	for (long i = 0; i < st->n; i++)
		if (study_case_text(st->s, i, k, text, sizeof text) == 1)
			break;
	if ((unit = strchr(text, ' ')) == NULL)
		unit = "";
	snprintf(buf, len, "%s%s%s%s", dot ? dot + 1 : key, *unit ? " (" : "",
	         *unit ? unit + 1 : "", *unit ? ")" : "");
}

static int
col_width(const char *label)
{
	int n = (int)strlen(label);
	return n < COLW_MIN ? COLW_MIN : n;
}

/* Case I's row as text: the settings' numbers (the units are the
 * header's), "-" where the case leaves a key at the base. */
static void
case_line(const tui_study *st, long i, const int *kw, char *buf, size_t len)
{
	int n = snprintf(buf, len, "%5ld", i);
	const study_row *r = &st->rows[i];
	int status = atomic_load(&r->status);
	for (int k = 0; k < study_nkeys(st->s) && n > 0 && (size_t)n < len; k++) {
		char text[128];
		if (study_case_text(st->s, i, k, text, sizeof text) != 1)
			snprintf(text, sizeof text, "-");
		char *sp = strchr(text, ' ');
		if (sp)
			*sp = '\0';
		n += snprintf(buf + n, len - (size_t)n, "  %*s", kw[k], text);
	}
	for (int m = 0; m < STUDY_VIEW_NMETRICS && n > 0 && (size_t)n < len; m++) {
		char v[32] = "";
		if (status == SC_OK)   /* a view: five digits, the exports keep all */
			snprintf(v, sizeof v, isfinite(r->m[m]) ? "%.5g" : "-", r->m[m]);
		n += snprintf(buf + n, len - (size_t)n, "  %*.*s", col_width(metric_head[m]),
		              col_width(metric_head[m]), v);
	}
	if (n > 0 && (size_t)n < len)
		n += snprintf(buf + n, len - (size_t)n, "  %s", status_word[status]);
	if (status == SC_FAILED && n > 0 && (size_t)n < len)
		snprintf(buf + n, len - (size_t)n, ": %s", r->error ? r->error : "out of memory");
}

void
draw_study_view(const tui *t, int y0, int x0, int h, int w)
{
	const tui_study *st = t->study;
	char line[1024], label[128];
	int kw[STUDY_MAX_KEYS], n;
	long done = atomic_load(&st->finished);

	n = snprintf(line, sizeof line, "study %s (%s, %ld cases): ", base_name(st->name),
	             study_design_name(study_get_design(st->s)), st->n);
	if (n > 0 && (size_t)n < sizeof line)
		snprintf(line + n, sizeof line - (size_t)n, st->folder ? "%ld/%ld in the folder"
		         : st->ended && done < st->n ? "cancelled at %ld/%ld"
		         : st->ended ? "%ld/%ld done" : "%ld/%ld running", done, st->n);
	put_str(t, y0, x0 + 1, w - 1, line, A_BOLD);
	put_str(t, y0 + 1, x0 + 1, w - 1, "j/k select, Enter: case as the variant, Esc: plots",
	        A_DIM);
	n = snprintf(line, sizeof line, "%5s", "case");
	for (int k = 0; k < study_nkeys(st->s) && n > 0 && (size_t)n < sizeof line; k++) {
		key_label(st, k, label, sizeof label);
		kw[k] = col_width(label);
		n += snprintf(line + n, sizeof line - (size_t)n, "  %*s", kw[k], label);
	}
	for (int m = 0; m < STUDY_VIEW_NMETRICS && n > 0 && (size_t)n < sizeof line; m++)
		n += snprintf(line + n, sizeof line - (size_t)n, "  %*s",
		              col_width(metric_head[m]), metric_head[m]);
	if (n > 0 && (size_t)n < sizeof line)
		snprintf(line + n, sizeof line - (size_t)n, "  status");
	put_str(t, y0 + 3, x0 + 1, w - 1, line, A_UNDERLINE);
	/* the selection kept in sight: the window follows it (no state) */
	int rows = h - 4;
	if (rows < 1)
		return;
	long top = st->sel < rows ? 0 : st->sel - rows + 1;
	for (int r = 0; r < rows && top + r < st->n; r++) {
		long i = top + r;
		case_line(st, i, kw, line, sizeof line);
		attr_t a = i == st->sel ? A_REVERSE : A_NORMAL;
		if (atomic_load(&st->rows[i].status) == SC_FAILED)
			a |= pair_attr(t, PAIR_ERR);
		if (i == st->sel)
			fill(y0 + 4 + r, x0 + 1, w - 1, a);
		put_str(t, y0 + 4 + r, x0 + 1, w - 1, line, a);
	}
}
