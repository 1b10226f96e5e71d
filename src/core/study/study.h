/* study.h - study files: many variants of one base config, numbered cases
 * (doc/studies.md §1-§3), and the effects of each varied key over the
 * collected metrics (doc/studies.md §6).
 *
 * A study is a [study] section (base, design, samples, seed) and one
 * [vary KEY] section per varied config key (values = N... UNIT, or
 * range = A .. B UNIT with steps).  Cases are numbered from 0 in the fixed
 * order of doc/studies.md §2; case I's settings are config key = text pairs
 * that study_apply() hands to config_set_many(), so every key and unit rule
 * is the config layer's.
 *
 * Owns: a zmp_study from study_load()/study_load_string() until study_free();
 * strings returned by the accessors point into it.  No I/O beyond reading
 * the study file and writing a case's config to the caller's stream; running cases and writing folders is the front end's
 * (src/batch/study_run.c).
 *
 * Errors: "FILE:LINE: KEY: message" (class ZMP_EINPUT), like config files;
 * ZMP_ESYSTEM for a file that cannot be read or no memory.
 */
#ifndef ZMP_STUDY_H
#define ZMP_STUDY_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "core/config/config.h"
#include "core/base/err.h"

/* Bounds, so that no study file can make a run endless (doc/studies.md §1):
 * at most 1e6 cases (the case folders' six digits), 1e6 lhs samples, 32
 * varied keys, 1e6 values or steps per key. */
#define STUDY_MAX_CASES 1000000L
#define STUDY_MAX_KEYS 32
#define STUDY_MAX_STEPS 1000000L

typedef enum { STUDY_FULL, STUDY_OAT, STUDY_LHS } study_design;

typedef struct zmp_study zmp_study;

/* Read and parse PATH.  The base config is not read here: study_resolve()
 * checks the [vary] keys against it. */
zmp_study *study_load(const char *path, zmp_err *err);
/* Parse TEXT (LEN bytes); NAME is used in messages, DIR is where a relative
 * base is looked up (NULL: the current directory). */
zmp_study *study_load_string(const char *text, size_t len, const char *name,
                             const char *dir, zmp_err *err);
void study_free(zmp_study *s);

/* Check every [vary] key against BASE (the study's base config, loaded by
 * the caller from study_base_path()): the key exists and takes a number,
 * each value's unit is of the key's kind, whole-number keys get whole
 * numbers, and every listed value and range end is accepted by config_set
 * on its own.  A value written without a unit gets the unit a config file
 * would give it (SI, or deg for steer_amplitude and bank_angle), so that
 * the settings mean the same whatever unit BASE's lines use. */
int study_resolve(zmp_study *s, const zmp_config *base, zmp_err *err);

const char *study_path(const zmp_study *s);
/* The base config's path: relative bases joined to the study's folder. */
const char *study_base_path(const zmp_study *s);
study_design study_get_design(const zmp_study *s);
/* [study] keep = full: a folder per case beside the shards (doc/studies.md §4). */
int study_keep_full(const zmp_study *s);
const char *study_design_name(study_design d);   /* "full", "oat", "lhs" */
long study_ncases(const zmp_study *s);
int study_nkeys(const zmp_study *s);
const char *study_key(const zmp_study *s, int k);  /* "payload.rack.height" */

/* Case I's setting of key K as config text ("50000 N*m/rad") into BUF:
 * returns 1 when the case sets K, 0 when K stays at the base (oat), -1 for
 * an I or K out of range. */
int study_case_text(const zmp_study *s, long i, int k, char *buf, size_t len);
/* The same setting's SI value (NaN when the case leaves K at the base). */
double study_case_si(const zmp_study *s, long i, int k);
/* Apply case I's settings to C (config_set_many: all or nothing). */
int study_apply(const zmp_study *s, long i, zmp_config *c, zmp_err *err);

/* Case I's config file into FP: an include of the base (absolute path) and
 * the case's settings in their sections, as a variant file would write them
 * (doc/config.md §3), so that loading it gives the base with study_apply()'s
 * settings.  Needs study_resolve() first; BASE is the resolved base. */
void study_write_case_config(FILE *fp, const zmp_study *s, const zmp_config *base,
                             long i);

/* The study as one canonical text: a study file that gives the same cases
 * (base as an absolute path, every unit explicit, numbers as parsed), for a
 * run's output folder; and its 64-bit FNV-1a hash, which tells whether a
 * folder belongs to this study.  Needs study_resolve() first.  The text is
 * the caller's to free (NULL: no memory). */
char *study_canonical(const zmp_study *s);
uint64_t study_hash(const zmp_study *s);

/* The main effect of each key on one metric (doc/studies.md §6): Y[i] is
 * case I's metric, OK[i] whether case I has one.  full and oat: the mean
 * at the key's largest value minus the mean at its smallest (over the
 * cases that have both, others' values averaged over); lhs: the slope of a
 * least-squares fit of Y on every key's SI value, times the key's range.
 * EFFECT[k] is NaN when it cannot be estimated (too few cases).  0, or -1
 * with ERR (no memory). */
int study_effects(const zmp_study *s, const double *y, const unsigned char *ok,
                  double *effect, zmp_err *err);

/* The generator lhs draws from (doc/studies.md §2.3), exposed for tests:
 * splitmix64's output function applied to X. */
uint64_t study_mix64(uint64_t x);
/* Stratum of case I for key K (a permutation of 0..N-1 for each K). */
long study_lhs_stratum(uint64_t seed, int k, long i, long n);

#endif
