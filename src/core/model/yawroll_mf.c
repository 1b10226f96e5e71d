/* yawroll_mf.c - model yawroll-mf: the yaw-roll model with saturating tyres
 * and lateral load transfer (doc/physics.md §8, §9).
 *
 * The states, the mass matrix and every term of the equations of motion but
 * the axle forces are yawroll's (yawroll.c), so init starts from it: its
 * M (inverted here once), its kinematics rows and its linear trim as
 * Newton's first guess.  Each axle force is the sum of two wheels'
 * Magic-Formula forces under their own loads, and those loads depend on the
 * forces and on dv/dt, dr/dt (§9.1): the right-hand side solves that loop
 * by fixed-point iteration on (F_yf, F_yr) every time it is called.
 *
 * The linearisation the analytic preview and the eigenvalues use is this
 * model's own, by central differences with a Richardson step (M = I,
 * A = df/dx, B = df/ddelta at the trim).
 */
#include "core/model/model.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Layout of m->priv. */
#define P_MINV 0   /* M^-1, 16 */
#define P_MSHS 16  /* (m_s/m) h_s, for a_Gy */
#define P_FZNF 17  /* nominal wheel loads, front and rear (N) */
#define P_FZNR 18
#define P_KREF 19  /* sin(2 atan(1/k_2)): K_y at the nominal load */
#define P_JZ 20    /* dFz_w/dF_yf, dFz_w/dF_yr for each wheel w: 8 */
#define P_AXLE 28  /* per axle (front, then rear), 4 each: */
#define A_IFZN 0   /*   1 / nominal wheel load */
#define A_IK2 1    /*   1 / k_2 */
#define A_KC 2     /*   C_axle / 2 / sin(2 atan(1/k_2)): K_y = A_KC 2u/(1+u^2) */
#define P_TAB_OK 36 /* 1: tyre_tab holds the shape function (shape_build) */

/* The algebraic loop: relative accuracy, and iterations before giving up
 * (it contracts by the load transfer's small share, ~0.1 an iteration). */
#define LOOP_TOL 1e-12
#define LOOP_MAX 100
/* Below this share of mu0 a wheel's friction is not a tyre any more. */
#define MU_FLOOR 0.05

static const char *const mf_state_names[] = { "v", "r", "phi", "p" };

/* atan to within 2 ulp of libm's (Moshier's rational approximation on
 * [0, 0.66] after reduction by pi/4 or pi/2): libm's atan was 40 % of a
 * yawroll-mf sweep, and the loop below calls it twice a wheel.  Odd, and
 * exact at 0; NaN in, NaN out. */
static inline double
mf_atan(double x)
{
	/* pi/2 = PIO2 + MOREBITS to twice a double's precision */
	static const double PIO2 = 1.57079632679489661923, PIO4 = 0.785398163397448309616,
	                    MOREBITS = 6.123233995736765886130e-17, T3P8 = 2.41421356237309504880;
	double a = fabs(x), t, y, extra, z, p, q;

	if (a > T3P8) {
		t = -1 / a;
		y = PIO2;
		extra = MOREBITS;
	} else if (a > 0.66) {
		t = (a - 1) / (a + 1);
		y = PIO4;
		extra = 0.5 * MOREBITS;
	} else {
		t = a;
		y = 0;
		extra = 0;
	}
	z = t * t;
	p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z
	      - 7.500855792314704667340e1) * z - 1.228866684490136173410e2) * z
	    - 6.485021904942025371773e1;
	q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z
	      + 4.328810604912902668951e2) * z + 4.853903996359136964868e2) * z
	    + 1.945506571482613964425e2;
	return copysign(y + (extra + (t + t * z * p / q)), x);
}

