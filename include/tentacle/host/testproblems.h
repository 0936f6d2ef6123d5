/* tentacle: standard multi-objective test problems, for tests and `tentacle bench
 * optimizers`: ZDT1, ZDT2, ZDT3 (Zitzler, Deb and Thiele 2000; two objectives, 30 variables
 * in [0, 1] by default) and DTLZ2 (Deb, Thiele, Laumanns and Zitzler 2002; three objectives,
 * 12 variables in [0, 1] by default), with gradients and the hypervolume of the true front. */
#ifndef TENTACLE_TESTPROBLEMS_H
#define TENTACLE_TESTPROBLEMS_H

#include "tentacle/optimizer.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TN_TESTPROBLEM_MAXDIM 64

typedef enum tn_testproblem_id {
    TN_TP_ZDT1 = 1,
    TN_TP_ZDT2,
    TN_TP_ZDT3,
    TN_TP_DTLZ2
} tn_testproblem_id;

/** A test problem ready to pass to an optimizer: problem.eval is tn_testproblem_eval with
 * user pointing at the struct itself (so do not copy it after tn_testproblem_init), ref is
 * 1.1 in every objective, has_grad is 1. evals counts the points evaluated. */
typedef struct tn_testproblem {
    int id;
    const char *name;       /* "zdt1", "zdt2", "zdt3", "dtlz2" */
    int dim, nobj;
    double lo[TN_TESTPROBLEM_MAXDIM], hi[TN_TESTPROBLEM_MAXDIM];
    double ref[3];
    long evals;
    tn_problem problem;
} tn_testproblem;

/** Sets up the named problem ("zdt1", "zdt2", "zdt3", "dtlz2") with dim variables (0 for the
 * default: 30 for ZDT, 12 for DTLZ2; at least 2 for ZDT and 3 for DTLZ2, at most
 * TN_TESTPROBLEM_MAXDIM). Returns 0 or TN_ERR_INVALID. */
TN_API int tn_testproblem_init(tn_testproblem *tp, const char *name, int dim);

/** The batch evaluation (a tn_batch_fn; user is the tn_testproblem). grad, if not NULL, gets
 * n x nobj x dim partial derivatives. Returns 0. */
TN_API int tn_testproblem_eval(void *user, int n, const double *x, double *f, double *grad);

/** Writes npts points of the true Pareto front into f (npts x nobj) and returns the number
 * written (the non-dominated ones of an even sampling: for ZDT3 fewer than npts; for DTLZ2
 * the largest s*(s+1)/2 <= npts of a triangular grid on the sphere's octant), or
 * TN_ERR_INVALID / TN_ERR_NOMEM. */
TN_API int tn_testproblem_front(const tn_testproblem *tp, int npts, double *f);

/** The hypervolume of the true front for the reference point ref (NULL for tp->ref). When
 * every r_j >= 1 it is analytic for ZDT1 (r1 r2 - 1/3), ZDT2 (r1 r2 - 2/3) and DTLZ2
 * (r1 r2 r3 - pi/6, the box less the unit ball's octant); otherwise, and for ZDT3 always,
 * the exact hypervolume of the sampled front of 10^6 points (2-D) or about 2 x 10^5 points
 * (DTLZ2), a lower bound within about 1e-6 (2-D). NaN on failure. */
TN_API double tn_testproblem_true_hv(const tn_testproblem *tp, const double *ref);

#ifdef __cplusplus
}
#endif
#endif
