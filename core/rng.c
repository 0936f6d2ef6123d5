/* Random-number streams (rng.h): a wrapper of GSL's mt19937, so that the draws are GSL's. */
#include <stdlib.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <tentacle/rng.h>

struct tn_rng {
    gsl_rng *r;
};

tn_rng *tn_rng_new_seeded(unsigned long seed) {
    tn_rng *g = malloc(sizeof *g);
    if (!g) return NULL;
    g->r = gsl_rng_alloc(gsl_rng_mt19937);
    if (!g->r) {
        free(g);
        return NULL;
    }
    gsl_rng_set(g->r, seed);
    return g;
}

void tn_rng_free(tn_rng *rng) {
    if (!rng) return;
    gsl_rng_free(rng->r);
    free(rng);
}

double tn_rng_uniform(tn_rng *rng) { return gsl_rng_uniform(rng->r); }

unsigned long tn_rng_uniform_int(tn_rng *rng, unsigned long n) { return gsl_rng_uniform_int(rng->r, n); }

double tn_rng_gaussian(tn_rng *rng, double sigma) { return gsl_ran_gaussian(rng->r, sigma); }

unsigned long tn_rng_get(tn_rng *rng) { return gsl_rng_get(rng->r); }

void tn_rng_shuffle(tn_rng *rng, void *base, size_t n, size_t size) { gsl_ran_shuffle(rng->r, base, n, size); }
