/* draw_editor.c - the parameter editor panel: the shown config's keys by
 * section, the selection, the in-place edit field's place, and the derived
 * values and metrics below (read from the results, never computed here).
 */
#include "tui/tui_int.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tui/draw_int.h"
#include "tui/ampjob.h"
#include "tui/plot.h"

/* ---- parameter editor ------------------------------------------------- */

typedef struct erow {
	int key;                   /* index for config_key_at, -1 for a header */
	char label[ZMP_NAME_MAX + 48];
} erow;

static int
editor_rows(const zmp_config *c, erow **out)
{
	int nk = config_nkeys(c), n = 0;
	erow *r = calloc((size_t)(2 * nk + 4), sizeof *r);
	char group[ZMP_NAME_MAX + 48] = "";
	if (r == NULL)
		return 0;
	for (int i = 0; i < nk; i++) {
		zmp_keyinfo ki;
		char g[ZMP_NAME_MAX + 48];
		if (config_key_at(c, i, &ki) < 0)
			continue;
		const char *label = ki.key;
		if (strcmp(ki.section, "payload") == 0) {
			/* "payload.rack.mass": group "[payload rack]", label "mass" */
			const char *name = ki.key + strlen("payload.");
			const char *dot = strrchr(name, '.');
			int len = dot ? (int)(dot - name) : (int)strlen(name);
			snprintf(g, sizeof g, "[payload %.*s]", len, name);
			label = dot ? dot + 1 : name;
		} else if (strcmp(ki.section, "tyre") == 0 && config_test(c)->model != ZMP_MODEL_YAWROLL_MF)
			/* accepted, checked, unused (doc/config.md §6): say so */
			snprintf(g, sizeof g, "[tyre] unused by %s",
			         zmp_model_words[config_test(c)->model]);
		else
			snprintf(g, sizeof g, "[%s]", ki.section);
		if (strcmp(g, group) != 0) {
			snprintf(group, sizeof group, "%s", g);
			r[n].key = -1;
			snprintf(r[n].label, sizeof r[n].label, "%s", g);
			n++;
		}
		r[n].key = i;
		snprintf(r[n].label, sizeof r[n].label, "%.*s", (int)sizeof r[n].label - 1, label);
		n++;
	}
	*out = r;
	return n;
}

/* The info lines' text and whether each is an error or a worsening. */
typedef struct info_line {
	char s[128];
	int err;          /* an engine message */
	int worse;        /* a delta that worsens rollover: bold and '!' */
} info_line;

/* TEXT (a number as printed) shows a digit other than zero. */
static int
shows_nonzero(const char *text)
{
	for (; *text; text++)
		if (*text >= '1' && *text <= '9')
			return 1;
	return 0;
}

/* V in FMT, or "-" when it is not a number (no nan on screen). */
static void
num_or_dash(char *buf, size_t len, const char *fmt, double v)
{
	if (isfinite(v))
		snprintf(buf, len, fmt, v);
	else
		snprintf(buf, len, "-");
}

/* A metric beside the other vehicle's and their difference, the delta at
 * the values' precision.  UP_IS_WORSE: a larger value brings rollover
 * closer (+1), a smaller one does (-1), or neither is plainly worse (0); a
 * delta that shows as zero at that precision is no worsening. */
static void
metric_row(info_line *l, const char *name, double b, double v, double d, const char *fmt,
           int up_is_worse)
{
	char cb[24], cv[24], cd[24], dfmt[16];
	snprintf(dfmt, sizeof dfmt, "%%+%s", fmt + 1);   /* "%.3f" -> "%+.3f" */
	num_or_dash(cb, sizeof cb, fmt, b);
	num_or_dash(cv, sizeof cv, fmt, v);
	num_or_dash(cd, sizeof cd, dfmt, d);
	l->worse = isfinite(d) && shows_nonzero(cd)
	           && ((up_is_worse > 0 && d > 0) || (up_is_worse < 0 && d < 0));
	snprintf(l->s, sizeof l->s, "%-9s%7s %7s %7s%s", name, cb, cv, cd, l->worse ? "!" : "");
}

/* Baseline, variant and delta in one table (when a variant is swept and
 * the two bands overlap, so a delta means something). */
