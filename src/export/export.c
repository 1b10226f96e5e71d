/* export.c - the design-review export folder (see export.h). */
#include "export/export.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <libgen.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "batch/output.h"
#include "export/gnuplot.h"
#include "core/units.h"

#ifndef PACKAGE_VERSION
#define PACKAGE_VERSION "unknown"
#endif

#define NUM "%.12g"
/* Okabe-Ito blue and vermillion: told apart by colour-blind readers too;
 * the glyphs differ as well, so colour is never the only difference. */
#define COL_BASE "#0072b2"
#define COL_VAR  "#d55e00"

/* One export in the making. */
typedef struct ex {
	char tmp[PATH_MAX + 16]; /* the temporary folder everything goes into */
	const zmp_results *r;
	const zmp_trace *bt, *vt;
	int nfiles;
	int failed;
	zmp_err err;
} ex;

static void
put_num(FILE *fp, double v)
{
	if (isfinite(v))
		fprintf(fp, NUM, output_nz(v));
	else
		fputs("NaN", fp);   /* gnuplot skips it; only a partial result has one */
}

/* ---- the target folder ------------------------------------------------ */

/* DIR without trailing slashes, a symbolic link to a folder resolved, and
 * its parent folder. */
static int
target_paths(const char *dir, char *path, size_t len, char *parent, size_t plen,
             zmp_err *err)
{
	struct stat st;
	size_t n;
	char tmp[PATH_MAX];

	if (dir == NULL || *dir == '\0')
		return zmp_err_set(err, ZMP_EINPUT, "export: no folder given");
	if (strlen(dir) >= len - 32)
		return zmp_err_set(err, ZMP_EINPUT, "export: folder name too long");
	snprintf(path, len, "%s", dir);
	n = strlen(path);
	while (n > 1 && path[n - 1] == '/')
		path[--n] = '\0';
	if (strcmp(path, "/") == 0 || strcmp(path, ".") == 0 || strcmp(path, "..") == 0 ||
	    (n >= 2 && strcmp(path + n - 2, "/.") == 0) ||
	    (n >= 3 && strcmp(path + n - 3, "/..") == 0))
		return zmp_err_set(err, ZMP_EINPUT, "%s: give the export folder by its own name", dir);
	if (lstat(path, &st) == 0 && S_ISLNK(st.st_mode) && stat(path, &st) == 0 &&
	    S_ISDIR(st.st_mode)) {
		if (realpath(path, tmp) == NULL || strlen(tmp) >= len - 32)
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", dir, strerror(errno));
		snprintf(path, len, "%s", tmp);
	}
	snprintf(tmp, sizeof tmp, "%s", path);
	snprintf(parent, plen, "%s", dirname(tmp));
	return 0;
}

/* 1 if folder PATH holds anything, 0 if empty, -1 on error. */
static int
dir_nonempty(const char *path)
{
	DIR *d = opendir(path);
	struct dirent *e;
	int any = 0;

	if (d == NULL)
		return -1;
	while ((e = readdir(d)) != NULL)
		if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
			any = 1;
			break;
		}
	closedir(d);
	return any;
}

/* 0: absent or empty; 1: non-empty and FORCE; -1 refused. */
static int
check_paths(const char *dir, const char *path, const char *parent, int force, zmp_err *err)
{
	struct stat st;
	int ne;

	if (lstat(path, &st) != 0) {
		if (errno != ENOENT)
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", dir, strerror(errno));
		if (stat(parent, &st) != 0 || !S_ISDIR(st.st_mode))
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: the folder %s does not exist",
			                   dir, parent);
		return 0;
	}
	if (!S_ISDIR(st.st_mode))
		return zmp_err_set(err, ZMP_EINPUT, "%s exists and is not a folder", dir);
	ne = dir_nonempty(path);
	if (ne < 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", dir, strerror(errno));
	if (ne && !force)
		return zmp_err_set(err, ZMP_EINPUT,
		    "%s exists and is not empty; force to replace it (--force, or :export! in "
		    "the designer)", dir);
	return ne;
}

int
export_check_target(const char *dir, int force, zmp_err *err)
{
	char path[PATH_MAX], parent[PATH_MAX];

	if (target_paths(dir, path, sizeof path, parent, sizeof parent, err) != 0)
		return -1;
	return check_paths(dir, path, parent, force, err) < 0 ? -1 : 0;
}

static int
rm_one(const char *p, const struct stat *st, int flag, struct FTW *ftw)
{
	(void)st;
	(void)flag;
	(void)ftw;
	return remove(p);
}

/* Remove a folder this module made (or renamed aside), without following
 * symbolic links in it. */
static void
rm_tree(const char *path)
{
	nftw(path, rm_one, 16, FTW_DEPTH | FTW_PHYS);
}

static void
fsync_dir(const char *path)
{
	int fd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
	if (fd >= 0) {
		fsync(fd);   /* best effort: the rename is what makes it atomic */
		close(fd);
	}
}

/* ---- files ------------------------------------------------------------ */

static FILE *
ex_open(ex *x, const char *name)
{
	char p[PATH_MAX + 64];
	FILE *fp;

	if (x->failed)
		return NULL;
	snprintf(p, sizeof p, "%s/%s", x->tmp, name);
	fp = fopen(p, "w");
	if (fp == NULL) {
		zmp_err_set(&x->err, ZMP_ESYSTEM, "%s: %s", p, strerror(errno));
		x->failed = 1;
	}
	return fp;
}

static void
ex_close(ex *x, FILE *fp, const char *name)
{
	int bad;

	if (fp == NULL)
		return;
	bad = fflush(fp) != 0 || ferror(fp) || fsync(fileno(fp)) != 0;
	if (fclose(fp) != 0)
		bad = 1;
	if (bad && !x->failed) {
		zmp_err_set(&x->err, ZMP_ESYSTEM, "%s/%s: write error: %s", x->tmp, name,
		            strerror(errno));
		x->failed = 1;
	}
	if (!bad)
		x->nfiles++;
}

/* ---- data files ------------------------------------------------------- */

static void
dat_header(FILE *fp, const char *what, const zmp_vehicle_result *v)
{
	char name[ZMP_NAME_MAX];

	gp_clean_text(name, sizeof name, v->name);
	fprintf(fp, "# zmptui %s - %s: %s\n", PACKAGE_VERSION, what, name);
}

