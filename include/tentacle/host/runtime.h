/* tentacle: the runtime, a study's resolved configuration. It loads the plugins, reads the
 * configuration (the built-in paper study, a file, --set overrides), validates every section
 * against its option table, and makes plugin instances from it. */
#ifndef TENTACLE_RUNTIME_H
#define TENTACLE_RUNTIME_H

#include <stdio.h>

#include "tentacle/host/config.h"
#include "tentacle/host/constraints.h"
#include "tentacle/host/instance.h"
#include "tentacle/host/objectives.h"
#include "tentacle/host/registry.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TN_MAX_DIM 16

/** The design space: the model's variables, then the waveform's, with their bounds; a variable
 * fixed by one value in [design] has lo == hi (see tn_space_nfree). */
typedef struct tn_space {
    int dim;
    const char *name[TN_MAX_DIM];
    const char *unit[TN_MAX_DIM];
    double lo[TN_MAX_DIM], hi[TN_MAX_DIM];
    int nmodel;  /* the first nmodel variables are the model's, the rest the waveform's */
    double sigma0[TN_MAX_DIM]; /* the plugins' default perturbation (design_sigma), 0: none */
} tn_space;

/** [study] */
typedef struct tn_study_opts {
    int seed;
    char output[TN_STR_MAX];
    int threads;          /* 0: one per core */
    double sim_timeout;   /* seconds of wall time per simulation; 0: no limit */
    int progress;         /* 1: progress on stderr */
    char objectives[TN_STR_MAX]; /* OUTPUT:max / OUTPUT:min ...; "": the model's flags */
    char constraints[TN_STR_MAX]; /* OUTPUT<=VALUE / OUTPUT>=VALUE ...; "": none */
} tn_study_opts;

/** [active] */
typedef struct tn_active_opts {
    int batch;
    tn_dlist sigma;       /* per design variable, in the space's order and units */
    double hv_tolerance;  /* in the hypervolume's unit (tn_objectives_hv_unit) */
    int patience;
    int max_iterations;
    int verify;           /* front designs simulated at the end; 0: all */
    int polish;           /* polish the two ends with the nlopt optimizer */
    double hv_scale;      /* the hypervolume = hv_scale x the volume in the objectives' units;
                           * its unit is their product / hv_scale (tn_objectives_hv_unit) */
    tn_dlist hv_reference; /* the reference point in the objectives' units; empty: all 0 */
    int sweep_points;     /* points per variable in the one-at-a-time sweeps (figure 7) */
    int redraw_stored;    /* redraw the batch's perturbations that fall on stored designs */
    int strategy;         /* TN_ACQ_PERTURB, TN_ACQ_EHVI or TN_ACQ_PAREGO (tentacle/host/acq.h) */
    int budget;           /* simulations of the DOE and the batches at most; 0: no limit */
    int acq_candidates;   /* Sobol points screened for the acquisition's starts */
    int acq_starts;       /* local searches per batch design */
    int acq_evals;        /* acquisition evaluations per local search */
    int acq_mc_samples;   /* draws of the Monte-Carlo estimates (parego; ehvi with 3+ objectives) */
    int refine;           /* the end's simulations per objective refining the front's ends; 0: none */
    int refine_algorithm; /* 0 bobyqa, 1 cobyla, 2 neldermead, 3 sbplx (NLopt's local derivative-free) */
    double refine_step;   /* the search's initial step, a fraction of each free variable's range */
    int refine_gaps;      /* then searches of the front's widest gaps, refine simulations each; 0: none */
    int refine_starts;    /* each search's distinct starts, sharing its simulations */
    int exploit;          /* each batch's designs taken from the surrogate's front, spread; 0: none */
    int features;         /* the surrogate also sees the model's features (tn_model_ops.features) */
} tn_active_opts;

typedef struct tn_runtime_args {
    const char *config_file;          /* NULL: the built-in configuration */
    const char *const *sets;          /* "section.key=value" */
    int nsets;
    const char *const *plugin_paths;  /* --plugin-path folders */
    int npaths;
} tn_runtime_args;

typedef struct tn_runtime tn_runtime;

/** Loads plugins and configuration and validates everything; on error the message names the
 * file, line, section, key, value and what was expected, and the status is TN_ERR_INVALID
 * (or TN_ERR_PLUGIN / TN_ERR_IO). */
TN_API int tn_runtime_open(tn_context *ctx, const tn_runtime_args *args, tn_runtime **out);