static int
metrics_table(const tui *t, info_line *lines, int max)
{
	const session *s = &t->ses;
	const zmp_metrics *mb = &s->c[SES_BASE].res.metrics, *mv = &s->c[SES_VAR].res.metrics;
	const zmp_derived *db = &s->c[SES_BASE].res.derived, *dv = &s->c[SES_VAR].res.derived;
	int n = 0;
	if (max < 9)
		return 0;
	snprintf(lines[n++].s, 128, "%-9s%7s %7s %7s", "", "base", "var", "delta");
	metric_row(&lines[n++], "dc dB", mb->dc_gain_db, mv->dc_gain_db,
	           s->delta.metrics.dc_gain_db, "%.2f", 1);
	/* the peak and notch located between the grid points, as the plot's
	 * marks (doc/designer.md §2) */
	metric_row(&lines[n++], "peak dB", mb->peak_gain_refined_db, mv->peak_gain_refined_db,
	           mv->peak_gain_refined_db - mb->peak_gain_refined_db, "%.2f", 1);
	metric_row(&lines[n++], "peak Hz", mb->peak_freq_refined_hz, mv->peak_freq_refined_hz,
	           mv->peak_freq_refined_hz - mb->peak_freq_refined_hz, "%.3f", 0);
	metric_row(&lines[n++], "notch Hz", mb->notch_freq_refined_hz, mv->notch_freq_refined_hz,
	           mv->notch_freq_refined_hz - mb->notch_freq_refined_hz, "%.3f", 0);
	metric_row(&lines[n++], "roll zeta", mb->roll_damping_ratio, mv->roll_damping_ratio,
	           mv->roll_damping_ratio - mb->roll_damping_ratio, "%.3f", -1);
	metric_row(&lines[n++], "crit deg", mb->critical_steer_deg, mv->critical_steer_deg,
	           mv->critical_steer_deg - mb->critical_steer_deg, "%.2f", -1);
	metric_row(&lines[n++], "SSF", db->ssf, dv->ssf, dv->ssf - db->ssf, "%.3f", -1);
	/* the static rollover threshold beside it (doc/physics.md §19.2) */
	metric_row(&lines[n++], "SRT g", mb->srt_g, mv->srt_g, mv->srt_g - mb->srt_g, "%.3f", -1);
	return n;
}

static int
editor_info_lines(const tui *t, info_line *lines, int max, int w, int h)
{
	const session *s = &t->ses;
	const ses_curve *c = &s->c[t->shown];
	int n = 0, cw = w - 2 > 20 ? w - 2 : 20;

	memset(lines, 0, (size_t)max * sizeof *lines);
	if (c->cfg == NULL)
		return 0;
	if (!c->have_res) {
		if (c->error[0]) {
			/* wrap the engine's message over the lines we have */
			const char *m = c->error;
			while (*m && n < max) {
				lines[n].err = 1;
				snprintf(lines[n++].s, 128, "%.*s", cw, m);
				m += strlen(m) < (size_t)cw ? strlen(m) : (size_t)cw;
			}
		}
		return n;
	}
	const zmp_vehicle_result *r = &c->res;
	const zmp_derived *d = &r->derived;
	const zmp_metrics *m = &r->metrics;
	const char *deg = t->ascii ? " deg" : "\xc2\xb0";
	int both = s->c[SES_VAR].cfg && s->have_delta && s->delta.npoints > 0 &&
	           s->c[SES_BASE].have_res && s->c[SES_VAR].have_res;
	snprintf(lines[n++].s, 128, "m %.0f kg  m_s %.0f kg  h %.3f m", d->m, d->ms, d->h);
	snprintf(lines[n++].s, 128, "h_s %.3f m  SSF %.3f  a %.3f m", d->hs, d->ssf, d->a);
	snprintf(lines[n++].s, 128, "roll mode %.2f Hz  zeta %.2f", m->roll_freq_hz,
	         m->roll_damping_ratio);
	/* the table only where the list keeps ten rows beside it */
	if (both && h - 1 - (n + 9 + 2) >= 10 && max - n >= 10) {
		n += metrics_table(t, lines + n, max - n);
	} else {
		/* the refined peak and notch ("-" until the core has them) */
		if (isfinite(m->peak_gain_refined_db))
			snprintf(lines[n++].s, 128, "dc %.1f dB  peak %.1f dB @%.2g Hz", m->dc_gain_db,
			         m->peak_gain_refined_db, m->peak_freq_refined_hz);
		else
			snprintf(lines[n++].s, 128, "dc %.1f dB  peak -", m->dc_gain_db);
		if (isfinite(m->notch_gain_refined_db))
			snprintf(lines[n++].s, 128, "notch %.1f dB @%.3g Hz", m->notch_gain_refined_db,
			         m->notch_freq_refined_hz);
		else
			snprintf(lines[n++].s, 128, "notch -");
		if (isfinite(m->critical_steer_deg))
			snprintf(lines[n++].s, 128, "critical steer %.2f%s @%.3g Hz",
			         m->critical_steer_deg, deg, m->critical_freq_hz);
		else
			snprintf(lines[n++].s, 128, "critical steer n/a");
		if (both && n < max) {
			const zmp_metrics *mb = &s->c[SES_BASE].res.metrics;
			const zmp_metrics *mv = &s->c[SES_VAR].res.metrics;
			char dd[24];
			num_or_dash(dd, sizeof dd, "%+.1f", s->delta.metrics.dc_gain_db);
			lines[n].worse = s->delta.metrics.dc_gain_db > 0 && shows_nonzero(dd);
			char notch[64] = "";
			if (isfinite(mb->notch_freq_refined_hz) && isfinite(mv->notch_freq_refined_hz))
				snprintf(notch, sizeof notch, "notch %.3g%s%.3g Hz", mb->notch_freq_refined_hz,
				         t->ascii ? "->" : "\xe2\x86\x92", mv->notch_freq_refined_hz);
			snprintf(lines[n].s, 128, "delta dc %s dB%s%s%s", dd,
			         lines[n].worse ? "!" : "", notch[0] ? ", " : "", notch);
			/* too wide for the panel (80 columns): the notch on a line of
			 * its own, rather than cut */
			if (notch[0] && (int)strlen(lines[n].s) - (t->ascii ? 0 : 2) > cw && n + 1 < max) {
				snprintf(lines[n].s, 128, "delta dc %s dB%s", dd, lines[n].worse ? "!" : "");
				snprintf(lines[++n].s, 128, "delta %s", notch);
			}
			n++;
		} else if (s->c[SES_VAR].cfg && s->c[SES_VAR].have_res && n < max)
			snprintf(lines[n++].s, 128, "(no delta: the bands do not overlap)");
	}
	if (c->error[0] && n < max) {
		lines[n].err = 1;
		snprintf(lines[n++].s, 128, "! %.120s", c->error);
	}
	return n < max ? n : max;
}

