/* The design of experiments: the configured sampler's points in the design box (the free
 * variables'; the fixed ones at their value). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <tentacle/sampler.h>
#include <tentacle/host/config.h>
#include <tentacle/host/doe.h>
#include <tentacle/host/evaluator.h>

#define TN_DOE_MAX_POINTS 100000000L

/* The name of the free variable of index j (0-based among the free ones). */
static const char *free_name(const tn_space *sp, int j) {
    for (int i = 0; i < sp->dim; i++)
        if (sp->lo[i] != sp->hi[i] && j-- == 0) return sp->name[i];
    return "?";
}

/* Where the sampler's size came from: its settings in the configuration ("--set #1: [sampler.
 * factorial] levels = 100; ..."), or its defaults when the configuration sets none. */
static void sampler_settings(const tn_runtime *rt, const char *name, char *buf, size_t size) {
    char section[160], where[512];
    snprintf(section, sizeof section, "sampler.%s", name);
    const tn_config *cfg = tn_runtime_config(rt);
    size_t len = 0;
    buf[0] = 0;
    for (int i = 0; i < tn_config_count(cfg) && len + 1 < size; i++) {
        const tn_config_entry *e = tn_config_at(cfg, i);
        if (strcmp(e->section, section) != 0) continue;
        int w = snprintf(buf + len, size - len, "%s%s: [%s] %s = %s", len ? "; " : "", tn_config_where(e, where, sizeof where),
                         section, e->key, e->value);
        if (w < 0) break;
        len += (size_t)w;
    }
    if (!len) snprintf(buf, size, "the defaults of [%s]", section);
}

/* The machine's memory in bytes (0 if unknown): a design needing more cannot be allocated. */
static double machine_bytes(void) {
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    return pages > 0 && page > 0 ? (double)pages * (double)page : 0;
}

int tn_doe_points(const tn_runtime *rt, tn_context *ctx, double **x, int *n) {
    *x = NULL;
    *n = 0;
    const tn_space *sp = tn_runtime_space(rt);
    tn_instance *in;
    int rc = tn_runtime_instance(rt, ctx, TN_KIND_SAMPLER, &in);
    if (rc) return rc;
    char name[128];
    snprintf(name, sizeof name, "%s", in->desc->name);
    const tn_sampler_ops *ops = in->ops;
    const int nfree = tn_space_nfree(sp);
    long count = ops->count(in->state, nfree);
    if (count <= 0 || count > TN_DOE_MAX_POINTS) {
        tn_instance_free(in);
        if (count <= 0)
            return tn_error(ctx, TN_ERR_INVALID,
                            "[sampler] %s: its count is %ld for %d design variables: out of range, expected 1 to 1e8 points (too many for its options, or none)",
                            name, count, nfree);
        return tn_error(ctx, TN_ERR_INVALID, "[sampler] %s: %ld points in %d dimensions is out of range (1 to 1e8)",
                        name, count, nfree);
    }
    /* The points and their simulation's work (tn_evaluate) must fit in the machine's memory. */
    double need = (double)count * (double)sp->dim * sizeof(double) + (double)tn_evaluate_bytes(count);
    double have = machine_bytes();
    if (have > 0 && need > have) {
        char set[1024];
        sampler_settings(rt, name, set, sizeof set);
        tn_instance_free(in);
        return tn_error(ctx, TN_ERR_INVALID,
                        "%s: %ld points in %d dimensions need %.3g GB to simulate, more than the %.3g GB of this "
                        "machine's memory (expected fewer points)",
                        set, count, nfree, need / 1e9, have / 1e9);
    }
    double *u = malloc((size_t)count * (size_t)sp->dim * sizeof *u);
    tn_rng *rng = tn_rng_new(ctx, "sampler", 0);
    if (!u || !rng) rc = tn_error(ctx, TN_ERR_NOMEM, "[sampler] %s: out of memory for %ld points (%.3g GB)", name, count, need / 1e9);
    if (!rc) rc = ops->sample(in->state, ctx, nfree, count, rng, u);
    /* A plugin's points must lie in the unit cube: outside it, the design box is not kept. */
    for (long i = 0; !rc && i < count * nfree; i++)
        if (!(u[i] >= 0 && u[i] <= 1))
            rc = tn_error(ctx, TN_ERR_PLUGIN,
                          "[sampler] %s placed point %ld outside the unit cube (%s = %.17g, expected 0 to 1): the plugin is faulty",
                          name, i / nfree + 1, free_name(sp, (int)(i % nfree)), u[i]);
    /* From the last point down: point i's nfree values become its dim values in place. */
    if (!rc)
        for (long i = count - 1; i >= 0; i--) tn_space_from_unit(sp, u + i * nfree, u + i * sp->dim);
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