static void
write_points(ex *x, const char *file, const char *what, const zmp_vehicle_result *v)
{
	FILE *fp = ex_open(x, file);
	int i;

	if (fp == NULL)
		return;
	dat_header(fp, what, v);
	fputs("# columns: 1 freq_hz  2 gain_db  3 phase_deg  4 lin_gain_db  5 lin_phase_deg"
	      "  6 margin  7 peak_margin  8 state (1 simulated, 0 analytic preview, 2 failed)\n",
	      fp);
	fputs("# freq_hz\tgain_db\tphase_deg\tlin_gain_db\tlin_phase_deg\tmargin\tpeak_margin\tstate\n",
	      fp);
	for (i = 0; i < v->npoints; i++) {
		const zmp_point *p = &v->points[i];
		double vals[] = { p->freq_hz, p->gain_db, p->phase_deg, p->lin_gain_db,
		                  p->lin_phase_deg, p->margin, p->peak_margin };
		size_t k;
		for (k = 0; k < sizeof vals / sizeof vals[0]; k++) {
			put_num(fp, vals[k]);
			fputc('\t', fp);
		}
		fprintf(fp, "%d\n", (int)p->state);
	}
	ex_close(x, fp, file);
}

static void
write_delta(ex *x)
{
	const zmp_delta *d = &x->r->delta;
	FILE *fp = ex_open(x, "delta.dat");
	int i;

	if (fp == NULL)
		return;
	fprintf(fp, "# zmptui %s - variant minus baseline, at the baseline's frequencies in the"
	        " overlap of the two bands\n", PACKAGE_VERSION);
	fputs("# columns: 1 freq_hz  2 delta_gain_db  3 delta_phase_deg\n", fp);
	for (i = 0; i < d->npoints; i++) {
		put_num(fp, d->points[i].freq_hz);
		fputc('\t', fp);
		put_num(fp, d->points[i].delta_gain_db);
		fputc('\t', fp);
		put_num(fp, d->points[i].delta_phase_deg);
		fputc('\n', fp);
	}
	ex_close(x, fp, "delta.dat");
}

static void
trace_block(FILE *fp, const char *what, const zmp_vehicle_result *v, const zmp_trace *tr,
            int index)
{
	int i;

	fprintf(fp, "# index %d: ", index);
	dat_header(fp, what, v);
	fprintf(fp, "# f = " NUM " Hz, correlation window " NUM " .. " NUM " s, T/2 = " NUM " m\n",
	        tr->freq_hz, tr->t_start, tr->t_end, tr->half_track);
	fputs("# t_s\tsteer_rad\ty_zmp_m\troll_rad\ta_y_m_s2\n", fp);
	for (i = 0; i < tr->n; i++) {
		put_num(fp, tr->t[i]);
		fputc('\t', fp);
		put_num(fp, tr->steer[i]);
		fputc('\t', fp);
		put_num(fp, tr->y_zmp[i]);
		fputc('\t', fp);
		put_num(fp, tr->roll[i]);
		fputc('\t', fp);
		put_num(fp, tr->a_y[i]);
		fputc('\n', fp);
	}
}

static void
write_trace_data(ex *x)
{
	FILE *fp = ex_open(x, "trace.dat");

	if (fp == NULL)
		return;
	fputs("# columns: 1 t_s (from the trim)  2 steer_rad (road wheel)  3 y_zmp_m (ISO, left +)"
	      "  4 roll_rad (suspension roll phi)  5 a_y_m_s2 (CG lateral acceleration)\n", fp);
	trace_block(fp, "baseline time history", &x->r->baseline, x->bt, 0);
	if (x->vt) {
		/* two blank lines: gnuplot's next "index" */
		fputs("\n\n", fp);
		trace_block(fp, "variant time history", &x->r->variant, x->vt, 1);
	}
	ex_close(x, fp, "trace.dat");
}

static void
write_results(ex *x, const char *file, zmp_format fmt)
{
	FILE *fp = ex_open(x, file);

	if (fp == NULL)
		return;
	if (output_results(fp, fmt, x->r) != 0 && !x->failed) {
		zmp_err_set(&x->err, ZMP_ESYSTEM, "%s/%s: write error", x->tmp, file);
		x->failed = 1;
	}
	ex_close(x, fp, file);
}

/* ---- gnuplot scripts -------------------------------------------------- */

/* The test conditions in a line, for titles: numbers we format, no user
 * text (it still goes through gp_put_string as part of a title). */
static void
conditions(char *buf, size_t len, const zmp_test *t)
{
	snprintf(buf, len, "U = %.4g m/s (%.4g km/h), steer amplitude %.3g deg, bank %.3g deg, "
	         "%.3g-%.3g Hz", t->speed, t->speed * 3.6, t->steer_amplitude / ZMP_DEG,
	         t->bank_angle / ZMP_DEG, t->f_min, t->f_max);
}

static int
same_test(const zmp_test *a, const zmp_test *b)
{
	return a->speed == b->speed && a->steer_amplitude == b->steer_amplitude &&
	       a->bank_angle == b->bank_angle && a->f_min == b->f_min && a->f_max == b->f_max;
}

/* Preamble: how to run it, and the terminal chosen on the command line. */
static void
gp_preamble(FILE *fp, const char *stem, const char *what, const char *data, int w, int h)
{
	fprintf(fp,
"# %s.gp - %s, written by zmptui %s for a design review.\n"
"#\n"
"# Render (in this folder; the data are read by relative path):\n"
"#   gnuplot %s.gp                      -> %s.png\n"
"#   gnuplot -e \"term='svg'\" %s.gp      -> %s.svg  (also 'pdf' and 'png')\n"
"#   gnuplot -e \"term='qt'\" %s.gp       -> a window (any gnuplot terminal name)\n"
"# Data: %s (columns named in their headers; SI units).\n"
"reset\n"
"set encoding utf8\n"
"if (!exists('term')) term = 'png'\n"
"if (term eq 'png') {\n"
"    if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
"        set terminal pngcairo size %d,%d noenhanced font 'Sans,10'\n"
"    } else {\n"
"        set terminal png size %d,%d noenhanced\n"
"    }\n"
"    set output '%s.png'\n"
"} else {\n"
"    if (term eq 'svg') {\n"
"        set terminal svg size %d,%d dynamic noenhanced font 'Sans,10' background '#ffffff'\n"
"        set output '%s.svg'\n"
"    } else {\n"
"        if (term eq 'pdf') {\n"
"            if (strstrt(GPVAL_TERMINALS, 'pdfcairo') > 0) {\n"
"                set terminal pdfcairo size %.2fin,%.2fin noenhanced font 'Sans,9'\n"
"            } else {\n"
"                set terminal pdf size %.2fin,%.2fin noenhanced\n"
"            }\n"
"            set output '%s.pdf'\n"
"        } else {\n"
"            eval('set terminal '.term)\n"
"            set termoption noenhanced\n"
"        }\n"
"    }\n"
"}\n"
"base_col = '" COL_BASE "'\n"
"var_col = '" COL_VAR "'\n",
	        stem, what, PACKAGE_VERSION, stem, stem, stem, stem, stem, data,
	        w, h, w, h, stem, w, h, stem, w / 150.0, h / 150.0, w / 150.0, h / 150.0, stem);
}

