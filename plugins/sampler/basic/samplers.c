/* Samplers: full factorial, Latin hypercube, Sobol (GSL) and uniform random, in the unit
 * cube; the core maps them to the design bounds and seeds the generator. */
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_qrng.h>

#include <tentacle/sampler.h>

typedef struct factorial_state { int levels; } factorial_state;
typedef struct count_state { int count; int skip; } count_state;

static const tn_design_var no_design[] = { { NULL, NULL, 0, 0, NULL } };

/* --- factorial --- */

static long factorial_count(const void *self, int dim) {
    const factorial_state *s = self;
    double n = pow((double)s->levels, (double)dim);
    return n > 1e8 ? -1 : (long)n;
}

static int factorial_sample(void *self, tn_context *ctx, int dim, long count, tn_rng *rng, double *x) {
    const factorial_state *s = self;
    (void)rng;
    if (factorial_count(self, dim) < 0)
        return tn_error(ctx, TN_ERR_INVALID, "levels = %d in %d dimensions makes more than 1e8 points", s->levels, dim);
    /* The first variable varies slowest: point i's digits in base levels, most significant first. */
    for (long i = 0; i < count; i++) {
        long r = i;
        for (int d = dim - 1; d >= 0; d--) {
            x[i * dim + d] = (double)(r % s->levels) / (double)(s->levels - 1);
            r /= s->levels;
        }
    }
    return 0;
}

static const tn_option factorial_options[] = {
    TN_OPT_INT_(factorial_state, levels, "levels", "8", 2, 10000, "levels per variable, the ends of each range included"),
    TN_OPT_END
};
static const tn_sampler_ops factorial_ops = { sizeof(tn_sampler_ops), factorial_count, factorial_sample };
static const tn_plugin_desc factorial_desc = {
    TN_PLUGIN_DESC_HEAD, .kind = TN_KIND_SAMPLER, .name = "factorial", .version = "1.0.0",
    .summary = "full factorial grid: levels^dim points, the ends of each range included",
    .options = factorial_options, .state_size = sizeof(factorial_state), .ops = &factorial_ops,
    .design = no_design,
};

/* --- samplers with a count --- */

static long count_count(const void *self, int dim) {
    (void)dim;
    return ((const count_state *)self)->count;
}

static const tn_option count_options[] = {
    TN_OPT_INT_(count_state, count, "count", "256", 1, 100000000, "number of points"),
    TN_OPT_END
};
static const tn_option sobol_options[] = {
    TN_OPT_INT_(count_state, count, "count", "256", 1, 100000000, "number of points"),
    TN_OPT_INT_(count_state, skip, "skip", "0", 0, 100000000, "points of the sequence skipped first"),
    TN_OPT_END
};

/* Latin hypercube: in each dimension, one point in each of count strata, at a uniform random
 * place within it; the strata are matched across dimensions by random permutations. */
static int lhs_sample(void *self, tn_context *ctx, int dim, long count, tn_rng *rng, double *x) {
    size_t *perm = malloc((size_t)count * sizeof *perm);
    if (!perm) return tn_error(ctx, TN_ERR_NOMEM, "out of memory for %ld points", count);
    for (int d = 0; d < dim; d++) {
        for (long i = 0; i < count; i++) perm[i] = (size_t)i;
        tn_rng_shuffle(rng, perm, (size_t)count, sizeof *perm);
        for (long i = 0; i < count; i++)
            x[i * dim + d] = ((double)perm[i] + tn_rng_uniform(rng)) / (double)count;
    }
    free(perm);
    (void)self;
    return 0;
}

static int sobol_sample(void *self, tn_context *ctx, int dim, long count, tn_rng *rng, double *x) {
    const count_state *s = self;
    (void)rng;
    gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)dim);
    if (!q) return tn_error(ctx, TN_ERR_INVALID, "GSL's Sobol generator supports 1 to 40 dimensions, not %d", dim);
    double skip[TN_LIST_MAX > 40 ? TN_LIST_MAX : 40];
    for (int i = 0; i < s->skip; i++) gsl_qrng_get(q, skip);
    for (long i = 0; i < count; i++) gsl_qrng_get(q, x + i * dim);
    gsl_qrng_free(q);
    return 0;
}

static int random_sample(void *self, tn_context *ctx, int dim, long count, tn_rng *rng, double *x) {
    (void)self;
    (void)ctx;
    for (long i = 0; i < count * dim; i++) x[i] = tn_rng_uniform(rng);
    return 0;
}

static const tn_sampler_ops lhs_ops = { sizeof(tn_sampler_ops), count_count, lhs_sample };
static const tn_sampler_ops sobol_ops = { sizeof(tn_sampler_ops), count_count, sobol_sample };
static const tn_sampler_ops random_ops = { sizeof(tn_sampler_ops), count_count, random_sample };

static const tn_plugin_desc lhs_desc = {
    TN_PLUGIN_DESC_HEAD, .kind = TN_KIND_SAMPLER, .name = "lhs", .version = "1.0.0",
    .summary = "Latin hypercube: one point per stratum in every variable",
    .options = count_options, .state_size = sizeof(count_state), .ops = &lhs_ops, .design = no_design,
};
static const tn_plugin_desc sobol_desc = {
    TN_PLUGIN_DESC_HEAD, .kind = TN_KIND_SAMPLER, .name = "sobol", .version = "1.0.0",
    .summary = "Sobol quasi-random sequence (GSL), up to 40 variables",
    .options = sobol_options, .state_size = sizeof(count_state), .ops = &sobol_ops, .design = no_design,
};
static const tn_plugin_desc random_desc = {
    TN_PLUGIN_DESC_HEAD, .kind = TN_KIND_SAMPLER, .name = "random", .version = "1.0.0",
    .summary = "independent uniform random points",
    .options = count_options, .state_size = sizeof(count_state), .ops = &random_ops, .design = no_design,
};

TN_PLUGIN_DEFINE(&factorial_desc, &lhs_desc, &sobol_desc, &random_desc);
