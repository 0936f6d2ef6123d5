/* The option tables of [study] and [active]: the paper's study is their defaults. */
#include <limits.h>
#include <math.h>

#include "runtime_tables.h"

static const char *const strategy_names[] = { "perturb", "ehvi", "parego", NULL };
static const char *const refine_names[] = { "bobyqa", "cobyla", "neldermead", "sbplx", NULL };

const tn_option tn_study_table[] = {
    TN_OPT_INT_(tn_study_opts, seed, "seed", "1", 0, INT_MAX, "seed of every random-number stream of the study"),
    TN_OPT_STRING_(tn_study_opts, output, "output", "tentacle-out", "output folder (-o overrides it)"),
    TN_OPT_INT_(tn_study_opts, threads, "threads", "0", 0, 1024, "simulation threads; 0: one per core"),
    TN_OPT_DOUBLE_(tn_study_opts, sim_timeout, "sim_timeout", "0", 0, INFINITY, "s",
                   "wall-time limit of one simulation; 0: none"),
    TN_OPT_BOOL_(tn_study_opts, progress, "progress", "true", "show progress on stderr"),
    TN_OPT_STRING_(tn_study_opts, objectives, "objectives", "",
                   "the objectives: model outputs as OUTPUT:max or OUTPUT:min, separated by spaces (not given: the model's own objective flags, see `tentacle plugins MODEL`; an empty value is refused)"),
    TN_OPT_STRING_(tn_study_opts, constraints, "constraints", "",
                   "constraints on model outputs as OUTPUT<=VALUE or OUTPUT>=VALUE (the output's unit), separated by spaces; a design breaking one is stored as simulated and infeasible, and the fronts keep feasible designs only (empty: none)"),
    TN_OPT_END
};

