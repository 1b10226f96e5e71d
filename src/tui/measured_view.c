/* measured_view.c - the designer's measured log (measured_view.h). */
#include "tui/measured_view.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <readline/tilde.h>

#include "core/measured/measured.h"
#include "tui/cmdparse.h"

struct tui_measured {
	char path[4096];
	zmp_measured m;
	unsigned gen;      /* the session generation it was analysed for */
};

/* Analyse PATH for the baseline as it is now into *OUT. */
static int
analyse(const tui *t, const char *path, zmp_measured *out, zmp_err *err)
{
	const ses_curve *b = &t->ses.c[SES_BASE];
	double *f;
	int i, rc;

	if (b->cfg == NULL || !b->have_res || b->res.npoints < 1)
		return zmp_err_set(err, ZMP_EINPUT, "no baseline results to compare a log with");
	f = malloc((size_t)b->res.npoints * sizeof *f);
	if (f == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	for (i = 0; i < b->res.npoints; i++)
		f[i] = b->res.points[i].freq_hz;
	rc = measured_analyse(path, config_vehicle(b->cfg), config_test(b->cfg), f,
	                      b->res.npoints, out, err);
	free(f);
	return rc;
}

static int
nlow(const zmp_measured *m)
{
	int i, n = 0;

	for (i = 0; i < m->npoints; i++)
		n += m->points[i].low_coherence;
	return n;
}

static tui_react
say_loaded(tui *t, const char *verb)
{
	const zmp_measured *m = &t->measured->m;

	return tui_message(t, 0, "measured %s: %s: %zu samples, %.4g s at %.4g Hz, %d segments;"
	                   " %d of %d points below coherence %.1f (drawn dim)", verb,
	                   m->file, m->samples, m->duration_s, 1 / m->dt, m->segments, nlow(m),
	                   m->npoints, ZMP_MEASURED_COHERENCE_MIN);
}

tui_react
measured_cmd(tui *t, char *args)
{
	char *arg = cmdparse_arg(args), *path;
	zmp_measured m;
	zmp_err err;

	if (*arg == '\0') {
		if (t->measured == NULL)
			return tui_message(t, 1, "usage: :measured FILE.csv | off (none loaded)");
		return say_loaded(t, "log");
	}
	if (strcmp(arg, "off") == 0) {
		if (t->measured == NULL)
			return tui_message(t, 0, "no measured log loaded");
		measured_fini(t);
		return tui_message(t, 0, "measured log dropped") | TR_REDRAW;
	}
	path = tilde_expand(arg);
	if (path == NULL)
		return tui_message(t, 1, "out of memory");
	if (analyse(t, path, &m, &err) != 0) {
		free(path);
		return tui_message(t, 1, "%s", err.msg);   /* the old log stays */
	}
	if (t->measured == NULL && (t->measured = calloc(1, sizeof *t->measured)) == NULL) {
		measured_free(&m);
		free(path);
		return tui_message(t, 1, "out of memory");
	}
	measured_free(&t->measured->m);
	t->measured->m = m;
	t->measured->gen = t->ses.gen;
	snprintf(t->measured->path, sizeof t->measured->path, "%s", path);
	free(path);
	return say_loaded(t, "log") | TR_REDRAW;
}

void
measured_refresh(tui *t)
{
	zmp_measured m;
	zmp_err err;
	size_t n;

	if (t->measured == NULL || t->measured->gen == t->ses.gen)
		return;
	if (analyse(t, t->measured->path, &m, &err) != 0) {
		n = strlen(t->msg);
		snprintf(t->msg + n, sizeof t->msg - n, "%smeasured log dropped: %s",
		         n ? "; " : "", err.msg);
		t->msg_err = 1;
		measured_fini(t);
		return;
	}
	measured_free(&t->measured->m);
	t->measured->m = m;
	t->measured->gen = t->ses.gen;
}

void
measured_fini(tui *t)
{
	if (t->measured == NULL)
		return;
	measured_free(&t->measured->m);
	free(t->measured);
	t->measured = NULL;
}

const zmp_measured *
measured_current(const tui *t)
{
	return t->measured ? &t->measured->m : NULL;
}

plot_mark *
measured_points(const tui *t, int phase, int *n)
{
	const zmp_measured *m = measured_current(t);
	plot_mark *pts;
	int i, k = 0;

	*n = 0;
	if (m == NULL || m->npoints == 0 || (pts = calloc((size_t)m->npoints, sizeof *pts)) == NULL)
		return NULL;
	for (i = 0; i < m->npoints; i++) {
		const zmp_measured_point *p = &m->points[i];
		if (!p->valid)
			continue;
		/* a filled circle where the steer explains the output, an open one
		 * (and dim) where it does not: apart in glyph and in colour */
		pts[k++] = (plot_mark){ p->freq_hz, phase ? p->phase_deg : p->gain_db,
		                        p->low_coherence ? 0x25cb : 0x25cf,
		                        p->low_coherence ? '?' : 'm', 0,
		                        p->low_coherence ? PLOT_S_MEASURED_LOW : PLOT_S_MEASURED };
	}
	*n = k;
	return pts;
}

void
measured_readout(const tui *t, double f, char *buf, size_t len)
{
	const zmp_measured *m = measured_current(t);
	size_t used = strlen(buf);
	int i;

	for (i = 0; m != NULL && i < m->npoints; i++) {
		const zmp_measured_point *p = &m->points[i];
		if (fabs(p->freq_hz - f) > 1e-9 * f)
			continue;
		if (!p->valid)
			snprintf(buf + used, len - used, "  meas (no steer power)");
		else
			snprintf(buf + used, len - used, "  meas %.2f dB %.1f%s coh %.2f%s", p->gain_db,
			         p->phase_deg, t->ascii ? " deg" : "\xc2\xb0", p->coherence,
			         p->low_coherence ? " (low)" : "");
		return;
	}
}

int
measured_attach(const tui *t, zmp_results *res)
{
	const zmp_measured *m = measured_current(t);
	zmp_measured *c;

	if (m == NULL)
		return 0;
	if ((c = malloc(sizeof *c)) == NULL || measured_copy(c, m) != 0) {
		free(c);
		return -1;
	}
	res->measured = c;
	return 0;
}
