/* A study's two best designs, seen (simplot.h): figures 1 and 2 and the shapes of the
 * best-thrust and best-velocity designs of summary.json, drawn into DIR/figures/. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include <tentacle/simplot.h>

/* The design of summary.json's entry `key` in space order. */
static int read_design(tn_context *ctx, const char *path, json_t *root, const char *key,
                       const tn_space *sp, double *x) {
    json_t *d = json_object_get(json_object_get(root, key), "design");
    if (!json_is_object(d))
        return tn_error(ctx, TN_ERR_INVALID, "%s: no %s.design object", path, key);
    for (int k = 0; k < sp->dim; k++) {
        json_t *v = json_object_get(d, sp->name[k]);
        if (!json_is_number(v) || !isfinite(json_number_value(v)))
            return tn_error(ctx, TN_ERR_INVALID, "%s: %s.design.%s is missing or not a number",
                            path, key, sp->name[k]);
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
    static const char *const keys[2] = { "best_thrust", "best_velocity" };
    const tn_space *sp = tn_runtime_space(rt);
    double x[2][TN_MAX_DIM];
    int rc = 0;
    for (int i = 0; i < 2 && !rc; i++) rc = read_design(ctx, path, root, keys[i], sp, x[i]);
    json_decref(root);
    if (rc) return rc;
    tn_sim *sim = NULL;
    if ((rc = tn_sim_new(rt, ctx, &sim)) != 0) return rc;
    for (int i = 0; i < 2 && !rc; i++) {
        char prefix[32];
        snprintf(prefix, sizeof prefix, "%s_", keys[i]);
        tn_sim_result res;
        rc = tn_plot_sim(ctx, rt, sim, x[i], figdir, prefix, NULL, NULL, 1, &res);
        if (rc && res.status)
            tn_error_prefix(ctx, "%s (%s)", keys[i], tn_status_name(res.status));
    }
    tn_sim_free(sim);
    return rc;
}
