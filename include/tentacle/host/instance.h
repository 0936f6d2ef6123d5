/* tentacle: a plugin instance: a descriptor with its private state, options applied. */
#ifndef TENTACLE_INSTANCE_H
#define TENTACLE_INSTANCE_H

#include "tentacle/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tn_instance {
    const tn_plugin_desc *desc;
    void *state;      /* desc->state_size bytes, zeroed, then the defaults applied */
    const void *ops;  /* desc->ops, cast by the kind's user */
    int initialised;
} tn_instance;

/** A new instance with its options at their defaults (not yet initialised). */
TN_API int tn_instance_new(tn_context *ctx, const tn_plugin_desc *desc, tn_instance **out);

/** Sets one option by name, with the option engine's checks. */
TN_API int tn_instance_set(tn_context *ctx, tn_instance *inst, const char *key, const char *value);

/** Calls the plugin's init; after it, options must not change. */
TN_API int tn_instance_init(tn_context *ctx, tn_instance *inst);

/** New, set pairs of key and value (kv ends with NULL), init: for tests and tools. */
TN_API int tn_instance_create(tn_context *ctx, const tn_plugin_desc *desc,
                              const char *const *kv, tn_instance **out);

/** Calls fini (if initialised) and frees the instance. NULL is allowed. */
TN_API void tn_instance_free(tn_instance *inst);

#ifdef __cplusplus
}
#endif
#endif
