/* json.c - see json.h. */
#include "report/json.h"

#include "report/number.h"

void
report_json_string(FILE *fp, const char *s)
{
	const unsigned char *p = (const unsigned char *)s;

	fputc('"', fp);
	for (; *p; p++) {
		if (*p == '"' || *p == '\\')
			fprintf(fp, "\\%c", *p);
		else if (*p == '\n')
			fputs("\\n", fp);
		else if (*p == '\t')
			fputs("\\t", fp);
		else if (*p < 0x20 || *p == 0x7f)
			fprintf(fp, "\\u%04x", *p);
		else
			fputc(*p, fp);
	}
	fputc('"', fp);
}

void
report_json_pair(FILE *fp, const char *key, double v)
{
	fprintf(fp, "\"%s\": ", key);
	report_num(fp, v);
}

void
report_json_object(FILE *fp, const report_kv *kv, int n)
{
	int i;

	fputc('{', fp);
	for (i = 0; i < n; i++) {
		if (i)
			fputs(", ", fp);
		report_json_pair(fp, kv[i].k, kv[i].v);
	}
	fputc('}', fp);
}
