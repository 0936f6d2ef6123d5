/* NLopt for the host's own searches (the acquisition's local search, core/acq_batch.c, and the
 * end phase's refinement on the model, core/study_refine.c): NLopt's functions are reached
 * through the module tentacle-nlopt.so (core/nlopt_fns.c, the only host object that links
 * NLopt), loaded on the first call of tn_nlopt, so that the commands that run no such search
 * (config, simulate, plugins, --version, ...) do not load libnlopt (issue 17). NLopt does the
 * work; the table holds its own functions. Internal to libtentacle-host. */
#ifndef TENTACLE_CORE_NLOPT_MODULE_H
#define TENTACLE_CORE_NLOPT_MODULE_H

#include <stddef.h>

#include <nlopt.h>

/* NLopt's functions that the host calls, by their NLopt names. */
typedef struct tn_nlopt_fns {
    size_t size; /* sizeof(tn_nlopt_fns) of the module's build */
    nlopt_opt (*create)(nlopt_algorithm, unsigned);
    void (*destroy)(nlopt_opt);
    nlopt_result (*set_lower_bounds)(nlopt_opt, const double *);
    nlopt_result (*set_upper_bounds)(nlopt_opt, const double *);
    nlopt_result (*set_min_objective)(nlopt_opt, nlopt_func, void *);
    nlopt_result (*set_max_objective)(nlopt_opt, nlopt_func, void *);
    nlopt_result (*set_maxeval)(nlopt_opt, int);
    nlopt_result (*set_xtol_abs1)(nlopt_opt, double);
    nlopt_result (*set_initial_step1)(nlopt_opt, double);
    nlopt_result (*optimize)(nlopt_opt, double *, double *);
    nlopt_result (*force_stop)(nlopt_opt);
} tn_nlopt_fns;

/* The entry function of tentacle-nlopt.so: its table of NLopt's functions. */
typedef const tn_nlopt_fns *(*tn_nlopt_module_entry)(void);

/* Room enough for tn_nlopt's reason (a path and dlerror's text). */
#define TN_NLOPT_ERR_SIZE 4608

/* NLopt's functions, from tentacle-nlopt.so (loaded once, thread-safe); NULL if the module
 * cannot be loaded, with "the NLopt module PATH cannot be loaded: REASON" in err (err_size
 * bytes, TN_NLOPT_ERR_SIZE at most used). */
const tn_nlopt_fns *tn_nlopt(char *err, size_t err_size);

#endif
