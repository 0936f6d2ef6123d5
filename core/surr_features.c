/* tentacle: the model's features for a surrogate (surr_features.h). */
#include "surr_features.h"

#include <math.h>
#include <string.h>

int tn_surr_feat_attach(tn_surr_feat *F, const tn_runtime *rt, tn_context *ctx,
                        const char *expect_model, int expect_n)
{
    memset(F, 0, sizeof *F);
    const tn_plugin_desc *d = tn_runtime_plugin(rt, TN_KIND_MODEL);
    const char *name = d && d->name ? d->name : "?";
    if (expect_model && strcmp(expect_model, name) != 0)
        return tn_error(ctx, TN_ERR_INVALID, "the surrogate was fitted with the features of the model '%s', and the "
                        "study's model is '%s'", expect_model, name);
    const tn_model_ops *ops = d ? d->ops : NULL;
    if (!ops || !TN_HAS_OP(ops, features))
        return tn_error(ctx, TN_ERR_INVALID, "the model '%s' declares no features (it has no 'features' op, ABI 2.3)",
                        name);
    tn_instance *inst = NULL;
    int rc = tn_runtime_instance(rt, ctx, TN_KIND_MODEL, &inst);
    if (rc)
        return rc;
    int n = ops->features(inst->state, NULL, 0, NULL);
    if (n < 1 || n > TN_MAX_FEATURES) {
        tn_instance_free(inst);
        return tn_error(ctx, TN_ERR_PLUGIN, "model '%s': its features op declares %d features, expected 1 to %d",
                        name, n, TN_MAX_FEATURES);
    }
    if (expect_n >= 0 && n != expect_n) {
        tn_instance_free(inst);
        return tn_error(ctx, TN_ERR_INVALID, "the surrogate was fitted with %d features of the model '%s', which now "
                        "declares %d", expect_n, name, n);
    }
    F->model = inst;
    F->ops = ops;
    F->n = n;
    /* so that a broken op is refused before a study writes anything */
    if ((rc = tn_surr_feat_probe(F, ctx, tn_runtime_space(rt), 33)))
        tn_surr_feat_free(F);
    return rc;
}

int tn_surr_feat_probe(const tn_surr_feat *F, tn_context *ctx, const tn_space *sp, int designs)
{
    for (int i = 0; i < designs; i++) {
        double x[TN_MAX_DIM], u[TN_MAX_FEATURES];
        for (int k = 0; k < sp->dim; k++)
            x[k] = sp->lo[k] + (i < 2 ? i : fmod((i + 1) * (0.7548776662466927 + 0.1 * k), 1.0)) * (sp->hi[k] - sp->lo[k]);
        int rc = tn_surr_feat_eval(F, ctx, x, u);
        if (rc)
            return rc;
    }
    return 0;
}

const char *tn_surr_feat_model(const tn_surr_feat *F)
{
    return F->model ? F->model->desc->name : "";
}

int tn_surr_feat_eval(const tn_surr_feat *F, tn_context *ctx, const double *x, double *u)
{
    int got = F->ops->features(F->model->state, x, F->n, u);
    if (got != F->n)
        return tn_error(ctx, got < 0 ? got : TN_ERR_PLUGIN, "model '%s': its features op gave %d features of the design "
                        "%g, ..., expected %d", tn_surr_feat_model(F), got, x[0], F->n);
    for (int k = 0; k < F->n; k++)
        if (!(u[k] >= 0 && u[k] <= 1))
            return tn_error(ctx, TN_ERR_PLUGIN, "model '%s': feature %d of the design %g, ... is %g, expected a value "
                            "in [0, 1]", tn_surr_feat_model(F), k + 1, x[0], u[k]);
    return 0;
}

void tn_surr_feat_free(tn_surr_feat *F)
{
    if (F->model)
        tn_instance_free(F->model);
    memset(F, 0, sizeof *F);
}
