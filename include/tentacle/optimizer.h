/* tentacle: the optimizer kind. An optimizer minimises a vector objective over a box; the
 * objective is evaluated a batch at a time (a surrogate predicts a population in one call). */
#ifndef TENTACLE_OPTIMIZER_H
#define TENTACLE_OPTIMIZER_H

#include "tentacle/instance.h"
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
    size_t struct_size; /* sizeof(tn_optimizer_ops) */
    /** Minimises the problem; draws random numbers from rng only. Fills res (allocated with
     * malloc, freed by tn_opt_result_free). */
    int (*minimize)(void *self, tn_context *ctx, const tn_problem *p, gsl_rng *rng,
                    tn_opt_result *res);
    /** Optional (NULL, or beyond the struct_size of a plugin built before it): checks the
     * options against the problem's shape before the study simulates anything, so that a
     * setting the study's objectives or variables cannot meet is refused at once
     * (TN_ERR_INVALID, naming the option). shape has dim, nobj and the bounds; eval is NULL
     * and has_grad is -1 (not known before the surrogate is fitted). */
    int (*check)(void *self, tn_context *ctx, const tn_problem *shape);
} tn_optimizer_ops;

/** Calls the optimizer instance's check (see tn_optimizer_ops) when it has one; else 0. */
TN_API int tn_optimizer_check(const tn_instance *inst, tn_context *ctx, const tn_problem *shape);

/** Frees the arrays of a result and zeroes it. */
TN_API void tn_opt_result_free(tn_opt_result *res);

#ifdef __cplusplus
}
#endif
#endif
