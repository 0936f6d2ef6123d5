/* The plugin kinds: names and the ops-table sizes the core reads. */
#include <stddef.h>
#include <string.h>

#include <tentacle/integrator.h>
#include <tentacle/model.h>
#include <tentacle/optimizer.h>
#include <tentacle/sampler.h>
#include <tentacle/surrogate.h>
#include <tentacle/waveform.h>

static const char *const kind_names[] = { NULL, "model", "waveform", "integrator", "sampler",
                                          "surrogate", "optimizer" };

const char *tn_kind_name(int kind) {
    return (kind >= TN_KIND_FIRST && kind <= TN_KIND_LAST) ? kind_names[kind] : NULL;
}

int tn_kind_from_name(const char *name) {
    for (int k = TN_KIND_FIRST; k <= TN_KIND_LAST; k++)
        if (strcmp(kind_names[k], name) == 0) return k;
    return 0;
}

size_t tn_kind_ops_min_size(int kind) {
    switch (kind) {
    /* ABI 1.2 added the optional shape members at the end: older models stop before them */
    case TN_KIND_MODEL: return offsetof(tn_model_ops, shape_materials);
    case TN_KIND_WAVEFORM: return sizeof(tn_waveform_ops);
    case TN_KIND_INTEGRATOR: return sizeof(tn_integrator_ops);
    case TN_KIND_SAMPLER: return sizeof(tn_sampler_ops);
    case TN_KIND_SURROGATE: return sizeof(tn_surrogate_ops);
    case TN_KIND_OPTIMIZER: return offsetof(tn_optimizer_ops, check); /* check is optional */
    default: return 0;
    }
}
