/* main.c - parse the command line and pick a front end.  Nothing else.
 *
 * Every option is one row of opts[] below: its name, short form, argument,
 * the modes it is allowed in, the mode it selects and its help lines.  The
 * getopt table, --help and the check of what goes together are made from
 * those rows (one loop, check_modes), so adding an option is one row and
 * one case in take_option (doc/architecture.md §2.3). */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "batch/batch.h"
#include "batch/design_run.h"
#include "batch/study_run.h"
#include "core/base/datadir.h"
#include "core/base/units.h"
#include "core/analysis/analysis.h"
#include "core/analysis/sweep.h"
#include "core/model/tyrecurve.h"
#include "report/results_out.h"
#include "report/version.h"
#include "tui/tui.h"

/* ---- the option table ------------------------------------------------ */

/* What a command line asks for: one mode, chosen by the options that
 * select one (--batch alone: the sweep; none: the designer). */
enum {
	M_DESIGNER = 1 << 0,   /* no --batch: the interactive designer */
	M_SWEEP = 1 << 1,      /* --batch: the sweep (doc/output.md §2) */
	M_CHECK = 1 << 2,      /* --check */
	M_TRACE = 1 << 3,      /* --batch --trace FREQ */
	M_MANOEUVRE = 1 << 4,  /* --batch --manoeuvre NAME, --tip-up */
	M_SENS = 1 << 5,       /* --batch --sensitivity */
	M_OPT = 1 << 6,        /* --batch --optimise */
	M_FIT = 1 << 7,        /* --batch --fit */
	M_LISTKEYS = 1 << 8,   /* --list-keys */
	M_STUDY = 1 << 9,      /* --study S */
	M_COLLECT = 1 << 10,   /* --collect DIR */
	M_FMVSS = 1 << 11,     /* --batch --fmvss126 */
	M_TYRE = 1 << 12,      /* --batch --tyre-curve */
	M_NEEDS_BATCH = M_TRACE | M_MANOEUVRE | M_SENS | M_OPT | M_FIT | M_FMVSS | M_TYRE,
	M_BATCH = M_SWEEP | M_CHECK | M_NEEDS_BATCH,
	M_DESIGN = M_SENS | M_OPT | M_FIT,
	M_ANY = (1 << 13) - 1
};

/* The options, by row of opts[] (same order). */
enum {
	O_LOAD, O_VARIANT, O_BATCH, O_CHECK, O_SET, O_FORMAT, O_OUTPUT, O_JOBS, O_TRACE,
	O_EXPORT, O_FORCE, O_AMPLITUDES, O_CRITICAL, O_MEASURED, O_MANOEUVRE, O_TIP_UP,
	O_FMVSS126, O_TYRE_CURVE, O_FZ, O_CAMBER,
	O_ASCII, O_LIST_KEYS, O_STUDY, O_FULL, O_LIST, O_CASE, O_CASES, O_COLLECT, O_METRIC,
	O_OVER,
	O_SENSITIVITY, O_SIMULATED, O_OPTIMISE, O_FREE, O_CONSTRAINT, O_BAND,
	O_WRITE_VARIANT, O_FIT, O_MAX_ITER, O_HELP, O_VERSION, NOPTS
};

typedef struct optdef {
	const char *name;      /* --NAME */
	char shortopt;         /* -C, or 0 */
	const char *arg;       /* its argument as --help shows it; NULL: none */
	unsigned modes;        /* the modes it is allowed in */
	unsigned selects;      /* the mode it chooses; 0: none */
	const char *help;      /* its help, lines separated by '\n' */
} optdef;

/* In --help's order.  A new option: a row here (its O_ name in the enum
 * above at the same place) and its case in take_option. */
