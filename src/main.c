/* main.c - parse the command line and pick a front end.  Nothing else. */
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
#include "core/datadir.h"
#include "core/units.h"
#include "core/analysis.h"
#include "core/sweep.h"
#include "report/results_out.h"
#include "report/version.h"
#include "core/tyrecurve.h"
#include "tui/tui.h"


static void
usage(FILE *fp)
{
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
"\n"
"  -l, --load FILE        baseline vehicle (.cfg); a bare name that is not a\n"
"                         file is looked up among the bundled examples\n"
"      --variant FILE     variant vehicle to compare against the baseline\n"
"  -b, --batch            run without a terminal, print the results\n"
"      --check            validate and print the derived values only\n"
"  -s, --set KEY=VALUE    override a baseline key (mass=2600kg, speed=30m/s,\n"
"                         payload.rack.mass=800kg) or change it by a share\n"
"                         of its value (mass=+10%, cg_height=-5%); repeatable;\n"
"                         a variant that includes the baseline's file follows\n"
"                         them for the keys it does not set itself\n"
"  -f, --format FMT       tsv (default), csv or json\n"
"  -o, --output FILE      write the results to FILE (atomically)\n"
"  -j, --jobs N           worker threads (default: one per online processor)\n"
"      --trace FREQ       print the time history at FREQ (Hz, or with a unit:\n"
"                         1.2Hz, 7.5rad/s) instead of the sweep: t, steer,\n"
"                         y_zmp, roll, a_y in SI; --trace chirp: a chirp\n"
"                         test's whole record\n"
"      --export DIR       also write a design-review export to the new folder\n"
"                         DIR: gnuplot scripts and data, plots rendered when\n"
"                         gnuplot is found, summaries; its time trace is at\n"
"                         --trace FREQ, else at the baseline's critical_freq_hz\n"
"      --force            let --export replace a DIR that is not empty\n"
"      --amplitudes LIST  also sweep the baseline at each steer amplitude of\n"
"                         LIST (degrees, 1,2,4,8): a family, JSON only\n"
"      --critical         also find the steer amplitude that lifts a wheel at\n"
"                         each frequency, by full simulations (both criteria;\n"
"                         with --study, for each case)\n"
"      --measured LOG     also estimate steer -> y_zmp from a measured log (CSV\n"
"                         with units, doc/config.md §7) on the baseline's grid:\n"
"                         Welch H1 with coherence, beside the model's sweep\n"
"      --manoeuvre NAME   run one steer manoeuvre instead of the sweep: sis,\n"
"                         j-turn, fishhook, sine-dwell, step or profile\n"
"                         ([manoeuvre NAME] keys); prints its history at\n"
"                         100 Hz and, in JSON, the first wheel lift and the\n"
"                         ZMP margin\n"
"      --tip-up           the fishhook at 35, 40, 45, 47.5 and 50 mph: the\n"
"                         lowest entry speed that lifts a wheel\n"
"      --fmvss126         FMVSS 126's sine-with-dwell series from 1.5 A (A: the\n"
"                         handwheel angle of 0.3 g in sis): yaw-rate ratios,\n"
"                         lateral displacement, pass/fail (the model has no ESC)\n"
"      --tyre-curve       print each axle's tyre force over slip (-20 to 20\n"
"                         deg) in its .tir file's ISO-W axes instead of the\n"
"                         sweep, at 0.5, 1, 1.5 x the static wheel load\n"
"      --fz LIST          with --tyre-curve: the loads (N, or with a unit)\n"
"      --camber LIST      with --tyre-curve: the cambers (deg, ISO-W; default 0)\n"
"      --ascii            no braille or other non-ASCII glyphs in the designer\n"
"      --list-keys        print the keys --set takes for --load FILE (without:\n"
"                         those every file has), one a line, and exit\n"
"      --study S          a study file (many variants of one base config,\n"
"                         doc/studies.md): --list its cases, or run them\n"
"                         into --output DIR (a shard file of results per\n"
"                         worker), skipping complete cases unless --force\n"
"      --full             with --study: also a folder per case (its config,\n"
"                         results JSON or error), e.g. --case N --full\n"
"      --list             print the study's cases (number and settings)\n"
"      --case N           run case N only (from 0, as Slurm array task IDs\n"
"                         and HTCondor's $(Process) count)\n"
"      --cases A-B        run cases A to B (B past the last case stops there)\n"
"      --collect DIR      one table of a study folder's cases in case order:\n"
"                         settings, metrics, status (ok, failed, missing)\n"
"      --metric M         with --collect DIR --export OUT: the metric of the\n"
"                         carpet and of the effects' ranking\n"
"                         (peak_gain_refined_db)\n"
"      --over K1,K2       the carpet's two keys (default: the first two)\n"
"      --sensitivity      the change of each headline metric for +1 % of each\n"
"                         numeric [vehicle], [tyre] and payload key (central\n"
"                         differences at +-1 %, on the analytic response),\n"
"                         ranked by effect\n"
"      --simulated        with --sensitivity: full sweeps at each step\n"
"      --optimise OBJ     min:M minimises (max:M maximises) metric M over the\n"
"                         --free keys within their bounds, full sweeps\n"
"      --free KEY=LO..HI  a free key of --optimise and its bounds (values with\n"
"                         units as --set); repeatable\n"
"      --constraint C     'M>=X' or 'M<=X' on a metric; repeatable\n"
"      --band F1..F2      the gain metrics of --optimise over F1..F2 Hz only\n"
"      --write-variant F  write the optimum (or the fit) as a variant file F\n"
"                         that includes the baseline and sets the changed keys\n"
"      --fit KEYS         fit KEY,KEY,... so the model's response matches the\n"
"                         one --measured LOG gives (weighted by coherence)\n"
"      --max-iterations N\n"
"                         with --fit: stop after N iterations (default 200)\n"
"  -h, --help             show this help and exit\n"
"      --version          show the version and exit\n"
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

/* ---- studies (doc/studies.md §3) ------------------------------------- */

enum { OPT_STUDY = 512, OPT_LIST, OPT_CASE, OPT_CASES, OPT_COLLECT, OPT_METRIC, OPT_OVER,
       OPT_FULL, OPT_STUDY_END };
#define STUDY_LONGOPTS \
	{ "study", required_argument, NULL, OPT_STUDY }, \
	{ "list", no_argument, NULL, OPT_LIST }, \
	{ "case", required_argument, NULL, OPT_CASE }, \
	{ "cases", required_argument, NULL, OPT_CASES }, \
	{ "collect", required_argument, NULL, OPT_COLLECT }, \
	{ "metric", required_argument, NULL, OPT_METRIC }, \
	{ "over", required_argument, NULL, OPT_OVER }, \
	{ "full", no_argument, NULL, OPT_FULL },

/* ---- design analyses (doc/physics.md §17, batch/design_run.h) ------- */
enum { OPT_SENSITIVITY = 600, OPT_SIMULATED, OPT_OPTIMISE, OPT_FREE, OPT_CONSTRAINT,
       OPT_BAND, OPT_WRITE_VARIANT, OPT_FIT, OPT_MAX_ITER, OPT_DESIGN_END };
#define DESIGN_LONGOPTS \
	{ "sensitivity", no_argument, NULL, OPT_SENSITIVITY }, \
	{ "simulated", no_argument, NULL, OPT_SIMULATED }, \
	{ "optimise", required_argument, NULL, OPT_OPTIMISE }, \
	{ "free", required_argument, NULL, OPT_FREE }, \
	{ "constraint", required_argument, NULL, OPT_CONSTRAINT }, \
	{ "band", required_argument, NULL, OPT_BAND }, \
	{ "write-variant", required_argument, NULL, OPT_WRITE_VARIANT }, \
	{ "fit", required_argument, NULL, OPT_FIT }, \
	{ "max-iterations", required_argument, NULL, OPT_MAX_ITER },

struct cmdline;
static void take_design_option(struct cmdline *c, int opt, const char *arg);
static int take_study_option(struct cmdline *c, int opt, const char *arg);
static int run_study(struct cmdline *c);

enum { OPT_VARIANT = 256, OPT_CHECK, OPT_ASCII, OPT_VERSION, OPT_TRACE, OPT_EXPORT, OPT_FORCE,
       OPT_LIST_KEYS };
/* the amplitude options (doc/physics.md §12), apart from the others */
enum { OPT_AMPLITUDES = 320, OPT_CRITICAL };
/* the measured-log option (doc/physics.md §15) */
enum { OPT_MEASURED = 384 };
/* the manoeuvre options (doc/physics.md §16) */
enum { OPT_MANOEUVRE = 392, OPT_TIP_UP, OPT_FMVSS126 };
/* the tyre-curve options (doc/output.md §10) */
enum { OPT_TYRE_CURVE = 400, OPT_FZ, OPT_CAMBER };

static const struct option longopts[] = {
	{ "load", required_argument, NULL, 'l' },
	{ "variant", required_argument, NULL, OPT_VARIANT },
	{ "batch", no_argument, NULL, 'b' },
	{ "check", no_argument, NULL, OPT_CHECK },
	{ "set", required_argument, NULL, 's' },
	{ "format", required_argument, NULL, 'f' },
	{ "output", required_argument, NULL, 'o' },
	{ "jobs", required_argument, NULL, 'j' },
	{ "ascii", no_argument, NULL, OPT_ASCII },
	STUDY_LONGOPTS
	{ "help", no_argument, NULL, 'h' },
	{ "version", no_argument, NULL, OPT_VERSION },
	{ "trace", required_argument, NULL, OPT_TRACE },
	{ "export", required_argument, NULL, OPT_EXPORT },
	{ "force", no_argument, NULL, OPT_FORCE },
	{ "list-keys", no_argument, NULL, OPT_LIST_KEYS },
	{ "amplitudes", required_argument, NULL, OPT_AMPLITUDES },
	{ "critical", no_argument, NULL, OPT_CRITICAL },
	{ "measured", required_argument, NULL, OPT_MEASURED },
	{ "manoeuvre", required_argument, NULL, OPT_MANOEUVRE },
	{ "tip-up", no_argument, NULL, OPT_TIP_UP },
	{ "fmvss126", no_argument, NULL, OPT_FMVSS126 },
	{ "tyre-curve", no_argument, NULL, OPT_TYRE_CURVE },
	{ "fz", required_argument, NULL, OPT_FZ },
	{ "camber", required_argument, NULL, OPT_CAMBER },
	DESIGN_LONGOPTS
	{ NULL, 0, NULL, 0 }
};

/* The command line as parsed: the batch options, and what only the
 * designer or both use. */
typedef struct cmdline {
	zmp_batch_options bo;
	int batch, ascii, nthreads, format_given, jobs_given, list_keys;
	double amplitudes[ZMP_MAX_AMPLITUDES];   /* --amplitudes, rad */
	double fz[ZMP_TC_LIST_MAX], camber[ZMP_TC_LIST_MAX];   /* --fz N, --camber rad */
	study_options so;        /* --study, --collect and what only they take */
	int study_mode;
	design_options dz;       /* --sensitivity, --optimise, --fit and theirs */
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

/* --amplitudes LIST and --critical: 1 if OPT was one of them (*RC: -1 to
 * go on, else the exit status), 0 if not. */
static int
take_amplitude_option(cmdline *c, int opt, const char *arg, int *rc)
{
	zmp_err err;
	int n;

	*rc = -1;
	if (opt == OPT_CRITICAL) {
		c->bo.critical = 1;
		return 1;
	}
	if (opt != OPT_AMPLITUDES)
		return 0;
	n = analysis_parse_amplitudes(arg, c->amplitudes, ZMP_MAX_AMPLITUDES, &err);
	if (n < 0) {
		fprintf(stderr, "zmptui: --%s\n", err.msg);
		*rc = 2;
		return 1;
	}
	c->bo.amplitudes = c->amplitudes;
	c->bo.namplitudes = n;
	return 1;
}

/* One option OPT with ARG.  Returns -1 to go on, else the exit status
 * (0 after --help and --version). */
static int
take_option(cmdline *c, int opt, const char *arg, char **argv)
{
	zmp_batch_options *bo = &c->bo;
	int rc;

	if (take_amplitude_option(c, opt, arg, &rc))
		return rc;
	if (opt == OPT_FMVSS126) {
		bo->fmvss126 = 1;
		return -1;
	}
	if (opt == OPT_MANOEUVRE || opt == OPT_TIP_UP)
		return batch_manoeuvre_option(&c->bo, opt == OPT_TIP_UP ? NULL : arg);
	if (opt == OPT_TYRE_CURVE) {
		c->bo.tyre_curve = 1;
		return -1;
	}
	if (opt == OPT_FZ || opt == OPT_CAMBER) {
		int n = batch_tyre_list(opt == OPT_FZ ? "fz" : "camber", arg,
		                        opt == OPT_FZ ? c->fz : c->camber, ZMP_TC_LIST_MAX);
		if (n < 0)
			return 2;
		if (opt == OPT_FZ) {
			c->bo.fz = c->fz;
			c->bo.nfz = n;
		} else {
			c->bo.camber = c->camber;
			c->bo.ncamber = n;
		}
		return -1;
	}
	switch (opt) {
	case 'l': bo->load = arg; break;
	case OPT_VARIANT: bo->variant = arg; break;
	case 'b': c->batch = 1; break;
	case OPT_CHECK: bo->check = 1; break;
	case 's': bo->sets[bo->nsets++] = arg; break;
	case 'f':
		if (report_parse_format(arg, &bo->format) != 0) {
			fprintf(stderr, "zmptui: --format: '%s' is not one of tsv, csv, json\n", arg);
			return 2;
		}
		c->format_given = 1;
		break;
	case 'o': bo->output = arg; break;
	case 'j': return parse_jobs(c, arg) ? 2 : -1;
	case OPT_ASCII: c->ascii = 1; break;
	case OPT_TRACE: return parse_trace(c, arg) ? 2 : -1;
	case OPT_EXPORT: bo->export_dir = arg; break;
	case OPT_FORCE: bo->force = 1; break;
	case OPT_LIST_KEYS: c->list_keys = 1; break;
	case OPT_MEASURED: bo->measured = arg; break;
	case 'h':
		usage(stdout);
		return 0;
	case OPT_VERSION:
		printf("zmptui %s\n", report_version());
		return 0;
	default:
		if (opt >= OPT_STUDY && opt < OPT_STUDY_END)
			return take_study_option(c, opt, arg);
		if (opt >= OPT_SENSITIVITY && opt < OPT_DESIGN_END) {
			take_design_option(c, opt, arg);
			return -1;
		}
		return bad_option(opt, argv);
	}
	return -1;
}

/* Every option, then no operands.  -1 to go on, else the exit status. */
static int
parse_args(cmdline *c, int argc, char **argv)
{
	int opt, rc;

	opterr = 0;
	while ((opt = getopt_long(argc, argv, ":l:bs:f:o:j:h", longopts, NULL)) != -1)
		if ((rc = take_option(c, opt, optarg, argv)) >= 0)
			return rc;
	if (optind < argc) {
		fprintf(stderr, "zmptui: unexpected argument '%s'\n", argv[optind]);
		return usage_error();
	}
	return -1;
}

/* Options that do not go together.  -1 when they do, else 2. */
static int
check_combinations(cmdline *c)
{
	const zmp_batch_options *bo = &c->bo;

	if (c->list_keys) {
		/* a query for completion: anything else given is a mistake */
		if (c->batch || bo->check || bo->variant || bo->nsets || c->format_given ||
		    bo->output || bo->trace || bo->export_dir || bo->force || c->ascii ||
		    c->jobs_given) {
			fputs("zmptui: --list-keys goes with --load FILE only\n", stderr);
			return 2;
		}
		return -1;
	}
	if (bo->check)
		c->batch = 1;
	if (!c->batch && (bo->nsets || c->format_given || bo->output || bo->trace ||
	                  bo->export_dir || bo->force)) {
		fputs("zmptui: --set, --format, --output, --trace, --export and --force go with "
		      "--batch (in the designer: the trace view and :export DIR)\n", stderr);
		return 2;
	}
	if ((bo->namplitudes || bo->critical) && (!c->batch || bo->check || bo->trace)) {
		fputs("zmptui: --amplitudes and --critical go with --batch, not with --check "
		      "or --trace\n", stderr);
		return 2;
	}
	if (bo->measured && (!c->batch || bo->check || bo->trace)) {
		fputs("zmptui: --measured goes with --batch, not with --check or --trace (in "
		      "the designer: :measured FILE)\n", stderr);
		return 2;
	}
	if (bo->fmvss126 && (bo->manoeuvre || bo->tip_up || bo->export_dir)) {
		fputs("zmptui: --fmvss126 runs its own series of sine-dwell runs: not with "
		      "--manoeuvre, --tip-up or --export\n", stderr);
		return 2;
	}
	if ((bo->manoeuvre || bo->tip_up || bo->fmvss126) && (!c->batch || bo->check || bo->trace ||
	                                      (bo->tip_up && bo->export_dir) ||
	                                      bo->namplitudes || bo->critical || bo->measured)) {
		fputs("zmptui: --manoeuvre, --tip-up and --fmvss126 go with --batch, not with "
		      "--check, --trace, "
		      "--amplitudes, --critical or --measured (--export with --manoeuvre only)\n",
		      stderr);
		return 2;
	}
	if (bo->namplitudes && bo->format != ZMP_FMT_JSON && !bo->export_dir) {
		fputs("zmptui: --amplitudes: a family is written as JSON (--format json) or "
		      "exported (--export DIR)\n", stderr);
		return 2;
	}
	if ((bo->nfz || bo->ncamber) && !bo->tyre_curve) {
		fputs("zmptui: --fz and --camber go with --tyre-curve\n", stderr);
		return 2;
	}
	if (bo->tyre_curve && (!c->batch || bo->check || bo->trace || bo->export_dir ||
	                       bo->variant || bo->namplitudes || bo->critical ||
	                       bo->measured || bo->manoeuvre || bo->tip_up || c->dz.given)) {
		fputs("zmptui: --tyre-curve goes with --batch --load FILE (and --set, --fz, "
		      "--camber, --format, --output) only (in the designer: :view tyre)\n", stderr);
		return 2;
	}
	if (bo->check && (bo->trace || bo->export_dir)) {
		fputs("zmptui: --check does not go with --trace or --export\n", stderr);
		return 2;
	}
	if (bo->trace_chirp && bo->export_dir) {
		/* the export's trace is at a frequency (doc/output.md §4) */
		fputs("zmptui: --trace chirp does not go with --export\n", stderr);
		return 2;
	}
	if (bo->force && !bo->export_dir) {
		fputs("zmptui: --force goes with --export DIR\n", stderr);
		return 2;
	}
	if (c->batch && bo->load == NULL) {
		fputs("zmptui: --batch needs --load FILE\n", stderr);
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

/* A design option (design_check_options judges the combination). */
static void
take_design_option(cmdline *c, int opt, const char *arg)
{
	design_options *d = &c->dz;

	d->given = 1;
	switch (opt) {
	case OPT_SENSITIVITY: d->sensitivity = 1; break;
	case OPT_SIMULATED: d->simulated = 1; break;
	case OPT_OPTIMISE: d->optimise = arg; break;
	case OPT_FREE: d->frees[d->nfrees++] = arg; break;
	case OPT_CONSTRAINT: d->constraints[d->nconstraints++] = arg; break;
	case OPT_BAND: d->band = arg; break;
	case OPT_WRITE_VARIANT: d->write_variant = arg; break;
	case OPT_MAX_ITER: d->max_iter = arg; break;
	default: d->fit = arg; break;   /* OPT_FIT (its log: --measured) */
	}
}

/* A study option.  -1 to go on, else the exit status of a bad one. */
static int
take_study_option(cmdline *c, int opt, const char *arg)
{
	study_options *so = &c->so;

	c->study_mode = 1;
	switch (opt) {
	case OPT_STUDY: so->study = arg; break;
	case OPT_LIST: so->list = 1; break;
	case OPT_COLLECT: so->collect = arg; break;
	case OPT_METRIC: so->metric = arg; break;
	case OPT_OVER: so->over = arg; break;
	case OPT_FULL: so->full = 1; break;
	default:
		if (so->have_range || study_parse_range(arg, opt == OPT_CASES, &so->first,
		                                        &so->last) != 0) {
			fprintf(stderr, "zmptui: %s: '%s' is not %s\n",
			        opt == OPT_CASE ? "--case" : "--cases", arg,
			        so->have_range ? "allowed twice (one --case or --cases)"
			        : opt == OPT_CASE ? "a case number (0, 1, ...)"
			                          : "a range of case numbers A-B, A <= B");
			return 2;
		}
		so->have_range = 1;
	}
	return -1;
}

/* --study or --collect: the options that go with them, then the study
 * front end; its exit status. */
static int
run_study(cmdline *c)
{
	study_options *so = &c->so;
	const zmp_batch_options *bo = &c->bo;
	char sbuf[PATH_MAX];
	const char *bad = c->batch ? "--batch" : bo->load ? "--load" : bo->variant ? "--variant"
	                : bo->nsets ? "--set" : bo->check ? "--check" : bo->trace ? "--trace"
	                : c->ascii ? "--ascii" : c->list_keys ? "--list-keys" : NULL;

	if (bad) {
		fprintf(stderr, "zmptui: %s does not go with --study or --collect\n", bad);
		return usage_error();
	}
	if (!so->study == !so->collect) {
		fputs("zmptui: give one of --study S or --collect DIR\n", stderr);
		return usage_error();
	}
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
	if (so->study && (c->format_given || bo->export_dir || so->metric || so->over)) {
		fputs("zmptui: --format, --export, --metric and --over go with --collect DIR\n",
		      stderr);
		return usage_error();
	}
	if (so->collect && (so->list || so->have_range || (bo->force && !bo->export_dir) ||
	                    ((so->metric || so->over) && !bo->export_dir))) {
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
		rc = c.study_mode ? run_study(&c) : check_combinations(&c);
	if (rc < 0 && !c.study_mode)
		rc = design_check_options(&c.dz, &c.bo, c.batch);
	if (rc < 0)
		rc = run_front_end(&c);
	free((void *)c.bo.sets);
	free((void *)c.dz.frees);
	free((void *)c.dz.constraints);
	return rc;
}