/* ---- the shape function --------------------------------------------------
 *
 * A wheel's force is D Y(B alpha) with Y(x) = sin(C atan(x - E (x - atan x))):
 * C and E are the model's, so Y is one function of one variable for the
 * whole run.  init tabulates R(x) = Y(x) / x (even, smooth, C at 0; Y = x R
 * keeps Y's relative accuracy at small slip) on u = x / (1 + x) in [0, 1):
 * TY_SEG segments, each a degree-TY_DEG polynomial in its local t in
 * [-1, 1] (Chebyshev interpolation, stored as powers of t).  One division
 * and a Horner pass then replace two atan and a sin, and give dY/dx on the
 * way.  init checks the table against the formula between the nodes and
 * falls back to the formula (P_TAB_OK 0) if any value is off by more than
 * TY_CHECK relative (1e-15 absolute past x = 10): over C in [1, 2], E in
 * [-10, 1] (the [tyre] bounds) the worst seen is 1.2e-14, at x ~ 200; the
 * check is there so that no parameter set can make it silently wrong. */
#define TY_SEG 64
#define TY_DEG 11   /* shape_tab's Horner is written out for 11 */
#define TY_CHECK 5e-14

static double
shape_direct(const zmp_tyre *y, double x)
{
	double at = mf_atan(x);

	return sin(y->shape_factor * mf_atan(x - y->curvature_factor * (x - at)));
}

/* R(x) = Y(x)/x for x >= 0 (its limit C at 0). */
static double
shape_ratio(const zmp_tyre *y, double x)
{
	if (x < 1e-8)   /* Y = C x (1 + O(x^2)): the series' first term */
		return y->shape_factor;
	return shape_direct(y, x) / x;
}

/* Y(X) and, in *DY, dY/dx, from the table. */
static inline double
shape_tab(const double *tab, double x, double *dy)
{
	double a = fabs(x), u, t, r, dr = 0, w;
	const double *c;
	int s;

	u = a < 1e15 ? a / (1 + a) : 1;
	w = u * TY_SEG;
	s = (int)w;
	if (s >= TY_SEG)
		s = TY_SEG - 1;
	t = 2 * (w - s) - 1;
	c = tab + s * (TY_DEG + 1);
	/* Horner for R and dR/dt, written out: -O2 keeps a counted loop */
#define TY_STEP(k) (dr = dr * t + r, r = r * t + c[k])
	r = c[TY_DEG];
	TY_STEP(10); TY_STEP(9); TY_STEP(8); TY_STEP(7); TY_STEP(6); TY_STEP(5);
	TY_STEP(4); TY_STEP(3); TY_STEP(2); TY_STEP(1); TY_STEP(0);
#undef TY_STEP
	/* dR/dx = dR/dt dt/du du/dx, dt/du = 2 TY_SEG, du/dx = (1 - u)^2 */
	dr *= 2 * TY_SEG * (1 - u) * (1 - u);
	*dy = r + a * dr;     /* Y = x R: even R, odd Y, even dY/dx */
	return x * r;
}

