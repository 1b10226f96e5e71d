/* nonfinite.h - what the fuzz harnesses share about NaN and inf in
 * messages: a NaN or inf in a message is the program's own only when the
 * input never said one (a message may give back the file's own text: a
 * unit, a section name).  Header-only, for the harnesses. */
#ifndef ZMP_FUZZ_NONFINITE_H
#define ZMP_FUZZ_NONFINITE_H

#include <stddef.h>
#include <stdint.h>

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
