/* Plugin instances: private state allocated, zeroed and freed by the core. */
#include <stdlib.h>

#include <tentacle/host/instance.h>

int tn_instance_new(tn_context *ctx, const tn_plugin_desc *desc, tn_instance **out) {
    *out = NULL;
    tn_instance *in = calloc(1, sizeof *in);
    if (!in) return tn_error(ctx, TN_ERR_NOMEM, "out of memory creating plugin '%s'", desc->name);
    in->desc = desc;
    in->ops = desc->ops;
    if (desc->state_size) {
        in->state = calloc(1, desc->state_size);
        if (!in->state) {
            free(in);
            return tn_error(ctx, TN_ERR_NOMEM, "out of memory creating plugin '%s'", desc->name);
        }
    }
    int rc = tn_options_defaults(ctx, desc->options, in->state);
    if (rc) {
        tn_error_prefix(ctx, "plugin '%s'", desc->name);
        tn_instance_free(in);
        return rc;
    }
    *out = in;
    return 0;
}

int tn_instance_set(tn_context *ctx, tn_instance *inst, const char *key, const char *value) {
    return tn_option_set(ctx, inst->desc->options, inst->state, key, value);
}

int tn_instance_init(tn_context *ctx, tn_instance *inst) {
    if (inst->initialised) return 0;
    if (inst->desc->init) {
        int rc = inst->desc->init(inst->state, ctx);
        if (rc < 0) {
            if (!*tn_errmsg(ctx)) tn_error(ctx, rc, "%s", tn_status_message(rc));
            return tn_error_prefix(ctx, "%s plugin '%s' failed to initialise",
                                   tn_kind_name((int)inst->desc->kind), inst->desc->name);
        }
    }
    inst->initialised = 1;
    return 0;
}

int tn_instance_create(tn_context *ctx, const tn_plugin_desc *desc, const char *const *kv,
                       tn_instance **out) {
    tn_instance *in;
    int rc = tn_instance_new(ctx, desc, &in);
    if (rc) return rc;
    for (int i = 0; kv && kv[i] && kv[i + 1]; i += 2)
        if ((rc = tn_instance_set(ctx, in, kv[i], kv[i + 1]))) {
            tn_error_prefix(ctx, "plugin '%s'", desc->name);
            tn_instance_free(in);
            return rc;
        }
    if ((rc = tn_instance_init(ctx, in))) {
        tn_instance_free(in);
        return rc;
    }
    *out = in;
    return 0;
}

void tn_instance_free(tn_instance *inst) {
    if (!inst) return;
    if (inst->initialised && inst->desc->fini) inst->desc->fini(inst->state);
    free(inst->state);
    free(inst);
}