/* Fill TAB; 1 if it matches the formula everywhere it was checked. */
static int
shape_build(const zmp_tyre *y, double *tab)
{
	double node[TY_DEG + 1], val[TY_DEG + 1], ch[TY_DEG + 1], T[3][TY_DEG + 1];
	int s, j, k, i;

	for (j = 0; j <= TY_DEG; j++)
		node[j] = cos(M_PI * (j + 0.5) / (TY_DEG + 1));
	for (s = 0; s < TY_SEG; s++) {
		double *c = tab + s * (TY_DEG + 1);
		for (j = 0; j <= TY_DEG; j++) {
			double u = (s + (node[j] + 1) / 2) / TY_SEG;
			val[j] = shape_ratio(y, u / (1 - u));
		}
		/* Chebyshev coefficients, then their sum as powers of t
		 * (T_0 = 1, T_1 = t, T_k+1 = 2t T_k - T_k-1) */
		for (k = 0; k <= TY_DEG; k++) {
			double sum = 0;
			for (j = 0; j <= TY_DEG; j++)
				sum += val[j] * cos(M_PI * k * (j + 0.5) / (TY_DEG + 1));
			ch[k] = 2 * sum / (TY_DEG + 1);
		}
		ch[0] /= 2;
		memset(c, 0, (TY_DEG + 1) * sizeof *c);
		memset(T, 0, sizeof T);
		T[0][0] = 1;
		T[1][1] = 1;
		for (k = 0; k <= TY_DEG; k++) {
			double *tk = T[k % 3];
			if (k >= 2) {
				double *t1 = T[(k - 1) % 3], *t2 = T[(k - 2) % 3];
				for (i = 0; i <= TY_DEG; i++)
					tk[i] = (i > 0 ? 2 * t1[i - 1] : 0) - t2[i];
			}
			for (i = 0; i <= TY_DEG; i++)
				c[i] += ch[k] * tk[i];
		}
	}
	/* between the nodes, near both ends and in the middle of each segment */
	for (s = 0; s < TY_SEG; s++)
		for (j = 0; j < 8; j++) {
			double u = (s + (j + 0.37) / 8) / TY_SEG, x = u / (1 - u), dy;
			double want = shape_direct(y, x), got = shape_tab(tab, x, &dy);
			/* relative, and absolute past the peak, where Y may tend to
			 * 0 (C = 2) and u/(1-u) costs digits of its own */
			if (!(fabs(got - want) <= TY_CHECK * fabs(want))
			    && !(x > 10 && fabs(got - want) <= 1e-15))
				return 0;
		}
	return 1;
}

/* One wheel of axle AX (0 front, 1 rear) at slip ALPHA and load FZ
 * (doc/physics.md §8.1): its lateral force and, when DF is not NULL, the
 * force's derivative by the load (for the loop's Newton step: it need not
 * be exact, the residual decides).  *MU_LOW is set when the friction falls
 * below the floor.  The axle's constants come from init (P_AXLE), so that
 * the only divisions left are the ones the formula needs. */
static double
mf_force(const zmp_model *mo, int ax, double alpha, double fz, double *df, int *mu_low)
{
	const zmp_tyre *y = &mo->d.tyre;
	const double *k = mo->priv + P_AXLE + 4 * ax;
	double rho, u, w, ky, mu, D, icd, B, Ba, at, phi, th, sn, C = y->shape_factor;
	double E = y->curvature_factor;

	if (!(fz > 0)) {
		if (df != NULL)
			*df = 0;
		return 0;   /* lifted: no force */
	}
	rho = fz * k[A_IFZN];
	/* sin(2 atan(u)) = 2u / (1 + u^2): the same K_y(rho), without the
	 * trigonometry */
	u = rho * k[A_IK2];
	mu = y->friction * (1 + y->friction_load_sensitivity * (rho - 1));
	if (mu < MU_FLOOR * y->friction) {
		*mu_low = 1;
		return 0;
	}
	D = mu * fz;
	/* 1 / (1 + u^2) and 1 / (C D) from one division */
	icd = 1 / ((1 + u * u) * (C * D));
	w = icd * (C * D);
	icd *= 1 + u * u;
	ky = k[A_KC] * (2 * u * w);
	B = ky * icd;
	Ba = B * alpha;
	if (mo->priv[P_TAB_OK] != 0) {
		double dy;
		sn = shape_tab(mo->tyre_tab, Ba, &dy);
		if (df != NULL) {
			double dky = k[A_KC] * (2 * (1 - u * u) * w * w) * k[A_IK2] * k[A_IFZN];
			double dD = mu + fz * y->friction * y->friction_load_sensitivity * k[A_IFZN];
			double dB = (dky - B * C * dD) * icd;
			*df = dD * sn + D * dy * alpha * dB;
		}
		return D * sn;
	}
	at = mf_atan(Ba);
	phi = Ba - E * (Ba - at);
	th = C * mf_atan(phi);
	sn = sin(th);
	if (df != NULL) {
		double dky = k[A_KC] * (2 * (1 - u * u) * w * w) * k[A_IK2] * k[A_IFZN];
		double dD = mu + fz * y->friction * y->friction_load_sensitivity * k[A_IFZN];
		double dB = (dky - B * C * dD) * icd, b2 = Ba * Ba, p2 = 1 + phi * phi;
		double inv = 1 / ((1 + b2) * p2);   /* both quotients from one division */
		double dphi = alpha * dB * (1 - E * b2 * p2 * inv);
		/* cos from sin: |th| < C pi/2 <= pi, negative past pi/2 */
		double c2 = 1 - sn * sn, cs = sqrt(c2 > 0 ? c2 : 0);
		if (fabs(th) > M_PI_2)
			cs = -cs;
		*df = dD * sn + D * cs * C * (1 + b2) * inv * dphi;
	}
	return D * sn;
}

