/* The numerics of `tentacle-legacy` (MODEL.md), free of the plugin ABI so that the tests can
 * compile them in and check the post-processing on hand-computed values. */
#ifndef TENTACLE_PLUGIN_LEGACY_EQS_H
#define TENTACLE_PLUGIN_LEGACY_EQS_H

typedef struct leg_params {
    double rho_water, rho_silicone;
    double e_stiff, e_soft, b_stiff, b_soft;
    double cd;
    double d_base, d_tip, segment;
} leg_params;

/* Geometry; per segment arrays (0-based), k and b per joint (joint i joins segment i-1, the
 * base for i = 0, to segment i; k[n] = b[n] = 0). State, interleaved (a Jacobian of bandwidths
 * 2 and 3): theta_i = y[2i], omega_i = y[2i + 1]. */
typedef struct leg_eqs {
    leg_params p;
    int n, cap;
    double l, c, L;
    double *dm, *m, *I, *k, *b, *area; /* area: the code's lateral surface pi dm L */
    double mtot;                       /* the tentacle alone */
    double body_drag;                  /* (1/2) rho cd l (d_base + d_tip) / 2 */
} leg_eqs;

/** round(l / segment) with halves to even (numpy), at least 1. */
int leg_segments(double l, double segment);

/** Builds the geometry; 0 or -1 (no memory). */
int leg_build(leg_eqs *e, const leg_params *p, double l, double c);

/** Frees the arrays. */
void leg_free(leg_eqs *e);

/** dtheta/dt = omega, domega/dt = springs and dampers only (no hydrodynamic moment). */
void leg_rhs(const leg_eqs *e, double theta0, double omega0, const double *y, double *ydot);

/** The exact Jacobian into a zeroed column-major J with leading dimension ld. */
void leg_jac(const leg_eqs *e, const double *y, double *J, int ld);

/** The post-processed thrust at one sample of the state y: U_i = omega_i L,
 * P = numpy.gradient(U, L), T = sum_i (-(1/2) rho cd a_i U_i |U_i| - rho a_i L P_i) sin theta_i
 * [N]. */
double leg_thrust(const leg_eqs *e, const double *y);

/** One forward-Euler step of the velocity: v + dt (T - body_drag v |v|) / mtot. */
double leg_velocity_step(const leg_eqs *e, double v, double T, double dt);

/** The plain means of thrust and velocity over N samples T[0..N-1] spaced dt (v_0 = 0). */
void leg_means(const leg_eqs *e, const double *T, int N, double dt, double *mean_T,
               double *mean_v);

#endif