static void
gp_epilogue(FILE *fp)
{
	fputs("if (term eq 'png' || term eq 'svg' || term eq 'pdf') {\n"
	      "    set output\n"
	      "} else {\n"
	      "    if (term ne 'dumb') { pause mouse close }\n"
	      "}\n", fp);
}

/* set title '<line 1>'."\n".'<line 2>' */
static void
gp_title(FILE *fp, const char *cmd, const char *l1, const char *l2)
{
	fprintf(fp, "%s ", cmd);
	gp_put_string(fp, l1);
	if (l2 && *l2) {
		fputs(".\"\\n\".", fp);
		gp_put_string(fp, l2);
	}
	fputc('\n', fp);
}

static void
vehicles_line(char *buf, size_t len, const zmp_results *r)
{
	if (r->has_variant)
		snprintf(buf, len, "baseline: %s   variant: %s", r->baseline.name, r->variant.name);
	else
		snprintf(buf, len, "%s", r->baseline.name);
}

static void
conditions_line(char *buf, size_t len, const zmp_results *r)
{
	char a[256], b[256];

	conditions(a, sizeof a, &r->baseline.test);
	if (r->has_variant && !same_test(&r->baseline.test, &r->variant.test)) {
		conditions(b, sizeof b, &r->variant.test);
		snprintf(buf, len, "baseline %s; variant %s", a, b);
	} else {
		snprintf(buf, len, "%s", a);
	}
}

/* Where along the log-frequency axis F lies, 0 (left) .. 1 (right). */
static double
axis_pos(double f, double fmin, double fmax)
{
	if (!(f > 0) || !(fmax > fmin) || !(fmin > 0))
		return 0.5;
	return log(f / fmin) / log(fmax / fmin);
}

/* A label beside X (our own text): to its right, or to its left near the
 * right-hand edge so it stays inside the plot. */
static void
gp_label_at(FILE *fp, int tag, const char *text, const char *at, double pos, double dy,
            const char *col, const char *extra)
{
	fprintf(fp, "set label %d ", tag);
	gp_put_string(fp, text);
	fprintf(fp, " at %s %s%s offset char %g,%g tc rgb %s front\n", at,
	        pos > 0.7 ? "right" : "left", extra, pos > 0.7 ? -1.2 : 1.2, dy, col);
}

/* A marked point: a ring at (F, G) and a label beside it. */
static void
gp_mark(FILE *fp, int tag, const char *text, double f, double g, const char *col, double dy,
        double pos)
{
	char at[96];

	snprintf(at, sizeof at, NUM "," NUM, output_nz(f), output_nz(g));
	fprintf(fp, "set object %d circle at " NUM "," NUM " size screen 0.008 front fillstyle "
	        "empty border lc rgb %s lw 1.5\n", tag, output_nz(f), output_nz(g), col);
	gp_label_at(fp, tag, text, at, pos, dy, col, "");
}

/* Sweep plots: gain (column 2, analytic 4) or phase (3, analytic 5). */
static void
write_bode(ex *x, int phase)
{
	const zmp_results *r = x->r;
	const char *stem = phase ? "phase" : "gain";
	char l1[1400], l2[700], buf[128], file[32];
	FILE *fp;
	double fmin = r->baseline.test.f_min, fmax = r->baseline.test.f_max;
	int sim = phase ? 3 : 2, lin = phase ? 5 : 4;

	snprintf(file, sizeof file, "%s.gp", stem);
	fp = ex_open(x, file);
	if (fp == NULL)
		return;
	gp_preamble(fp, stem, phase ? "phase of y_zmp re steer over frequency"
	                            : "gain |y_zmp / steer| over frequency",
	            r->has_variant ? "baseline.dat, variant.dat" : "baseline.dat", 1000, 620);
	if (r->has_variant) {
		fmin = fmin < r->variant.test.f_min ? fmin : r->variant.test.f_min;
		fmax = fmax > r->variant.test.f_max ? fmax : r->variant.test.f_max;
	}
	/* three lines: what, who, under which conditions */
	fprintf(fp, "set title '%s'.\"\\n\".", phase ? "Phase of y_zmp / steer" :
	        "Rollover propensity: gain of y_zmp / steer");
	vehicles_line(l1, sizeof l1, r);
	conditions_line(l2, sizeof l2, r);
	gp_title(fp, "", l1, l2);
	fputs("set xlabel 'frequency, Hz'\n", fp);
	fprintf(fp, "set ylabel '%s'\n", phase ? "phase of y_zmp re steer, deg"
	                                     : "gain |y_zmp / steer|, dB re 1 m/rad");
	fprintf(fp, "set logscale x\nset xrange [" NUM ":" NUM "]\nset format x '%%g'\n", fmin, fmax);
	fputs("set mxtics 10\nset grid xtics mxtics ytics lc rgb '#d8d8d8'\n", fp);
	fputs("set key below maxrows 2\n", fp);
	if (phase)
		fputs("set ytics 45\n", fp);
	if (!phase) {
		/* the gain's features: notch and peak of each vehicle */
		const zmp_vehicle_result *vs[2] = { &r->baseline, &r->variant };
		int k, tag = 1;
		for (k = 0; k < (r->has_variant ? 2 : 1); k++) {
			const zmp_metrics *m = &vs[k]->metrics;
			const char *col = k ? "var_col" : "base_col";
			snprintf(buf, sizeof buf, "notch %.3g Hz, %.1f dB", m->notch_freq_hz, m->notch_gain_db);
			gp_mark(fp, tag++, buf, m->notch_freq_hz, m->notch_gain_db, col, -1.2,
			        axis_pos(m->notch_freq_hz, fmin, fmax));
			snprintf(buf, sizeof buf, "peak %.3g Hz, %.1f dB", m->peak_freq_hz, m->peak_gain_db);
			gp_mark(fp, tag++, buf, m->peak_freq_hz, m->peak_gain_db, col, 1.2,
			        axis_pos(m->peak_freq_hz, fmin, fmax));
		}
	}
	if (x->bt) {
		/* where the trace was taken, so the two figures read together */
		fprintf(fp, "set arrow 1 from " NUM ", graph 0 to " NUM ", graph 1 nohead dt 2 lc rgb '#808080'\n",
		        x->bt->freq_hz, x->bt->freq_hz);
		char at[64];
		snprintf(buf, sizeof buf, "trace %.3g Hz", x->bt->freq_hz);
		snprintf(at, sizeof at, NUM ", graph 0.04", x->bt->freq_hz);
		gp_label_at(fp, 20, buf, at, axis_pos(x->bt->freq_hz, fmin, fmax), 0, "'#606060'", "");
	}
	fprintf(fp, "plot 'baseline.dat' using 1:%d with linespoints lw 2 pt 7 ps 0.8 lc rgb base_col title ", sim);
	snprintf(l1, sizeof l1, "%s (simulated)", r->baseline.name);
	gp_put_string(fp, l1);
	fprintf(fp, ", \\\n     'baseline.dat' using 1:%d with lines dt 3 lw 1.5 lc rgb base_col title ", lin);
	snprintf(l1, sizeof l1, "%s (linear, analytic)", r->baseline.name);
	gp_put_string(fp, l1);
	if (r->has_variant) {
		fprintf(fp, ", \\\n     'variant.dat' using 1:%d with linespoints lw 2 pt 5 ps 0.8 lc rgb var_col title ", sim);
		snprintf(l1, sizeof l1, "%s (simulated)", r->variant.name);
		gp_put_string(fp, l1);
		fprintf(fp, ", \\\n     'variant.dat' using 1:%d with lines dt 3 lw 1.5 lc rgb var_col title ", lin);
		snprintf(l1, sizeof l1, "%s (linear, analytic)", r->variant.name);
		gp_put_string(fp, l1);
	}
	fputc('\n', fp);
	gp_epilogue(fp);
	ex_close(x, fp, file);
}

