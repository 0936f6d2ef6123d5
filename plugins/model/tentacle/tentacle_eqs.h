/* The equations of the `tentacle` model (MODEL.md), free of the plugin ABI so that the tests
 * can compile them in and check their parts (tests/test_model_tentacle.c). */
#ifndef TENTACLE_PLUGIN_TENTACLE_EQS_H
#define TENTACLE_PLUGIN_TENTACLE_EQS_H

/* Which forces make up the thrust T(t): all (the model), or one part for checks. */
enum { TENT_THRUST_ALL = 0, TENT_THRUST_DRAG = 1, TENT_THRUST_ADDED_MASS = 2 };

typedef struct tent_params {
    double rho_water, rho_silicone;
    double e_stiff, e_soft, b_stiff, b_soft;
    double cd, ca;
    double d_base, d_tip, segment;
    double body_mass, body_cda;
    int thrust_terms;
} tent_params;

/* Geometry of one design and the right-hand side's workspace. State layout, interleaved so
 * that the springs and dampers make a Jacobian of bandwidths 2 (upper) and 3 (lower):
 * theta_i = y[2i], omega_i = y[2i + 1] (i = 0..n-1), then v, Q_T, Q_v (neq = 2n + 3). Arrays are per segment (0-based), k and b per
 * joint: joint i joins segment i-1 (the base for i = 0) to segment i; k[n] = b[n] = 0. */
typedef struct tent_eqs {
    tent_params p;
    int n, cap;
    double l, c, L;
    double *m, *I, *a, *ma, *cm; /* mass, inertia, lateral area, added mass, hydro moment coef */
    double *k, *b;               /* n + 1 entries */
    double mtot;                 /* tentacle and body */
    /* workspace (n each) */
    double *cs, *sn, *U, *W, *alpha;
    double *bt; /* tent_base_torque's: 7 n */
} tent_eqs;

/** The number of segments for a length: max(1, round(l / segment)), halves away from zero. */
int tent_segments(double l, double segment);

/** The number of stiff segments of a tentacle of length l [m] in n segments at composition c:
 * those whose centre lies within c l of the base, as tent_build makes them. */
int tent_stiff_count(double l, double c, int n);

/** The features of the design (l, c) for a surrogate (tn_model_ops.features): u[0] the phase
 * of l within its segments, l / segment - n + 1/2 clamped to [0, 1] (it wraps to 0 where n
 * steps up), u[1] the stiff fraction as built, tent_stiff_count / n (c acts only through it:
 * the outputs are flat in c between its steps). Writes min(2, max) values and returns 2. */
int tent_features(double segment, double l, double c, int max, double *u);

/** Builds the geometry of the design (l, c); grows the arrays if needed. 0 or -1 (no memory). */
int tent_build(tent_eqs *e, const tent_params *p, double l, double c);

/** Frees the arrays. */
void tent_free(tent_eqs *e);

/** dy/dt at base = (theta_0, omega_0, alpha_0); also returns T(t) [N]. O(n), 2n sin/cos. */
double tent_rhs(tent_eqs *e, const double base[3], const double *y, double *ydot);

/** The forward impulse of the added mass, sum_i ma_i U_i sin(theta_i) [N s]. */
double tent_impulse(tent_eqs *e, const double base[3], const double *y);

/** The Jacobian, column-major with leading dimension ld, into a zeroed J: the tridiagonal
 * springs and dampers, the hydrodynamic moment and the swimmer's drag exactly; the thrust's
 * dependence on the tentacle in the v and Q_T rows is left out (a Newton iteration converges
 * with it because the tentacle does not depend on v or the quadratures). */
void tent_jac(tent_eqs *e, const double base[3], const double *y, double *J, int ld);

#endif