int
draw_editor_width(int cols)
{
	/* wider on a wide screen, so long names and values show whole; the
	 * plots keep the larger part */
	int ew = cols * 2 / 5;
	return ew < 34 ? 34 : ew > 60 ? 60 : ew;
}

/* The list's rows and the info lines for a panel of H rows, W columns. */
static int
editor_layout(const tui *t, int h, int w, info_line *info, int max, int *list_h)
{
	int ninfo = editor_info_lines(t, info, max, w, h);
	*list_h = h - 1 - (ninfo + 1);
	if (*list_h < 3) {
		ninfo = 0;
		*list_h = h - 1;
	}
	return ninfo;
}

static int
top_for(const erow *rows, int nrows, int sel, int top, int list_h)
{
	int selrow = 0;
	for (int i = 0; i < nrows; i++)
		if (rows[i].key == sel)
			selrow = i;
	/* keep the selection visible, with its group header when it fits */
	if (selrow - 1 < top)
		top = selrow > 0 && rows[selrow - 1].key < 0 ? selrow - 1 : selrow;
	if (selrow >= top + list_h)
		top = selrow - list_h + 1;
	if (top > nrows - list_h)
		top = nrows - list_h;
	return top < 0 ? 0 : top;
}

int
draw_editor_top(const tui *t, int rows, int cols)
{
	const zmp_config *c = tui_shown_config(t);
	info_line info[16];
	erow *r = NULL;
	int list_h;
	if (c == NULL)
		return 0;
	editor_layout(t, rows - 3, draw_editor_width(cols), info, 16, &list_h);
	int nrows = editor_rows(c, &r);
	int top = top_for(r, nrows, t->sel, t->top, list_h);
	free(r);
	return top;
}

/* VAL in W columns: whole, or cut in the middle with '~' so both ends
 * (which tell "..., unladen" from "..., 784 kg rack") stay. */
static void
fit_middle(const char *val, int w, char *out, size_t len)
{
	size_t n = strlen(val);
	if ((int)n <= w || w < 8) {
		snprintf(out, len, "%s", val);
		return;
	}
	int head = (w - 1) / 2, tail = w - 1 - head;
	/* not inside a UTF-8 character */
	while (head > 0 && (val[head] & 0xC0) == 0x80)
		head--;
	const char *tp = val + n - tail;
	while (*tp && (*tp & 0xC0) == 0x80)
		tp++;
	snprintf(out, len, "%.*s~%s", head, val, tp);
}