static const optdef opts[NOPTS] = {
	[O_LOAD] = { "load", 'l', "FILE", M_DESIGNER | M_BATCH | M_LISTKEYS, 0,
	  "baseline vehicle (.cfg); a bare name that is not a\n"
	  "file is looked up among the bundled examples" },
	[O_VARIANT] = { "variant", 0, "FILE",
	  M_DESIGNER | M_SWEEP | M_CHECK | M_TRACE | M_MANOEUVRE | M_FMVSS,
	  0, "variant vehicle to compare against the baseline" },
	[O_BATCH] = { "batch", 'b', NULL, M_BATCH, M_SWEEP,
	  "run without a terminal, print the results" },
	[O_CHECK] = { "check", 0, NULL, M_CHECK, M_CHECK,
	  "validate and print the derived values only" },
	[O_SET] = { "set", 's', "KEY=VALUE", M_BATCH, 0,
	  "override a baseline key (mass=2600kg, speed=30m/s,\n"
	  "payload.rack.mass=800kg) or change it by a share\n"
	  "of its value (mass=+10%, cg_height=-5%); repeatable;\n"
	  "a variant that includes the baseline's file follows\n"
	  "them for the keys it does not set itself" },
	[O_FORMAT] = { "format", 'f', "FMT", M_BATCH | M_COLLECT, 0,
	  "tsv (default), csv or json" },
	[O_OUTPUT] = { "output", 'o', "FILE", M_BATCH | M_STUDY | M_COLLECT, 0,
	  "write the results to FILE (atomically)" },
	[O_JOBS] = { "jobs", 'j', "N", M_ANY & ~M_LISTKEYS, 0,
	  "worker threads (default: one per online processor)" },
	[O_TRACE] = { "trace", 0, "FREQ", M_TRACE, M_TRACE,
	  "print the time history at FREQ (Hz, or with a unit:\n"
	  "1.2Hz, 7.5rad/s) instead of the sweep: t, steer,\n"
	  "y_zmp, roll, a_y in SI; --trace chirp: a chirp\n"
	  "test's whole record" },
	[O_EXPORT] = { "export", 0, "DIR", M_SWEEP | M_TRACE | M_MANOEUVRE | M_DESIGN | M_COLLECT, 0,
	  "also write a design-review export to the new folder\n"
	  "DIR: gnuplot scripts and data, plots rendered when\n"
	  "gnuplot is found, summaries; its time trace is at\n"
	  "--trace FREQ, else at the baseline's critical_freq_hz" },
	[O_FORCE] = { "force", 0, NULL,
	  M_SWEEP | M_TRACE | M_MANOEUVRE | M_DESIGN | M_STUDY | M_COLLECT, 0,
	  "let --export replace a DIR that is not empty" },
	[O_AMPLITUDES] = { "amplitudes", 0, "LIST", M_SWEEP, 0,
	  "also sweep the baseline at each steer amplitude of\n"
	  "LIST (degrees, 1,2,4,8): a family, JSON only" },
	[O_CRITICAL] = { "critical", 0, NULL, M_SWEEP | M_STUDY, 0,
	  "also find the steer amplitude that lifts a wheel at\n"
	  "each frequency, by full simulations (both criteria;\n"
	  "with --study, for each case)" },
	[O_MEASURED] = { "measured", 0, "LOG", M_SWEEP | M_FIT, 0,
	  "also estimate steer -> y_zmp from a measured log (CSV\n"
	  "with units, doc/config.md §7) on the baseline's grid:\n"
	  "Welch H1 with coherence, beside the model's sweep" },
	[O_MANOEUVRE] = { "manoeuvre", 0, "NAME", M_MANOEUVRE, M_MANOEUVRE,
	  "run one steer manoeuvre instead of the sweep: sis,\n"
	  "j-turn, fishhook, sine-dwell, step or profile\n"
	  "([manoeuvre NAME] keys); prints its history at\n"
	  "100 Hz and, in JSON, the first wheel lift and the\n"
	  "ZMP margin" },
	[O_TIP_UP] = { "tip-up", 0, NULL, M_MANOEUVRE, M_MANOEUVRE,
	  "the fishhook at 35, 40, 45, 47.5 and 50 mph: the\n"
	  "lowest entry speed that lifts a wheel" },
	[O_FMVSS126] = { "fmvss126", 0, NULL, M_FMVSS, M_FMVSS,
	  "FMVSS 126's sine-with-dwell series from 1.5 A (A: the\n"
	  "handwheel angle of 0.3 g in sis): yaw-rate ratios,\n"
	  "lateral displacement, pass/fail (the model has no ESC)" },
	[O_TYRE_CURVE] = { "tyre-curve", 0, NULL, M_TYRE, M_TYRE,
	  "print each axle's tyre force over slip (-20 to 20\n"
	  "deg) in its .tir file's ISO-W axes instead of the\n"
	  "sweep, at 0.5, 1, 1.5 x the static wheel load" },
	[O_FZ] = { "fz", 0, "LIST", M_TYRE, 0,
	  "with --tyre-curve: the loads (N, or with a unit)" },
	[O_CAMBER] = { "camber", 0, "LIST", M_TYRE, 0,
	  "with --tyre-curve: the cambers (deg, ISO-W; default 0)" },
	[O_ASCII] = { "ascii", 0, NULL, M_DESIGNER, 0,
	  "no braille or other non-ASCII glyphs in the designer" },
	[O_LIST_KEYS] = { "list-keys", 0, NULL, M_LISTKEYS, M_LISTKEYS,
	  "print the keys --set takes for --load FILE (without:\n"
	  "those every file has), one a line, and exit" },
	[O_STUDY] = { "study", 0, "S", M_STUDY, M_STUDY,
	  "a study file (many variants of one base config,\n"
	  "doc/studies.md): --list its cases, or run them\n"
	  "into --output DIR (a shard file of results per\n"
	  "worker), skipping complete cases unless --force" },
	[O_FULL] = { "full", 0, NULL, M_STUDY, 0,
	  "with --study: also a folder per case (its config,\n"
	  "results JSON or error), e.g. --case N --full" },
	[O_LIST] = { "list", 0, NULL, M_STUDY, 0,
	  "print the study's cases (number and settings)" },
	[O_CASE] = { "case", 0, "N", M_STUDY, 0,
	  "run case N only (from 0, as Slurm array task IDs\n"
	  "and HTCondor's $(Process) count)" },
	[O_CASES] = { "cases", 0, "A-B", M_STUDY, 0,
	  "run cases A to B (B past the last case stops there)" },
	[O_COLLECT] = { "collect", 0, "DIR", M_COLLECT, M_COLLECT,
	  "one table of a study folder's cases in case order:\n"
	  "settings, metrics, status (ok, failed, missing)" },
	[O_METRIC] = { "metric", 0, "M", M_COLLECT, 0,
	  "with --collect DIR --export OUT: the metric of the\n"
	  "carpet and of the effects' ranking\n"
	  "(peak_gain_refined_db)" },
	[O_OVER] = { "over", 0, "K1,K2", M_COLLECT, 0,
	  "the carpet's two keys (default: the first two)" },
	[O_SENSITIVITY] = { "sensitivity", 0, NULL, M_SENS, M_SENS,
	  "the change of each headline metric for +1 % of each\n"
	  "numeric [vehicle], [tyre] and payload key (central\n"
	  "differences at +-1 %, on the analytic response),\n"
	  "ranked by effect" },
	[O_SIMULATED] = { "simulated", 0, NULL, M_SENS, 0,
	  "with --sensitivity: full sweeps at each step" },
	[O_OPTIMISE] = { "optimise", 0, "OBJ", M_OPT, M_OPT,
	  "min:M minimises (max:M maximises) metric M over the\n"
	  "--free keys within their bounds, full sweeps" },
	[O_FREE] = { "free", 0, "KEY=LO..HI", M_OPT, 0,
	  "a free key of --optimise and its bounds (values with\n"
	  "units as --set); repeatable" },
	[O_CONSTRAINT] = { "constraint", 0, "C", M_OPT, 0,
	  "'M>=X' or 'M<=X' on a metric; repeatable" },
	[O_BAND] = { "band", 0, "F1..F2", M_OPT, 0,
	  "the gain metrics of --optimise over F1..F2 Hz only" },
	[O_WRITE_VARIANT] = { "write-variant", 0, "F", M_OPT | M_FIT, 0,
	  "write the optimum (or the fit) as a variant file F\n"
	  "that includes the baseline and sets the changed keys" },
	[O_FIT] = { "fit", 0, "KEYS", M_FIT, M_FIT,
	  "fit KEY,KEY,... so the model's response matches the\n"
	  "one --measured LOG gives (weighted by coherence)" },
	[O_MAX_ITER] = { "max-iterations", 0, "N", M_FIT, 0,
	  "with --fit: stop after N iterations (default 200)" },
	[O_HELP] = { "help", 'h', NULL, M_ANY, 0, "show this help and exit" },
	[O_VERSION] = { "version", 0, NULL, M_ANY, 0, "show the version and exit" },
};

