/* export.c - the design-review export folder (see export.h): which files,
 * in which order, in the C locale; the pieces are in export_int.h. */
#include "export/export_int.h"

#include <errno.h>
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Every file into X->tmp, stopping at the first failure; STEMS gets the
 * scripts to render.  Returns how many. */
static int
write_files(ex *x, const char **stems)
{
	const zmp_results *r = x->r;
	int nstems = 0;

	ex_write_points(x, "baseline.dat", "baseline sweep", &r->baseline);
	ex_write_measured(x);   /* measured.dat when a log is loaded */
	stems[nstems++] = "gain";
	stems[nstems++] = "phase";
	if (r->has_variant) {
		ex_write_points(x, "variant.dat", "variant sweep", &r->variant);
		if (r->delta.npoints > 0) {
			ex_write_delta(x);
			if (!x->failed)
				ex_write_delta_plot(x);
			stems[nstems++] = "delta";
		}
	}
	if (!x->failed)
		ex_write_bode(x, 0);
	if (!x->failed)
		ex_write_bode(x, 1);
	if (!x->failed) {   /* y_cop over y_zmp; the amplitude plots when computed */
		ex_write_cop_plot(x);
		stems[nstems++] = "cop";
	}
	if (!x->failed && ex_has_tyre_file(x)) {   /* doc/config.md §9 */
		ex_write_tyre_plot(x);
		stems[nstems++] = "tyre";
	}
	if (r->nfamily > 0 && !x->failed) {
		ex_write_family(x);
		stems[nstems++] = "family";
	}
	if (r->baseline.has_critical && !x->failed) {
		ex_write_critical(x);
		stems[nstems++] = "critical";
	}
	if (x->bt && !x->failed) {
		ex_write_trace_data(x);
		if (!x->failed)
			ex_write_trace_plot(x);
		stems[nstems++] = "trace";
	}
	if (r->manoeuvre && r->manoeuvre->has_manoeuvre && !x->failed) {
		ex_write_manoeuvre_data(x);
		if (!x->failed)
			ex_write_manoeuvre_plot(x);
		stems[nstems++] = "manoeuvre";
	}
	if (!x->failed)
		nstems = ex_write_design(x, stems, nstems);
	for (int i = 0; i < 2 && !x->failed; i++)
		if (x->cfg[i] && (i == 0 || r->has_variant))
			ex_write_params(x, i);
	if (!x->failed)
		ex_write_summary(x, 0);
	if (!x->failed)
		ex_write_summary(x, 1);
	if (!x->failed)
		ex_write_results(x, "results.csv", ZMP_FMT_CSV);
	if (!x->failed)
		ex_write_results(x, "results.json", ZMP_FMT_JSON);
	return nstems;
}

int
export_write(const export_options *o, const zmp_results *r, const zmp_trace *base_trace,
             const zmp_trace *var_trace, export_report *rep, zmp_err *err)
{
	char path[PATH_MAX], parent[PATH_MAX];
	const char *stems[EX_MAX_PLOTS];   /* the plots written (write_files) */
	int nstems;
	locale_t cloc, oldloc = (locale_t)0;
	ex x;

	memset(rep, 0, sizeof *rep);
	memset(&x, 0, sizeof x);
	if (ex_target_paths(o->dir, path, sizeof path, parent, sizeof parent, err) != 0 ||
	    ex_check_paths(o->dir, path, parent, o->force, err) < 0)
		return -1;
	if (r->baseline.npoints < 1)
		return zmp_err_set(err, ZMP_EINPUT, "export: no results to export");
	x.r = r;
	x.cfg[0] = o->config[0];
	x.cfg[1] = o->config[1];
	x.bt = base_trace && base_trace->n > 0 ? base_trace : NULL;
	x.vt = x.bt && r->has_variant && var_trace && var_trace->n > 0 ? var_trace : NULL;
	if (ex_make_tmp(&x, o->dir, path, err) != 0)
		return -1;
	rep->began = 1;   /* from here a failure is the export's (exit 1) */

	/* numbers in the C locale whatever the designer's LC_NUMERIC (the
	 * summaries' and titles' short formats; report/number.h sees to its
	 * own) */
	cloc = newlocale(LC_ALL_MASK, "C", (locale_t)0);
	if (cloc != (locale_t)0)
		oldloc = uselocale(cloc);
	nstems = write_files(&x, stems);
	if (cloc != (locale_t)0) {
		uselocale(oldloc);
		freelocale(cloc);
	}
	if (x.failed) {
		if (err)
			*err = x.err;
		ex_abort_tmp(&x);
		return -1;
	}
	if (o->render) {
		if (ex_render(o, &x, stems, nstems, rep, err) != 0) {
			ex_abort_tmp(&x);
			return -1;
		}
	} else {
		rep->gnuplot_missing = 1;
		ex_note_add(rep, "not rendered; ");
		ex_how_to_render(rep, o->dir);
	}
	/* on disk, then in place: the folder appears whole or not at all */
	if (ex_seal_tmp(&x, err) != 0 ||
	    ex_commit(&x, o->dir, path, parent, o->force, err) != 0) {
		ex_abort_tmp(&x);
		return -1;
	}
	snprintf(rep->dir, sizeof rep->dir, "%s", path);
	rep->nfiles = x.nfiles;
	return 0;
}