static void
draw_key_row(const tui *t, const erow *r, int y, int x0, int w, int focus, draw_cursor *cur)
{
	const zmp_config *c = tui_shown_config(t);
	zmp_keyinfo ki;
	char val[256] = "", shown[256], label[ZMP_NAME_MAX + 64];
	if (config_key_at(c, r->key, &ki) < 0)
		return;
	config_get_text(c, ki.key, val, sizeof val);
	/* no [test] amplitudes: the steers the family view uses are in force,
	 * so they are what shows (dim, as a value not set here) */
	int dflt = strcmp(ki.key, "amplitudes") == 0 && strcmp(val, "none") == 0;
	if (dflt)
		ampjob_default_steers(val, sizeof val);
	int kw = w - 3 - 15 < 26 ? w - 3 - 15 : 26;   /* marker, key; edited mark */
	int vw = w - 3 - kw;                          /* value column */
	int sel = r->key == t->sel;
	int indent = strncmp(ki.key, "payload.", 8) == 0;
	attr_t a = sel && focus ? A_REVERSE : A_NORMAL;
	if (sel)
		fill(y, x0, w, a);
	put_str(t, y, x0, 1, sel ? ">" : " ", a);
	size_t ll = strlen(r->label);
	if ((int)ll > kw - 1 && kw > 8) {
		/* cut in the middle, visibly: the ends tell keys apart
		 * (cornering_stiffness_front / _rear) */
		int head = (kw - 2) / 2, tail = kw - 2 - head;
		snprintf(label, sizeof label, "%.*s~%s", head, r->label, r->label + ll - tail);
	} else
		snprintf(label, sizeof label, "%s", r->label);
	put_str(t, y, x0 + 1 + indent, kw, label, a);
	/* a value longer than its column (a vehicle's name) takes the room the
	 * short key leaves */
	int vx = x0 + w - vw - 1, room = vw + 1;
	int free_from = x0 + 1 + indent + (int)strlen(label) + 2;
	if ((int)strlen(val) > room && free_from < vx) {
		room += vx - free_from;
		vx = free_from;
	}
	if (ki.edited)
		put_str(t, y, vx - 1, 1, "*", a | A_BOLD);
	if (sel && t->mode == MODE_EDIT) {
		cur->y = y;
		cur->x = draw_field(t, y, x0 + w - vw - 1, vw + 1, "", A_UNDERLINE);
		return;
	}
	fit_middle(val, room, shown, sizeof shown);
	put_str(t, y, vx, room, shown, a | ((ki.from_include || dflt) && !ki.edited ? A_DIM : 0));
}

void
draw_editor(const tui *t, int y0, int x0, int h, int w, draw_cursor *cur)
{
	const session *s = &t->ses;
	const zmp_config *c = tui_shown_config(t);
	int focus = t->panel == PANEL_EDITOR && t->mode != MODE_HELP;

	/* header: whose parameters; brackets, not only reverse video, say which */
	char hdr[128];
	int has_var = s->c[SES_VAR].cfg != NULL;
	snprintf(hdr, sizeof hdr, " %s  %s", t->shown == SES_BASE ? "[Baseline]" : "Baseline",
	         has_var ? (t->shown == SES_VAR ? "[Variant]" : "Variant") : "(no variant)");
	put_str(t, y0, x0, w, hdr, focus ? A_BOLD | A_UNDERLINE : A_NORMAL);

	info_line info[16];
	int list_h;
	int ninfo = editor_layout(t, h, w, info, 16, &list_h);

	erow *rows = NULL;
	int nrows = c ? editor_rows(c, &rows) : 0;
	int top = t->top > nrows - 1 ? 0 : t->top;
	for (int i = 0; i < list_h && top + i < nrows; i++) {
		const erow *r = &rows[top + i];
		int y = y0 + 1 + i;
		if (r->key < 0)
			put_str(t, y, x0 + 1, w - 1, r->label, A_BOLD);
		else
			draw_key_row(t, r, y, x0, w, focus, cur);
	}
	/* where the list is: the selection's number, and arrows for the rows
	 * above and below the panel (the list is longer than 24 rows) */
	char pos[48];
	int above = top > 0, below = top + list_h < nrows;
	/* in ASCII "..." for the rows below: a 'v' there read as the v key
	 * of the "(v)" beside it */
	snprintf(pos, sizeof pos, "%s%s %d/%d%s", above ? (t->ascii ? "^" : "\xe2\x86\x91") : " ",
	         below ? (t->ascii ? "..." : "\xe2\x86\x93") : " ", c ? t->sel + 1 : 0,
	         c ? config_nkeys(c) : 0, has_var ? " (v)" : "");
	int pl = (int)strlen(pos) - (t->ascii ? 0 : (above ? 2 : 0) + (below ? 2 : 0));
	put_str(t, y0, x0 + w - pl, pl, pos, A_DIM);
	free(rows);

	if (ninfo > 0) {
		int y = y0 + h - ninfo - 1;
		for (int x = x0; x < x0 + w; x++)
			put_cp(t, y, x, box_glyph(t, 0x2500, '-'), A_DIM, 0);
		put_str(t, y, x0 + 1, w - 2, s->c[t->shown].have_res ? " derived, metrics " : " ",
		        A_DIM);
		for (int i = 0; i < ninfo; i++)
			put_str(t, y + 1 + i, x0 + 1, w - 1, info[i].s,
			        info[i].err ? A_BOLD | pair_attr(t, PAIR_ERR) :
			        info[i].worse ? A_BOLD : A_NORMAL);
	}
}
