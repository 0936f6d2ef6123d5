/* The design of experiments: the configured sampler's points in the design box. */
#include <stdlib.h>

#include <tentacle/sampler.h>
#include <tentacle/host/study.h>

int tn_doe_points(const tn_runtime *rt, tn_context *ctx, double **x, int *n) {
    *x = NULL;
    *n = 0;
    const tn_space *sp = tn_runtime_space(rt);
    tn_instance *in;
    int rc = tn_runtime_instance(rt, ctx, TN_KIND_SAMPLER, &in);
    if (rc) return rc;
    const tn_sampler_ops *ops = in->ops;
    long count = ops->count(in->state, sp->dim);
    if (count <= 0 || count > 100000000L) {
        tn_instance_free(in);
        return tn_error(ctx, TN_ERR_INVALID, "[sampler] %s: %ld points in %d dimensions is out of range (1 to 1e8)",
                        in->desc->name, count, sp->dim);
    }
    double *u = malloc((size_t)count * (size_t)sp->dim * sizeof *u);
    tn_rng *rng = tn_rng_new(ctx, "sampler", 0);
    if (!u || !rng) rc = tn_error(ctx, TN_ERR_NOMEM, "out of memory for %ld points", count);
    if (!rc) rc = ops->sample(in->state, ctx, sp->dim, count, rng, u);
    if (!rc)
        for (long i = 0; i < count; i++) tn_space_from_unit(sp, u + i * sp->dim, u + i * sp->dim);
    tn_rng_free(rng);
    tn_instance_free(in);
    if (rc) {
        free(u);
        return rc;
    }
    *x = u;
    *n = (int)count;
    return 0;
}
