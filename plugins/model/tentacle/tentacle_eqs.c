/* The `tentacle` equations (MODEL.md): geometry, an O(n) right-hand side with prefix sums,
 * the added-mass impulse and the Jacobian. */
#include "tentacle_eqs.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The right-hand side, the impulse and the Jacobian in AVX2 too where the processor has it,
 * chosen at load time (GCC's function multiversioning), with the static helpers inlined into
 * each clone: the sines and cosines' loop runs four angles wide instead of two. The build
 * enables no FMA (-std=c11: no contraction either) and every operation is element-wise, so
 * each clone rounds exactly as the other: the same bits on any processor. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define WIDE __attribute__((target_clones("avx2", "default")))
#define INLINED static inline __attribute__((always_inline))
#else
#define WIDE
#define INLINED static inline
#endif

int tent_segments(double l, double segment) {
    double r = l / segment;
    if (!(r < 1e9)) return INT_MAX; /* refused by the caller before any allocation */
    long n = lround(r);
    return n < 1 ? 1 : (int)n;
}

static double clamp01(double v) { return v < 0 ? 0.0 : v > 1 ? 1.0 : v; }

int tent_stiff_count(double l, double c, int n) {
    double L = l / n, z = ceil(c * n - 0.5);
    int k = z < 0 ? 0 : z > n ? n : (int)z;
    while (k < n && (k + 0.5) * L < c * l) k++; /* tent_build's test, at the rounding's edge */
    while (k > 0 && !((k - 0.5) * L < c * l)) k--;
    return k;
}

int tent_features(double segment, double l, double c, int max, double *u) {
    int n = tent_segments(l, segment);
    if (max > 0) u[0] = clamp01(l / segment - n + 0.5);
    if (max > 1) u[1] = (double)tent_stiff_count(l, c, n) / n;
    return 2;
}

static int grow(double **p, int n) {
    double *q = realloc(*p, (size_t)n * sizeof(double));
    if (!q) return -1;
    *p = q;
    return 0;
}

int tent_build(tent_eqs *e, const tent_params *p, double l, double c) {
    int n = tent_segments(l, p->segment);
    e->p = *p;
    if (n > e->cap) {
        double **arr[] = { &e->m, &e->I, &e->a, &e->ma, &e->cm, &e->k, &e->b,
                           &e->cs, &e->sn, &e->U, &e->W, &e->alpha };
        for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++)
            if (grow(arr[i], n + 1)) return -1;
        if (grow(&e->bt, 7 * n)) return -1;
        e->cap = n;
    }
    e->n = n;
    e->l = l;
    e->c = c;
    double L = l / n;
    e->L = L;
    e->mtot = 0;
    for (int i = 0; i < n; i++) {
        double d0 = p->d_base + (p->d_tip - p->d_base) * (i * L) / l;
        double d1 = p->d_base + (p->d_tip - p->d_base) * ((i + 1) * L) / l;
        double dm = 0.5 * (d0 + d1);
        double m = p->rho_silicone * (M_PI * L / 12.0) * (d0 * d0 + d0 * d1 + d1 * d1);
        double J = M_PI * dm * dm * dm * dm / 64.0;
        int stiff = (i + 0.5) * L < c * l;
        double E = stiff ? p->e_stiff : p->e_soft;
        e->m[i] = m;
        e->I[i] = m * L * L / 12.0;
        e->k[i] = 3.0 * E * J / (4.0 * L);
        e->b[i] = stiff ? p->b_stiff : p->b_soft;
        e->a[i] = dm * L;
        e->ma[i] = p->ca * p->rho_water * (M_PI * dm * dm / 4.0) * L;
        e->cm[i] = p->rho_water * p->cd * e->a[i] * L * L / 12.0;
        e->mtot += m;
    }
    e->k[n] = e->b[n] = 0.0;
    e->mtot += p->body_mass;
    return 0;
}

void tent_free(tent_eqs *e) {
    free(e->m); free(e->I); free(e->a); free(e->ma); free(e->cm); free(e->k); free(e->b);
    free(e->cs); free(e->sn); free(e->U); free(e->W); free(e->alpha); free(e->bt);
    e->bt = NULL;
    e->m = e->I = e->a = e->ma = e->cm = e->k = e->b = NULL;
    e->cs = e->sn = e->U = e->W = e->alpha = NULL;
    e->cap = e->n = 0;
}