static void
write_delta_plot(ex *x)
{
	const zmp_results *r = x->r;
	const zmp_delta *d = &r->delta;
	char l1[1400], l2[700], buf[128];
	FILE *fp = ex_open(x, "delta.gp");
	const zmp_vehicle_result *vs[2] = { &r->baseline, &r->variant };
	int k;

	if (fp == NULL)
		return;
	gp_preamble(fp, "delta", "gain difference variant - baseline over frequency",
	            "delta.dat", 1000, 620);
	vehicles_line(l1, sizeof l1, r);
	snprintf(l2, sizeof l2, "delta dc %+.2f dB, delta notch gain %+.2f dB, notch %.3g -> %.3g Hz",
	         d->metrics.dc_gain_db, d->metrics.notch_gain_db,
	         r->baseline.metrics.notch_freq_hz, r->variant.metrics.notch_freq_hz);
	fputs("set title 'Gain difference, variant - baseline'.\"\\n\".", fp);
	gp_title(fp, "", l1, l2);
	fputs("set xlabel 'frequency, Hz'\nset ylabel 'delta gain, dB (variant - baseline)'\n", fp);
	fprintf(fp, "set logscale x\nset xrange [" NUM ":" NUM "]\nset format x '%%g'\n",
	        d->points[0].freq_hz, d->points[d->npoints - 1].freq_hz);
	fputs("set mxtics 10\nset grid xtics mxtics ytics lc rgb '#d8d8d8'\nset key below\n", fp);
	fputs("set xzeroaxis lt -1 lw 1\n", fp);
	for (k = 0; k < 2; k++) {
		const char *col = k ? "var_col" : "base_col";
		double f = vs[k]->metrics.notch_freq_hz;
		fprintf(fp, "set arrow %d from " NUM ", graph 0 to " NUM ", graph 1 nohead dt %d lw 1.5 lc rgb %s\n",
		        k + 1, f, f, k ? 4 : 2, col);
		char at[64];
		snprintf(buf, sizeof buf, "%s notch %.3g Hz", k ? "variant" : "baseline", f);
		snprintf(at, sizeof at, NUM ", graph %s", f, k ? "0.90" : "0.96");
		gp_label_at(fp, k + 1, buf, at, axis_pos(f, d->points[0].freq_hz,
		            d->points[d->npoints - 1].freq_hz), 0, col, "");
	}
	fputs("plot 'delta.dat' using 1:2 with linespoints lw 2 pt 9 ps 1 lc rgb '#000000' title ", fp);
	snprintf(l1, sizeof l1, "%s - %s", r->variant.name, r->baseline.name);
	gp_put_string(fp, l1);
	fputc('\n', fp);
	gp_epilogue(fp);
	ex_close(x, fp, "delta.gp");
}

/* Largest |y_zmp| inside the correlation window (a reading of the data
 * the core produced, no physics). */
static double
trace_peak(const zmp_trace *tr)
{
	double m = 0;
	int i;

	for (i = 0; i < tr->n; i++)
		if (tr->t[i] >= tr->t_start && fabs(tr->y_zmp[i]) > m)
			m = fabs(tr->y_zmp[i]);
	return m;
}

