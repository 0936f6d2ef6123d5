/* The local searches of the end phase on the model, shared by the refinement of the front's
 * ends and of its gaps (study_refine.c). Internal. */
#ifndef TENTACLE_REFINE_SEARCH_H
#define TENTACLE_REFINE_SEARCH_H

#include "nlopt_module.h"
#include "study_impl.h"

/* One search: of an objective, or of a gap of the front. */
typedef struct refine_run {
    study *S;
    int j;               /* the objective; -1: the gap below */
    double corner[2];    /* a gap's corner and widths, minimisation values (front_gaps.h) */
    double width[2];
    double *gf;          /* a gap search's successful results, minimisation values (ngf x 2) */
    int ngf, capgf;
    int tag;             /* its iteration in the store */
    int budget;          /* simulations at most */
    const tn_nlopt_fns *nl; /* NLopt (nlopt_module.h) */
    nlopt_opt opt;
    double *tagged;      /* designs stored under tag (ntagged x dim) */
    int ntagged, captagged;
    int counted;         /* evaluations counted against the budget */
    int evals, failed;
    int rc;              /* the first error (store, interrupt) */
    double best;         /* the best minimised value, and its design and result */
    double *bx;
    tn_sim_result *br;
    char reason[600];    /* why the search stopped early, or "" */
} refine_run;

/* The minimised value of a simulated result: sign x the objective R->j, or for a gap (j < 0)
 * the Tchebycheff distance past its corner, max_k (f_k - corner_k) / width_k (negative where the
 * design dominates the corner); NaN for a failed one. */
double tn_refine_value(const refine_run *R, const tn_sim_result *r);

/* The name of [active] refine_algorithm a ("bobyqa", "cobyla", "neldermead", "sbplx"). */
const char *tn_refine_algorithm_name(int a);

/* Whether refine_algorithm a is BOBYQA (which needs 2 or more free variables). */
int tn_refine_algorithm_is_bobyqa(int a);

/* The successful samples of the iterations before R->tag with finite objectives: their designs
 * and results (*n of them, malloc'd); the designs stored under R->tag go to R's own list (those
 * a killed run simulated, counted against the budget). 0 or the store's error. */
int tn_refine_samples_before(refine_run *R, double **x, tn_sim_result **res, int *n);

/* The search from up to [active] refine_starts starts among the n samples (sx, sr): the best by
 * R's value, then the best at least refine_step from every earlier start in some free variable
 * of the unit cube, the budget shared equally in that order, each restarted from its best while
 * its share lasts and a round improves. R->best, bx and br end as the best of all; *nstarts gets
 * the starts searched. 0, or the store's error, TN_ERR_INTERRUPTED. */
int tn_refine_multi_search(refine_run *R, int n, const double *sx, const tn_sim_result *sr, int *nstarts);

/* Appends to report (NULL: nothing) a search's object: what, its iteration, algorithm, start
 * and best values, evaluations, simulations, failures and starts. */
void tn_refine_report_add(json_t *report, const char *what, int tag, const char *alg, double start, double best,
                          const refine_run *R, int nstarts);

#endif