/* Wheel W's lateral force at the model's slip ALPHA, load FZ and roll PHI,
 * and in *DF its derivative by the load: the axle's property file when it
 * has one (doc/physics.md §18.2: ISO-W slip -ALPHA, the wheel's camber,
 * the file mirrored for the other side), else the built-in tyre. */
static double
wheel_force(const zmp_model *mo, int w, double alpha, double fz, double phi, double *df,
            int *mu_low)
{
	const zmp_derived *d = &mo->d;
	int ax = w >= ZMP_WHEEL_RL, left = w == ZMP_WHEEL_FL || w == ZMP_WHEEL_RL;
	const zmp_tir *t = &d->tyre.tir[ax];
	double gamma, p;

	if (!t->loaded)
		return mf_force(mo, ax, alpha, fz, df, mu_low);
	gamma = (left ? -d->static_camber[ax] : d->static_camber[ax]) + d->camber_gain[ax] * phi;
	p = d->tyre.inflation_pressure > 0 ? d->tyre.inflation_pressure : t->inflpres;
	return tir_fy_side(t, left ? ZMP_TIR_LEFT : ZMP_TIR_RIGHT, -alpha, fz, gamma, p, df);
}

/* dx/dt for given axle forces: M^-1 times the right-hand side of doc/physics.md §2's
 * equations of motion with F_yf, F_yr left free. */
static void
mf_accel(const zmp_model *mo, const double *x, double fyf, double fyr, double *dxdt)
{
	const zmp_derived *d = &mo->d;
	const double *Mi = mo->priv + P_MINV;
	double g = ZMP_G, st = mo->sin_phi_t, mshs = d->ms * d->hs, q[4];
	int i;

	q[0] = fyf + fyr - d->m * mo->U * x[1] - d->m * g * st;
	q[1] = d->a * fyf - d->b * fyr;
	q[2] = x[3];
	q[3] = mshs * mo->U * x[1] + (mshs * g - d->Kphi) * x[2] - d->Cphi * x[3]
	       + mshs * g * st;
	for (i = 0; i < 4; i++)
		dxdt[i] = Mi[i * 4] * q[0] + Mi[i * 4 + 1] * q[1] + Mi[i * 4 + 2] * q[2]
		          + Mi[i * 4 + 3] * q[3];
}

/* The friction floor's message: which wheel, at which load. */
static int
mu_low_error(const zmp_model *mo, const double *Fz, zmp_err *err)
{
	const zmp_derived *d = &mo->d;
	double fnf = mo->priv[P_FZNF], fnr = mo->priv[P_FZNR];
	int w;

	for (w = 0; w < ZMP_NWHEELS; w++) {
		double fn = w < ZMP_WHEEL_RL ? fnf : fnr, rho = Fz[w] / fn;
		if (Fz[w] > 0 && d->tyre.friction * (1 + d->tyre.friction_load_sensitivity
		                  * (rho - 1)) < MU_FLOOR * d->tyre.friction)
			break;
	}
	if (w == ZMP_NWHEELS)
		w = 0;
	return zmp_err_set(err, ZMP_ECOMPUTE,
	    "wheel %s: friction below %g mu0 at load %.6g N (%.3g x nominal; "
	    "friction_load_sensitivity %g)", zmp_wheel_names[w], MU_FLOOR, Fz[w],
	    Fz[w] / (w < ZMP_WHEEL_RL ? fnf : fnr), d->tyre.friction_load_sensitivity);
}