/* The interleaved state: theta_i = y[2i], omega_i = y[2i + 1]. */
#define TH(i) y[2 * (i)]
#define OM(i) y[2 * (i) + 1]

/* sin and cos of n angles, within 2 ulp of the exact values (libm's are within 0.5 ulp, and
 * cost about three times as much: the right-hand side spent half of its time in them).
 * Reduction by pi/2 in two parts (Cody and Waite: k pio2_1 is exact for |k| < 2^20), then
 * fdlibm's minimax polynomials on [-pi/4, pi/4], the quadrant applied without branches (it
 * changes as the segments swing, and a mispredicted branch costs as much as a polynomial), so
 * the loop vectorises; libm beyond |x| = 1e5 (and for NaN). */
INLINED void fast_sincos(int n, const double *restrict y, double *restrict sn, double *restrict cs) {
    static const double invpio2 = 6.36619772367581382433e-01,
        pio2_1 = 1.57079632673412561417e+00,  /* the first 33 bits of pi/2 */
        pio2_1t = 6.07710050650619224932e-11, /* pi/2 - pio2_1 */
        shift = 6755399441055744.0,           /* 1.5 * 2^52 */
        S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
        S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
        S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10,
        C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
        C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
        C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
    for (int i = 0; i < n; i++) {
        double x = TH(i);
        /* round to the nearest integer by the shift (exact for |x| < 2^51); the shifted
         * value's low bits are k's, two's complement */
        double ks = x * invpio2 + shift, k = ks - shift;
        uint64_t q;
        memcpy(&q, &ks, sizeof q);
        double r = (x - k * pio2_1) - k * pio2_1t;
        double z = r * r;
        double ps = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
        double pc = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
        /* quadrant q & 3: (s, c) = (ps, pc), (pc, -ps), (-ps, -pc), (-pc, ps) */
        uint64_t bs, bc, odd = 0 - (q & 1);
        memcpy(&bs, &ps, sizeof bs);
        memcpy(&bc, &pc, sizeof bc);
        uint64_t us = (bs & ~odd) | (bc & odd), uc = (bc & ~odd) | (bs & odd);
        us ^= (q & 2) << 62; /* the sign bit */
        uc ^= ((q + 1) & 2) << 62;
        memcpy(&sn[i], &us, sizeof us);
        memcpy(&cs[i], &uc, sizeof uc);
    }
    for (int i = 0; i < n; i++)
        if (!(fabs(TH(i)) < 1e5)) {
            sn[i] = sin(TH(i));
            cs[i] = cos(TH(i));
        }
}

/* sin/cos of the angles, then U and W by prefix sums of omega cos, omega sin. */
INLINED void normal_velocity(tent_eqs *e, const double *y) {
    const int n = e->n;
    const double L = e->L;
    double *restrict cs = e->cs, *restrict sn = e->sn, *restrict Uv = e->U, *restrict Wv = e->W;
    double Sc = 0, Ss = 0;
    fast_sincos(n, y, sn, cs);
    for (int i = 0; i < n; i++) {
        double c = cs[i], s = sn[i], w = OM(i);
        Uv[i] = L * (c * Sc + s * Ss) + 0.5 * L * w;
        Wv[i] = L * (s * Sc - c * Ss);
        Sc += w * c;
        Ss += w * s;
    }
}