/* getopt's values: an option's row plus this (above every character). */
#define OPT_BASE 256

/* getopt_long's table and option string, from opts[]. */
static void
getopt_tables(struct option *lo, char *shortopts)
{
	char *p = shortopts;
	int i;

	*p++ = ':';   /* a missing argument is ':', told apart from unknown */
	for (i = 0; i < NOPTS; i++) {
		lo[i].name = opts[i].name;
		lo[i].has_arg = opts[i].arg ? required_argument : no_argument;
		lo[i].flag = NULL;
		lo[i].val = OPT_BASE + i;
		if (opts[i].shortopt) {
			*p++ = opts[i].shortopt;
			if (opts[i].arg)
				*p++ = ':';
		}
	}
	*p = '\0';
	memset(&lo[NOPTS], 0, sizeof lo[NOPTS]);
}

/* The options' column of --help: "  -l, --load FILE" or "      --ascii". */
#define HELP_COL 25

static void
usage(FILE *fp)
{
	int i;

	fputs(
"Usage: zmptui [--load FILE] [--variant FILE] [--ascii] [-j N]\n"
"       zmptui --batch --load FILE [--variant FILE] [--set KEY=VALUE]...\n"
"              [--format tsv|csv|json] [--output FILE] [-j N] [--check]\n"
"              [--trace FREQ] [--export DIR [--force]]\n"
"              [--amplitudes DEG,DEG,...] [--critical] [--measured LOG.csv]\n"
"              [--manoeuvre NAME] [--tip-up] [--fmvss126]\n"
"       zmptui --batch --load FILE --tyre-curve [--fz N,N,...]\n"
"              [--camber DEG,DEG,...] [--format tsv|csv|json] [--output FILE]\n"
"       zmptui --batch --load FILE [--set KEY=VALUE]... [--format F] [-j N]\n"
"              (--sensitivity [--simulated]\n"
"               | --optimise min:METRIC|max:METRIC --free KEY=LO..HI...\n"
"                 [--constraint 'METRIC>=X']... [--band F1..F2]\n"
"                 [--write-variant FILE]\n"
"               | --fit KEY[,KEY...] --measured LOG.csv [--write-variant FILE])\n"
"       zmptui --list-keys [--load FILE]\n"
"       zmptui --study S (--list | --output DIR [--case N | --cases A-B]\n"
"              [--force] [--full] [--critical] [-j N])\n"
"       zmptui --collect DIR [--format tsv|csv|json] [--output FILE]\n"
"              [--export OUT [--metric M] [--over KEY1,KEY2] [--force]]\n"
"Evaluate vehicle rollover propensity with the Zero-Moment Point in the\n"
"frequency domain: the Bode response steer -> y_zmp of a yaw-roll model.\n"
"\n"
"Without --batch the interactive designer opens (on the bundled example\n"
"when no --load is given).\n"
"\n", fp);
	for (i = 0; i < NOPTS; i++) {
		const optdef *o = &opts[i];
		const char *h = o->help, *nl;
		int w;

		if (o->shortopt)
			w = fprintf(fp, "  -%c, --%s", o->shortopt, o->name);
		else
			w = fprintf(fp, "      --%s", o->name);
		if (o->arg)
			w += fprintf(fp, " %s", o->arg);
		if (w >= HELP_COL - 1) {   /* no room: the help on the next line */
			fputc('\n', fp);
			w = 0;
		}
		for (;;) {
			nl = strchr(h, '\n');
			fprintf(fp, "%*s%.*s\n", HELP_COL - w, "", nl ? (int)(nl - h) : (int)strlen(h), h);
			if (nl == NULL)
				break;
			h = nl + 1;
			w = 0;
		}
	}
	fputs(
"\n"
"Exit status: 0 done; 1 a computation failed (or gnuplot failed to render an\n"
"export); 2 bad usage, bad input, an unstable or unsettleable parameter set,\n"
"or an export refused.\n", fp);
}

