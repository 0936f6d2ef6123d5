/* A study's best designs, seen (simplot.h): figures 1 and 2 and the shapes of the best
 * design of each objective in summary.json's best[], drawn into DIR/figures/best_OBJECTIVE_*. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include <tentacle/host/simplot.h>

/* The design of summary.json's entry best[i] in space order, and its objective's name. */
static int read_design(tn_context *ctx, const char *path, json_t *best, size_t i, const tn_space *sp,
                       double *x, char *name, size_t size) {
    json_t *e = json_array_get(best, i);
    json_t *o = json_object_get(e, "objective");
    json_t *d = json_object_get(e, "design");
    if (!json_is_string(o) || !json_is_object(d))
        return tn_error(ctx, TN_ERR_INVALID, "%s: best[%zu] has no objective name and design object", path, i);
    snprintf(name, size, "%s", json_string_value(o));
    for (const char *c = name; *c; c++)
        if (!(*c == '_' || *c == '-' || *c == '.' || (*c >= '0' && *c <= '9') || (*c >= 'a' && *c <= 'z') ||
              (*c >= 'A' && *c <= 'Z')))
            return tn_error(ctx, TN_ERR_INVALID, "%s: best[%zu].objective '%s' is not a plain name", path, i, name);
    for (int k = 0; k < sp->dim; k++) {
        json_t *v = json_object_get(d, sp->name[k]);
        if (!json_is_number(v) || !isfinite(json_number_value(v)))
            return tn_error(ctx, TN_ERR_INVALID, "%s: best[%zu].design.%s is missing or not a number", path, i,
                            sp->name[k]);
        x[k] = json_number_value(v);
    }
    return 0;
}

int tn_plot_best(tn_context *ctx, const tn_runtime *rt, const char *dir) {
    char path[4200], figdir[4200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    snprintf(figdir, sizeof figdir, "%s/figures", dir);
    json_error_t je;
    json_t *root = json_load_file(path, 0, &je);
    if (!root)
        return tn_error(ctx, TN_ERR_INVALID, "%s:%d: %s", path, je.line, je.text);
    json_t *best = json_object_get(root, "best");
    if (!json_is_array(best) || json_array_size(best) == 0 || json_array_size(best) > TN_MAX_OUTPUTS) {
        json_decref(root);
        return tn_error(ctx, TN_ERR_INVALID, "%s: no best[] array of 1 to %d designs", path, TN_MAX_OUTPUTS);
    }
    const size_t nb = json_array_size(best);
    const tn_space *sp = tn_runtime_space(rt);
    if (sp->nmodel == sp->dim) { /* a waveform without variables: no period to draw */
        json_decref(root);
        fprintf(stderr, "tentacle: plot: no figures of the best designs: the waveform has no design variables "
                        "(figures 1 and 2 draw periods of its frequency, its first variable)\n");
        return 0;
    }
    double x[TN_MAX_OUTPUTS][TN_MAX_DIM];
    char name[TN_MAX_OUTPUTS][64];
    int rc = 0;
    for (size_t i = 0; i < nb && !rc; i++) rc = read_design(ctx, path, best, i, sp, x[i], name[i], sizeof name[i]);
    json_decref(root);
    if (rc) return rc;
    tn_sim *sim = NULL;
    if ((rc = tn_sim_new(rt, ctx, &sim)) != 0) return rc;
    for (size_t i = 0; i < nb && !rc && !tn_interrupted(); i++) {
        char prefix[96];
        snprintf(prefix, sizeof prefix, "best_%s_", name[i]);
        tn_sim_result res;
        rc = tn_plot_sim(ctx, rt, sim, x[i], figdir, prefix, NULL, NULL, 1, &res);
        if (rc && res.status)
            tn_error_prefix(ctx, "the best %s design (%s)", name[i], tn_status_name(res.status));
    }
    tn_sim_free(sim);
    return rc;
}
