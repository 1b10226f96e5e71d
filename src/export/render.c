/* render.c - running gnuplot over the export's scripts (see export.h). */
#include "export/export_int.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "export/gnuplot.h"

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

void
ex_note_add(export_report *rep, const char *fmt, ...)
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
			ex_note_add(rep, "\n    %.*s", (int)n, p);
		p += n;
		if (*p)
			p++;
	}
	if (c->truncated)
		ex_note_add(rep, "\n    ...");
}

void
ex_how_to_render(export_report *rep, const char *dir)
{
	ex_note_add(rep, "to render them: cd %s && gnuplot gain.gp (PNG); "
	         "gnuplot -e \"term='svg'\" gain.gp (or 'pdf'); likewise the other .gp files", dir);
}

/* Find gnuplot and ask it which of png, svg and pdf it can write (PNG and
 * SVG are expected, PDF is optional: pdfcairo, or the old pdf terminal).
 * Returns how many went into FMTS, 0 when there is nothing to render with
 * (REP says why). */
static int
probe_formats(const export_options *o, ex *x, char *gp, size_t gplen, const char **fmts,
              int timeout_ms, export_report *rep)
{
	int found = gp_find(o->gnuplot, gp, gplen);
	char *probe_argv[] = { gp, "-e", "print GPVAL_TERMINALS", NULL };
	gp_child probe;
	zmp_err e;
	int nf = 0;

	if (found != 0) {
		rep->gnuplot_missing = 1;
		if (found > 0)
			ex_note_add(rep, "rendering is off (ZMPTUI_GNUPLOT is empty): scripts and data "
			            "written; ");
		else
			ex_note_add(rep, "gnuplot not found (%s): scripts and data written; ",
			            strchr(gp, '/') ? gp : "looked for it in PATH; install gnuplot-nox");
		ex_how_to_render(rep, o->dir);
		return 0;
	}
	if (gp_spawn(&probe, gp, probe_argv, x->tmp, &e) != 0) {
		rep->render_failed = 1;
		ex_note_add(rep, "%s; ", e.msg);
		ex_how_to_render(rep, o->dir);
		return 0;
	}
	gp_wait(&probe, 1, timeout_ms);
	if (!gp_succeeded(&probe)) {
		rep->render_failed = 1;
		if (probe.timed_out)
			ex_note_add(rep, "%s timed out after %d s (killed)", gp, timeout_ms / 1000);
		else
			ex_note_add(rep, "%s failed:", gp);
		note_output(rep, &probe);
		return 0;
	}
	if (has_word(probe.out, "png") || has_word(probe.out, "pngcairo"))
		fmts[nf++] = "png";
	if (has_word(probe.out, "svg"))
		fmts[nf++] = "svg";
	if (has_word(probe.out, "pdfcairo") || has_word(probe.out, "pdf"))
		fmts[nf++] = "pdf";
	if (nf == 0) {
		rep->render_failed = 1;
		ex_note_add(rep, "%s has none of the png, svg and pdf terminals; ", gp);
		ex_how_to_render(rep, o->dir);
	}
	return nf;
}

/* One gnuplot per script, RENDER_AT_ONCE at a time (a wave is waited for
 * before the next starts); each renders every format in turn
 * ("-e term='png' gain.gp -e term='svg' gain.gp ..."); their failures and
 * warnings go into REP.  Every script written is rendered. */
#define RENDER_AT_ONCE 8

static void
run_wave(ex *x, const char *gp, const char *const *stems, int first, int nstems,
         const char **fmts, int nf, int timeout_ms, export_report *rep)
{
	gp_child kids[RENDER_AT_ONCE];
	int kid_stem[RENDER_AT_ONCE];
	char args[RENDER_AT_ONCE][6][96];
	char *argv[RENDER_AT_ONCE][1 + 3 * 3 + 1];
	int i, j, k, nk = 0;
	zmp_err e;

	for (j = 0; j < RENDER_AT_ONCE && first + j < nstems; j++) {
		int a = 0;
		i = first + j;
		argv[j][a++] = (char *)gp;
		for (k = 0; k < nf; k++) {
			snprintf(args[j][2 * k], sizeof args[j][0], "term='%s'", fmts[k]);
			snprintf(args[j][2 * k + 1], sizeof args[j][0], "%s.gp", stems[i]);
			argv[j][a++] = "-e";
			argv[j][a++] = args[j][2 * k];
			argv[j][a++] = args[j][2 * k + 1];
		}
		argv[j][a] = NULL;
		if (gp_spawn(&kids[nk], gp, argv[j], x->tmp, &e) != 0) {
			rep->render_failed = 1;
			ex_note_add(rep, "%s%s.gp: %s", rep->note[0] ? "\n" : "", stems[i], e.msg);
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
				ex_note_add(rep, "%sgnuplot timed out on %s.gp after %d s (killed)",
				            rep->note[0] ? "\n" : "", stems[i], timeout_ms / 1000);
			else
				ex_note_add(rep, "%sgnuplot failed on %s.gp:", rep->note[0] ? "\n" : "",
				            stems[i]);
			note_output(rep, &kids[k]);
		} else if (kids[k].len > 0) {
			ex_note_add(rep, "%sgnuplot warned on %s.gp:", rep->note[0] ? "\n" : "",
			            stems[i]);
			note_output(rep, &kids[k]);
		}
	}
}