/* A --load/--variant argument that is not a file but names a bundled
 * example is taken as that example, so "--load gmc2500-loaded.cfg" works
 * from anywhere. */
static const char *
resolve(const char *arg, char *buf, size_t len)
{
	if (arg == NULL || access(arg, F_OK) == 0 || strchr(arg, '/') != NULL)
		return arg;
	if (zmp_example_path(arg, buf, len) == 0)
		return buf;
	return arg;
}


/* The command line as parsed: the batch options, and what only the
 * designer or both use. */
typedef struct cmdline {
	zmp_batch_options bo;
	int batch, ascii, nthreads, format_given, jobs_given, list_keys;
	double amplitudes[ZMP_MAX_AMPLITUDES];   /* --amplitudes, rad */
	double fz[ZMP_TC_LIST_MAX], camber[ZMP_TC_LIST_MAX];   /* --fz (N), --camber (rad) */
	study_options so;        /* --study, --collect and what only they take */
	int study_mode;
	design_options dz;       /* --sensitivity, --optimise, --fit and theirs */
	int given[NOPTS];        /* each option, by row: its first place on the line, from 1; 0 not given */
	int ngiven;
} cmdline;

/* Exit status of a bad command line, after saying where help is. */
static int
usage_error(void)
{
	fputs("Try 'zmptui --help' for more information.\n", stderr);
	return 2;
}

