/* test_tir.c - the .tir reader's syntax and the Magic Formula's pieces that
 * the batch tests (tests/tir.sh) do not reach: dFy0/dFz against a
 * Richardson-extrapolated difference, the mirror identity, the cornering
 * stiffness against 4.E25 in closed form, and the reader's edge cases. */
#include <math.h>
#include <string.h>

#include "core/model/tir.h"
#include "check.h"

static const char mf6[] =
	"!:comment line\r\n"
	"$ another\r\n"
	"[units]\r\n"
	"length = 'mm'\r\n"
	"force\t=\t\"newton\"   $ double quotes too\r\n"
	"[Model]\r\n"
	"fittyp = 62\r\n"
	"tyreside = 'right'\r\n"
	"[SHAPE]\r\n"
	"{radial width}\r\n"
	" 1.00 0.00\r\n"
	"-0.5 .5\r\n"
	"[OPERATING_CONDITIONS]\r\n"
	"NOMPRES = 2e5\r\n"
	"INFLPRES = 2.4e5 ! a comment after the value\r\n"
	"[VERTICAL]\r\n"
	"FNOMIN = 5000\r\n"
	"SOME_OTHER_KEY = 'ignored text'\r\n"
	"[LATERAL_COEFFICIENTS]\r\n"
	"pcy1 = 1.3\r\n"
	"PDY1 = 0.95\r\n"
	"PDY2 = -0.12\r\n"
	"PEY1 = -0.6\r\n"
	"PEY2 = -0.3\r\n"
	"PKY1 = -14\r\n"
	"PKY2 = 1.6\r\n"
	"PKY4 = 2.1\r\n"
	"PKY6 = -0.9\r\n"
	"PKY7 = -0.2\r\n"
	"PPY1 = -0.4\r\n"
	"PPY2 = 0.6\r\n"
	"PPY3 = -0.1\r\n"
	"PPY4 = 0.2\r\n"
	"PVY3 = -0.3\r\n"
	"PHY1 = 0.004\r\n"
	"PVY1 = 0.03\r\n";

static int
parse(const char *text, zmp_tir *t, zmp_err *e)
{
	return tir_parse_text(text, strlen(text), "t.tir", t, e);
}

