/* tentacle: the plugin ABI.
 *
 * A plugin is a shared object whose only exported symbol is TN_PLUGIN_ENTRY_NAME, a function
 * returning a NULL-terminated array of const descriptors (one, or a family such as the CVODE
 * methods). Each descriptor starts with the ABI version and its own size; its ops table starts
 * with its own size too.
 *
 * Versions. A plugin built for another major is refused; one built for a newer minor than the
 * core's is refused (it may need what this core lacks). Structs only ever grow at the end
 * within a major: a minor may append members, never move or remove one. The smallest
 * descriptor and ops table the core accepts are frozen at the 2.0 layout (TN_*_OPS_MIN_SIZE),
 * so a plugin built for 2.0 keeps loading when later minors append ops; a plugin built with a
 * larger struct than the core knows loads too, and the core ignores what it does not know.
 *
 * Required and optional ops. Each kind header splits its ops table into a REQUIRED section
 * (the loader refuses a plugin whose required op is NULL, naming the op) and an OPTIONAL one
 * (NULL if the plugin lacks it). The core reads an optional op, and any op appended after 2.0,
 * only through TN_HAS_OP, which checks both that the table's size covers it and that it is
 * not NULL (as SQLite reads iVersion before a newer member of its vfs).
 *
 * Threads. The core gives each thread its own instance (state) and context: an op may be
 * called on different instances from several threads at once, never on one instance from two
 * threads at once, unless its header says so. Ops must not keep static mutable data.
 *
 *     static const tn_plugin_desc my_desc = { TN_PLUGIN_DESC_HEAD, TN_KIND_WAVEFORM, ... };
 *     TN_PLUGIN_DEFINE(&my_desc);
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

#define TN_ABI_MAJOR 2
#define TN_ABI_MINOR 4 /* 2.0: required/optional ops, frozen minimum sizes, tn_rng;
                        * 2.1: tn_ode_shape.mean_from, tn_model_ops.shape_materials and shape,
                        * tn_optimizer_ops.check, tn_plugin_desc.design_sigma;
                        * 2.2: tn_problem.ncon and eval_con, tn_optimizer_ops.constraints;
                        * 2.3: tn_model_ops.features;
                        * 2.4: tn_context_threads and tn_context_set_threads (context.h) */

/** Nonzero if the ops table ops (a pointer to a kind's ops struct, starting with struct_size)
 * covers the member field and that member is not NULL. The only way the core reads an optional
 * op or one appended after 2.0. */
#define TN_HAS_OP(ops, field)                                                                \
    ((ops)->struct_size >= (size_t)((const char *)&(ops)->field - (const char *)(ops)) +    \
                               sizeof((ops)->field) &&                                       \
     (ops)->field != NULL)

/** The size of a struct up to and including its member field (the frozen 2.0 sizes). */
#define TN_SIZE_THROUGH(type, field) (offsetof(type, field) + sizeof(((type *)0)->field))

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
    /* --- version 2.0 --- required: kind, name, ops; the rest may be NULL or 0 --- */
    uint32_t kind;               /* a tn_kind */
    const char *name;            /* unique among the loaded plugins of its kind */
    const char *version;         /* the plugin's own version, "1.0.0" */
    const char *summary;         /* one line */
    const tn_option *options;    /* NULL or a TN_OPT_END-terminated table, checked at load:
                                  * unique names, every default parses and lies in range */
    size_t state_size;           /* private state: allocated, zeroed and freed by the core */
    /** Called after the options are applied; may check them together and allocate. 0, or a
     * negative status with tn_error. NULL if nothing to do. Once per instance, one thread. */
    int (*init)(void *state, tn_context *ctx);
    /** Releases what init allocated (not the state itself). NULL if nothing to do. */
    void (*fini)(void *state);
    const void *ops;             /* the kind's ops table; it starts with its own size */
    const tn_design_var *design; /* NULL or a table ended by a NULL name */
    /* ---- appended after 2.0: read only through TN_HAS_OP ---- */
    /** ABI 2.1, optional (NULL): the active learning's default perturbation of each entry of
     * design, one standard deviation in the variable's unit (0: a tenth of its configured
     * range). NULL: a tenth of each range. [active] sigma overrides it. */
    const double *design_sigma;
} tn_plugin_desc;