/* -j N: 0, or the exit status of a bad N. */
static int
parse_jobs(cmdline *c, const char *arg)
{
	char *end;
	long n;

	errno = 0;
	n = strtol(arg, &end, 10);
	if (errno || *end || end == arg || n < 1 || n > 1024) {
		fprintf(stderr, "zmptui: -j: '%s' is not a thread count from 1 to 1024\n", arg);
		return 2;
	}
	c->nthreads = (int)n;
	c->jobs_given = 1;
	return 0;
}

/* --trace FREQ: a frequency, Hz without a unit; the unit table is the
 * config files' (Hz, rad/s).  0, or the exit status of a bad FREQ. */
static int
parse_trace(cmdline *c, const char *arg)
{
	char unit[ZMP_UNIT_MAX], msg[256];
	double hz;

	if (strcmp(arg, "chirp") == 0) {   /* the chirp's whole record */
		c->bo.trace = c->bo.trace_chirp = 1;
		return 0;
	}
	if (units_parse(arg, ZMP_Q_FREQUENCY, 1.0, &hz, unit, sizeof unit, msg, sizeof msg) != 0 ||
	    !(hz > 0) || !(hz <= 1000)) {
		fprintf(stderr, "zmptui: --trace: '%s' is not a frequency in (0, 1000] Hz "
		        "nor 'chirp'\n", arg);
		return 2;
	}
	c->bo.trace = 1;
	c->bo.trace_hz = hz;
	return 0;
}

/* An option getopt did not take: missing argument, or unknown. */
static int
bad_option(int opt, char **argv)
{
	/* For a long option getopt leaves optopt at its value, not a
	 * character: name the argument as the user typed it. */
	const char *arg = argv[optind - 1];

	if (opt == ':')
		fprintf(stderr, "zmptui: option '%s' needs an argument\n", arg);
	else if (arg && strncmp(arg, "--", 2) == 0)
		fprintf(stderr, "zmptui: unknown, ambiguous or malformed option '%s'\n", arg);
	else
		fprintf(stderr, "zmptui: unknown option '-%c'\n", optopt);
	return usage_error();
}

/* --amplitudes LIST: -1 to go on, else the exit status. */
static int
take_amplitudes(cmdline *c, const char *arg)
{
	zmp_err err;
	int n = analysis_parse_amplitudes(arg, c->amplitudes, ZMP_MAX_AMPLITUDES, &err);

	if (n < 0) {
		fprintf(stderr, "zmptui: --%s\n", err.msg);
		return 2;
	}
	c->bo.amplitudes = c->amplitudes;
	c->bo.namplitudes = n;
	return -1;
}

/* --case N, --cases A-B: -1 to go on, else the exit status of a bad one. */
static int
take_range(cmdline *c, int opt, const char *arg)
{
	study_options *so = &c->so;

	if (so->have_range || study_parse_range(arg, opt == O_CASES, &so->first,
	                                        &so->last) != 0) {
		fprintf(stderr, "zmptui: %s: '%s' is not %s\n",
		        opt == O_CASE ? "--case" : "--cases", arg,
		        so->have_range ? "allowed twice (one --case or --cases)"
		        : opt == O_CASE ? "a case number (0, 1, ...)"
		                        : "a range of case numbers A-B, A <= B");
		return 2;
	}
	so->have_range = 1;
	return -1;
}

