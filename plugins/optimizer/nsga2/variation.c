/* NSGA-II's variation: binary tournaments on rank then crowding, simulated binary crossover
 * and polynomial mutation, as in Deb's reference code (the bounded forms). */
#include <math.h>
#include <string.h>

#include "nsga2.h"

/* Differences below this are treated as equal parents: SBX copies them. */
#define SBX_EPS 1e-14

static void shuffle(tn_rng *rng, int n, int *perm) {
    for (int i = 0; i < n; i++) perm[i] = i;
    for (int i = n - 1; i > 0; i--) {
        int j = (int)tn_rng_uniform_int(rng, (unsigned long)i + 1);
        int t = perm[i];
        perm[i] = perm[j];
        perm[j] = t;
    }
}

/* The winner of a and b: the lower rank, then the larger crowding, then a coin. */
static int tournament(tn_rng *rng, int a, int b, const int *rank, const double *crowd) {
    if (rank[a] != rank[b]) return rank[a] < rank[b] ? a : b;
    if (crowd[a] != crowd[b]) return crowd[a] > crowd[b] ? a : b;
    return tn_rng_uniform(rng) < 0.5 ? a : b;
}

static double sbx_betaq(double beta, double eta, double u) {
    double alpha = 2.0 - pow(beta, -(eta + 1.0));
    if (u <= 1.0 / alpha) return pow(u * alpha, 1.0 / (eta + 1.0));
    return pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0));
}

static void sbx(const nsga2_opts *o, const tn_problem *p, tn_rng *rng, const double *a,
                const double *b, double *c1, double *c2) {
    const int d = p->dim;
    if (tn_rng_uniform(rng) > o->crossover) {
        memcpy(c1, a, (size_t)d * sizeof *c1);
        memcpy(c2, b, (size_t)d * sizeof *c2);
        return;
    }
    for (int i = 0; i < d; i++) {
        if (tn_rng_uniform(rng) > 0.5 || fabs(a[i] - b[i]) <= SBX_EPS) {
            c1[i] = a[i];
            c2[i] = b[i];
            continue;
        }
        double y1 = fmin(a[i], b[i]), y2 = fmax(a[i], b[i]);
        double yl = p->lo[i], yu = p->hi[i];
        double u = tn_rng_uniform(rng);
        double bq1 = sbx_betaq(1.0 + 2.0 * (y1 - yl) / (y2 - y1), o->eta_c, u);
        double bq2 = sbx_betaq(1.0 + 2.0 * (yu - y2) / (y2 - y1), o->eta_c, u);
        double v1 = 0.5 * ((y1 + y2) - bq1 * (y2 - y1));
        double v2 = 0.5 * ((y1 + y2) + bq2 * (y2 - y1));
        v1 = fmin(fmax(v1, yl), yu);
        v2 = fmin(fmax(v2, yl), yu);
        if (tn_rng_uniform(rng) <= 0.5) {
            c1[i] = v2;
            c2[i] = v1;
        } else {
            c1[i] = v1;
            c2[i] = v2;
        }
    }
}

static void mutate(const nsga2_opts *o, double pmut, const tn_problem *p, tn_rng *rng,
                   double *x) {
    const double mp = 1.0 / (o->eta_m + 1.0);
    for (int i = 0; i < p->dim; i++) {
        if (tn_rng_uniform(rng) >= pmut) continue;
        double y = x[i], yl = p->lo[i], yu = p->hi[i];
        if (!(yu > yl)) continue;
        double d1 = (y - yl) / (yu - yl), d2 = (yu - y) / (yu - yl);
        double u = tn_rng_uniform(rng), dq;
        if (u <= 0.5) {
            double val = 2.0 * u + (1.0 - 2.0 * u) * pow(1.0 - d1, o->eta_m + 1.0);
            dq = pow(val, mp) - 1.0;
        } else {
            double val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * pow(1.0 - d2, o->eta_m + 1.0);
            dq = 1.0 - pow(val, mp);
        }
        y += dq * (yu - yl);
        x[i] = fmin(fmax(y, yl), yu);
    }
}

void nsga2_offspring(const nsga2_opts *o, double pmut, const tn_problem *p, tn_rng *rng, int n,
                     const double *px, const int *rank, const double *crowd, double *cx,
                     int *perm) {
    const int d = p->dim;
    int k = 0; /* children made */
    for (int round = 0; round < 2; round++) {
        shuffle(rng, n, perm);
        for (int i = 0; i + 3 < n; i += 4) {
            int a = tournament(rng, perm[i], perm[i + 1], rank, crowd);
            int b = tournament(rng, perm[i + 2], perm[i + 3], rank, crowd);
            double *c1 = cx + (size_t)k * d, *c2 = cx + (size_t)(k + 1) * d;
            sbx(o, p, rng, px + (size_t)a * d, px + (size_t)b * d, c1, c2);
            mutate(o, pmut, p, rng, c1);
            mutate(o, pmut, p, rng, c2);
            k += 2;
        }
    }
}
