/* sensitivity.c - the change of each headline metric for +1 % of each
 * numeric [vehicle], [tyre] and payload key, by central differences
 * (design.h, doc/physics.md §17.1). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/analysis/design.h"
#include "core/base/units.h"

#define STEP_PERCENT 1.0

/* The headline metrics of C with KEY changed by TEXT ("+1%", "-1%"; NULL:
 * unchanged) into M.  1 when done, 0 when the edit is out of the key's
 * bounds (MSG says why), -1 on a failed evaluation (ERR). */
static int
metrics_at(const zmp_config *c, const char *key, const char *text, const design_ctl *ctl,
           double m[DESIGN_NHEAD], char *msg, size_t msglen, zmp_err *err)
{
	zmp_config *cp = NULL;
	zmp_vehicle_result r;
	zmp_err e;
	int i, rc;

	if (text) {
		cp = config_dup(c);
		if (cp == NULL)
			return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		if (config_set(cp, key, text, &e) != 0) {
			snprintf(msg, msglen, "%s", e.msg);
			config_free(cp);
			return 0;
		}
	}
	rc = design_evaluate(cp ? cp : c, ctl, &r, &e);
	config_free(cp);
	if (rc != 0) {
		if (e.cls == ZMP_EINPUT && text) {
			/* unstable or unsettleable at the step: as out of bounds */
			snprintf(msg, msglen, "%s", e.msg);
			return 0;
		}
		if (err)
			*err = e;
		return zmp_err_prefix(err, "%s%s%s", config_path(c), text ? " with " : "",
		                      text ? key : "");
	}
	for (i = 0; i < DESIGN_NHEAD; i++)
		m[i] = design_metric(&r, design_head[i], NULL);
	results_vehicle_free(&r);
	return 1;
}

static int
add_skip(zmp_sensitivity *s, const char *key, const char *reason)
{
	design_skip *k = &s->skipped[s->nskipped++];

	snprintf(k->key, sizeof k->key, "%s", key);
	snprintf(k->reason, sizeof k->reason, "%s", reason);
	return 0;
}

/* One key's row, or a skip.  0 or -1 (ERR). */
static int
one_key(zmp_sensitivity *s, const zmp_config *c, const zmp_keyinfo *ki,
        const design_ctl *ctl, int *done, int total, zmp_err *err)
{
	double v, mp[DESIGN_NHEAD], mm[DESIGN_NHEAD];
	char msgp[ZMP_ERR_MAX] = "", msgm[ZMP_ERR_MAX] = "", plus[16], minus[16];
	design_sens_row *row;
	int rp, rm, i;

	if (config_get(c, ki->key, &v) != 0)
		return 0;
	if (v == 0) {
		*done += 2;
		return add_skip(s, ki->key, "value 0: a 1 % change is no change");
	}
	snprintf(plus, sizeof plus, "+%g%%", STEP_PERCENT);
	snprintf(minus, sizeof minus, "-%g%%", STEP_PERCENT);
	rp = metrics_at(c, ki->key, plus, ctl, mp, msgp, sizeof msgp, err);
	if (rp < 0)
		return -1;
	rm = metrics_at(c, ki->key, minus, ctl, mm, msgm, sizeof msgm, err);
	if (rm < 0)
		return -1;
	*done += 2;
	if (ctl && ctl->progress)
		ctl->progress(ctl->progress_ctx, *done, total);
	if (!rp && !rm)
		return add_skip(s, ki->key, msgp);
	row = &s->rows[s->nrows++];
	memset(row, 0, sizeof *row);
	snprintf(row->key, sizeof row->key, "%s", ki->key);
	row->value = v;
	row->unit = units_si_name(ki->quantity);
	/* a one-sided difference where one step leaves the key's bounds */
	row->difference = rp && rm ? "central" : rp ? "forward" : "backward";
	for (i = 0; i < DESIGN_NHEAD; i++)
		row->effects[i] = rp && rm ? (mp[i] - mm[i]) / 2
		                : rp ? mp[i] - s->base[i] : s->base[i] - mm[i];
	return 0;
}

static int
by_rank(const void *a, const void *b)
{
	const design_sens_row *x = a, *y = b;

	if (x->rank != y->rank)
		return x->rank < y->rank ? 1 : -1;
	return strcmp(x->key, y->key);
}

/* Rank: each effect relative to its metric's largest over the keys (the
 * metrics have different units), the row's largest of those. */
static void
rank_rows(zmp_sensitivity *s)
{
	double top[DESIGN_NHEAD] = { 0 };
	int i, j;

	for (i = 0; i < s->nrows; i++)
		for (j = 0; j < DESIGN_NHEAD; j++)
			if (isfinite(s->rows[i].effects[j]) && fabs(s->rows[i].effects[j]) > top[j])
				top[j] = fabs(s->rows[i].effects[j]);
	for (i = 0; i < s->nrows; i++) {
		s->rows[i].rank = 0;
		for (j = 0; j < DESIGN_NHEAD; j++)
			if (top[j] > 0 && isfinite(s->rows[i].effects[j]) &&
			    fabs(s->rows[i].effects[j]) / top[j] > s->rows[i].rank)
				s->rows[i].rank = fabs(s->rows[i].effects[j]) / top[j];
	}
	qsort(s->rows, (size_t)s->nrows, sizeof *s->rows, by_rank);
}

static int
wanted(const zmp_keyinfo *ki)
{
	return !ki->is_text && !ki->is_integer &&
	       (strcmp(ki->section, "vehicle") == 0 || strcmp(ki->section, "tyre") == 0 ||
	        strcmp(ki->section, "payload") == 0);
}

zmp_sensitivity *
design_sensitivity(const zmp_config *c, const design_ctl *ctl, zmp_err *err)
{
	int n = config_nkeys(c), i, done = 0, total = 0;
	zmp_sensitivity *s = calloc(1, sizeof *s);
	char msg[ZMP_ERR_MAX];
	zmp_keyinfo ki;

	if (s == NULL || (s->rows = calloc((size_t)n, sizeof *s->rows)) == NULL ||
	    (s->skipped = calloc((size_t)n, sizeof *s->skipped)) == NULL) {
		design_sensitivity_free(s);
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		return NULL;
	}
	s->simulated = ctl && ctl->simulated;
	s->step_percent = STEP_PERCENT;
	if (metrics_at(c, NULL, NULL, ctl, s->base, msg, sizeof msg, err) != 1)
		goto fail;
	for (i = 0; i < n; i++)
		if (config_key_at(c, i, &ki) == 0 && wanted(&ki))
			total += 2;
	for (i = 0; i < n; i++) {
		if (ctl && ctl->cancel && atomic_load(ctl->cancel)) {
			zmp_err_set(err, ZMP_ECANCEL, "cancelled");
			goto fail;
		}
		if (config_key_at(c, i, &ki) != 0 || !wanted(&ki))
			continue;
		if (one_key(s, c, &ki, ctl, &done, total, err) != 0)
			goto fail;
	}
	rank_rows(s);
	return s;
fail:
	design_sensitivity_free(s);
	return NULL;
}
