/* number.c - the number writer (see number.h). */
#include "report/number.h"

#include <locale.h>
#include <math.h>
#include <pthread.h>

static locale_t c_locale = (locale_t)0;
static pthread_once_t c_once = PTHREAD_ONCE_INIT;

static void
make_c_locale(void)
{
	c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0);
}

double
report_nz(double v)
{
	return v == 0 ? 0.0 : v;
}

int
report_num_str(char *buf, size_t len, double v)
{
	locale_t old = (locale_t)0;

	if (len > 0)
		buf[0] = '\0';
	if (!isfinite(v))
		return -1;
	/* the decimal point is the only locale-dependent character of %g:
	 * format in "C" on this thread, then switch back */
	pthread_once(&c_once, make_c_locale);
	if (c_locale != (locale_t)0)
		old = uselocale(c_locale);
	snprintf(buf, len, REPORT_NUM, report_nz(v));
	if (c_locale != (locale_t)0)
		uselocale(old);
	return 0;
}

int
report_num(FILE *fp, double v)
{
	char buf[REPORT_NUM_LEN];

	if (report_num_str(buf, sizeof buf, v) != 0)
		return -1;
	fputs(buf, fp);
	return 0;
}

report_numstr
report_n(double v)
{
	report_numstr n;

	report_num_str(n.s, sizeof n.s, v);
	return n;
}