static void
write_trace_plot(ex *x)
{
	const zmp_results *r = x->r;
	const zmp_trace *bt = x->bt, *vt = x->vt;
	char head[64], l1[1400], l2[700];
	FILE *fp = ex_open(x, "trace.gp");
	static const struct { const char *ylabel, *using; } panel[4] = {
		{ "steer (road wheel), deg", "1:($2*180/pi)" },
		{ "y_zmp, m (left +)", "1:3" },
		{ "roll angle, deg", "1:($4*180/pi)" },
		{ "lateral acceleration, m/s^2", "1:5" },
	};
	int k;

	if (fp == NULL)
		return;
	gp_preamble(fp, "trace", "time histories at one frequency", "trace.dat (index 0 baseline,"
	            " index 1 variant)", 1000, 1100);
	snprintf(head, sizeof head, "Time histories at %.4g Hz", bt->freq_hz);
	vehicles_line(l1, sizeof l1, r);
	snprintf(l2, sizeof l2, "steer amplitude %.3g deg; shaded: %s correlation window; "
	         "max |y_zmp| there %.3g m = %.0f %% of T/2",
	         r->baseline.test.steer_amplitude / ZMP_DEG,
	         vt && (vt->t_start != bt->t_start || vt->t_end != bt->t_end) ? "the baseline's"
	                                                                        : "the",
	         trace_peak(bt),
	         100 * trace_peak(bt) / bt->half_track);
	if (vt) {
		size_t n = strlen(l2);
		snprintf(l2 + n, sizeof l2 - n, " (variant %.3g m = %.0f %%)", trace_peak(vt),
		         100 * trace_peak(vt) / vt->half_track);
	}
	/* fixed margins: the four panels line up whatever their keys */
	fputs("set multiplot layout 4,1 margins 0.09,0.97,0.06,0.88 spacing 0,0.045 title ", fp);
	gp_put_string(fp, head);
	fputs(".\"\\n\".", fp);
	gp_put_string(fp, l1);
	fputs(".\"\\n\".", fp);
	gp_put_string(fp, l2);
	fputc('\n', fp);
	fprintf(fp, "set object 1 rectangle from " NUM ", graph 0 to " NUM ", graph 1 behind "
	        "fillcolor rgb '#ebebeb' fillstyle solid 1.0 noborder\n", bt->t_start, bt->t_end);
	fputs("set grid xtics ytics lc rgb '#d8d8d8'\n", fp);
	fprintf(fp, "half_track = " NUM "\n", bt->half_track);
	if (vt)
		fprintf(fp, "var_half_track = " NUM "\n", vt->half_track);
	for (k = 0; k < 4; k++) {
		/* the vehicles' key once, above the panels; the wheel-lift key
		 * in the y_zmp panel */
		if (k == 0)
			fputs("set key at screen 0.5,0.915 center top horizontal\n", fp);
		else if (k == 1) {
			/* room above +-T/2 for the key, and all of the signal */
			double ym = 1.35 * bt->half_track;
			int i;
			for (i = 0; i < bt->n; i++)
				ym = fmax(ym, 1.1 * fabs(bt->y_zmp[i]));
			for (i = 0; vt && i < vt->n; i++)
				ym = fmax(ym, 1.1 * fabs(vt->y_zmp[i]));
			fprintf(fp, "set key inside right top opaque box\nset yrange [" NUM ":" NUM "]\n",
			        -ym, ym);
		} else if (k == 2) {
			fputs("unset key\nset autoscale y\n", fp);
		}
		else
			fputs("unset key\n", fp);
		fprintf(fp, "set ylabel '%s'\n", panel[k].ylabel);
		fprintf(fp, "%s\n", k == 3 ? "set xlabel 'time from the trim, s'" : "unset xlabel");
		fprintf(fp, "plot 'trace.dat' index 0 using %s with lines lw 2 lc rgb base_col ",
		        panel[k].using);
		if (k == 0) {
			fputs("title ", fp);
			gp_put_string(fp, r->baseline.name);
		} else {
			fputs("notitle", fp);
		}
		if (vt) {
			fprintf(fp, ", \\\n     'trace.dat' index 1 using %s with lines lw 2 dt 2 lc rgb var_col ",
			        panel[k].using);
			if (k == 0) {
				fputs("title ", fp);
				gp_put_string(fp, r->variant.name);
			} else {
				fputs("notitle", fp);
			}
		}
		if (k == 1) {
			/* the wheel-lift lines: |y_zmp| = T/2 */
			fputs(", \\\n     half_track with lines lw 1.5 dt 4 lc rgb '#000000' title "
			      "'wheel lift, +-T/2', \\\n     -half_track with lines lw 1.5 dt 4 lc rgb "
			      "'#000000' notitle", fp);
			if (vt && vt->half_track != bt->half_track)
				fputs(", \\\n     var_half_track with lines lw 1 dt 4 lc rgb var_col title "
				      "'variant +-T/2', \\\n     -var_half_track with lines lw 1 dt 4 lc rgb "
				      "var_col notitle", fp);
		}
		fputc('\n', fp);
	}
	fputs("unset multiplot\n", fp);
	gp_epilogue(fp);
	ex_close(x, fp, "trace.gp");
}

/* ---- summaries -------------------------------------------------------- */

typedef struct row {
	const char *key, *unit;
	double b, v;
} row;

static int
derived_rows(const zmp_vehicle_result *b, const zmp_vehicle_result *v, row *rw)
{
	const zmp_derived *d = &b->derived, *e = v ? &v->derived : &b->derived;
	int n = 0;

	rw[n++] = (row){ "mass", "kg", d->m, e->m };
	rw[n++] = (row){ "sprung_mass", "kg", d->ms, e->ms };
	rw[n++] = (row){ "cg_height", "m", d->h, e->h };
	rw[n++] = (row){ "h_s", "m", d->hs, e->hs };
	rw[n++] = (row){ "roll_inertia", "kg*m^2", d->Ixx, e->Ixx };
	rw[n++] = (row){ "roll_inertia_axis", "kg*m^2", d->IxxR, e->IxxR };
	rw[n++] = (row){ "pitch_inertia", "kg*m^2", d->Iyy, e->Iyy };
	rw[n++] = (row){ "yaw_inertia", "kg*m^2", d->Izz, e->Izz };
	rw[n++] = (row){ "product_inertia_xz", "kg*m^2", d->Ixz, e->Ixz };
	rw[n++] = (row){ "cg_to_front_axle", "m", d->a, e->a };
	rw[n++] = (row){ "cg_to_rear_axle", "m", d->b, e->b };
	rw[n++] = (row){ "ssf", "-", d->ssf, e->ssf };
	rw[n++] = (row){ "track_width", "m", d->T, e->T };
	rw[n++] = (row){ "sprung_cg_height", "m", d->zs, e->zs };
	return n;
}

static int
test_rows(const zmp_test *a, const zmp_test *b, row *rw)
{
	int n = 0;

	rw[n++] = (row){ "speed", "m/s", a->speed, b->speed };
	rw[n++] = (row){ "steer_amplitude", "deg", a->steer_amplitude / ZMP_DEG,
	                 b->steer_amplitude / ZMP_DEG };
	rw[n++] = (row){ "bank_angle", "deg", a->bank_angle / ZMP_DEG, b->bank_angle / ZMP_DEG };
	rw[n++] = (row){ "f_min", "Hz", a->f_min, b->f_min };
	rw[n++] = (row){ "f_max", "Hz", a->f_max, b->f_max };
	rw[n++] = (row){ "points", "-", a->points, b->points };
	rw[n++] = (row){ "settle", "periods", a->settle, b->settle };
	rw[n++] = (row){ "cycles", "periods", a->cycles, b->cycles };
	rw[n++] = (row){ "tolerance", "-", a->tolerance, b->tolerance };
	return n;
}

static const char *const metric_units[ZMP_NMETRICS] = {
	"dB", "dB", "Hz", "dB", "Hz", "Hz", "-", "m", "deg", "Hz"
};

static int
metric_rows(const zmp_results *r, row *rw)
{
	int i;

	for (i = 0; i < ZMP_NMETRICS; i++)
		rw[i] = (row){ zmp_metric_names[i], metric_units[i],
		               zmp_metric_get(&r->baseline.metrics, i),
		               r->has_variant ? zmp_metric_get(&r->variant.metrics, i) : 0 };
	return ZMP_NMETRICS;
}