int
main(void)
{
	zmp_tir t;
	zmp_err e;
	int i;

	CHECK(parse(mf6, &t, &e) == 0);
	CHECK(t.loaded && t.form == ZMP_TIR_MF6 && t.fittyp == 62 && t.side == ZMP_TIR_RIGHT);
	CHECK_NEAR(t.fnomin, 5000, 0, 0);
	CHECK_NEAR(t.nompres, 2e5, 0, 0);
	CHECK_NEAR(t.inflpres, 2.4e5, 0, 0);
	CHECK_NEAR(t.c[TIR_PCY1], 1.3, 0, 0);
	CHECK_NEAR(t.c[TIR_PKY4], 2.1, 0, 0);
	CHECK_NEAR(t.c[TIR_LMUY], 1, 0, 0);    /* a scaling left out is 1 */
	CHECK_NEAR(t.c[TIR_PEY3], 0, 0, 0);    /* a coefficient left out is 0 */

	/* dFy0/dFz: the central difference against Richardson's extrapolation
	 * of three coarser ones, over slip, camber and load */
	{
		static const double al[] = { -0.25, -0.03, 0, 0.004, 0.12 };
		static const double ga[] = { -0.08, 0, 0.05 };
		static const double fz[] = { 1500, 5000, 9000 };
		size_t a, g, k;
		for (a = 0; a < 5; a++)
			for (g = 0; g < 3; g++)
				for (k = 0; k < 3; k++) {
					double df, h = 20, d1, d2, d3, r;
					tir_fy0(&t, al[a], fz[k], ga[g], 2.2e5, &df);
					d1 = (tir_fy0(&t, al[a], fz[k] + h, ga[g], 2.2e5, NULL)
					      - tir_fy0(&t, al[a], fz[k] - h, ga[g], 2.2e5, NULL)) / (2 * h);
					d2 = (tir_fy0(&t, al[a], fz[k] + h / 2, ga[g], 2.2e5, NULL)
					      - tir_fy0(&t, al[a], fz[k] - h / 2, ga[g], 2.2e5, NULL)) / h;
					d3 = (tir_fy0(&t, al[a], fz[k] + h / 4, ga[g], 2.2e5, NULL)
					      - tir_fy0(&t, al[a], fz[k] - h / 4, ga[g], 2.2e5, NULL)) / (h / 2);
					/* O(h^4), then O(h^6) */
					r = (64 * (16 * d3 - d2) / 15 - (16 * d2 - d1) / 15) / 63;
					CHECK_NEAR(df, r, 1e-6, 1e-7);
				}
	}
	/* the mirror: the other side's force is -Fy0(-alpha, -gamma), exactly */
	CHECK(tir_fy_side(&t, ZMP_TIR_LEFT, 0.07, 4000, 0.02, 2.4e5, NULL)
	      == -tir_fy0(&t, -0.07, 4000, -0.02, 2.4e5, NULL));
	CHECK(tir_fy_side(&t, ZMP_TIR_RIGHT, 0.07, 4000, 0.02, 2.4e5, NULL)
	      == tir_fy0(&t, 0.07, 4000, 0.02, 2.4e5, NULL));
	CHECK(tir_fy0(&t, 0.1, 0, 0, 2.4e5, NULL) == 0);   /* lifted: no force */

	/* the cornering stiffness without shifts: -Kya of 4.E25 at gamma = 0 */
	{
		zmp_tir u = t;
		double fz = 4200, fz0 = 5000, dpi = (2.4e5 - 2e5) / 2e5;
		double kya = -14 * fz0 * (1 - 0.4 * dpi)
		             * sin(2.1 * atan(fz / fz0 / (1.6 * (1 + 0.6 * dpi))));
		u.c[TIR_PHY1] = u.c[TIR_PVY1] = 0;
		CHECK_NEAR(tir_cornering_stiffness(&u, fz, 2.4e5), -kya, 1e-8, 0);
	}

	/* the reader's edges */
	CHECK(parse("", &t, &e) != 0);
	CHECK_STR_CONTAINS(e.msg, "t.tir:1: FITTYP: missing");
	CHECK(tir_parse_text("FITTYP = 5\n\0\n", 13, "t.tir", &t, &e) != 0);
	CHECK_STR_CONTAINS(e.msg, "t.tir:2: a NUL byte");
	CHECK(parse("[UNITS\n", &t, &e) != 0);
	CHECK_STR_CONTAINS(e.msg, "t.tir:1: a section name without ']'");
	CHECK(parse("FITTYP = 5 6\n", &t, &e) != 0);
	CHECK_STR_CONTAINS(e.msg, "t.tir:1: FITTYP: unexpected '6' after the value");
	CHECK(parse("FITTYP =\n", &t, &e) != 0);
	CHECK_STR_CONTAINS(e.msg, "t.tir:1: FITTYP: no value");
	CHECK(parse("FITTYP = 5\nFNOMIN = 4000\nPCY1 = 1\nPDY1 = 1\nPKY1 = -10\nPKY2 = 2\n"
	            "[UNITS]\nFORCE = 'lbf'\n", &t, &e) != 0);
	CHECK_STR_CONTAINS(e.msg, "t.tir:8: FORCE: unit 'lbf' is not one zmptui converts");
	/* a PAC2002 file has no pressure: no NOMPRES needed */
	CHECK(parse("PROPERTY_FILE_FORMAT = 'PAC2002'\nFNOMIN = 4000\nPCY1 = 1\nPDY1 = 1\n"
	            "PKY1 = -10\nPKY2 = 2\n", &t, &e) == 0);
	CHECK(t.form == ZMP_TIR_MF52 && t.fittyp == 0 && t.side == ZMP_TIR_LEFT);
	CHECK(tir_load("/nonexistent/x.tir", &t, &e) != 0);
	CHECK_STR_CONTAINS(e.msg, "/nonexistent/x.tir: cannot open the tyre file");
	for (i = 0; i < TIR_NCOEF; i++)
		CHECK(tir_coef_name(i)[0] != '\0');
	return check_done("test_tir");
}
