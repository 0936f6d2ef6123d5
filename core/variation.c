/* The variation operators of the evolutionary optimizers (variation.h): simulated binary
 * crossover and polynomial mutation, the bounded forms of Deb's reference code. */
#include <math.h>
#include <string.h>

#include "tentacle/variation.h"

/* Differences below this are treated as equal parents: SBX copies them. */
#define SBX_EPS 1e-14

/* The spread factor of one child: beta from the distance to the bound, u the draw. */
static double sbx_betaq(double beta, double eta, double u) {
    double alpha = 2.0 - pow(beta, -(eta + 1.0));
    if (u <= 1.0 / alpha) return pow(u * alpha, 1.0 / (eta + 1.0));
    return pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0));
}

void tn_sbx(tn_rng *rng, int dim, const double *lo, const double *hi, double prob, double eta,
            const double *a, const double *b, double *c1, double *c2) {
    memcpy(c1, a, (size_t)dim * sizeof *c1);
    memcpy(c2, b, (size_t)dim * sizeof *c2);
    if (tn_rng_uniform(rng) > prob) return;
    for (int i = 0; i < dim; i++) {
        if (tn_rng_uniform(rng) > 0.5 || fabs(a[i] - b[i]) <= SBX_EPS) continue;
        double y1 = fmin(a[i], b[i]), y2 = fmax(a[i], b[i]);
        double yl = lo[i], yu = hi[i];
        double u = tn_rng_uniform(rng);
        double bq1 = sbx_betaq(1.0 + 2.0 * (y1 - yl) / (y2 - y1), eta, u);
        double bq2 = sbx_betaq(1.0 + 2.0 * (yu - y2) / (y2 - y1), eta, u);
        double v1 = fmin(fmax(0.5 * ((y1 + y2) - bq1 * (y2 - y1)), yl), yu);
        double v2 = fmin(fmax(0.5 * ((y1 + y2) + bq2 * (y2 - y1)), yl), yu);
        int swap = tn_rng_uniform(rng) <= 0.5;
        c1[i] = swap ? v2 : v1;
        c2[i] = swap ? v1 : v2;
    }
}

void tn_polynomial_mutation(tn_rng *rng, int dim, const double *lo, const double *hi,
                            double prob, double eta, double *x) {
    const double mp = 1.0 / (eta + 1.0);
    for (int i = 0; i < dim; i++) {
        if (tn_rng_uniform(rng) >= prob) continue;
        double y = x[i], yl = lo[i], yu = hi[i];
        if (!(yu > yl)) continue;
        double d1 = (y - yl) / (yu - yl), d2 = (yu - y) / (yu - yl);
        double u = tn_rng_uniform(rng), dq;
        if (u <= 0.5) {
            double val = 2.0 * u + (1.0 - 2.0 * u) * pow(1.0 - d1, eta + 1.0);
            dq = pow(val, mp) - 1.0;
        } else {
            double val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * pow(1.0 - d2, eta + 1.0);
            dq = 1.0 - pow(val, mp);
        }
        x[i] = fmin(fmax(y + dq * (yu - yl), yl), yu);
    }
}
