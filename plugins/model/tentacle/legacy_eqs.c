/* The `tentacle-legacy` numerics (MODEL.md, "tentacle-legacy: what differs"). */
#include "legacy_eqs.h"

#include <math.h>
#include <stdlib.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

int leg_segments(double l, double segment) {
    double n = nearbyint(l / segment); /* the default rounding mode: halves to even */
    return n < 1 ? 1 : n < 1e9 ? (int)n : 1000000000; /* refused by the caller */
}

int leg_build(leg_eqs *e, const leg_params *p, double l, double c) {
    int n = leg_segments(l, p->segment);
    e->p = *p;
    if (n > e->cap) {
        double **arr[] = { &e->dm, &e->m, &e->I, &e->k, &e->b, &e->area };
        for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) {
            double *q = realloc(*arr[i], (size_t)(n + 1) * sizeof(double));
            if (!q) return -1;
            *arr[i] = q;
        }
        e->cap = n;
    }
    e->n = n;
    e->l = l;
    e->c = c;
    double L = l / (n + 1); /* the code's slip: n segments of l / (n + 1) */
    e->L = L;
    double x = c * l / L, ifull = floor(x), w = x - ifull;
    e->mtot = 0;
    for (int i = 0; i < n; i++) {
        double d0 = p->d_base + (p->d_tip - p->d_base) * i / n;
        double d1 = p->d_base + (p->d_tip - p->d_base) * (i + 1) / n;
        double dm = 0.5 * (d0 + d1);
        double J = M_PI * dm * dm * dm * dm / 64.0;
        double kst = 3.0 * p->e_stiff * J / (4.0 * L), kso = 3.0 * p->e_soft * J / (4.0 * L);
        e->dm[i] = dm;
        e->m[i] = p->rho_silicone * M_PI * (dm / 2) * (dm / 2) * L;
        e->I[i] = e->m[i] * L * L / 12.0;
        if (i < ifull) {
            e->k[i] = kst;
            e->b[i] = p->b_stiff;
        } else if (i == ifull) {
            e->k[i] = w * kst + (1 - w) * kso;
            e->b[i] = w * p->b_stiff + (1 - w) * p->b_soft;
        } else {
            e->k[i] = kso;
            e->b[i] = p->b_soft;
        }
        e->area[i] = M_PI * dm * L;
        e->mtot += e->m[i];
    }
    e->k[n] = e->b[n] = 0;
    e->body_drag = 0.5 * p->rho_water * p->cd * (l * (p->d_base + p->d_tip) / 2.0);
    return 0;
}

void leg_free(leg_eqs *e) {
    free(e->dm); free(e->m); free(e->I); free(e->k); free(e->b); free(e->area);
    e->dm = e->m = e->I = e->k = e->b = e->area = NULL;
    e->n = e->cap = 0;
}

#define TH(i) y[2 * (i)]
#define OM(i) y[2 * (i) + 1]

void leg_rhs(const leg_eqs *e, double theta0, double omega0, const double *y, double *ydot) {
    int n = e->n;
    double thp = theta0, omp = omega0;
    for (int i = 0; i < n; i++) {
        double M = e->k[i] * (TH(i) - thp) + e->b[i] * (OM(i) - omp);
        if (i + 1 < n)
            M += e->k[i + 1] * (TH(i) - TH(i + 1)) + e->b[i + 1] * (OM(i) - OM(i + 1));
        ydot[2 * i] = OM(i);
        ydot[2 * i + 1] = -M / e->I[i];
        thp = TH(i);
        omp = OM(i);
    }
}

void leg_jac(const leg_eqs *e, const double *y, double *J, int ld) {
    int n = e->n;
    (void)y;
#define JX(r, c) J[(size_t)(c) * (size_t)ld + (size_t)(r)]
    for (int i = 0; i < n; i++) {
        double iI = -1.0 / e->I[i];
        int r = 2 * i + 1;
        JX(2 * i, 2 * i + 1) = 1.0;
        double kk = e->k[i] + (i + 1 < n ? e->k[i + 1] : 0.0);
        double bb = e->b[i] + (i + 1 < n ? e->b[i + 1] : 0.0);
        JX(r, 2 * i) = iI * kk;
        JX(r, 2 * i + 1) = iI * bb;
        if (i > 0) {
            JX(r, 2 * i - 2) = -iI * e->k[i];
            JX(r, 2 * i - 1) = -iI * e->b[i];
        }
        if (i + 1 < n) {
            JX(r, 2 * i + 2) = -iI * e->k[i + 1];
            JX(r, 2 * i + 3) = -iI * e->b[i + 1];
        }
    }
#undef JX
}

double leg_thrust(const leg_eqs *e, const double *y) {
    int n = e->n;
    double L = e->L, rho = e->p.rho_water, cd = e->p.cd, T = 0;
    for (int i = 0; i < n; i++) {
        double U = OM(i) * L, P;
        /* numpy.gradient(U, L): one-sided at the ends, central inside; 0 for one segment */
        if (n < 2) P = 0;
        else if (i == 0) P = (OM(1) * L - OM(0) * L) / L;
        else if (i == n - 1) P = (OM(n - 1) * L - OM(n - 2) * L) / L;
        else P = (OM(i + 1) * L - OM(i - 1) * L) / (2 * L);
        double mf = rho * e->area[i] * L;
        T += (-0.5 * rho * cd * e->area[i] * U * fabs(U) - mf * P) * sin(TH(i));
    }
    return T;
}

double leg_velocity_step(const leg_eqs *e, double v, double T, double dt) {
    return v + dt * (T - e->body_drag * v * fabs(v)) / e->mtot;
}

void leg_means(const leg_eqs *e, const double *T, int N, double dt, double *mean_T,
               double *mean_v) {
    double v = 0, sT = 0, sv = 0;
    for (int k = 0; k < N; k++) {
        if (k > 0) v = leg_velocity_step(e, v, T[k], dt);
        sT += T[k];
        sv += v;
    }
    *mean_T = sT / N;
    *mean_v = sv / N;
}
