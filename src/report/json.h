/* json.h - the pieces of JSON every JSON writer shares (doc/output.md §2).
 *
 * Owns: nothing; writes to the caller's FILE.  Numbers go through
 * number.h, so the caller checks beforehand that they are finite.
 */
#ifndef ZMP_REPORT_JSON_H
#define ZMP_REPORT_JSON_H

#include <stdio.h>

/* S as a JSON string literal: '"' and '\\' escaped, \n and \t by name,
 * other control characters (and DEL) as \u00XX; bytes from 0x80 up
 * (UTF-8) passed through unchanged. */
void report_json_string(FILE *fp, const char *s);

/* A key and its number, for report_json_object. */
typedef struct report_kv { const char *k; double v; } report_kv;

/* {"k1": v1, "k2": v2} (keys are ours: written as they are). */
void report_json_object(FILE *fp, const report_kv *kv, int n);

/* "KEY": V (no separator before or after). */
void report_json_pair(FILE *fp, const char *key, double v);

#endif