/* Markdown: a name must render as text (no emphasis, no table break, no
 * HTML: a viewer of the summary must not run anything either). */
static void
md_text(FILE *fp, const char *s)
{
	const unsigned char *p = (const unsigned char *)s;

	for (; *p; p++) {
		if (*p == '<')
			fputs("&lt;", fp);
		else if (*p == '>')
			fputs("&gt;", fp);
		else if (*p == '&')
			fputs("&amp;", fp);
		else if (*p < 0x20 || *p == 0x7f)
			fputc(' ', fp);
		else if (strchr("\\`*_{}[]()#+-.!|~", *p))
			fprintf(fp, "\\%c", *p);
		else
			fputc(*p, fp);
	}
}

static void
fmt_num(char *buf, size_t len, double v)
{
	if (isfinite(v))
		snprintf(buf, len, "%.6g", output_nz(v));
	else
		snprintf(buf, len, "-");
}

static void
table(FILE *fp, int md, const row *rw, int n, int has_var, int with_delta)
{
	char b[32], v[32], d[32];
	int i;

	if (md) {
		fprintf(fp, "| key | unit | baseline |%s%s\n", has_var ? " variant |" : "",
		        has_var && with_delta ? " delta |" : "");
		fprintf(fp, "|---|---|--:|%s%s\n", has_var ? "--:|" : "",
		        has_var && with_delta ? "--:|" : "");
	} else {
		fprintf(fp, "  %-22s %-8s %14s", "key", "unit", "baseline");
		if (has_var)
			fprintf(fp, " %14s%s", "variant", with_delta ? "          delta" : "");
		fputc('\n', fp);
	}
	for (i = 0; i < n; i++) {
		fmt_num(b, sizeof b, rw[i].b);
		fmt_num(v, sizeof v, rw[i].v);
		fmt_num(d, sizeof d, rw[i].v - rw[i].b);
		if (md) {
			fprintf(fp, "| `%s` | %s | %s |", rw[i].key, rw[i].unit, b);
			if (has_var)
				fprintf(fp, " %s |", v);
			if (has_var && with_delta)
				fprintf(fp, " %s |", d);
			fputc('\n', fp);
		} else {
			fprintf(fp, "  %-22s %-8s %14s", rw[i].key, rw[i].unit, b);
			if (has_var)
				fprintf(fp, " %14s", v);
			if (has_var && with_delta)
				fprintf(fp, " %14s", d);
			fputc('\n', fp);
		}
	}
}

static void
heading(FILE *fp, int md, const char *h)
{
	if (md)
		fprintf(fp, "\n## %s\n\n", h);
	else
		fprintf(fp, "\n%s\n", h);
}

static void
text_line(FILE *fp, int md, const char *label, const char *s)
{
	char clean[4096];

	if (md) {
		fprintf(fp, "- %s: ", label);
		md_text(fp, s);
		fputc('\n', fp);
	} else {
		gp_clean_text(clean, sizeof clean, s);
		fprintf(fp, "  %-10s %s\n", label, clean);
	}
}

static void
eigen_lines(FILE *fp, int md, const char *who, const zmp_vehicle_result *v)
{
	int i;

	fprintf(fp, md ? "- %s:" : "  %-10s", who);
	for (i = 0; i < v->neig; i++) {
		fprintf(fp, "%s%.6g", i ? ", " : " ", output_nz(v->eig_re[i]));
		if (v->eig_im[i] != 0)
			fprintf(fp, " %c %.6gj", v->eig_im[i] < 0 ? '-' : '+', fabs(v->eig_im[i]));
		if (i == v->roll_mode)
			fputs(" (roll)", fp);
	}
	fputc('\n', fp);
}

static void
trace_lines(FILE *fp, int md, const char *who, const zmp_trace *tr)
{
	double pk = trace_peak(tr);

	fprintf(fp, md ? "- %s: " : "  %-10s ", who);
	fprintf(fp, "window %.6g .. %.6g s; max |y_zmp| there %.4g m = %.1f %% of T/2 = %.4g m\n",
	        tr->t_start, tr->t_end, pk, 100 * pk / tr->half_track, tr->half_track);
}

static void
write_summary(ex *x, int md)
{
	const zmp_results *r = x->r;
	const char *file = md ? "summary.md" : "summary.txt";
	FILE *fp = ex_open(x, file);
	row rw[32];
	int n, hv = r->has_variant, k;
	const zmp_vehicle_result *vs[2] = { &r->baseline, &r->variant };

	if (fp == NULL)
		return;
	if (md)
		fprintf(fp, "# zmptui design-review export\n\nWritten by zmptui %s. "
		        "Rollover propensity by the Zero-Moment Point in the frequency domain "
		        "(Lapapong & Brennan, eq. 3): the gain of steer -> y_zmp; a wheel lifts when "
		        "|y_zmp| reaches half the track.\n", PACKAGE_VERSION);
	else
		fprintf(fp, "zmptui design-review export (zmptui %s)\n\nRollover propensity by the "
		        "Zero-Moment Point in the frequency domain\n(Lapapong & Brennan, eq. 3): the "
		        "gain of steer -> y_zmp; a wheel lifts when\n|y_zmp| reaches half the track.\n",
		        PACKAGE_VERSION);
	heading(fp, md, "Vehicles");
	for (k = 0; k < (hv ? 2 : 1); k++) {
		text_line(fp, md, k ? "variant" : "baseline", vs[k]->name);
		text_line(fp, md, "file", vs[k]->file[0] ? vs[k]->file : "(not saved)");
		if (vs[k]->nsimulated < vs[k]->npoints) {
			char buf[160];
			snprintf(buf, sizeof buf, "only %d of %d points simulated; the others are the "
			         "analytic preview (state 0 in the .dat files)", vs[k]->nsimulated,
			         vs[k]->npoints);
			text_line(fp, md, "NOTE", buf);
		}
		if (vs[k]->error[0])
			text_line(fp, md, "error", vs[k]->error);
	}
	heading(fp, md, "Test conditions");
	n = test_rows(&r->baseline.test, hv ? &r->variant.test : &r->baseline.test, rw);
	table(fp, md, rw, n, hv, 0);
	fputs(md ? "\nSpacing: " : "  spacing: ", fp);
	fprintf(fp, "%s", r->baseline.test.spacing == ZMP_SPACING_LINEAR ? "linear" : "log");
	if (hv)
		fprintf(fp, " / %s", r->variant.test.spacing == ZMP_SPACING_LINEAR ? "linear" : "log");
	fputc('\n', fp);
	heading(fp, md, "Derived values (payloads folded in; SI)");
	n = derived_rows(&r->baseline, hv ? &r->variant : NULL, rw);
	table(fp, md, rw, n, hv, 1);
	heading(fp, md, "Eigenvalues of M^-1 A (1/s)");
	eigen_lines(fp, md, "baseline", &r->baseline);
	if (hv)
		eigen_lines(fp, md, "variant", &r->variant);
	heading(fp, md, hv ? "Metrics (delta = variant - baseline)" : "Metrics");
	n = metric_rows(r, rw);
	table(fp, md, rw, n, hv, 1);
	if (x->bt) {
		char h[96];
		snprintf(h, sizeof h, "Time trace at %.6g Hz", x->bt->freq_hz);
		heading(fp, md, h);
		trace_lines(fp, md, "baseline", x->bt);
		if (x->vt)
			trace_lines(fp, md, "variant", x->vt);
	}
	heading(fp, md, "Files");
	fprintf(fp, "%sgain.gp, phase.gp%s%s: gnuplot scripts; baseline.dat%s%s%s: their data "
	        "(columns in the headers)\n", md ? "- " : "  ", hv && r->delta.npoints ? ", delta.gp" : "",
	        x->bt ? ", trace.gp" : "", hv ? ", variant.dat" : "",
	        hv && r->delta.npoints ? ", delta.dat" : "", x->bt ? ", trace.dat" : "");
	fprintf(fp, "%sresults.csv, results.json: the full results, as zmptui --batch prints them\n",
	        md ? "- " : "  ");
	fprintf(fp, "%sTo render (in this folder): gnuplot gain.gp -> gain.png; "
	        "gnuplot -e \"term='svg'\" gain.gp -> gain.svg (or 'pdf')\n", md ? "- " : "  ");
	ex_close(x, fp, file);
}

