/* An optimizer's problem over the free design variables only: the fixed ones (one value in
 * [design]) are put back before each evaluation and into the result. Internal to libtentacle. */
#ifndef TENTACLE_SPACE_PROBLEM_H
#define TENTACLE_SPACE_PROBLEM_H

#include <tentacle/optimizer.h>
#include <tentacle/host/runtime.h>

typedef struct tn_free_problem {
    tn_problem p;            /* what the optimizer gets */
    const tn_problem *full;  /* the problem over every variable */
    const tn_space *space;
    double lo[TN_MAX_DIM], hi[TN_MAX_DIM];
} tn_free_problem;

/** The problem to hand an optimizer for full (over the space's every variable): full itself
 * when no variable is fixed, otherwise fp->p, over the free ones. fp must outlive its use. */
const tn_problem *tn_free_problem_init(tn_free_problem *fp, const tn_space *s, const tn_problem *full);

/** Checks an optimizer's result of the problem tn_free_problem_init handed it (at least one
 * point, its dimension and objectives, every coordinate finite and inside the box: else
 * TN_ERR_SOLVER naming the point and value), then turns it into one over every variable (r->x
 * grows to r->n x dim; nothing more when no variable is fixed). 0, TN_ERR_SOLVER or
 * TN_ERR_NOMEM. */
int tn_free_problem_result(const tn_free_problem *fp, tn_context *ctx, tn_opt_result *r);

#endif
