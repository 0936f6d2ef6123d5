/* tentacle: the plugin ABI.
 *
 * A plugin is a shared object whose only exported symbol is TN_PLUGIN_ENTRY_NAME, a function
 * returning a NULL-terminated array of const descriptors (one, or a family such as the CVODE
 * methods). Each descriptor starts with the ABI version and its own size; its ops table starts
 * with its own size too. Structs only ever grow at the end: a loader reads the fields its size
 * covers and refuses one smaller than the fields it must read.
 *
 *     static const tn_plugin_desc my_desc = { TN_PLUGIN_DESC_HEAD, .kind = TN_KIND_WAVEFORM, ... };
 *     TN_PLUGIN_DEFINE(&my_desc)
 */
#ifndef TENTACLE_PLUGIN_H
#define TENTACLE_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#include "tentacle/context.h"
#include "tentacle/export.h"
#include "tentacle/options.h"
#include "tentacle/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TN_ABI_MAJOR 1
#define TN_ABI_MINOR 2 /* 1: tn_ode_shape.nquad, tn_ode.nquad; 2: tn_ode_shape.mean_from,
                        * tn_model_ops.shape_materials and shape */

typedef enum tn_kind {
    TN_KIND_MODEL = 1,
    TN_KIND_WAVEFORM = 2,
    TN_KIND_INTEGRATOR = 3,
    TN_KIND_SAMPLER = 4,
    TN_KIND_SURROGATE = 5,
    TN_KIND_OPTIMIZER = 6
} tn_kind;
#define TN_KIND_FIRST TN_KIND_MODEL
#define TN_KIND_LAST TN_KIND_OPTIMIZER

/** A design variable that a plugin contributes to [design]: the model contributes l and c,
 * the waveform f and A (and any of its own, such as ramp's duty). */
typedef struct tn_design_var {
    const char *name;  /* key in [design] and column in the store */
    const char *unit;  /* "m", "-", "Hz", "deg" */
    double lo, hi;     /* default bounds */
    const char *help;
} tn_design_var;

typedef struct tn_plugin_desc {
    /* --- ABI head: never moves --- */
    uint32_t abi_major;
    uint32_t abi_minor;
    uint32_t struct_size;        /* sizeof(tn_plugin_desc) as the plugin was built */
    /* --- version 1.0 --- */
    uint32_t kind;               /* a tn_kind */
    const char *name;            /* unique among loaded plugins */
    const char *version;         /* the plugin's own version, "1.0.0" */
    const char *summary;         /* one line */
    const tn_option *options;    /* NULL or a TN_OPT_END-terminated table */
    size_t state_size;           /* private state: allocated, zeroed and freed by the core */
    /** Called after the options are applied; may check them together and allocate. 0, or a
     * negative status with tn_error. NULL if nothing to do. */
    int (*init)(void *state, tn_context *ctx);
    /** Releases what init allocated (not the state itself). NULL if nothing to do. */
    void (*fini)(void *state);
    const void *ops;             /* the kind's ops table; it starts with its own size */
    const tn_design_var *design; /* NULL or a table ended by a NULL name */
} tn_plugin_desc;

/* The first fields of every descriptor. */
#define TN_PLUGIN_DESC_HEAD \
    .abi_major = TN_ABI_MAJOR, .abi_minor = TN_ABI_MINOR, .struct_size = sizeof(tn_plugin_desc)

/* The smallest descriptor the loader accepts: every field of ABI 1.0. */
#define TN_PLUGIN_DESC_MIN_SIZE (offsetof(tn_plugin_desc, design) + sizeof(void *))

#define TN_PLUGIN_ENTRY_NAME "tn_plugin_entry"
typedef const tn_plugin_desc *const *(*tn_plugin_entry_fn)(void);

/* Defines the entry function of a plugin with one or more descriptors. */
#define TN_PLUGIN_DEFINE(...)                                                   \
    TN_PLUGIN_EXPORT const tn_plugin_desc *const *tn_plugin_entry(void);        \
    TN_PLUGIN_EXPORT const tn_plugin_desc *const *tn_plugin_entry(void) {       \
        static const tn_plugin_desc *const list[] = { __VA_ARGS__, NULL };      \
        return list;                                                            \
    }

/** The name of a kind ("model", ...), or NULL for an unknown kind. */
TN_API const char *tn_kind_name(int kind);

/** The kind with this name, or 0. */
TN_API int tn_kind_from_name(const char *name);

/** The smallest size of a kind's ops table that the core accepts, or 0 for an unknown kind. */
TN_API size_t tn_kind_ops_min_size(int kind);

#ifdef __cplusplus
}
#endif
#endif
