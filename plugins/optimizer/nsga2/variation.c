/* NSGA-II's variation: binary tournaments on rank then crowding, then the runtime's simulated
 * binary crossover and polynomial mutation (variation.h), as in Deb's reference code. */
#include <tentacle/variation.h>

#include "nsga2.h"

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
            tn_sbx(rng, d, p->lo, p->hi, o->crossover, o->eta_c, px + (size_t)a * d,
                   px + (size_t)b * d, c1, c2);
            tn_polynomial_mutation(rng, d, p->lo, p->hi, pmut, o->eta_m, c1);
            tn_polynomial_mutation(rng, d, p->lo, p->hi, pmut, o->eta_m, c2);
            k += 2;
        }
    }
}
