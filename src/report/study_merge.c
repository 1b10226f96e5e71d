/* study_merge.c - the shards of a study folder in case order (see
 * study_merge.h): the first pass (headers, runs, broken records), then a
 * k-way merge of the runs on a binary heap.
 */
#include "report/study_merge.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <unistd.h>

#define BROKEN_KEEP 1000   /* broken records remembered, to name them */

typedef struct shard_file {
	char *path;
	shard_hdr h;
	int rank;                 /* order of (created, name): higher is newer */
} shard_file;

typedef struct run_span {
	int shard;
	off_t start, end;         /* byte offsets of its first line and past its last */
	long line;                /* its first line's number */
	int seq;                  /* runs of one shard: later is higher */
} run_span;

typedef struct broken_rec {
	long index;
	char *what;               /* "FILE:LINE: why" */
} broken_rec;

struct study_shards {
	const zmp_study *s;
	shard_file *f;
	int nf;
	run_span *run;
	int nrun, caprun;
	broken_rec *brk;
	int nbrk;
};

int
study_shards_count(const study_shards *sh)
{
	return sh->nf;
}

void
study_shards_close(study_shards *sh)
{
	int k;

	if (sh == NULL)
		return;
	for (k = 0; k < sh->nf; k++)
		free(sh->f[k].path);
	for (k = 0; k < sh->nbrk; k++)
		free(sh->brk[k].what);
	free(sh->brk);
	free(sh->f);
	free(sh->run);
	free(sh);
}

static int
has_suffix(const char *name)
{
	size_t n = strlen(name), k = strlen(SHARD_SUFFIX);

	return n > k && strcmp(name + n - k, SHARD_SUFFIX) == 0 && name[0] != '.';
}

static int
add_run(study_shards *sh, int shard, off_t start, long line, int seq)
{
	if (sh->nrun == sh->caprun) {
		int cap = sh->caprun ? sh->caprun * 2 : 16;
		run_span *r = realloc(sh->run, (size_t)cap * sizeof *r);
		if (r == NULL)
			return -1;
		sh->run = r;
		sh->caprun = cap;
	}
	sh->run[sh->nrun++] = (run_span){ shard, start, start, line, seq };
	return 0;
}

static void
add_broken(study_shards *sh, long index, const char *path, long line, const char *why)
{
	broken_rec *b;

	if (index < 0 || sh->nbrk >= BROKEN_KEEP)
		return;
	if (sh->nbrk % 64 == 0) {
		b = realloc(sh->brk, (size_t)(sh->nbrk + 64) * sizeof *b);
		if (b == NULL)
			return;
		sh->brk = b;
	}
	b = &sh->brk[sh->nbrk];
	if (asprintf(&b->what, "%s:%ld: %s", path, line, why) < 0)
		return;
	b->index = index;
	sh->nbrk++;
}

/* The first pass over shard K: its header, its runs, its broken records.
 * 0, 1 (left out, said on NOTES), or -1 with ERR. */