/* The first fields of every descriptor, positional so that C++ before C++20 accepts it; the
 * kind comes next: { TN_PLUGIN_DESC_HEAD, TN_KIND_MODEL, "name", ... }. In C the rest may be
 * designated: { TN_PLUGIN_DESC_HEAD, .kind = TN_KIND_MODEL, ... }. */
#define TN_PLUGIN_DESC_HEAD TN_ABI_MAJOR, TN_ABI_MINOR, (uint32_t)sizeof(tn_plugin_desc)

/* The smallest descriptor the loader accepts: every field of ABI 2.0 (frozen). */
#define TN_PLUGIN_DESC_MIN_SIZE TN_SIZE_THROUGH(tn_plugin_desc, design)

#define TN_PLUGIN_ENTRY_NAME "tn_plugin_entry"
typedef const tn_plugin_desc *const *(*tn_plugin_entry_fn)(void);

#ifdef __cplusplus
#define TN_EXTERN_C extern "C"
#else
#define TN_EXTERN_C
#endif

/* Defines the entry function of a plugin with one or more descriptors (with C linkage in C++
 * too). It ends with a declaration, so a trailing `;` is allowed and warns under no flag. */
#define TN_PLUGIN_DEFINE(...)                                                              \
    TN_EXTERN_C TN_PLUGIN_EXPORT const tn_plugin_desc *const *tn_plugin_entry(void);       \
    TN_EXTERN_C TN_PLUGIN_EXPORT const tn_plugin_desc *const *tn_plugin_entry(void) {      \
        static const tn_plugin_desc *const list[] = { __VA_ARGS__, NULL };                 \
        return list;                                                                       \
    }                                                                                      \
    TN_EXTERN_C const tn_plugin_desc *const *tn_plugin_entry(void)

/** The name of a kind ("model", ...), or NULL for an unknown kind. */
TN_API const char *tn_kind_name(int kind);

/** The kind with this name, or 0. */
TN_API int tn_kind_from_name(const char *name);

/** The smallest size of a kind's ops table that the core accepts (its frozen 2.0 layout,
 * TN_*_OPS_MIN_SIZE), or 0 for an unknown kind. */
TN_API size_t tn_kind_ops_min_size(int kind);

/** The longest name of a design variable or output, in bytes. */
#define TN_NAME_MAX 63
#define TN_NAME_MAX_TEXT "63"

/** Why name cannot name a design variable or an output (they become [design] keys, words of
 * [study] objectives and constraints, store and CSV columns), or NULL if it can: 1 to
 * TN_NAME_MAX bytes of ASCII letters, digits, '_', '-' and UTF-8 (bytes >= 0x80), not starting
 * with a digit or '-', and none of the core's own columns in any case (id, iteration, x,
 * status, message, steps, rhs_evals, jac_evals, wall_s, violation, ...). */
TN_API const char *tn_name_fault(const char *name);

/** Checks a descriptor's ops table against its kind's contract: the size covers the 2.0
 * layout and no required op is NULL; the plugin's name is 1 to TN_NAME_MAX bytes of letters,
 * digits, '_', '-' and UTF-8, not starting with '-', and so is each option's (none 'plugin'); a
 * model has 1..TN_MAX_OUTPUTS named outputs; the names of
 * its design variables and outputs pass tn_name_fault and differ in more than case, their units
 * hold no control character and the default bounds are finite with lo <= hi. 0, or
 * TN_ERR_PLUGIN with a message naming the op or the name ("has no required op 'rhs'"); the
 * caller adds the file. */
TN_API int tn_kind_check_ops(tn_context *ctx, const tn_plugin_desc *desc);

#ifdef __cplusplus
}
#endif
#endif
