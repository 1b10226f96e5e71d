/* fuzz_tir.c - libFuzzer harness for the Magic Formula property-file reader
 * and the pure lateral force (tir.h).
 *
 * Input: the bytes of a .tir file, read with tir_parse_text() (no file
 * system: the reader's own work).  Besides "no crash, no leak, no UB", the
 * harness checks the reader's promises and abort()s when one is broken:
 *  - an error is "FUZZ.tir:LINE: KEY: message" (or "FUZZ.tir:LINE: message")
 *    and leaves the caller's record untouched;
 *  - a file read has FNOMIN > 0, NOMPRES and INFLPRES > 0 for MF 6, every
 *    coefficient finite, a known form and side;
 *  - Fy0 and dFy0/dFz are finite or (for a file whose numbers overflow the
 *    formula) at least never make the mirrored force differ from the
 *    negated one: tir_fy_side(other side) == -Fy0(-alpha, -gamma).
 *
 * Built by "make fuzz-tir" (clang -fsanitize=fuzzer,address,undefined); the
 * same file is linked into tests/test_fuzz_tir (make check), which replays
 * tests/fuzz/regress-tir, tests/data/tir and the bad-input catalogue's
 * tests/data/bad/tir.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/model/tir.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int
is_located(const char *msg)
{
	const char *p = "FUZZ.tir:";
	size_t n = strlen(p);

	if (strncmp(msg, p, n) != 0)
		return 0;
	msg += n;
	if (*msg < '0' || *msg > '9')
		return 0;
	while (*msg >= '0' && *msg <= '9')
		msg++;
	return strncmp(msg, ": ", 2) == 0 && msg[2] != '\0';
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	zmp_tir t, before;
	zmp_err err;
	int i, rc;

	memset(&t, 0x5a, sizeof t);
	before = t;
	rc = tir_parse_text((const char *)data, size, "FUZZ.tir", &t, &err);
	if (rc != 0) {
		if (!is_located(err.msg) || memcmp(&t, &before, sizeof t) != 0)
			abort();
		return 0;
	}
	if (!t.loaded || !(t.fnomin > 0) || !isfinite(t.fnomin)
	    || (t.form != ZMP_TIR_MF52 && t.form != ZMP_TIR_MF6)
	    || (t.side != ZMP_TIR_LEFT && t.side != ZMP_TIR_RIGHT))
		abort();
	if (t.form == ZMP_TIR_MF6 && !(t.nompres > 0 && t.inflpres > 0))
		abort();
	for (i = 0; i < TIR_NCOEF; i++)
		if (!isfinite(t.c[i]))
			abort();
	{
		static const double alpha[] = { -0.3, -0.01, 0, 0.02, 0.35 };
		static const double gam[] = { -0.1, 0, 0.05 };
		zmp_tir_side other = t.side == ZMP_TIR_LEFT ? ZMP_TIR_RIGHT : ZMP_TIR_LEFT;
		size_t a, g;
		for (a = 0; a < sizeof alpha / sizeof alpha[0]; a++)
			for (g = 0; g < sizeof gam / sizeof gam[0]; g++) {
				double df, f = tir_fy0(&t, -alpha[a], t.fnomin, -gam[g], t.inflpres, &df);
				double m = tir_fy_side(&t, other, alpha[a], t.fnomin, gam[g], t.inflpres, NULL);
				if (!(m == -f) && !(isnan(m) && isnan(f)))
					abort();
				if (tir_fy0(&t, alpha[a], -1, gam[g], t.inflpres, &df) != 0 || df != 0)
					abort();
			}
	}
	return 0;
}