/* The algebraic loop (doc/physics.md §9.1) by Newton on (F_yf, F_yr).  The
 * wheel loads are affine in the axle forces with constant coefficients
 * (P_JZ: dFz_w/dF_yf, dFz_w/dF_yr, from init), so one evaluation of the
 * loads at zero force and those coefficients give them at every iterate;
 * each iterate costs the four tyres and their load derivatives.  From zero
 * force the first step is the closed-form linear-in-load solution, and the
 * steps converge quadratically: 3-4 tyre evaluations a call where the
 * fixed-point iteration this replaces took 6-8.  Converged as before: the
 * tyres' forces at the iterate within LOOP_TOL of the iterate. */
static int
mf_rhs(const zmp_model *mo, const double *x, double delta, double *dxdt,
       zmp_kin *kin, zmp_err *err)
{
	const zmp_derived *d = &mo->d;
	const double *J = mo->priv + P_JZ;
	double U = mo->U, z0[ZMP_NWHEELS], Fz[ZMP_NWHEELS], f[2] = { 0, 0 }, tiny, sprev = -1;
	double af = delta - mf_atan((x[0] + d->a * x[1]) / U);
	double ar = -mf_atan((x[0] - d->b * x[1]) / U);
	int it, w, low = 0;

	tiny = LOOP_TOL * 1e-6 * d->m * ZMP_G;
	mf_accel(mo, x, 0, 0, dxdt);
	model_wheel_loads(mo, x, dxdt, 0, 0, z0);
	/* Start at the linear tyres' forces, within the axle's friction: the
	 * loads there are close to the answer's (the two wheels' load
	 * sensitivities nearly cancel), so the first Newton step lands much
	 * closer than one from zero force would. */
	{
		double lim0 = d->tyre.friction * (z0[ZMP_WHEEL_FL] + z0[ZMP_WHEEL_FR]);
		double lim1 = d->tyre.friction * (z0[ZMP_WHEEL_RL] + z0[ZMP_WHEEL_RR]);
		f[0] = fmax(-lim0, fmin(lim0, d->Cf * af));
		f[1] = fmax(-lim1, fmin(lim1, d->Cr * ar));
		if (!isfinite(f[0]) || !isfinite(f[1]))
			f[0] = f[1] = 0;
	}
	for (it = 0; it < LOOP_MAX; it++) {
		double n[2], g[ZMP_NWHEELS], r0, r1, a00, a01, a10, a11, det;
		for (w = 0; w < ZMP_NWHEELS; w++)
			Fz[w] = z0[w] + J[2 * w] * f[0] + J[2 * w + 1] * f[1];
		n[0] = wheel_force(mo, ZMP_WHEEL_FL, af, Fz[ZMP_WHEEL_FL], x[2], &g[ZMP_WHEEL_FL], &low)
		       + wheel_force(mo, ZMP_WHEEL_FR, af, Fz[ZMP_WHEEL_FR], x[2], &g[ZMP_WHEEL_FR], &low);
		n[1] = wheel_force(mo, ZMP_WHEEL_RL, ar, Fz[ZMP_WHEEL_RL], x[2], &g[ZMP_WHEEL_RL], &low)
		       + wheel_force(mo, ZMP_WHEEL_RR, ar, Fz[ZMP_WHEEL_RR], x[2], &g[ZMP_WHEEL_RR], &low);
		if (low)
			return mu_low_error(mo, Fz, err);
		r0 = n[0] - f[0];
		r1 = n[1] - f[1];
		if (fabs(r0) + fabs(r1) <= LOOP_TOL * (fabs(n[0]) + fabs(n[1])) + tiny) {
			f[0] = n[0];
			f[1] = n[1];
			break;
		}
		/* d(n - f)/df, and the step that zeroes its linearisation */
		a00 = g[ZMP_WHEEL_FL] * J[2 * ZMP_WHEEL_FL] + g[ZMP_WHEEL_FR] * J[2 * ZMP_WHEEL_FR] - 1;
		a01 = g[ZMP_WHEEL_FL] * J[2 * ZMP_WHEEL_FL + 1] + g[ZMP_WHEEL_FR] * J[2 * ZMP_WHEEL_FR + 1];
		a10 = g[ZMP_WHEEL_RL] * J[2 * ZMP_WHEEL_RL] + g[ZMP_WHEEL_RR] * J[2 * ZMP_WHEEL_RR];
		a11 = g[ZMP_WHEEL_RL] * J[2 * ZMP_WHEEL_RL + 1] + g[ZMP_WHEEL_RR] * J[2 * ZMP_WHEEL_RR + 1] - 1;
		det = a00 * a11 - a01 * a10;
		if (fabs(det) > 1e-3 && isfinite(det)) {
			double s0 = -(a11 * r0 - a01 * r1) / det, s1 = -(a00 * r1 - a10 * r0) / det;
			double sn = fabs(s0) + fabs(s1);
			f[0] += s0;
			f[1] += s1;
			/* Quadratic convergence: the error after this step is about
			 * K sn^2 with K = sn / (the step before)^2.  Once that is
			 * well inside the tolerance, the step is the answer and
			 * the tyres need not be evaluated once more to confirm it. */
			if (sprev > 0 && sn < 0.1 * sprev
			    && sn * sn * sn <= 0.01 * LOOP_TOL * (fabs(n[0]) + fabs(n[1])) * sprev * sprev)
				break;
			sprev = sn;
		} else {   /* a degenerate linearisation: a plain fixed-point step */
			f[0] = n[0];
			f[1] = n[1];
			sprev = -1;
		}
	}
	if (it == LOOP_MAX || !isfinite(f[0]) || !isfinite(f[1]))
		return zmp_err_set(err, ZMP_ECOMPUTE,
		    "the tyre forces and wheel loads do not converge (v = %.6g m/s, "
		    "r = %.6g rad/s, phi = %.6g rad, p = %.6g rad/s)", x[0], x[1], x[2], x[3]);
	mf_accel(mo, x, f[0], f[1], dxdt);
	if (kin != NULL)
		model_yawroll_kin(mo, x, dxdt, mo->priv[P_MSHS], f[0], f[1], kin);
	return 0;
}