/* One option OPT (a row of opts[]) with ARG.  Returns -1 to go on, else
 * the exit status (0 after --help and --version). */
static int
take_option(cmdline *c, int opt, const char *arg)
{
	zmp_batch_options *bo = &c->bo;
	study_options *so = &c->so;
	design_options *d = &c->dz;

	if (c->given[opt] == 0)
		c->given[opt] = ++c->ngiven;
	switch (opt) {
	case O_LOAD: bo->load = arg; break;
	case O_VARIANT: bo->variant = arg; break;
	case O_BATCH: c->batch = 1; break;
	case O_CHECK: bo->check = 1; break;
	case O_SET: bo->sets[bo->nsets++] = arg; break;
	case O_FORMAT:
		if (report_parse_format(arg, &bo->format) != 0) {
			fprintf(stderr, "zmptui: --format: '%s' is not one of tsv, csv, json\n", arg);
			return 2;
		}
		c->format_given = 1;
		break;
	case O_OUTPUT: bo->output = arg; break;
	case O_JOBS: return parse_jobs(c, arg) ? 2 : -1;
	case O_TRACE: return parse_trace(c, arg) ? 2 : -1;
	case O_EXPORT: bo->export_dir = arg; break;
	case O_FORCE: bo->force = 1; break;
	case O_AMPLITUDES: return take_amplitudes(c, arg);
	case O_CRITICAL: bo->critical = 1; break;
	case O_MEASURED: bo->measured = arg; break;
	case O_MANOEUVRE: return batch_manoeuvre_option(bo, arg);
	case O_TIP_UP: return batch_manoeuvre_option(bo, NULL);
	case O_FMVSS126: bo->fmvss126 = 1; break;
	case O_TYRE_CURVE: bo->tyre_curve = 1; break;
	case O_FZ:
	case O_CAMBER: {
		int n = batch_tyre_list(opt == O_FZ ? "fz" : "camber", arg,
		                        opt == O_FZ ? c->fz : c->camber, ZMP_TC_LIST_MAX);
		if (n < 0)
			return 2;
		if (opt == O_FZ) {
			bo->fz = c->fz;
			bo->nfz = n;
		} else {
			bo->camber = c->camber;
			bo->ncamber = n;
		}
		break;
	}
	case O_ASCII: c->ascii = 1; break;
	case O_LIST_KEYS: c->list_keys = 1; break;
	case O_STUDY: so->study = arg; c->study_mode = 1; break;
	case O_FULL: so->full = 1; break;
	case O_LIST: so->list = 1; break;
	case O_CASE:
	case O_CASES: return take_range(c, opt, arg);
	case O_COLLECT: so->collect = arg; c->study_mode = 1; break;
	case O_METRIC: so->metric = arg; break;
	case O_OVER: so->over = arg; break;
	case O_SENSITIVITY: d->sensitivity = 1; d->given = 1; break;
	case O_SIMULATED: d->simulated = 1; d->given = 1; break;
	case O_OPTIMISE: d->optimise = arg; d->given = 1; break;
	case O_FREE: d->frees[d->nfrees++] = arg; d->given = 1; break;
	case O_CONSTRAINT: d->constraints[d->nconstraints++] = arg; d->given = 1; break;
	case O_BAND: d->band = arg; d->given = 1; break;
	case O_WRITE_VARIANT: d->write_variant = arg; d->given = 1; break;
	case O_FIT: d->fit = arg; d->given = 1; break;   /* its log: --measured */
	case O_MAX_ITER: d->max_iter = arg; d->given = 1; break;
	case O_HELP:
		usage(stdout);
		return 0;
	case O_VERSION:
		printf("zmptui %s\n", report_version());
		return 0;
	default:   /* a row without a case: a mistake here, refused */
		fprintf(stderr, "zmptui: internal error: option --%s is not handled\n",
		        opts[opt].name);
		return 2;
	}
	return -1;
}

