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
#include "core/datadir.h"
#include "core/units.h"
#include "core/sweep.h"
#include "tui/tui.h"

#ifndef PACKAGE_VERSION
#define PACKAGE_VERSION "unknown"
#endif

static void
usage(FILE *fp)
{
	fputs(
"Usage: zmptui [--load FILE] [--variant FILE] [--ascii] [-j N]\n"
"       zmptui --batch --load FILE [--variant FILE] [--set KEY=VALUE]...\n"
"              [--format tsv|csv|json] [--output FILE] [-j N] [--check]\n"
"              [--trace FREQ] [--export DIR [--force]]\n"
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
"                         payload.rack.mass=800kg); repeatable\n"
"  -f, --format FMT       tsv (default), csv or json\n"
"  -o, --output FILE      write the results to FILE (atomically)\n"
"  -j, --jobs N           worker threads (default: one per online processor)\n"
"      --trace FREQ       print the time history at FREQ (Hz, or with a unit:\n"
"                         1.2Hz, 7.5rad/s) instead of the sweep: t, steer,\n"
"                         y_zmp, roll, a_y in SI\n"
"      --export DIR       also write a design-review export to the new folder\n"
"                         DIR: gnuplot scripts and data, plots rendered when\n"
"                         gnuplot is found, summaries; its time trace is at\n"
"                         --trace FREQ, else at the baseline's critical_freq_hz\n"
"      --force            let --export replace a DIR that is not empty\n"
"      --ascii            no braille or other non-ASCII glyphs in the designer\n"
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

enum { OPT_VARIANT = 256, OPT_CHECK, OPT_ASCII, OPT_VERSION, OPT_TRACE, OPT_EXPORT, OPT_FORCE };

int
main(int argc, char **argv)
{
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
		{ "help", no_argument, NULL, 'h' },
		{ "version", no_argument, NULL, OPT_VERSION },
		{ "trace", required_argument, NULL, OPT_TRACE },
		{ "export", required_argument, NULL, OPT_EXPORT },
		{ "force", no_argument, NULL, OPT_FORCE },
		{ NULL, 0, NULL, 0 }
	};
	zmp_batch_options bo;
	zmp_tui_options to;
	const char **sets;
	char lbuf[PATH_MAX], vbuf[PATH_MAX];
	int c, batch = 0, ascii = 0, nthreads = 0, format_given = 0, rc;

	memset(&bo, 0, sizeof bo);
	memset(&to, 0, sizeof to);
	sets = calloc(argc > 0 ? argc : 1, sizeof *sets);
	if (sets == NULL) {
		fputs("zmptui: out of memory\n", stderr);
		return 2;
	}
	bo.sets = sets;
	bo.format = ZMP_FMT_TSV;
	opterr = 0;
	while ((c = getopt_long(argc, argv, ":l:bs:f:o:j:h", longopts, NULL)) != -1) {
		switch (c) {
		case 'l':
			bo.load = optarg;
			break;
		case OPT_VARIANT:
			bo.variant = optarg;
			break;
		case 'b':
			batch = 1;
			break;
		case OPT_CHECK:
			bo.check = 1;
			break;
		case 's':
			sets[bo.nsets++] = optarg;
			break;
		case 'f':
			if (output_parse_format(optarg, &bo.format) != 0) {
				fprintf(stderr, "zmptui: --format: '%s' is not one of tsv, csv, json\n", optarg);
				rc = 2;
				goto out;
			}
			format_given = 1;
			break;
		case 'o':
			bo.output = optarg;
			break;
		case 'j': {
			char *end;
			long n;
			errno = 0;
			n = strtol(optarg, &end, 10);
			if (errno || *end || end == optarg || n < 1 || n > 1024) {
				fprintf(stderr, "zmptui: -j: '%s' is not a thread count from 1 to 1024\n", optarg);
				rc = 2;
				goto out;
			}
			nthreads = (int)n;
			break;
		}
		case OPT_ASCII:
			ascii = 1;
			break;
		case OPT_TRACE: {
			/* a frequency, Hz without a unit; the unit table is the
			 * config files' (Hz, rad/s) */
			char unit[ZMP_UNIT_MAX], msg[256];
			double hz;
			if (units_parse(optarg, ZMP_Q_FREQUENCY, 1.0, &hz, unit, sizeof unit,
			                msg, sizeof msg) != 0 || !(hz > 0) || !(hz <= 1000)) {
				fprintf(stderr, "zmptui: --trace: '%s' is not a frequency in (0, 1000] Hz\n",
				        optarg);
				rc = 2;
				goto out;
			}
			bo.trace = 1;
			bo.trace_hz = hz;
			break;
		}
		case OPT_EXPORT:
			bo.export_dir = optarg;
			break;
		case OPT_FORCE:
			bo.force = 1;
			break;
		case 'h':
			usage(stdout);
			rc = 0;
			goto out;
		case OPT_VERSION:
			printf("zmptui %s\n", PACKAGE_VERSION);
			rc = 0;
			goto out;
		case ':':
			fprintf(stderr, "zmptui: option '%s' needs an argument\n", argv[optind - 1]);
			fputs("Try 'zmptui --help' for more information.\n", stderr);
			rc = 2;
			goto out;
		default: {
			/* For a long option getopt leaves optopt at its value, not
			 * a character: name the argument as the user typed it. */
			const char *arg = argv[optind - 1];
			if (arg && strncmp(arg, "--", 2) == 0)
				fprintf(stderr, "zmptui: unknown, ambiguous or malformed option '%s'\n", arg);
			else
				fprintf(stderr, "zmptui: unknown option '-%c'\n", optopt);
			fputs("Try 'zmptui --help' for more information.\n", stderr);
			rc = 2;
			goto out;
		}
		}
	}
	if (optind < argc) {
		fprintf(stderr, "zmptui: unexpected argument '%s'\n", argv[optind]);
		fputs("Try 'zmptui --help' for more information.\n", stderr);
		rc = 2;
		goto out;
	}
	if (bo.check)
		batch = 1;
	if (!batch && (bo.nsets || format_given || bo.output || bo.trace || bo.export_dir ||
	               bo.force)) {
		fputs("zmptui: --set, --format, --output, --trace, --export and --force go with "
		      "--batch (in the designer: the trace view and :export DIR)\n", stderr);
		rc = 2;
		goto out;
	}
	if (bo.check && (bo.trace || bo.export_dir)) {
		fputs("zmptui: --check does not go with --trace or --export\n", stderr);
		rc = 2;
		goto out;
	}
	if (bo.force && !bo.export_dir) {
		fputs("zmptui: --force goes with --export DIR\n", stderr);
		rc = 2;
		goto out;
	}
	bo.load = resolve(bo.load, lbuf, sizeof lbuf);
	bo.variant = resolve(bo.variant, vbuf, sizeof vbuf);
	zmp_core_init();
	/* Past a file-size limit (ulimit -f) write() then fails with EFBIG,
	 * which the atomic writers report, leaving the target intact and no
	 * temporary file behind; the default action would kill us mid-write. */
	signal(SIGXFSZ, SIG_IGN);
	if (batch) {
		if (bo.load == NULL) {
			fputs("zmptui: --batch needs --load FILE\n", stderr);
			rc = 2;
			goto out;
		}
		bo.nthreads = nthreads;
		rc = batch_run(&bo);
	} else {
		to.load = bo.load;
		to.variant = bo.variant;
		to.ascii = ascii;
		to.nthreads = nthreads;
		to.no_variant_default = bo.load != NULL;
		rc = tui_run(&to);
	}
out:
	free(sets);
	return rc;
}