/* df/dx_j (j = n: df/ddelta) at (X, DELTA), central differences with one
 * Richardson step: O(h^4), about 1e-12 relative at model_fd_step's h. */
static int
mf_column(const zmp_model *mo, const double *x0, double delta, int j, double *col,
          zmp_err *err)
{
	double x[ZMP_MAX_STATE], fp[4], fm[4], D[2][4], h = model_fd_step(mo, j);
	int k, i;

	for (k = 0; k < 2; k++, h /= 2) {
		memcpy(x, x0, sizeof x);
		if (j < 4)
			x[j] += h;
		if (mf_rhs(mo, x, j < 4 ? delta : delta + h, fp, NULL, err) != 0)
			return -1;
		memcpy(x, x0, sizeof x);
		if (j < 4)
			x[j] -= h;
		if (mf_rhs(mo, x, j < 4 ? delta : delta - h, fm, NULL, err) != 0)
			return -1;
		for (i = 0; i < 4; i++)
			D[k][i] = (fp[i] - fm[i]) / (2 * h);
	}
	for (i = 0; i < 4; i++)
		col[i] = (4 * D[1][i] - D[0][i]) / 3;
	return 0;
}

/* Trim (doc/physics.md §8.2): r = p = 0 and dv/dt = dr/dt = dp/dt = 0,
 * Newton on (v, phi, delta) from yawroll's linear trim.  On a flat road the
 * start is the answer (all zero) and Newton stops at once. */