const tn_option tn_active_table[] = {
    TN_OPT_INT_(tn_active_opts, batch, "batch", "50", 1, 1000000, "designs simulated per active-learning iteration"),
    TN_OPT_DLIST_(tn_active_opts, sigma, "sigma", NULL, 0, INFINITY, 1, TN_MAX_DIM, NULL,
                  "standard deviation of the perturbation, per design variable (default: each plugin's design_sigma, else a tenth of the range; the paper's plugins: 0.2 0.2 0.4 10 for l c f A)"),
    TN_OPT_DOUBLE_(tn_active_opts, hv_tolerance, "hv_tolerance", "0.01", 0, INFINITY, NULL,
                   "a change of hypervolume below this counts as no progress; in the hypervolume's unit, the product of the objectives' units divided by hv_scale (mW for the paper's model)"),
    TN_OPT_INT_(tn_active_opts, patience, "patience", "5", 1, 100000, "iterations without progress before stopping"),
    TN_OPT_INT_(tn_active_opts, max_iterations, "max_iterations", "60", 0, 1000000,
                "stop after this many iterations at the latest (the paper's study ended at its 60th)"),
    TN_OPT_INT_(tn_active_opts, verify, "verify", "50", 0, 1000000,
                "front designs simulated at the end to check the surrogate; 0: all"),
    TN_OPT_BOOL_(tn_active_opts, polish, "polish", "true", "polish the two ends of the front with the nlopt optimizer"),
    TN_OPT_DOUBLE_(tn_active_opts, hv_scale, "hv_scale", "0.01", 0, INFINITY, NULL,
                   "the hypervolume reported is hv_scale x the volume in the product of the objectives' units, so its unit is that product / hv_scale (dimensionless factor; 0.01 makes mN x cm/s, the paper's model's, into 100 mN*cm/s = mW)"),
    TN_OPT_DLIST_(tn_active_opts, hv_reference, "hv_reference", NULL, -INFINITY, INFINITY, 1, TN_MAX_OUTPUTS, NULL,
                  "the hypervolume's reference point, one value per objective in the objectives' own units (default: 0 for each)"),
    TN_OPT_INT_(tn_active_opts, sweep_points, "sweep_points", "61", 2, 100000,
                "points per variable in the one-at-a-time sweeps of the surrogate (figure 7)"),
    TN_OPT_BOOL_(tn_active_opts, redraw_stored, "redraw_stored", "false",
                 "redraw (up to 100 times) each perturbation of a batch that falls on a stored design or repeats one of the batch"),
    TN_OPT_ENUM_(tn_active_opts, strategy, "strategy", "perturb", strategy_names,
                 "how a batch is chosen: perturb (the paper's: Gaussian perturbations of designs spread along the surrogate's front), ehvi (batch expected hypervolume improvement; needs a surrogate with variances, such as gp) or parego (expected improvement of random augmented Tchebycheff scalarisations; likewise)"),
    TN_OPT_INT_(tn_active_opts, budget, "budget", "0", 0, 100000000,
                "stop once the study has simulated this many designs, the design of experiments included (the last batch is cut to fit; the end's verification and polished ends come on top); 0: no limit"),
    TN_OPT_INT_(tn_active_opts, exploit, "exploit", "0", 0, 100000,
                "the first designs of each batch (at most this many): the surrogate's predicted front, spread along it as the end's verification is, the rest chosen by the strategy (ehvi and parego take them as observed at their predicted means; perturb's are drawn first, as without); 0: none"),
    TN_OPT_INT_(tn_active_opts, acq_candidates, "acq_candidates", "1024", 1, 1000000,
                "ehvi, parego: points of a randomly shifted Sobol set screened, with the observed front's designs, for the starts of the acquisition's maximisation"),
    TN_OPT_INT_(tn_active_opts, acq_starts, "acq_starts", "4", 1, 10000,
                "ehvi, parego: local searches (NLopt BOBYQA) per batch design, from the best screened points"),
    TN_OPT_INT_(tn_active_opts, acq_evals, "acq_evals", "100", 1, 1000000,
                "ehvi, parego: acquisition evaluations per local search"),
    TN_OPT_INT_(tn_active_opts, acq_mc_samples, "acq_mc_samples", "128", 1, 1000000,
                "parego, and ehvi with 3 or more objectives: normal draws of the Monte-Carlo expectation (fixed per batch)"),
    TN_OPT_INT_(tn_active_opts, refine, "refine", "0", 0, 1000000,
                "at the end, after the verification: simulations per objective of a local derivative-free search (refine_algorithm) of that objective alone on the model, from the best simulated design for it (on top of the budget, as verify); 0: none"),
    TN_OPT_ENUM_(tn_active_opts, refine_algorithm, "refine_algorithm", "bobyqa", refine_names,
                 "refine: NLopt's local derivative-free algorithm (bobyqa needs 2 or more free design variables)"),
    TN_OPT_DOUBLE_(tn_active_opts, refine_step, "refine_step", "0.05", 1e-6, 1, NULL,
                   "refine: the search's initial step, a fraction of each free variable's range (a search restarts from its best with this step when it has converged, while its simulations last)"),
    TN_OPT_INT_(tn_active_opts, refine_starts, "refine_starts", "1", 1, 1000,
                "refine: each search's starts, sharing its simulations equally: the best simulated designs for it, each at least refine_step from every earlier start in some free variable (unit cube)"),
    TN_OPT_INT_(tn_active_opts, refine_gaps, "refine_gaps", "0", 0, 1000000,
                "after refine's ends, with 2 objectives: searches on the model of the widest gaps of the front of every simulated design, one after another, each of refine simulations minimising the Tchebycheff distance past the gap's corner, started as refine's searches are from the best simulated designs for that distance: the gap's two neighbours, the one stored first (on top of the budget); 0: none"),
    TN_OPT_BOOL_(tn_active_opts, features, "features", "false",
                 "the surrogate also sees the model's features of each design, values in [0, 1] where its outputs do not vary smoothly (the paper's model: the phase of l within its segments and the stiff fraction as built), as more inputs; needs a model with a features op (ABI 2.3); the surrogate then gives no gradients"),
    TN_OPT_END
};

const tn_option tn_plot_table[] = {
    TN_OPT_STRING_(tn_plot_opts, colour, "colour", "",
                   "the output figure 5 colours the front by (empty: the model's first reported-only output, or none)"),
    TN_OPT_END
};
