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
		} else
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

static int
editor_info_lines(const tui *t, char lines[][128], int max)
{
	const session *s = &t->ses;
	const ses_curve *c = &s->c[t->shown];
	int n = 0;

	if (c->cfg == NULL)
		return 0;
	if (!c->have_res) {
		if (c->error[0]) {
			/* wrap the engine's message over the lines we have */
			const char *m = c->error;
			while (*m && n < max) {
				snprintf(lines[n++], 128, "%.34s", m);
				m += strlen(m) < 34 ? strlen(m) : 34;
			}
		}
		return n;
	}
	const zmp_vehicle_result *r = &c->res;
	const zmp_derived *d = &r->derived;
	const zmp_metrics *m = &r->metrics;
	const char *deg = t->ascii ? " deg" : "\xc2\xb0";
	snprintf(lines[n++], 128, "m %.0f kg  m_s %.0f kg  h %.3f m", d->m, d->ms, d->h);
	snprintf(lines[n++], 128, "h_s %.3f m  SSF %.3f  a %.3f m", d->hs, d->ssf, d->a);
	snprintf(lines[n++], 128, "roll mode %.2f Hz  zeta %.2f", m->roll_freq_hz,
	         m->roll_damping_ratio);
	snprintf(lines[n++], 128, "dc %.1f dB  peak %.1f dB @%.2g Hz", m->dc_gain_db,
	         m->peak_gain_db, m->peak_freq_hz);
	snprintf(lines[n++], 128, "notch %.1f dB @%.3g Hz", m->notch_gain_db, m->notch_freq_hz);
	snprintf(lines[n++], 128, "critical steer %.2f%s @%.3g Hz", m->critical_steer_deg,
	         deg, m->critical_freq_hz);
	if (s->have_delta && n < max && s->c[SES_BASE].have_res && s->c[SES_VAR].have_res) {
		const zmp_metrics *mb = &s->c[SES_BASE].res.metrics, *mv = &s->c[SES_VAR].res.metrics;
		snprintf(lines[n++], 128, "delta dc %+.1f dB, notch %.3g%s%.3g Hz",
		         s->delta.metrics.dc_gain_db, mb->notch_freq_hz,
		         t->ascii ? "->" : "\xe2\x86\x92", mv->notch_freq_hz);
	}
	if (c->error[0] && n < max)
		snprintf(lines[n++], 128, "! %.120s", c->error);
	return n < max ? n : max;
}

void
draw_editor(tui *t, int y0, int x0, int h, int w)
{
	session *s = &t->ses;
	const zmp_config *c = tui_shown_config(t);
	int focus = t->panel == PANEL_EDITOR && t->mode != MODE_HELP;

	/* header: whose parameters; brackets, not only reverse video, say which */
	char hdr[128];
	int has_var = s->c[SES_VAR].cfg != NULL;
	snprintf(hdr, sizeof hdr, " %s  %s", t->shown == SES_BASE ? "[Baseline]" : "Baseline",
	         has_var ? (t->shown == SES_VAR ? "[Variant]" : "Variant") : "(no variant)");
	put_str(t, y0, x0, w, hdr, focus ? A_BOLD : A_NORMAL);
	if (has_var)
		put_str(t, y0, x0 + w - 4, 4, " (v)", A_DIM);

	char info[10][128];
	int ninfo = editor_info_lines(t, info, 8);
	int list_h = h - 1 - (ninfo + 1);
	if (list_h < 3) {
		ninfo = 0;
		list_h = h - 1;
	}

	erow *rows = NULL;
	int nrows = c ? editor_rows(c, &rows) : 0;
	int nk = c ? config_nkeys(c) : 0;
	if (t->sel >= nk)
		t->sel = nk - 1;
	if (t->sel < 0)
		t->sel = 0;
	int selrow = 0;
	for (int i = 0; i < nrows; i++)
		if (rows[i].key == t->sel)
			selrow = i;
	/* keep the selection visible, with its group header when it fits */
	if (selrow - 1 < t->top)
		t->top = selrow > 0 && rows[selrow - 1].key < 0 ? selrow - 1 : selrow;
	if (selrow >= t->top + list_h)
		t->top = selrow - list_h + 1;
	if (t->top > nrows - list_h)
		t->top = nrows - list_h;
	if (t->top < 0)
		t->top = 0;

	int vw = 15;                         /* value column */
	int kw = w - vw - 3;                 /* marker, key, edited mark */
	for (int i = 0; i < list_h && t->top + i < nrows; i++) {
		const erow *r = &rows[t->top + i];
		int y = y0 + 1 + i;
		if (r->key < 0) {
			put_str(t, y, x0 + 1, w - 1, r->label, A_BOLD);
			continue;
		}
		zmp_keyinfo ki;
		char val[256] = "";
		if (config_key_at(c, r->key, &ki) < 0)
			continue;
		config_get_text(c, ki.key, val, sizeof val);
		int sel = r->key == t->sel;
		attr_t a = sel && focus ? A_REVERSE : A_NORMAL;
		if (sel)
			fill(y, x0, w, a);
		put_str(t, y, x0, 1, sel ? ">" : " ", a);
		char label[ZMP_NAME_MAX + 64];
		size_t ll = strlen(r->label);
		if ((int)ll > kw - 1 && kw > 8) {
			/* cut in the middle, visibly: the ends tell keys apart
			 * (cornering_stiffness_front / _rear) */
			int head = (kw - 2) / 2, tail = kw - 2 - head;
			snprintf(label, sizeof label, "%.*s~%s", head, r->label,
			         r->label + ll - tail);
		} else
			snprintf(label, sizeof label, "%s", r->label);
		put_str(t, y, x0 + 1 + (strncmp(ki.key, "payload.", 8) == 0), kw, label, a);
		if (ki.edited)
			put_str(t, y, x0 + w - vw - 2, 1, "*", a | A_BOLD);
		if (sel && t->mode == MODE_EDIT) {
			t->edit_y = y;
			t->edit_x = x0 + w - vw - 1;
			t->edit_w = vw + 1;
		} else
			put_str(t, y, x0 + w - vw - 1, vw + 1, val,
			        a | (ki.from_include && !ki.edited ? A_DIM : 0));
	}
	free(rows);

	if (ninfo > 0) {
		int y = y0 + h - ninfo - 1;
		for (int x = x0; x < x0 + w; x++)
			put_cp(t, y, x, box_glyph(t, 0x2500, '-'), A_DIM, 0);
		put_str(t, y, x0 + 1, w - 2, t->ses.c[t->shown].have_res ? " derived, metrics " : " ",
		        A_DIM);
		for (int i = 0; i < ninfo; i++)
			put_str(t, y + 1 + i, x0 + 1, w - 1, info[i],
			        info[i][0] == '!' ? A_BOLD | pair_attr(t, PAIR_ERR) : A_NORMAL);
	}
}