/* Every option, then no operands.  -1 to go on, else the exit status. */
static int
parse_args(cmdline *c, int argc, char **argv)
{
	struct option lo[NOPTS + 1];
	char shortopts[2 * NOPTS + 2];
	int opt, rc;

	getopt_tables(lo, shortopts);
	opterr = 0;
	while ((opt = getopt_long(argc, argv, shortopts, lo, NULL)) != -1) {
		int row = -1, i;
		if (opt >= OPT_BASE && opt < OPT_BASE + NOPTS)
			row = opt - OPT_BASE;
		for (i = 0; row < 0 && i < NOPTS && opt != '?' && opt != ':'; i++)
			if (opts[i].shortopt == opt)
				row = i;
		if (row < 0)
			return bad_option(opt, argv);
		if ((rc = take_option(c, row, optarg)) >= 0)
			return rc;
	}
	if (optind < argc) {
		fprintf(stderr, "zmptui: unexpected argument '%s'\n", argv[optind]);
		return usage_error();
	}
	return -1;
}

/* The mode the options choose, checked: each option is one its row allows
 * and no two options choose different modes.  *MODE receives it; -1 when
 * all goes together, else 2 with both options named. */
static int
check_modes(cmdline *c, unsigned *mode)
{
	int i, j, by = -1;

	/* the options that choose a mode, in their order on the line (--batch
	 * chooses the sweep only when nothing else is chosen) */
	*mode = 0;
	for (j = 1; j <= c->ngiven; j++)
		for (i = 0; i < NOPTS; i++) {
			if (c->given[i] != j || !opts[i].selects || i == O_BATCH)
				continue;
			if (by >= 0 && opts[i].selects != *mode) {
				fprintf(stderr, "zmptui: --%s does not go with --%s\n", opts[i].name,
				        opts[by].name);
				return 2;
			}
			if (by < 0) {
				by = i;
				*mode = opts[i].selects;
			}
		}
	if (*mode == 0) {
		*mode = c->batch ? M_SWEEP : M_DESIGNER;
		by = c->batch ? O_BATCH : -1;
	}
	if ((*mode & M_NEEDS_BATCH) && !c->batch) {
		fprintf(stderr, "zmptui: --%s goes with --batch\n", opts[by].name);
		return 2;
	}
	for (j = 1; j <= c->ngiven; j++)
		for (i = 0; i < NOPTS; i++) {
			unsigned ok = opts[i].modes;
			int only = -1, k;
			if (c->given[i] != j || (ok & *mode))
				continue;
			if (by < 0) {   /* the designer: what it does not take is a batch run's */
				fprintf(stderr, "zmptui: --%s goes with --batch\n", opts[i].name);
				return 2;
			}
			/* an option of one mode: say which option chooses it */
			for (k = 0; k < NOPTS; k++)
				if (k != O_BATCH && opts[k].selects && opts[k].selects == ok)
					only = k;
			if (only >= 0)
				fprintf(stderr, "zmptui: --%s goes with --%s, not with --%s\n",
				        opts[i].name, opts[only].name, opts[by].name);
			else
				fprintf(stderr, "zmptui: --%s does not go with --%s\n", opts[i].name,
				        opts[by].name);
			return 2;
		}
	return -1;
}

/* What the modes leave: an option that needs another, and combinations
 * within a mode that mean nothing.  -1 when all is well, else 2. */
static int
check_rules(cmdline *c, unsigned mode)
{
	const zmp_batch_options *bo = &c->bo;

	if (mode & M_CHECK)
		c->batch = 1;
	if (bo->namplitudes && bo->format != ZMP_FMT_JSON && !bo->export_dir) {
		fputs("zmptui: --amplitudes: a family is written as JSON (--format json) or "
		      "exported (--export DIR)\n", stderr);
		return 2;
	}
	if (bo->trace_chirp && bo->export_dir) {
		/* the export's trace is at a frequency (doc/output.md §4) */
		fputs("zmptui: --trace chirp does not go with --export\n", stderr);
		return 2;
	}
	if (bo->tip_up && bo->export_dir) {
		fputs("zmptui: --tip-up does not go with --export (--export with --manoeuvre "
		      "only)\n", stderr);
		return 2;
	}
	if (bo->force && !bo->export_dir && !(mode & M_STUDY)) {
		fputs("zmptui: --force goes with --export DIR\n", stderr);
		return 2;
	}
	if ((mode & M_BATCH) && bo->load == NULL) {
		fputs(mode & M_DESIGN ? "zmptui: --sensitivity, --optimise and --fit need --load FILE\n"
		                      : "zmptui: --batch needs --load FILE\n", stderr);
		return 2;
	}
	return -1;
}

