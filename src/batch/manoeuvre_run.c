/* manoeuvre_run.c - --manoeuvre NAME and --tip-up in batch (doc/output.md
 * §7): each vehicle's runs, on a thread of their own when there are two,
 * into the results' manoeuvre set.  The physics is the core's
 * (core/analysis/manoeuvre.h); the printing is report/manoeuvre_out.c's. */
#include "batch/batch.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/config/config.h"
#include "core/analysis/manoeuvre.h"
#include "report/manoeuvre_out.h"

/* One vehicle's share of the work. */
struct job {
	const zmp_config *c;
	const zmp_batch_options *o;
	zmp_manoeuvre_result *m;
	zmp_tipup_result *tip;
	zmp_fmvss126 *fm;
	int rc;
	zmp_err err;
};

static void *
run_job(void *arg)
{
	struct job *j = arg;
	zmp_manoeuvres mp;

	config_manoeuvres(j->c, &mp);
	j->rc = 0;
	if (j->o->manoeuvre)
		j->rc = manoeuvre_run(config_vehicle(j->c), config_test(j->c), &mp,
		                      (zmp_manoeuvre_kind)(j->o->manoeuvre - 1), NULL, j->m, &j->err);
	if (j->rc == 0 && j->o->tip_up)
		j->rc = manoeuvre_tipup(config_vehicle(j->c), config_test(j->c), &mp, NULL, j->tip,
		                        &j->err);
	if (j->rc == 0 && j->o->fmvss126)
		j->rc = manoeuvre_fmvss126(config_vehicle(j->c), config_test(j->c), &mp, NULL, j->fm, NULL,
		                           &j->err);
	if (j->rc != 0)
		zmp_err_prefix(&j->err, "%s", config_path(j->c));
	return NULL;
}

/* The vehicle block's identity: name, file, model (no sweep behind it). */
static void
name_vehicle(zmp_vehicle_result *v, const zmp_config *c)
{
	snprintf(v->name, sizeof v->name, "%s", config_vehicle(c)->name);
	snprintf(v->file, sizeof v->file, "%s", config_path(c));
	snprintf(v->model, sizeof v->model, "%s", zmp_model_words[config_test(c)->model]);
}

int
batch_manoeuvres(const zmp_config *base, const zmp_config *var, const zmp_batch_options *o,
                 zmp_results *res, zmp_err *err)
{
	zmp_manoeuvre_set *s = calloc(1, sizeof *s);
	struct job jobs[2];
	pthread_t th;
	int i, n = var ? 2 : 1, threaded = 0;
	char what[256];

	if (s == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	res->manoeuvre = s;
	s->nvehicles = n;
	s->has_manoeuvre = o->manoeuvre != 0;
	s->has_tipup = o->tip_up;
	s->has_fmvss126 = o->fmvss126;
	res->has_variant = var != NULL;
	name_vehicle(&res->baseline, base);
	if (var)
		name_vehicle(&res->variant, var);
	memset(jobs, 0, sizeof jobs);
	for (i = 0; i < n; i++) {
		jobs[i].c = i ? var : base;
		jobs[i].o = o;
		jobs[i].m = &s->m[i];
		jobs[i].tip = &s->tip[i];
		jobs[i].fm = &s->fmvss126[i];
	}
	/* the variant beside the baseline: two cores, half the wait */
	if (n == 2 && o->nthreads != 1)
		threaded = pthread_create(&th, NULL, run_job, &jobs[1]) == 0;
	run_job(&jobs[0]);
	if (threaded)
		pthread_join(th, NULL);
	else if (n == 2)
		run_job(&jobs[1]);
	for (i = 0; i < n; i++)
		if (jobs[i].rc != 0) {
			*err = jobs[i].err;
			return -1;
		}
	for (i = 0; i < n; i++)   /* sis that never got there: said, not an error */
		if (s->has_manoeuvre && s->m[i].refused[0])
			fprintf(stderr, "zmptui: %s: %s\n", config_path(jobs[i].c), s->m[i].refused);
	if (!report_manoeuvre_finite(res, what, sizeof what))
		return zmp_err_set(err, ZMP_ECOMPUTE, "%s", what);
	return 0;
}

int
batch_manoeuvre_option(zmp_batch_options *o, const char *name)
{
	int k;

	if (name == NULL) {
		o->tip_up = 1;
		return -1;
	}
	k = manoeuvre_find(name);
	if (k < 0) {
		fprintf(stderr, "zmptui: --manoeuvre: '%s' is not one of sis, j-turn, fishhook, "
		        "sine-dwell, step, profile\n", name);
		return 2;
	}
	o->manoeuvre = k + 1;
	return -1;
}
