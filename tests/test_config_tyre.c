/* test_config_tyre.c - the [tyre] file keys through the config API: read
 * relative to the file that sets them (an include's neighbour too), edited
 * (config_set), saved into the file's own line and read back, the
 * cornering stiffness a file gives, and the refusals' origins
 * (doc/config.md §9). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/config/config.h"
#include "core/model/tir.h"
#include "check.h"

#ifndef ZMP_SRCDIR
#define ZMP_SRCDIR "."
#endif

static const char vehicle[] =
	"[vehicle]\nmass = 2000 kg\nsprung_mass = 1700 kg\ncg_to_front_axle = 1.2 m\n"
	"cg_to_rear_axle = 1.5 m\ntrack_width = 1.6 m\ncg_height = 0.6 m\n"
	"roll_axis_height = 0.4 m\nunsprung_cg_height = 0.35 m\nroll_inertia = 800 kg*m^2\n"
	"yaw_inertia = 3500 kg*m^2\nroll_stiffness = 60000 N*m/rad\nroll_damping = 5000 N*m*s/rad\n";

static void
put(const char *path, const char *a, const char *b)
{
	FILE *fp = fopen(path, "w");
	if (fp == NULL)
		abort();
	fputs(a, fp);
	fputs(b, fp);
	fclose(fp);
}

static char *
slurp(const char *path)
{
	FILE *fp = fopen(path, "r");
	static char buf[65536];
	size_t n;
	if (fp == NULL)
		return NULL;
	n = fread(buf, 1, sizeof buf - 1, fp);
	buf[n] = '\0';
	fclose(fp);
	return buf;
}

int
main(void)
{
	char dir[] = "/tmp/zmp-cfgtyre.XXXXXX", p[4096], q[4096], src[4096], txt[512];
	zmp_config *c;
	zmp_err e;
	const zmp_vehicle *v;
	double K;

	if (mkdtemp(dir) == NULL)
		return 99;
	snprintf(p, sizeof p, "%s/sub", dir);
	mkdir(p, 0700);
	/* two tyres beside the configs: the test data's, copied */
	snprintf(src, sizeof src, "cp %s/tests/data/tir/mf61.tir %s/sub/a.tir && "
	         "cp %s/tests/data/tir/pac2002.tir %s/b.tir", ZMP_SRCDIR, dir, ZMP_SRCDIR, dir);
	CHECK(system(src) == 0);

	/* an include in sub/ names a.tir: its neighbour, not the top file's */
	snprintf(p, sizeof p, "%s/sub/base.cfg", dir);
	put(p, vehicle, "[tyre]\nfile = a.tir   # every wheel\n");
	snprintf(q, sizeof q, "%s/top.cfg", dir);
	put(q, "include = sub/base.cfg\n", "[tyre]\nfile_rear = b.tir\n");
	c = config_load(q, &e);
	CHECK(c != NULL);
	if (c == NULL) {
		fprintf(stderr, "%s\n", e.msg);
		return check_done("test_config_tyre");
	}
	v = config_vehicle(c);
	CHECK(v->tyre.tir[0].loaded && v->tyre.tir[0].form == ZMP_TIR_MF6);
	CHECK(v->tyre.tir[1].loaded && v->tyre.tir[1].form == ZMP_TIR_MF52);
	CHECK_STR_CONTAINS(v->tyre.file[0], "/sub/a.tir");
	CHECK_STR_CONTAINS(v->tyre.file[1], "/b.tir");
	CHECK(strstr(v->tyre.file[1], "sub/b.tir") == NULL);
	/* yawroll's stiffnesses: twice the files' at the static wheel loads */
	K = 2 * tir_cornering_stiffness(&v->tyre.tir[0], 2000 * 9.80665 * 1.5 / (2 * 2.7),
	                                 v->tyre.tir[0].inflpres);
	CHECK_NEAR(v->cornering_stiffness_front, K, 1e-12, 0);
	CHECK(config_get_text(c, "tyre.file_rear", txt, sizeof txt) == 0 && strcmp(txt, "b.tir") == 0);
	CHECK(config_get_text(c, "tyre.file_front", txt, sizeof txt) == 0 && txt[0] == '\0');

	/* an edit: the rear on a.tir too, relative to the top file's folder */
	CHECK(config_set(c, "tyre.file_rear", "sub/a.tir", &e) == 0);
	v = config_vehicle(c);
	CHECK(v->tyre.tir[1].loaded && v->tyre.tir[1].form == ZMP_TIR_MF6);
	CHECK(config_dirty(c));
	/* a bad edit is refused and changes nothing */
	CHECK(config_set(c, "tyre.file_rear", "none.tir", &e) != 0);
	CHECK_STR_CONTAINS(e.msg, "none.tir: cannot open the tyre file");
	CHECK(config_vehicle(c)->tyre.tir[1].form == ZMP_TIR_MF6);
	/* saved into its own line, the comment of the other kept */
	CHECK(config_save(c, NULL, &e) == 0);
	CHECK_STR_CONTAINS(slurp(q), "file_rear = sub/a.tir\n");
	CHECK_STR_CONTAINS(slurp(p), "file = a.tir   # every wheel\n");
	config_free(c);
	c = config_load(q, &e);
	CHECK(c != NULL && config_vehicle(c)->tyre.tir[1].form == ZMP_TIR_MF6);
	CHECK(c != NULL && !config_dirty(c));
	config_free(c);

	/* a built-in key beside the files: refused, naming both with their lines */
	put(q, "include = sub/base.cfg\n", "[tyre]\nfile_rear = b.tir\nshape_factor = 1.4\n");
	CHECK(config_load(q, &e) == NULL);
	CHECK_STR_CONTAINS(e.msg, "top.cfg:4: tyre.shape_factor: the built-in tyre's keys do not "
	                   "apply with a tyre file (tyre.file = a.tir, ");
	CHECK_STR_CONTAINS(e.msg, "sub/base.cfg:15)");
	/* one axle on the built-in tyre: its keys and cornering stiffness stay */
	put(q, vehicle, "cornering_stiffness_rear = 90000\n[tyre]\nfile_front = b.tir\n"
	    "shape_factor = 1.4\n");
	c = config_load(q, &e);
	CHECK(c != NULL && config_vehicle(c)->cornering_stiffness_rear == 90000
	      && !config_vehicle(c)->tyre.tir[1].loaded);
	config_free(c);
	put(q, vehicle, "[tyre]\nfile_front = b.tir\n");
	CHECK(config_load(q, &e) == NULL);
	CHECK_STR_CONTAINS(e.msg, "cornering_stiffness_rear: required key missing");

	snprintf(src, sizeof src, "rm -rf %s", dir);
	CHECK(system(src) == 0);
	return check_done("test_config_tyre");
}