/* The front end the command line asked for; its exit status. */
static int
run_front_end(cmdline *c)
{
	char lbuf[PATH_MAX], vbuf[PATH_MAX];
	zmp_tui_options to;

	c->bo.load = resolve(c->bo.load, lbuf, sizeof lbuf);
	c->bo.variant = resolve(c->bo.variant, vbuf, sizeof vbuf);
	zmp_core_init();
	if (c->list_keys)
		return batch_list_keys(c->bo.load);
	/* Past a file-size limit (ulimit -f) write() then fails with EFBIG,
	 * which the atomic writers report, leaving the target intact and no
	 * temporary file behind; the default action would kill us mid-write. */
	signal(SIGXFSZ, SIG_IGN);
	if (c->batch && c->dz.given) {
		c->bo.nthreads = c->nthreads;
		return design_batch(&c->dz, &c->bo);
	}
	if (c->batch && c->bo.tyre_curve)
		return batch_tyre_curve(&c->bo);
	if (c->batch) {
		c->bo.nthreads = c->nthreads;
		return batch_run(&c->bo);
	}
	memset(&to, 0, sizeof to);
	to.load = c->bo.load;
	to.variant = c->bo.variant;
	to.ascii = c->ascii;
	to.nthreads = c->nthreads;
	to.no_variant_default = c->bo.load != NULL;
	return tui_run(&to);
}

/* --study or --collect (the modes checked): what goes with each, then the
 * study front end; its exit status. */
static int
run_study(cmdline *c)
{
	study_options *so = &c->so;
	const zmp_batch_options *bo = &c->bo;
	char sbuf[PATH_MAX];

	so->study = resolve(so->study, sbuf, sizeof sbuf);   /* a bundled example by name */
	so->output = bo->output;
	so->force = bo->force;
	so->format = bo->format;
	so->nthreads = c->nthreads;
	so->export_dir = bo->export_dir;
	so->critical = bo->critical;
	if ((so->full || so->critical) && (!so->study || so->list)) {
		fputs("zmptui: --full and --critical go with --study S --output DIR\n", stderr);
		return usage_error();
	}
	if (so->study && (so->list ? bo->output || so->have_range || bo->force
	                  : !bo->output)) {
		fputs(so->list ? "zmptui: --list prints the cases: no --output, --case or --force\n"
		               : "zmptui: --study S needs --list, or --output DIR to run cases in\n",
		      stderr);
		return usage_error();
	}
	if (so->collect && ((bo->force && !bo->export_dir)
	                    || ((so->metric || so->over) && !bo->export_dir))) {
		fputs("zmptui: --collect DIR takes --format, --output FILE, and --export OUT "
		      "with --metric, --over and --force\n", stderr);
		return usage_error();
	}
	zmp_core_init();
	signal(SIGXFSZ, SIG_IGN);   /* as in run_front_end */
	return study_main(so);
}

int
main(int argc, char **argv)
{
	cmdline c;
	unsigned mode = 0;
	int rc;

	memset(&c, 0, sizeof c);
	c.bo.sets = calloc(argc > 0 ? argc : 1, sizeof *c.bo.sets);
	c.dz.frees = calloc(argc > 0 ? argc : 1, sizeof *c.dz.frees);
	c.dz.constraints = calloc(argc > 0 ? argc : 1, sizeof *c.dz.constraints);
	if (c.bo.sets == NULL || c.dz.frees == NULL || c.dz.constraints == NULL) {
		fputs("zmptui: out of memory\n", stderr);
		return 2;
	}
	c.bo.format = ZMP_FMT_TSV;
	rc = parse_args(&c, argc, argv);
	if (rc < 0)
		rc = check_modes(&c, &mode);
	if (rc < 0 && c.study_mode)
		rc = run_study(&c);
	if (rc < 0)
		rc = check_rules(&c, mode);
	if (rc < 0)
		rc = design_check_options(&c.dz, &c.bo);
	if (rc < 0)
		rc = run_front_end(&c);
	free((void *)c.bo.sets);
	free((void *)c.dz.frees);
	free((void *)c.dz.constraints);
	return rc;
}