static int
mf_trim(zmp_model *mo, zmp_err *err)
{
	static const int var[3] = { 0, 2, 4 };   /* v, phi, delta (4) */
	static const int row[3] = { 0, 1, 3 };   /* dv/dt, dr/dt, dp/dt */
	double x[ZMP_MAX_STATE] = { 0 }, f[4], J[3][4], cols[3][4];
	int it, i, k;

	x[0] = mo->x_trim[0];
	x[2] = mo->x_trim[2];
	for (it = 0; it < 50; it++) {
		double det, s[3], scale[3] = { mo->U, 1, 1 }, big = 0;
		if (mf_rhs(mo, x, mo->delta_trim, f, NULL, err) != 0)
			return -1;
		if (f[0] == 0 && f[1] == 0 && f[3] == 0)
			break;
		for (k = 0; k < 3; k++)
			if (mf_column(mo, x, mo->delta_trim, var[k], cols[k], err) != 0)
				return -1;
		for (i = 0; i < 3; i++) {
			for (k = 0; k < 3; k++)
				J[i][k] = cols[k][row[i]];
			J[i][3] = -f[row[i]];
		}
		/* Cramer's rule: 3x3, solved a few times per parameter set */
		det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1])
		    - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0])
		    + J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
		if (!(fabs(det) > 0) || !isfinite(det))
			break;
		for (k = 0; k < 3; k++) {
			double M[3][3];
			int a, b;
			for (a = 0; a < 3; a++)
				for (b = 0; b < 3; b++)
					M[a][b] = b == k ? J[a][3] : J[a][b];
			s[k] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
			      - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
			      + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
		}
		x[0] += s[0];
		x[2] += s[1];
		mo->delta_trim += s[2];
		for (k = 0; k < 3; k++)
			if (fabs(s[k]) / scale[k] > big)
				big = fabs(s[k]) / scale[k];
		if (big < 1e-14)
			break;
	}
	if (mf_rhs(mo, x, mo->delta_trim, f, NULL, err) != 0)
		return -1;
	if (it == 50 || !(fabs(f[0]) + fabs(f[1]) + fabs(f[3]) < 1e-9 * ZMP_G))
		return zmp_err_set(err, ZMP_EINPUT,
		    "bank_angle: no straight-running trim with these tyres (the "
		    "residual stays %.3g m/s^2): the bank is too steep for their friction",
		    fabs(f[0]) + fabs(f[1]) + fabs(f[3]));
	memcpy(mo->x_trim, x, sizeof x);
	return 0;
}

