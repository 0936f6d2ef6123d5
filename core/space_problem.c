/* The optimizer's problem over the free design variables (tn_space_expand / tn_space_reduce
 * around the full problem's evaluation). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "space_problem.h"

/* fn (the full problem's eval or eval_con, m values per point) at the expanded points. */
static int free_call(const tn_free_problem *fp, tn_batch_fn fn, int m, int n, const double *z, double *f,
                     double *grad) {
    const tn_space *s = fp->space;
    const int dim = s->dim, nf = fp->p.dim;
    double *x = calloc((size_t)n * dim + 1, sizeof *x);
    double *g = grad ? malloc((size_t)n * m * dim * sizeof *g) : NULL;
    if (!x || (grad && !g)) {
        free(x);
        free(g);
        return TN_ERR_NOMEM;
    }
    for (int i = 0; i < n; i++) tn_space_expand(s, z + (size_t)i * nf, x + (size_t)i * dim);
    int rc = fn(fp->full->user, n, x, f, g);
    for (int k = 0; !rc && g && k < n * m; k++) tn_space_reduce(s, g + (size_t)k * dim, grad + (size_t)k * nf);
    free(x);
    free(g);
    return rc;
}

static int free_eval(void *user, int n, const double *z, double *f, double *grad) {
    const tn_free_problem *fp = user;
    return free_call(fp, fp->full->eval, fp->p.nobj, n, z, f, grad);
}

static int free_con(void *user, int n, const double *z, double *g, double *grad) {
    const tn_free_problem *fp = user;
    return free_call(fp, fp->full->eval_con, fp->p.ncon, n, z, g, grad);
}

const tn_problem *tn_free_problem_init(tn_free_problem *fp, const tn_space *s, const tn_problem *full) {
    memset(fp, 0, sizeof *fp);
    fp->full = full;
    fp->space = s;
    if (tn_space_nfree(s) == s->dim) return full;
    fp->p = *full;
    fp->p.dim = tn_space_nfree(s);
    tn_space_reduce(s, full->lo, fp->lo);
    tn_space_reduce(s, full->hi, fp->hi);
    fp->p.lo = fp->lo;
    fp->p.hi = fp->hi;
    fp->p.eval = free_eval;
    if (full->eval_con) fp->p.eval_con = free_con;
    fp->p.user = fp;
    return &fp->p;
}

/* What a plugin's minimize returned against the problem q it was given: at least one point, of
 * q's dimension and objectives, every coordinate finite and inside q's box. */
static int check_result(const tn_problem *q, const tn_space *s, tn_context *ctx, const tn_opt_result *r) {
    if (r->n < 1 || !r->x || !r->f)
        return tn_error(ctx, TN_ERR_SOLVER, "the optimizer returned no point (n = %d)", r->n);
    if (r->dim != q->dim || r->nobj != q->nobj)
        return tn_error(ctx, TN_ERR_SOLVER, "the optimizer returned points of %d variables and %d objectives, expected %d and %d",
                        r->dim, r->nobj, q->dim, q->nobj);
    for (int i = 0; i < r->n; i++)
        for (int j = 0; j < q->dim; j++) {
            double v = r->x[(size_t)i * (size_t)q->dim + (size_t)j];
            if (!(v >= q->lo[j] && v <= q->hi[j])) {
                int k = -1; /* the j-th free variable */
                for (int f = -1; f < j && k + 1 < s->dim;) f += !tn_space_fixed(s, ++k);
                return tn_error(ctx, TN_ERR_SOLVER, "the optimizer returned point %d with %s = %g, outside its bounds [%g, %g]",
                                i, k >= 0 && k < s->dim ? s->name[k] : "?", v, q->lo[j], q->hi[j]);
            }
        }
    return 0;
}

int tn_free_problem_result(const tn_free_problem *fp, tn_context *ctx, tn_opt_result *r) {
    const tn_space *s = fp->space;
    if (!fp->full) return 0;
    int rc = check_result(tn_space_nfree(s) == s->dim ? fp->full : &fp->p, s, ctx, r);
    if (rc || tn_space_nfree(s) == s->dim) return rc;
    double *x = malloc(((size_t)r->n + 1) * s->dim * sizeof *x);
    if (!x) return tn_error(ctx, TN_ERR_NOMEM, "out of memory");
    for (int i = 0; i < r->n; i++) tn_space_expand(s, r->x + (size_t)i * r->dim, x + (size_t)i * s->dim);
    free(r->x);
    r->x = x;
    r->dim = s->dim;
    return 0;
}
