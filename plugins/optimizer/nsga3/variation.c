/* NSGA-III's variation: parents by a binary tournament on constraint violation only (random
 * parents when every one is feasible, as in Deb and Jain 2014 Part I; the feasibility
 * tournament of Part II otherwise), then the runtime's simulated binary crossover and
 * polynomial mutation (variation.h, the bounded forms of Deb's reference code). */
#include <tentacle/variation.h>

#include "nsga3.h"

static int tournament(tn_rng *rng, int n, const double *cv) {
    int a = (int)tn_rng_uniform_int(rng, (unsigned long)n);
    int b = (int)tn_rng_uniform_int(rng, (unsigned long)n);
    if (cv && cv[a] != cv[b]) return cv[a] < cv[b] ? a : b;
    return tn_rng_uniform(rng) < 0.5 ? a : b;
}

void nsga3_offspring(const nsga3_opts *o, double pmut, const tn_problem *p, tn_rng *rng, int n,
                     const double *px, const double *cv, double *cx) {
    const int d = p->dim;
    for (int k = 0; k < n; k += 2) {
        int a = tournament(rng, n, cv), b = tournament(rng, n, cv);
        double *c1 = cx + (size_t)k * d, *c2 = cx + (size_t)(k + 1) * d;
        tn_sbx(rng, d, p->lo, p->hi, o->crossover, o->eta_c, px + (size_t)a * d,
               px + (size_t)b * d, c1, c2);
        tn_polynomial_mutation(rng, d, p->lo, p->hi, pmut, o->eta_m, c1);
        tn_polynomial_mutation(rng, d, p->lo, p->hi, pmut, o->eta_m, c2);
    }
}
