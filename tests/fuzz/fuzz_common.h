/* fuzz_common.h - what the fuzz harnesses share: the temporary file a
 * harness whose reader takes paths writes each input to, and the rule for
 * NaN and inf in messages (one is the program's own only when the input
 * never said one: a message may give back the file's own text, a unit, a
 * section name).  Header-only, for the harnesses. */
#ifndef ZMP_FUZZ_COMMON_H
#define ZMP_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* A new empty file $TMPDIR/fuzz-TAG-XXXXXX (else in /tmp), its name in
 * PATH; aborts when it cannot be made. */
static inline void
fuzz_tmpfile(char *path, size_t len, const char *tag)
{
	const char *t = getenv("TMPDIR");
	int fd;

	snprintf(path, len, "%s/fuzz-%s-XXXXXX", t && *t ? t : "/tmp", tag);
	fd = mkstemp(path);
	if (fd < 0)
		abort();
	close(fd);
}

/* PATH holds exactly DATA (SIZE bytes) afterwards; aborts otherwise. */
static inline void
fuzz_put(const char *path, const uint8_t *data, size_t size)
{
	FILE *fp = fopen(path, "wb");

	if (fp == NULL || (size && fwrite(data, 1, size, fp) != size) || fclose(fp) != 0)
		abort();
}

/* Does the input itself say "nan" or "inf" (any case)? */
static inline int
mentions_nonfinite(const uint8_t *d, size_t n)
{
	size_t i;

	for (i = 0; i + 3 <= n; i++) {
		char a = (char)(d[i] | 0x20), b = (char)(d[i + 1] | 0x20), c = (char)(d[i + 2] | 0x20);
		if ((a == 'n' && b == 'a' && c == 'n') || (a == 'i' && b == 'n' && c == 'f'))
			return 1;
	}
	return 0;
}

#endif