static void
run_scripts(ex *x, const char *gp, const char *const *stems, int nstems, const char **fmts,
            int nf, int timeout_ms, export_report *rep)
{
	for (int first = 0; first < nstems; first += RENDER_AT_ONCE)
		run_wave(x, gp, stems, first, nstems, fmts, nf, timeout_ms, rep);
}

/* How an image of format FMT must end to be whole, trailing white space
 * aside (a file cut short by a full disk keeps its start but not this). */
static const char *
image_end(const char *fmt, size_t *len)
{
	/* the IEND chunk: length 0, type, CRC */
	static const char png_end[] = "\0\0\0\0IEND\xae\x42\x60\x82";

	if (strcmp(fmt, "png") == 0) {
		*len = sizeof png_end - 1;
		return png_end;
	}
	*len = strcmp(fmt, "pdf") == 0 ? 5 : 6;
	return strcmp(fmt, "pdf") == 0 ? "%%EOF" : "</svg>";
}

/* NULL if P (format FMT) is whole, else why not. */
static const char *
image_problem(const char *p, const char *fmt)
{
	char tail[64];
	size_t elen, n;
	const char *end = image_end(fmt, &elen);
	struct stat st;
	ssize_t got;
	int fd = open(p, O_RDONLY | O_CLOEXEC | O_NOFOLLOW);

	if (fd < 0)
		return "gnuplot did not write it";
	if (fstat(fd, &st) != 0 || st.st_size == 0) {
		close(fd);
		return "gnuplot left it empty";
	}
	n = st.st_size < (off_t)sizeof tail ? (size_t)st.st_size : sizeof tail;
	got = pread(fd, tail, n, st.st_size - (off_t)n);
	close(fd);
	if (got != (ssize_t)n)
		return "cannot read it back";
	if (strcmp(fmt, "png") != 0)   /* text formats may end with white space */
		while (n > 0 && (tail[n - 1] == '\n' || tail[n - 1] == '\r' ||
		                 tail[n - 1] == ' ' || tail[n - 1] == '\t'))
			n--;
	if (n < elen || memcmp(tail + n - elen, end, elen) != 0)
		return strcmp(fmt, "png") == 0 ? "cut short (no IEND chunk at its end)"
		     : strcmp(fmt, "pdf") == 0 ? "cut short (no %%EOF at its end)"
		                               : "cut short (no </svg> at its end)";
	return NULL;
}

/* Is the file system of folder P (nearly) full?  A torn image is then the
 * full disk's doing, and the message says so. */
static int
fs_full(const char *p)
{
	struct statvfs v;

	return statvfs(p, &v) == 0 && (unsigned long long)v.f_bavail * v.f_frsize < 65536;
}

/* What is there is what was rendered: every image of every script, whole;
 * the formats every script was rendered in.  0, or -1 with ERR naming the
 * first file missing or torn. */
static int
check_images(ex *x, const char *const *stems, int nstems, const char **fmts, int nf,
             export_report *rep, zmp_err *err)
{
	int i, k;

	rep->formats[0] = '\0';
	for (k = 0; k < nf; k++) {
		for (i = 0; i < nstems; i++) {
			char p[PATH_MAX + 64];
			const char *why;
			snprintf(p, sizeof p, "%s/%s.%s", x->tmp, stems[i], fmts[k]);
			if ((why = image_problem(p, fmts[k])) != NULL) {
				rep->render_failed = 1;
				return zmp_err_set(err, ZMP_ESYSTEM, "%s/%s.%s: %s%s%s", x->dir,
				                   stems[i], fmts[k], why, fs_full(x->tmp) ? ": " : "",
				                   fs_full(x->tmp) ? strerror(ENOSPC) : "");
			}
			rep->rendered++;
			x->nfiles++;
		}
		size_t n = strlen(rep->formats);
		snprintf(rep->formats + n, sizeof rep->formats - n, "%s%s", n ? " " : "", fmts[k]);
	}
	return 0;
}

/* gnuplot failed (REP->note has its words): ERR says so, on one line. */
static int
render_error(ex *x, const export_report *rep, zmp_err *err)
{
	char one[sizeof rep->note];
	size_t i;

	snprintf(one, sizeof one, "%s", rep->note);
	for (i = 0; one[i]; i++)
		if (one[i] == '\n' || one[i] == '\t')
			one[i] = ' ';
	return zmp_err_set(err, ZMP_ESYSTEM, "%s: rendering failed, nothing written: %s%s%s",
	                   x->dir, one, fs_full(x->tmp) ? ": " : "",
	                   fs_full(x->tmp) ? strerror(ENOSPC) : "");
}

int
ex_render(const export_options *o, ex *x, const char *const *stems, int nstems,
          export_report *rep, zmp_err *err)
{
	char gp[PATH_MAX];
	int timeout_ms = (o->timeout_s > 0 ? o->timeout_s : EXPORT_TIMEOUT_S) * 1000;
	const char *fmts[3];
	int nf = probe_formats(o, x, gp, sizeof gp, fmts, timeout_ms, rep);

	if (nf == 0)
		return rep->render_failed ? render_error(x, rep, err) : 0;
	run_scripts(x, gp, stems, nstems, fmts, nf, timeout_ms, rep);
	if (rep->render_failed)
		return render_error(x, rep, err);
	return check_images(x, stems, nstems, fmts, nf, rep, err);
}