static int
scan_shard(study_shards *sh, int k, FILE *notes, zmp_err *err)
{
	shard_file *f = &sh->f[k];
	FILE *fp = fopen(f->path, "r");
	char *line = NULL, why[256];
	size_t cap = 0;
	ssize_t n;
	long lineno = 1, prev = -1;
	int seq = 0, rc = 0;
	off_t at;

	if (fp == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot read: %s", f->path, strerror(errno));
	n = getline(&line, &cap, fp);
	if (n <= 0 || line[n - 1] != '\n') {
		/* made, then killed before its first record was written whole */
		rc = 1;
		goto out;
	}
	switch (shard_parse_header(line, (size_t)n, study_hash(sh->s), &f->h, why, sizeof why)) {
	case -2:
		rc = zmp_err_set(err, ZMP_EINPUT, "%s: %s: remove it or use another folder",
		                 f->path, why);
		goto out;
	case -1:
		if (notes)
			fprintf(notes, "zmptui: %s: left out: %s\n", f->path, why);
		rc = 1;
		goto out;
	}
	at = n;   /* offsets counted, not asked (ftello is a system call) */
	for (;;) {
		long index;
		if ((n = getline(&line, &cap, fp)) < 0)
			break;
		lineno++;
		if (n > SHARD_LINE_MAX ||
		    shard_frame(sh->s, line, (size_t)n, &index, why, sizeof why) != 0) {
			if (n > SHARD_LINE_MAX)
				snprintf(why, sizeof why, "a line of %zd bytes", n);
			add_broken(sh, index, f->path, lineno, why);
			at += n;
			continue;
		}
		/* the runs, from the framing alone: a record whose content is
		 * wrong is found (and named) by the merge's full check */
		if ((prev < 0 || index <= prev) && add_run(sh, k, at, lineno, seq++) != 0) {
			rc = zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
			goto out;
		}
		prev = index;
		at += n;
		sh->run[sh->nrun - 1].end = at;
	}
	if (ferror(fp))
		rc = zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot read: %s", f->path, strerror(errno));
out:
	free(line);
	fclose(fp);
	return rc;
}

static int
by_created(const void *a, const void *b)
{
	const shard_file *x = a, *y = b;

	if (x->h.created != y->h.created)
		return x->h.created < y->h.created ? -1 : 1;
	return strcmp(x->path, y->path);
}

static int
by_index(const void *a, const void *b)
{
	const broken_rec *x = a, *y = b;

	return x->index < y->index ? -1 : x->index > y->index;
}

study_shards *
study_shards_open(const char *dir, const zmp_study *s, FILE *notes, zmp_err *err)
{
	study_shards *sh = calloc(1, sizeof *sh);
	DIR *d;
	struct dirent *e;
	int cap = 0, k, keep;

	if (sh == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		return NULL;
	}
	sh->s = s;
	if ((d = opendir(dir)) == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot read: %s", dir, strerror(errno));
		free(sh);
		return NULL;
	}
	while ((e = readdir(d)) != NULL) {
		if (!has_suffix(e->d_name))
			continue;
		if (sh->nf == cap) {
			shard_file *f = realloc(sh->f, (size_t)(cap = cap ? cap * 2 : 16) * sizeof *f);
			if (f == NULL)
				goto nomem;
			sh->f = f;
		}
		memset(&sh->f[sh->nf], 0, sizeof sh->f[0]);
		if (asprintf(&sh->f[sh->nf].path, "%s/%s", dir, e->d_name) < 0)
			goto nomem;
		sh->nf++;
	}
	closedir(d);
	d = NULL;
	/* by name first, so the runs (and any message) come in one order on
	 * every machine, whatever readdir's */
	for (k = 1; k < sh->nf; k++)
		for (int j = k; j > 0 && strcmp(sh->f[j - 1].path, sh->f[j].path) > 0; j--) {
			shard_file t = sh->f[j];
			sh->f[j] = sh->f[j - 1];
			sh->f[j - 1] = t;
		}
	for (k = 0, keep = 0; k < sh->nf; k++) {
		int first_run = sh->nrun, rc = scan_shard(sh, k, notes, err);
		if (rc < 0)
			goto fail;
		if (rc > 0) {
			sh->nrun = first_run;
			free(sh->f[k].path);
			sh->f[k].path = NULL;
		}
	}
	/* drop the shards left out, renumbering the runs */
	{
		int *to = malloc((size_t)(sh->nf ? sh->nf : 1) * sizeof *to);
		if (to == NULL)
			goto nomem;
		for (k = 0; k < sh->nf; k++) {
			to[k] = sh->f[k].path ? keep : -1;
			if (sh->f[k].path)
				sh->f[keep++] = sh->f[k];
		}
		for (k = 0; k < sh->nrun; k++)
			sh->run[k].shard = to[sh->run[k].shard];
		free(to);
		sh->nf = keep;
	}
	/* ranks: the newest shard's record of a case wins */
	{
		shard_file *sorted = malloc((size_t)(sh->nf ? sh->nf : 1) * sizeof *sorted);
		if (sorted == NULL)
			goto nomem;
		if (sh->nf > 0) {   /* sh->f is NULL in a folder without shards */
			memcpy(sorted, sh->f, (size_t)sh->nf * sizeof *sorted);
			qsort(sorted, (size_t)sh->nf, sizeof *sorted, by_created);
		}
		for (k = 0; k < sh->nf; k++)
			for (int j = 0; j < sh->nf; j++)
				if (sorted[j].path == sh->f[k].path)
					sh->f[k].rank = j;
		free(sorted);
	}
	if (sh->nbrk > 0)
		qsort(sh->brk, (size_t)sh->nbrk, sizeof *sh->brk, by_index);
	return sh;
nomem:
	zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
fail:
	if (d)
		closedir(d);
	study_shards_close(sh);
	return NULL;
}

/* ---- the merge ------------------------------------------------------------ */

typedef struct cursor {
	int fd;                   /* -1: closed (with many runs, open for a read only) */
	int keep_open;
	const run_span *run;
	const shard_file *f;
	char *buf;                /* bytes [at, have) read and not yet taken */
	size_t cap, have, at;
	off_t next;               /* the file offset of buf[have] */
	long lineno;
	shard_rec r;              /* the current record; its error is in BUF */
} cursor;

/* The cursor's next line (with its end of line, unless the run ends in a
 * torn one) at *LINE: its length, 0 at the end of the run, -1 (errno) for
 * a read error.  Reads its own buffer with pread, never past the run, so a
 * folder of thousands of shards needs no file open for each. */
static ssize_t
next_line(cursor *c, char **line)
{
	for (;;) {
		char *nl = memchr(c->buf + c->at, '\n', c->have - c->at);
		size_t want;
		ssize_t n;

		if (nl != NULL) {
			*line = c->buf + c->at;
			n = nl - *line + 1;
			c->at += (size_t)n;
			return n;
		}
		memmove(c->buf, c->buf + c->at, c->have - c->at);
		c->have -= c->at;
		c->at = 0;
		if (c->have == c->cap) {
			if (c->cap > (size_t)SHARD_LINE_MAX) {
				*line = c->buf;   /* too long to be ours: the check says so */
				c->at = c->have;
				return (ssize_t)c->have;
			}
			char *p = realloc(c->buf, 2 * c->cap);
			if (p == NULL)
				return -1;
			c->buf = p;
			c->cap *= 2;
		}
		want = c->cap - c->have;
		if ((off_t)want > c->run->end - c->next)
			want = (size_t)(c->run->end - c->next);
		n = 0;
		if (want > 0) {
			if (c->fd < 0 && (c->fd = open(c->f->path, O_RDONLY | O_CLOEXEC)) < 0)
				return -1;
			n = pread(c->fd, c->buf + c->have, want, c->next);
			if (!c->keep_open) {
				close(c->fd);
				c->fd = -1;
			}
			if (n < 0)
				return -1;
		}
		if (n == 0) {
			*line = c->buf;
			c->at = c->have;
			return (ssize_t)c->have;   /* the run's end (0), or a torn last line */
		}
		c->have += (size_t)n;
		c->next += n;
	}
}

/* Records the merge's check found broken, ahead of the case being
 * written (each cursor finds them in case order), to name a missing case's. */
typedef struct ahead {
	broken_rec b[BROKEN_KEEP];
	int n;
} ahead;

/* The cursor's next complete record: 1, or 0 at the end of its run.  A
 * broken one on the way is remembered in A (to name it). */
static int
advance(const study_shards *sh, cursor *c, ahead *a, int *bad)
{
	char why[256], *line;

	for (;;) {
		ssize_t n = next_line(c, &line);
		if (n <= 0) {
			*bad |= n < 0;
			return 0;
		}
		c->lineno++;
		if (n <= SHARD_LINE_MAX &&
		    shard_check(sh->s, &c->f->h, line, (size_t)n, &c->r, why, sizeof why) == 0)
			return 1;
		if (c->r.index >= 0 && a->n < BROKEN_KEEP &&
		    asprintf(&a->b[a->n].what, "%s:%ld: %s", c->f->path, c->lineno, why) >= 0)
			a->b[a->n++].index = c->r.index;
	}
}

/* Heap order: the smaller case first; of one case, the newer record. */
static int
before(const cursor *a, const cursor *b)
{
	if (a->r.index != b->r.index)
		return a->r.index < b->r.index;
	if (a->f->rank != b->f->rank)
		return a->f->rank > b->f->rank;
	return a->run->seq > b->run->seq;
}

static void
sift_down(cursor **h, int n, int k)
{
	for (;;) {
		int l = 2 * k + 1, m = k;
		if (l < n && before(h[l], h[m]))
			m = l;
		if (l + 1 < n && before(h[l + 1], h[m]))
			m = l + 1;
		if (m == k)
			return;
		cursor *t = h[k];
		h[k] = h[m];
		h[m] = t;
		k = m;
	}
}

int
study_shards_merge(study_shards *sh, study_case_fn fn, void *ctx, zmp_err *err)
{
	cursor *cur = calloc((size_t)(sh->nrun ? sh->nrun : 1), sizeof *cur);
	cursor **heap = calloc((size_t)(sh->nrun ? sh->nrun : 1), sizeof *heap);
	char *err_copy = NULL;
	size_t err_cap = 0;
	char texts[ZMP_NMETRICS][48];
	ahead *a = calloc(1, sizeof *a);
	long i, n = study_ncases(sh->s);
	int k, nh = 0, rc = -1, b = 0, bad = 0, keep_open;
	struct rlimit rl;

	/* a file open for each run while they fit well under the limit, else
	 * opened for each read (a Slurm array's thousands of shards) */
	keep_open = getrlimit(RLIMIT_NOFILE, &rl) == 0 &&
	            (rl.rlim_cur == RLIM_INFINITY || (rlim_t)sh->nrun + 64 < rl.rlim_cur);

	for (k = 0; cur && k < sh->nrun; k++)
		cur[k].fd = -1;
	if (cur == NULL || heap == NULL || a == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto out;
	}
	for (k = 0; k < sh->nrun; k++) {
		cursor *c = &cur[k];
		c->run = &sh->run[k];
		c->f = &sh->f[c->run->shard];
		c->lineno = c->run->line - 1;
		c->next = c->run->start;
		c->fd = -1;
		c->keep_open = keep_open;
		c->cap = sh->nrun <= 64 ? 65536 : 8192;
		if ((c->buf = malloc(c->cap)) == NULL) {
			zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
			goto out;
		}
		if (advance(sh, c, a, &bad))
			heap[nh++] = c;
		if (bad) {
			zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot read: %s", c->f->path,
			            strerror(errno));
			goto out;
		}
	}
	for (k = nh / 2 - 1; k >= 0; k--)
		sift_down(heap, nh, k);
	for (i = 0; i < n; i++) {
		shard_rec best;
		int have = 0, st;
		const char *broken = NULL;

		/* the top is this case's newest record; the others of it go */
		while (nh > 0 && heap[0]->r.index <= i) {
			cursor *c = heap[0];
			if (!have && c->r.index == i) {
				best = c->r;
				/* the texts live in the cursor's line, which moves on */
				for (int m = 0; m < ZMP_NMETRICS; m++) {
					best.text[m] = NULL;
					if (c->r.text[m] && strlen(c->r.text[m]) < sizeof texts[m]) {
						strcpy(texts[m], c->r.text[m]);
						best.text[m] = texts[m];
					}
				}
				if (best.error) {
					size_t len = strlen(best.error) + 1;
					if (len > err_cap) {
						char *p = realloc(err_copy, len);
						if (p == NULL) {
							zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
							goto out;
						}
						err_copy = p;
						err_cap = len;
					}
					memcpy(err_copy, best.error, len);
					best.error = err_copy;
				}
				have = 1;
			}
			if (advance(sh, c, a, &bad))
				sift_down(heap, nh, 0);
			else {
				heap[0] = heap[--nh];
				sift_down(heap, nh, 0);
			}
			if (bad) {
				zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot read: %s", c->f->path,
				            strerror(errno));
				goto out;
			}
		}
		while (b < sh->nbrk && sh->brk[b].index < i)
			b++;
		if (!have && b < sh->nbrk && sh->brk[b].index == i)
			broken = sh->brk[b].what;
		for (k = 0; !have && !broken && k < a->n; k++)
			if (a->b[k].index == i)
				broken = a->b[k].what;
		if (a->n && (i & 1023) == 0) {
			/* forget what is behind us, so A has room for what is ahead */
			int w = 0;
			for (k = 0; k < a->n; k++)
				if (a->b[k].index < i)
					free(a->b[k].what);
				else
					a->b[w++] = a->b[k];
			a->n = w;
		}
		st = !have ? STUDY_MISSING : best.failed ? STUDY_FAILED : STUDY_OK;
		if (fn(ctx, i, st, have ? &best : NULL, broken) != 0)
			goto out;
	}
	rc = 0;
out:
	for (k = 0; cur && k < sh->nrun; k++) {
		if (cur[k].fd >= 0)
			close(cur[k].fd);
		free(cur[k].buf);
	}
	for (k = 0; a && k < a->n; k++)
		free(a->b[k].what);
	free(a);
	free(err_copy);
	free(cur);
	free(heap);
	return rc;
}