WIDE double tent_rhs(tent_eqs *e, const double base[3], const double *y, double *ydot) {
    const int n = e->n;
    const double L = e->L, rho = e->p.rho_water, cd = e->p.cd;
    const double v = y[2 * n];
    /* local copies of the arrays: ydot cannot alias them, so nothing is reloaded */
    const double *restrict k = e->k, *restrict b = e->b, *restrict cm = e->cm,
                           *restrict I = e->I, *restrict a = e->a, *restrict ma = e->ma;
    double *restrict cs = e->cs, *restrict sn = e->sn, *restrict Uv = e->U, *restrict Wv = e->W,
                     *restrict alpha = e->alpha;
    normal_velocity(e, y);
    /* angular accelerations: springs and dampers on both sides, hydrodynamic moment */
    double thp = base[0], omp = base[1];
    for (int i = 0; i < n; i++) {
        const double th = TH(i), om = OM(i);
        double M = k[i] * (th - thp) + b[i] * (om - omp) + cm[i] * om * fabs(Uv[i]);
        if (i + 1 < n) M += k[i + 1] * (th - TH(i + 1)) + b[i + 1] * (om - OM(i + 1));
        alpha[i] = -M / I[i];
        thp = th;
        omp = om;
    }
    /* normal accelerations by prefix sums, then the forces of the water */
    double Ac = 0, As = 0, Oc = 0, Os = 0, T = 0, drag_area = 0;
    const int terms = e->p.thrust_terms;
    for (int i = 0; i < n; i++) {
        const double c = cs[i], s = sn[i], U = Uv[i], w = OM(i), al = alpha[i];
        double P = L * (c * Ac + s * As) + L * (s * Oc - c * Os) + 0.5 * L * al;
        double D = -0.5 * rho * cd * a[i] * U * fabs(U);
        double G = -ma[i] * ((P - w * Wv[i]) * s + U * w * c);
        if (terms != TENT_THRUST_ADDED_MASS) T += D * s;
        if (terms != TENT_THRUST_DRAG) T += G;
        drag_area += a[i] * fabs(s);
        Ac += al * c;
        As += al * s;
        Oc += w * w * c;
        Os += w * w * s;
        ydot[2 * i] = w;
        ydot[2 * i + 1] = al;
    }
    ydot[2 * n] = (T - 0.5 * rho * v * fabs(v) * (e->p.body_cda + cd * drag_area)) / e->mtot;
    ydot[2 * n + 1] = T;
    ydot[2 * n + 2] = v;
    return T;
}

WIDE double tent_impulse(tent_eqs *e, const double base[3], const double *y) {
    (void)base;
    normal_velocity(e, y);
    double g = 0;
    for (int i = 0; i < e->n; i++) g += e->ma[i] * e->U[i] * e->sn[i];
    return g;
}

static double sgn(double x) { return (x > 0) - (x < 0); }

WIDE void tent_jac(tent_eqs *e, const double base[3], const double *y, double *J, int ld) {
    (void)base;
    const int n = e->n;
    const double L = e->L, rho = e->p.rho_water;
    double v = y[2 * n];
#define JX(r, c) J[(size_t)(c) * (size_t)ld + (size_t)(r)]
    normal_velocity(e, y);
    for (int i = 0; i < n; i++) {
        int r = 2 * i + 1;
        double iI = -1.0 / e->I[i];
        JX(2 * i, 2 * i + 1) = 1.0;
        double kk = e->k[i] + (i + 1 < n ? e->k[i + 1] : 0.0);
        double bb = e->b[i] + (i + 1 < n ? e->b[i + 1] : 0.0);
        /* hydrodynamic moment cm_i omega_i |U_i| */
        double g = e->cm[i] * OM(i) * sgn(e->U[i]);
        JX(r, 2 * i) += iI * (kk - g * e->W[i]);
        JX(r, 2 * i + 1) += iI * (bb + e->cm[i] * fabs(e->U[i]) + g * 0.5 * L);
        if (i > 0) {
            JX(r, 2 * i - 2) += iI * (-e->k[i]);
            JX(r, 2 * i - 1) += iI * (-e->b[i]);
        }
        if (i + 1 < n) {
            JX(r, 2 * i + 2) += iI * (-e->k[i + 1]);
            JX(r, 2 * i + 3) += iI * (-e->b[i + 1]);
        }
        if (g != 0.0) {
            for (int j = 0; j < i; j++) {
                double sij = e->sn[i] * e->cs[j] - e->cs[i] * e->sn[j];
                double cij = e->cs[i] * e->cs[j] + e->sn[i] * e->sn[j];
                JX(r, 2 * j) += iI * g * L * OM(j) * sij;
                JX(r, 2 * j + 1) += iI * g * L * cij;
            }
        }
    }
    /* swimmer: drag on the body and on the tentacle's projected area */
    double q = 0.5 * rho * v * fabs(v), area = e->p.body_cda;
    for (int i = 0; i < n; i++) {
        area += e->p.cd * e->a[i] * fabs(e->sn[i]);
        JX(2 * n, 2 * i) = -q * e->p.cd * e->a[i] * sgn(e->sn[i]) * e->cs[i] / e->mtot;
    }
    JX(2 * n, 2 * n) = -rho * fabs(v) * area / e->mtot;
    JX(2 * n + 2, 2 * n) = 1.0;
#undef JX
}
