/* config_tyre.c - [tyre] file, file_front, file_rear: the Magic Formula
 * property files a config names (doc/config.md §9).
 *
 * Read when a set of values is checked (cfg_check_set), so that a loaded
 * or edited config carries its tyres in zmp_vehicle.tyre.tir and the model
 * never touches a file.  A path is relative to the folder of the file whose
 * line set it (like an include); an edit's, to the config's own folder.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/config/config_int.h"
#include "core/model/tir.h"
#include "core/model/vehicle.h"

int
cfg_axle_file(const valset *vs, int axle)
{
	int i = CFG_YTEXT0 + 1 + axle;

	if (vs->y[i].set)
		return i;
	return vs->y[CFG_YTEXT0].set ? CFG_YTEXT0 : -1;
}

/* "CFG:LINE" of slot S, for messages ("" without origins). */
static void
origin(const zmp_config *c, const slot *s, int with_origin, char *buf, size_t len)
{
	if (with_origin && s->set && s->line > 0)
		snprintf(buf, len, ", %s:%d", cfg_file_name(c, s->file), s->line);
	else
		buf[0] = '\0';
}

/* Built-in tyre keys set while every axle has a file: refused, naming both. */
static int
refuse_builtin(const zmp_config *c, const valset *eff, int with_origin, zmp_err *err)
{
	int i, f = cfg_axle_file(eff, 0), r = cfg_axle_file(eff, 1);
	char at[ZMP_NAME_MAX + 32], fat[ZMP_NAME_MAX + 32];

	if (f < 0 || r < 0)
		return 0;
	for (i = 0; i < CFG_YTEXT0; i++) {
		const slot *s = &eff->y[i];
		if (!s->set)
			continue;
		at[0] = '\0';
		if (with_origin && s->line > 0)
			snprintf(at, sizeof at, "%s:%d: ", cfg_file_name(c, s->file), s->line);
		origin(c, &eff->y[f], with_origin, fat, sizeof fat);
		return zmp_err_set(err, ZMP_EINPUT, "%styre.%s: the built-in tyre's keys do not "
		    "apply with a tyre file (tyre.%s = %s%s): remove one of the two", at,
		    cfg_ykeys[i].name, cfg_ykeys[f].name, eff->ytext[f - CFG_YTEXT0], fat);
	}
	return 0;
}

/* The path to open for slot IDX's value. */
static void
resolve(const zmp_config *c, const valset *eff, int idx, char *out, size_t len)
{
	const char *val = eff->ytext[idx - CFG_YTEXT0];
	const slot *s = &eff->y[idx];
	char *dir;

	if (val[0] == '/') {
		snprintf(out, len, "%s", val);
		return;
	}
	dir = cfg_dir_of(s->file >= 0 ? cfg_file_name(c, s->file) : c->files[0]);
	if (dir == NULL || strcmp(dir, ".") == 0)
		snprintf(out, len, "%s", val);
	else
		snprintf(out, len, "%s/%s", dir, val);
	free(dir);
}

int
cfg_tyre_files(const zmp_config *c, const valset *eff, int with_origin, zmp_vehicle *v,
               zmp_err *err)
{
	int ax;

	if (refuse_builtin(c, eff, with_origin, err) != 0)
		return -1;
	for (ax = 0; ax < CFG_NYTEXT; ax++)
		snprintf(v->tyre.given[ax], sizeof v->tyre.given[ax], "%s",
		         eff->y[CFG_YTEXT0 + ax].set ? eff->ytext[ax] : "");
	for (ax = 0; ax < 2; ax++) {
		int idx = cfg_axle_file(eff, ax);
		char path[ZMP_NAME_MAX * 2 + 8], at[ZMP_NAME_MAX + 32];

		memset(&v->tyre.tir[ax], 0, sizeof v->tyre.tir[ax]);
		v->tyre.file[ax][0] = '\0';
		if (idx < 0)
			continue;
		resolve(c, eff, idx, path, sizeof path);
		if (strlen(path) >= sizeof v->tyre.file[ax])
			return zmp_err_set(err, ZMP_EINPUT, "tyre.%s: the path is too long",
			                   cfg_ykeys[idx].name);
		if (tir_load(path, &v->tyre.tir[ax], err) != 0) {
			origin(c, &eff->y[idx], with_origin, at, sizeof at);
			if (err != NULL) {
				size_t n = strlen(err->msg);
				snprintf(err->msg + n, sizeof err->msg - n, " (tyre.%s%s)",
				         cfg_ykeys[idx].name, at);
			}
			return -1;
		}
		snprintf(v->tyre.file[ax], sizeof v->tyre.file[ax], "%s", path);
	}
	return 0;
}

int
cfg_tyre_stiffness(const zmp_config *c, const valset *eff, int with_origin,
                   zmp_vehicle *v, zmp_err *err)
{
	zmp_derived d;
	zmp_err e2;
	int ax;

	(void)c;
	(void)with_origin;
	if (!v->tyre.tir[0].loaded && !v->tyre.tir[1].loaded)
		return 0;
	/* a vehicle that does not fold is validation's to report */
	if (vehicle_derive(v, &d, &e2) != 0)
		return 0;
	for (ax = 0; ax < 2; ax++) {
		const char *key = ax == 0 ? "cornering_stiffness_front" : "cornering_stiffness_rear";
		const zmp_tir *t = &v->tyre.tir[ax];
		double fz = d.m * ZMP_G * (ax == 0 ? d.b : d.a) / (2 * d.L), C;
		double p = v->tyre.inflation_pressure > 0 ? v->tyre.inflation_pressure : t->inflpres;
		if (!t->loaded || eff->v[cfg_keyindex(cfg_vkeys, NVKEYS, key)].set)
			continue;
		C = 2 * tir_cornering_stiffness(t, fz, p);
		if (!(C > 0))
			return zmp_err_set(err, ZMP_EINPUT, "%s: %s gives a cornering stiffness "
			    "of %.6g N/rad at the static wheel load %.6g N: not a tyre in ISO-W "
			    "axes (tyre.%s)", key, v->tyre.file[ax], C / 2, fz,
			    cfg_ykeys[cfg_axle_file(eff, ax)].name);
		if (ax == 0)
			v->cornering_stiffness_front = C;
		else
			v->cornering_stiffness_rear = C;
	}
	return 0;
}
