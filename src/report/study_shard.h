/* study_shard.h - a study's results as shards (doc/studies.md §4): the
 * record format, the one check that says whether a record is a complete
 * case (the run's resume and --collect both use it, so they agree), and
 * the shard header that names the study a shard belongs to.
 *
 * A shard is an append-only text file DIR/NAME.shard: a header line, then
 * one line per case, each ending in the CRC-32 of the line before it, so a
 * line cut short by a kill or mangled on the disk is told from a complete
 * one by itself.  Each worker of a run writes its own shard, its case
 * numbers increasing, so --collect merges sorted runs.
 *
 * Owns: a shard_buf's text (shard_buf_free); a shard_hdr holds only values.
 * Records parsed by shard_check() point into the caller's line, which the
 * check changes (the error is unescaped in place).
 */
#ifndef ZMP_STUDY_SHARD_H
#define ZMP_STUDY_SHARD_H

#include <stddef.h>
#include <stdint.h>

#include "core/config/config.h"
#include "core/analysis/results.h"
#include "core/study/study.h"

#define SHARD_SUFFIX ".shard"
#define SHARD_MAGIC "zmptui-study-shard"
#define SHARD_VERSION 1
/* A line longer than this is not ours: broken. */
#define SHARD_LINE_MAX (1L << 20)

/* A growing text: the record (or header) being written. */
typedef struct shard_buf {
	char *p;
	size_t len, cap;
	int nomem;
} shard_buf;

void shard_buf_free(shard_buf *b);

/* CRC-32 (IEEE 802.3, as zlib's crc32) of LEN bytes. */
uint32_t shard_crc32(const char *p, size_t len);

/* The header line into B: the study's hash, the writer's host and pid, the
 * time the shard was made (ns since 1970: newer shards win duplicates),
 * whether its cases have the simulated critical steer (--critical), and
 * the metric names in the order the records give them. */
void shard_header(shard_buf *b, uint64_t hash, const char *host, long pid,
                  uint64_t created, int critical);

/* Case I's record into B (appended): its settings (as study_case_text
 * writes them), the resolved values of C that differ from BASE (C NULL: the
 * settings were refused), then METRICS (NULL for a failed case, whose
 * message is ERROR). */
void shard_record(shard_buf *b, const zmp_study *s, long i, const zmp_config *base,
                  const zmp_config *c, const zmp_metrics *metrics, const char *error);

typedef struct shard_hdr {
	uint64_t hash, created;
	int critical;            /* its cases were run with --critical */
	int map[ZMP_NMETRICS];   /* our metric m is the record's item map[m]; -1 absent */
	int nitems;              /* metric items a record has */
} shard_hdr;

/* Parse header LINE (LEN bytes with its '\n').  0; -1 with WHY (not a shard
 * header, a checksum that does not match, another version); -2 with WHY
 * when it is the header of another study than HASH. */
int shard_parse_header(const char *line, size_t len, uint64_t hash, shard_hdr *h,
                       char *why, size_t whylen);

typedef struct shard_rec {
	long index;              /* -1: not even the case number is readable */
	int failed;
	double metrics[ZMP_NMETRICS];   /* NaN: none (null in results JSON) */
	const char *text[ZMP_NMETRICS]; /* each as written (report/number.h's format,
	                                 * so a table copies it): in the line; NULL:
	                                 * none (or, from the merge, too long to keep) */
	const char *error;       /* failed: the message, in the line */
} shard_rec;

/* The framing alone: LINE ends in '\n' and its checksum, and starts with a
 * case of S (*INDEX, -1 when not even that is readable).  0, or -1 with
 * WHY.  shard_check() begins with it; --collect's first pass, which only
 * looks for the runs of case numbers, needs no more. */
int shard_frame(const zmp_study *s, const char *line, size_t len, long *index, char *why,
                size_t whylen);

/* The one check (doc/studies.md §4): is LINE (LEN bytes, with its '\n' if
 * it has one) a complete record of a case of S?  Its framing (the end of
 * line, the checksum), the case number (a case of S), the status, the
 * settings (exactly case INDEX's), the metrics (numbers, as many as the
 * header names) or the error.  0 with R, or -1 with WHY (R->index set when
 * it could be read).  LINE is changed. */
int shard_check(const zmp_study *s, const shard_hdr *h, char *line, size_t len,
                shard_rec *r, char *why, size_t whylen);

#endif
