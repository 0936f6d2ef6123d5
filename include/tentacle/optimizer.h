/* tentacle: the optimizer kind. An optimizer minimises a vector objective over a box; the
 * objective is evaluated a batch at a time (a surrogate predicts a population in one call). */
#ifndef TENTACLE_OPTIMIZER_H
#define TENTACLE_OPTIMIZER_H

#include "tentacle/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Evaluates n points x (n x dim, row-major) into f (n x nobj); grad (n x nobj x dim) is NULL
 * unless the optimizer asks for it and the problem has gradients. */
typedef int (*tn_batch_fn)(void *user, int n, const double *x, double *f, double *grad);

typedef struct tn_problem {
    int dim, nobj;
    const double *lo, *hi;  /* dim bounds each */
    tn_batch_fn eval;
    void *user;
    int has_grad;           /* nonzero if eval can fill grad */
    const double *ref;      /* nobj reference point for the hypervolume history, or NULL */
    /* ---- ABI 2.2: constraints (zero in a problem without them) ---- */
    int ncon;               /* inequality constraints g_c(x) <= 0; 0: none */
    /** Evaluates the ncon constraint values of n points x into g (n x ncon, row-major): a point
     * is feasible when every g <= 0, and sum max(0, g) is its total violation. grad (n x ncon x
     * dim) is NULL unless the optimizer asks for it and has_grad is nonzero. NULL when ncon is 0.
     * Same return convention as eval. */
    tn_batch_fn eval_con;
} tn_problem;

/** The result: the final non-dominated set and a per-generation history. Free it with
 * tn_opt_result_free. */
typedef struct tn_opt_result {
    int n, dim, nobj;
    double *x;              /* n x dim */
    double *f;              /* n x nobj */
    int ngen;
    double *hv;             /* ngen entries (NaN if no reference point) */
    long *evals;            /* ngen entries, cumulative */
} tn_opt_result;

typedef struct tn_optimizer_ops {
    size_t struct_size; /* sizeof(tn_optimizer_ops) as the plugin was built */
    /* ---- REQUIRED (2.0): the loader refuses a NULL one, naming it ---- */
    /** Minimises the problem p (owned by the caller) by calling p->eval on batches; draws
     * random numbers from rng only. Fills res (arrays allocated with malloc, owned by the
     * caller, freed by tn_opt_result_free). 0, a negative status p->eval returned, or a
     * negative status with tn_error. Called from one thread (p->eval may use several). */
    int (*minimize)(void *self, tn_context *ctx, const tn_problem *p, tn_rng *rng,
                    tn_opt_result *res);
    /* ---- OPTIONAL: none in 2.0; ops appended after it are read only through TN_HAS_OP ---- */
    /** ABI 2.1, optional (NULL, or beyond the struct_size of a plugin built before it): checks the
     * options against the problem's shape before the study simulates anything, so that a
     * setting the study's objectives or variables cannot meet is refused at once
     * (TN_ERR_INVALID, naming the option). shape has dim, nobj and the bounds; eval is NULL
     * and has_grad is -1 (not known before the surrogate is fitted). */
    int (*check)(void *self, tn_context *ctx, const tn_problem *shape);
    /** ABI 2.2, optional: the plugin's word that it honours shape->ncon > 0 constraints through
     * eval_con with its configured options: 0, or TN_ERR_INVALID with a message naming what
     * cannot (an algorithm that takes no constraints). Called before the study simulates
     * anything, with shape as for check and eval_con NULL. A plugin without it (built before
     * 2.2, or one that ignores eval_con) is refused for a constrained study: the core never lets
     * constraints be silently ignored. */
    int (*constraints)(void *self, tn_context *ctx, const tn_problem *shape);
} tn_optimizer_ops;

/* The smallest optimizer ops table the core accepts: the 2.0 layout, frozen. */
#define TN_OPTIMIZER_OPS_MIN_SIZE TN_SIZE_THROUGH(tn_optimizer_ops, minimize)

/** Frees the arrays of a result and zeroes it. */
TN_API void tn_opt_result_free(tn_opt_result *res);

/** Fills res->x, res->f and res->n (res's arrays allocated with malloc) with the distinct
 * non-dominated points of the n points x (n x dim) with objectives f (n x nobj), in
 * lexicographic order of their objectives (tn_pareto_nondominated, then tn_pareto_spread's
 * order): an optimizer's final front. Returns 0 or TN_ERR_NOMEM. */
TN_API int tn_opt_result_front(tn_opt_result *res, int n, int dim, int nobj, const double *x,
                               const double *f);

#ifdef __cplusplus
}
#endif
#endif