/** As tn_runtime_open, for a caller that does not run the plugins of the kinds peek_kinds (bit
 * 1u << KIND), only checks and prints them (tn_runtime_write_ini): the selected one is read with
 * tn_registry_peek, so that a warm plugin cache spares loading its file, and its init is run
 * (loading the file) only when the cache does not record that it accepted these options
 * (tn_registry_init_known_ok). The same configurations are accepted and refused, with the same
 * messages, as by tn_runtime_open (for a plugin whose init depends on its options alone; an
 * optimizer with [study] constraints is always loaded, for its constraints op).
 * tn_runtime_plugin and tn_runtime_instance load such a plugin on demand. peek_kinds 0 is
 * tn_runtime_open. */
TN_API int tn_runtime_open_lazy(tn_context *ctx, const tn_runtime_args *args, unsigned peek_kinds,
                                tn_runtime **out);

/** Frees the runtime and unloads its plugins. NULL is allowed. */
TN_API void tn_runtime_free(tn_runtime *rt);

TN_API const tn_registry *tn_runtime_registry(const tn_runtime *rt);
TN_API const tn_config *tn_runtime_config(const tn_runtime *rt);
TN_API const tn_space *tn_runtime_space(const tn_runtime *rt);
TN_API const tn_study_opts *tn_runtime_study(const tn_runtime *rt);
TN_API const tn_active_opts *tn_runtime_active(const tn_runtime *rt);

/** The study's objectives, resolved from the model's outputs, [study] objectives and
 * [active] hv_reference: the one resolution every command reads. */
TN_API const tn_objectives *tn_runtime_objectives(const tn_runtime *rt);

/** The study's constraints, resolved from the model's outputs and [study] constraints (n = 0
 * without them). */
TN_API const tn_constraints *tn_runtime_constraints(const tn_runtime *rt);

/** [plot] colour: the output figure 5 colours the front by ("" for the default). */
TN_API const char *tn_runtime_plot_colour(const tn_runtime *rt);

/** The plugin selected for a kind: its loaded descriptor (loading its file first if the kind
 * was opened from a snapshot, tn_runtime_open_lazy; the snapshot if that load is refused). Like every
 * lookup that loads a file, call it from one thread at a time. */
TN_API const tn_plugin_desc *tn_runtime_plugin(const tn_runtime *rt, int kind);

/** A new initialised instance of a kind's selected plugin, with the configured options. */
TN_API int tn_runtime_instance(const tn_runtime *rt, tn_context *ctx, int kind, tn_instance **out);

/** As tn_runtime_instance, for a named plugin of the kind, configured from its own section
 * [KIND.NAME] and, where it is the selected plugin, the keys straight under [KIND]; then kv
 * overrides. */
TN_API int tn_runtime_instance_named(const tn_runtime *rt, tn_context *ctx, int kind,
                                     const char *name, const char *const *kv, tn_instance **out);

/** Writes the resolved configuration, every option with its value, as INI that reads back to
 * the same configuration: each kind's [KIND] with its plugin = NAME, then the selected plugin's
 * own section [KIND.NAME] with its options. */
TN_API int tn_runtime_write_ini(const tn_runtime *rt, FILE *out);

/** As tn_runtime_write_ini, with the own section of every loaded plugin, selected or not (the
 * unselected ones at their configured values, else their defaults). */
TN_API int tn_runtime_write_ini_all(const tn_runtime *rt, FILE *out);

/** A hash of what determines a simulation's result: the design variables and the resolved
 * model, waveform and integrator sections. */
TN_API uint64_t tn_runtime_sim_hash(const tn_runtime *rt);

/** The option table of a core section ("study" or "active"), or NULL. */
TN_API const tn_option *tn_runtime_core_table(const char *section);

/** The option table of [design] (built from the plugins' design variables). */
TN_API const tn_option *tn_runtime_design_table(const tn_runtime *rt);

/** Whether design variable i is fixed (one value in [design]: its bounds are equal). */
TN_API int tn_space_fixed(const tn_space *s, int i);

/** The number of free (not fixed) variables: the dimension of the sampler's, surrogate's and
 * optimizer's box. */
TN_API int tn_space_nfree(const tn_space *s);

/** Maps a point of the free variables' unit cube (tn_space_nfree values) to a full design
 * vector (dim values, the fixed ones at their value). u and x may be the same array. */
TN_API void tn_space_from_unit(const tn_space *s, const double *u, double *x);

/** Maps a full design vector to the free variables' unit cube (tn_space_nfree values). */
TN_API void tn_space_to_unit(const tn_space *s, const double *x, double *u);

/** A full design vector (dim) from the free variables' values z (tn_space_nfree, design
 * units); z and x may be the same array. */
TN_API void tn_space_expand(const tn_space *s, const double *z, double *x);

/** The free variables' values z of a full design vector x. */
TN_API void tn_space_reduce(const tn_space *s, const double *x, double *z);

/** The index of a design variable by name, or -1. */
TN_API int tn_space_index(const tn_space *s, const char *name);

#ifdef __cplusplus
}
#endif
#endif