/* ---- rendering -------------------------------------------------------- */

/* Is WORD one of the white-space separated words of LIST? */
static int
has_word(const char *list, const char *word)
{
	size_t n = strlen(word);
	const char *p = list;

	while ((p = strstr(p, word)) != NULL) {
		if ((p == list || p[-1] == ' ' || p[-1] == '\n' || p[-1] == '\t') &&
		    (p[n] == '\0' || p[n] == ' ' || p[n] == '\n' || p[n] == '\t'))
			return 1;
		p += n;
	}
	return 0;
}

static void
note_add(export_report *rep, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

static void
note_add(export_report *rep, const char *fmt, ...)
{
	size_t n = strlen(rep->note);
	va_list ap;

	if (n + 1 >= sizeof rep->note)
		return;
	va_start(ap, fmt);
	vsnprintf(rep->note + n, sizeof rep->note - n, fmt, ap);
	va_end(ap);
}

/* gnuplot's output, trimmed, each line indented, for a message. */
static void
note_output(export_report *rep, const gp_child *c)
{
	const char *p = c->out;

	while (*p == '\n' || *p == ' ')
		p++;
	while (*p) {
		const char *e = strchr(p, '\n');
		size_t n = e ? (size_t)(e - p) : strlen(p);
		if (n > 0)
			note_add(rep, "\n    %.*s", (int)n, p);
		p += n;
		if (*p)
			p++;
	}
	if (c->truncated)
		note_add(rep, "\n    ...");
}

static void
how_to_render(export_report *rep, const char *dir)
{
	note_add(rep, "to render them: cd %s && gnuplot gain.gp (PNG); "
	         "gnuplot -e \"term='svg'\" gain.gp (or 'pdf'); likewise the other .gp files", dir);
}

static void
render(const export_options *o, ex *x, const char *const *stems, int nstems,
       export_report *rep)
{
	char gp[PATH_MAX];
	int found = gp_find(o->gnuplot, gp, sizeof gp);
	int timeout_ms = (o->timeout_s > 0 ? o->timeout_s : EXPORT_TIMEOUT_S) * 1000;
	char *probe_argv[] = { gp, "-e", "print GPVAL_TERMINALS", NULL };
	const char *fmts[3];
	gp_child kids[8], probe;
	int kid_stem[8];
	char args[8][16][32];
	char *argv[8][16];
	int nf = 0, i, k, nk = 0;
	zmp_err e;

	if (found != 0) {
		rep->gnuplot_missing = 1;
		if (found > 0)
			note_add(rep, "rendering is off (ZMPTUI_GNUPLOT is empty): scripts and data "
			         "written; ");
		else
			note_add(rep, "gnuplot not found (%s): scripts and data written; ",
			         strchr(gp, '/') ? gp : "looked for it in PATH; install gnuplot-nox");
		how_to_render(rep, o->dir);
		return;
	}
	/* which terminals this gnuplot has: PNG and SVG are expected, PDF is
	 * optional (pdfcairo, or the old pdf terminal) */
	if (gp_spawn(&probe, gp, probe_argv, x->tmp, &e) != 0) {
		rep->render_failed = 1;
		note_add(rep, "%s; ", e.msg);
		how_to_render(rep, o->dir);
		return;
	}
	gp_wait(&probe, 1, timeout_ms);
	if (!gp_succeeded(&probe)) {
		rep->render_failed = 1;
		if (probe.timed_out)
			note_add(rep, "%s timed out after %d s (killed)", gp, timeout_ms / 1000);
		else
			note_add(rep, "%s failed:", gp);
		note_output(rep, &probe);
		return;
	}
	if (has_word(probe.out, "png") || has_word(probe.out, "pngcairo"))
		fmts[nf++] = "png";
	if (has_word(probe.out, "svg"))
		fmts[nf++] = "svg";
	if (has_word(probe.out, "pdfcairo") || has_word(probe.out, "pdf"))
		fmts[nf++] = "pdf";
	if (nf == 0) {
		rep->render_failed = 1;
		note_add(rep, "%s has none of the png, svg and pdf terminals; ", gp);
		how_to_render(rep, o->dir);
		return;
	}
	/* one gnuplot per script, all at once; each renders every format in
	 * turn ("-e term='png' gain.gp -e term='svg' gain.gp ...") */
	for (i = 0; i < nstems && i < 8; i++) {
		int a = 0;
		argv[i][a++] = gp;
		for (k = 0; k < nf; k++) {
			snprintf(args[i][2 * k], sizeof args[i][0], "term='%s'", fmts[k]);
			snprintf(args[i][2 * k + 1], sizeof args[i][0], "%s.gp", stems[i]);
			argv[i][a++] = "-e";
			argv[i][a++] = args[i][2 * k];
			argv[i][a++] = args[i][2 * k + 1];
		}
		argv[i][a] = NULL;
		if (gp_spawn(&kids[nk], gp, argv[i], x->tmp, &e) != 0) {
			rep->render_failed = 1;
			note_add(rep, "%s%s.gp: %s", rep->note[0] ? "\n" : "", stems[i], e.msg);
			continue;
		}
		kid_stem[nk++] = i;
	}
	gp_wait(kids, nk, timeout_ms);
	for (k = 0; k < nk; k++) {
		i = kid_stem[k];
		if (!gp_succeeded(&kids[k])) {
			rep->render_failed = 1;
			if (kids[k].timed_out)
				note_add(rep, "%sgnuplot timed out on %s.gp after %d s (killed)",
				         rep->note[0] ? "\n" : "", stems[i], timeout_ms / 1000);
			else
				note_add(rep, "%sgnuplot failed on %s.gp:", rep->note[0] ? "\n" : "",
				         stems[i]);
			note_output(rep, &kids[k]);
		} else if (kids[k].len > 0) {
			note_add(rep, "%sgnuplot warned on %s.gp:", rep->note[0] ? "\n" : "", stems[i]);
			note_output(rep, &kids[k]);
		}
	}
	/* what is there is what was rendered */
	rep->formats[0] = '\0';
	for (k = 0; k < nf; k++) {
		int all = 1;
		for (i = 0; i < nstems; i++) {
			char p[PATH_MAX + 64];
			struct stat st;
			snprintf(p, sizeof p, "%s/%s.%s", x->tmp, stems[i], fmts[k]);
			if (stat(p, &st) == 0 && st.st_size > 0) {
				rep->rendered++;
				x->nfiles++;
			} else {
				all = 0;
			}
		}
		if (all) {
			size_t n = strlen(rep->formats);
			snprintf(rep->formats + n, sizeof rep->formats - n, "%s%s", n ? " " : "", fmts[k]);
		} else if (!rep->render_failed) {
			rep->render_failed = 1;
			note_add(rep, "%sgnuplot wrote no %s for some scripts", rep->note[0] ? "\n" : "",
			         fmts[k]);
		}
	}
}

/* ---- putting it in place ---------------------------------------------- */

/* Checked again here: the folder may have changed while we wrote. */
static int
commit(ex *x, const char *dir, const char *path, const char *parent, int force, zmp_err *err)
{
	char old[PATH_MAX + 16];
	int st = check_paths(dir, path, parent, force, err);

	if (st < 0)
		return -1;
	if (st == 0) {
		/* absent, or an empty folder: rename() replaces an empty folder */
		if (rename(x->tmp, path) != 0)
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", dir, strerror(errno));
	} else {
		/* forced over a full folder: old aside, new in, old removed */
		snprintf(old, sizeof old, "%s.oldXXXXXX", path);
		if (mkdtemp(old) == NULL)
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", old, strerror(errno));
		if (rename(path, old) != 0) {
			int e = errno;
			rmdir(old);
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot move it aside: %s", dir,
			                   strerror(e));
		}
		if (rename(x->tmp, path) != 0) {
			int e = errno;
			if (rename(old, path) != 0)
				return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s; the old export is in %s",
				                   dir, strerror(e), old);
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", dir, strerror(e));
		}
		rm_tree(old);
	}
	fsync_dir(parent);
	return 0;
}