static int
mf_init(zmp_model *mo, zmp_err *err)
{
	const zmp_derived *d;
	double Mc[16], Minv[16], L0;
	int i, j, sgn, status;

	/* yawroll's M, kinematics rows, mass-matrix check and linear trim */
	if (zmp_model_yawroll.init(mo, err) != 0)
		return -1;
	d = &mo->d;
	for (i = 0; i < 4; i++)
		for (j = 0; j < 4; j++)
			Mc[i * 4 + j] = mo->M[i * ZMP_MAX_STATE + j];
	{
		gsl_matrix_view mv = gsl_matrix_view_array(Mc, 4, 4);
		gsl_matrix_view iv = gsl_matrix_view_array(Minv, 4, 4);
		gsl_permutation *perm = gsl_permutation_alloc(4);
		if (perm == NULL)
			return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		status = gsl_linalg_LU_decomp(&mv.matrix, perm, &sgn);
		if (status == 0)
			status = gsl_linalg_LU_invert(&mv.matrix, perm, &iv.matrix);
		gsl_permutation_free(perm);
		if (status != 0)
			return zmp_err_key(err, ZMP_EINPUT, "product_inertia_xz", "the mass "
			                   "matrix is singular");
	}
	memset(mo->priv, 0, sizeof mo->priv);
	memcpy(mo->priv + P_MINV, Minv, sizeof Minv);
	mo->priv[P_MSHS] = d->ms * d->hs / d->m;
	/* the tyre's reference: the unladen vehicle on a flat road (§8.1) */
	L0 = d->a0 + d->b0;
	mo->priv[P_FZNF] = d->m0 * ZMP_G * d->b0 / (2 * L0);
	mo->priv[P_FZNR] = d->m0 * ZMP_G * d->a0 / (2 * L0);
	{
		double u = 1 / d->tyre.stiffness_peak_load;
		mo->priv[P_KREF] = 2 * u / (1 + u * u);   /* sin(2 atan(1/k_2)) */
		for (i = 0; i < 2; i++) {
			double *k = mo->priv + P_AXLE + 4 * i;
			k[A_IFZN] = 1 / mo->priv[i == 0 ? P_FZNF : P_FZNR];
			k[A_IK2] = 1 / d->tyre.stiffness_peak_load;
			k[A_KC] = (i == 0 ? d->Cf : d->Cr) / 2 / mo->priv[P_KREF];
		}
	}
	{
		/* the loads' (constant) coefficients in the axle forces: the
		 * loads are affine in them (mf_accel, model_wheel_loads), so a
		 * difference over a force of the loads' size is exact to rounding */
		double x0[ZMP_MAX_STATE] = { 0 }, dx[4], f0[ZMP_NWHEELS], f1[ZMP_NWHEELS];
		double S = d->m * ZMP_G;
		int k, w;
		mf_accel(mo, x0, 0, 0, dx);
		model_wheel_loads(mo, x0, dx, 0, 0, f0);
		for (k = 0; k < 2; k++) {
			mf_accel(mo, x0, k == 0 ? S : 0, k == 1 ? S : 0, dx);
			model_wheel_loads(mo, x0, dx, k == 0 ? S : 0, k == 1 ? S : 0, f1);
			for (w = 0; w < ZMP_NWHEELS; w++)
				mo->priv[P_JZ + 2 * w + k] = (f1[w] - f0[w]) / S;
		}
	}
	if (!(d->tyre.friction > 0) || !(d->tyre.stiffness_peak_load > 0)
	    || !(d->tyre.shape_factor > 0))
		return zmp_err_key(err, ZMP_EINPUT, "friction", "the [tyre] values are not usable");

	mo->priv[P_TAB_OK] = shape_build(&d->tyre, mo->tyre_tab);
	if (mf_trim(mo, err) != 0)
		return -1;
	/* the model's own linearisation at its trim, in M dx/dt = A x + B u
	 * form with M = I (eigenvalues and analytic response as for yawroll) */
	memset(mo->M, 0, sizeof mo->M);
	memset(mo->A, 0, sizeof mo->A);
	for (j = 0; j <= 4; j++) {
		double col[4];
		if (mf_column(mo, mo->x_trim, mo->delta_trim, j, col, err) != 0)
			return zmp_err_prefix(err, "trim");
		for (i = 0; i < 4; i++) {
			if (j < 4)
				mo->A[i * ZMP_MAX_STATE + j] = col[i];
			else
				mo->B[i] = col[i];
		}
	}
	for (i = 0; i < 4; i++)
		mo->M[i * ZMP_MAX_STATE + i] = 1;
	return 0;
}

const zmp_model_ops zmp_model_yawroll_mf = {
	"yawroll-mf", mf_init, mf_rhs, mf_state_names, 0, 1
};
