/* The module tentacle-nlopt.so (core/nlopt_module.h): NLopt's own functions in a table, for
 * libtentacle-host's searches, which reach them through tn_nlopt. This object alone links
 * NLopt among the host's. */
#include <tentacle/export.h>

#include "nlopt_module.h"

/* The module's entry (tn_nlopt_module_entry), its only exported symbol. */
TN_API const tn_nlopt_fns *tn_nlopt_module_fns(void);

const tn_nlopt_fns *tn_nlopt_module_fns(void) {
    static const tn_nlopt_fns fns = {
        .size = sizeof fns,
        .create = nlopt_create,
        .destroy = nlopt_destroy,
        .set_lower_bounds = nlopt_set_lower_bounds,
        .set_upper_bounds = nlopt_set_upper_bounds,
        .set_min_objective = nlopt_set_min_objective,
        .set_max_objective = nlopt_set_max_objective,
        .set_maxeval = nlopt_set_maxeval,
        .set_xtol_abs1 = nlopt_set_xtol_abs1,
        .set_initial_step1 = nlopt_set_initial_step1,
        .optimize = nlopt_optimize,
        .force_stop = nlopt_force_stop,
    };
    return &fns;
}