int
export_write(const export_options *o, const zmp_results *r, const zmp_trace *base_trace,
             const zmp_trace *var_trace, export_report *rep, zmp_err *err)
{
	char path[PATH_MAX], parent[PATH_MAX];
	const char *stems[4];
	int nstems = 0, rc = 0;
	locale_t cloc, oldloc = (locale_t)0;
	mode_t um;
	ex x;

	memset(rep, 0, sizeof *rep);
	memset(&x, 0, sizeof x);
	if (target_paths(o->dir, path, sizeof path, parent, sizeof parent, err) != 0 ||
	    check_paths(o->dir, path, parent, o->force, err) < 0)
		return -1;
	if (r->baseline.npoints < 1)
		return zmp_err_set(err, ZMP_EINPUT, "export: no results to export");
	x.r = r;
	x.bt = base_trace && base_trace->n > 0 ? base_trace : NULL;
	x.vt = x.bt && r->has_variant && var_trace && var_trace->n > 0 ? var_trace : NULL;

	snprintf(x.tmp, sizeof x.tmp, "%s.tmpXXXXXX", path);
	if (mkdtemp(x.tmp) == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot create %s: %s", o->dir, x.tmp,
		                   strerror(errno));
	/* mkdtemp makes it 0700; the export should look like any new folder.
	 * umask() can only be read by setting it: set it straight back. */
	um = umask(022);
	umask(um);
	chmod(x.tmp, 0777 & ~um);

	/* numbers in the C locale whatever the designer's LC_NUMERIC */
	cloc = newlocale(LC_ALL_MASK, "C", (locale_t)0);
	if (cloc != (locale_t)0)
		oldloc = uselocale(cloc);

	write_points(&x, "baseline.dat", "baseline sweep", &r->baseline);
	stems[nstems++] = "gain";
	stems[nstems++] = "phase";
	if (r->has_variant) {
		write_points(&x, "variant.dat", "variant sweep", &r->variant);
		if (r->delta.npoints > 0) {
			write_delta(&x);
			if (!x.failed)
				write_delta_plot(&x);
			stems[nstems++] = "delta";
		}
	}
	if (!x.failed)
		write_bode(&x, 0);
	if (!x.failed)
		write_bode(&x, 1);
	if (x.bt && !x.failed) {
		write_trace_data(&x);
		if (!x.failed)
			write_trace_plot(&x);
		stems[nstems++] = "trace";
	}
	if (!x.failed)
		write_summary(&x, 0);
	if (!x.failed)
		write_summary(&x, 1);
	if (!x.failed)
		write_results(&x, "results.csv", ZMP_FMT_CSV);
	if (!x.failed)
		write_results(&x, "results.json", ZMP_FMT_JSON);

	if (cloc != (locale_t)0) {
		uselocale(oldloc);
		freelocale(cloc);
	}
	if (x.failed) {
		if (err)
			*err = x.err;
		rm_tree(x.tmp);
		return -1;
	}
	if (o->render)
		render(o, &x, stems, nstems, rep);
	else {
		rep->gnuplot_missing = 1;
		note_add(rep, "not rendered; ");
		how_to_render(rep, o->dir);
	}
	if (commit(&x, o->dir, path, parent, o->force, err) != 0) {
		rm_tree(x.tmp);
		return -1;
	}
	snprintf(rep->dir, sizeof rep->dir, "%s", path);
	rep->nfiles = x.nfiles;
	return rc;
}
