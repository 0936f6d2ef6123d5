/* The greedy batch of the acquisition strategies: kriging believer without refit. Each batch
 * design maximises the acquisition over the box (the free variables, in unit coordinates) by
 * NLopt's BOBYQA from the best few of a randomly shifted Sobol set (GSL's qrng) and the observed
 * non-dominated designs; its predicted mean then joins the front (ehvi) or the observed values
 * (parego) as if it had been simulated, and the next design is chosen against that. Everything
 * runs on the calling thread, and every draw comes from the rng passed in. NLopt is reached
 * through tn_nlopt (nlopt_module.h), loaded on the first search. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_qrng.h>

#include <tentacle/host/acq.h>
#include <tentacle/host/runtime.h>
#include <tentacle/pareto.h>
#include <tentacle/status.h>

#include "nlopt_module.h"

typedef struct acq_state {
    const tn_acq_problem *p;
    tn_context *ctx;
    int nfree, freeidx[TN_MAX_DIM];
    double *front;           /* ehvi: the front and the fantasies (nfront x m); parego: every value */
    int nfront, capfront;
    double lo[TN_MAX_OUTPUTS], hi[TN_MAX_OUTPUTS];  /* parego: the observed range */
    double w[TN_MAX_OUTPUTS];                       /* parego: this design's weights */
    double best;                                    /* parego: the least scalarisation */
    const double *e;                                /* the Monte-Carlo draws (ns x m) */
    int ns;
    int rc;                                         /* the first prediction error */
} acq_state;

/* The acquisition of a prediction against the current front. */
static double acq_value(const acq_state *st, const double *mu, const double *var) {
    const tn_acq_problem *p = st->p;
    double sd[TN_MAX_OUTPUTS];
    for (int j = 0; j < p->m; j++) sd[j] = var[j] > 0 ? sqrt(var[j]) : 0.0;
    if (p->strategy == TN_ACQ_PAREGO) return tn_acq_parego_ei(p->m, mu, sd, st->w, st->lo, st->hi, st->best, st->ns, st->e);
    if (p->m == 2) return tn_acq_ehvi2d(st->nfront, st->front, p->ref, mu, sd);
    return tn_acq_ehvi_mc(st->nfront, p->m, st->front, p->ref, mu, sd, st->ns, st->e);
}

static void to_design(const acq_state *st, const double *u, double *x) {
    const tn_acq_problem *p = st->p;
    memcpy(x, p->lo, (size_t)p->dim * sizeof *x);
    for (int i = 0; i < st->nfree; i++) {
        int d = st->freeidx[i];
        double v = p->lo[d] + u[i] * (p->hi[d] - p->lo[d]);
        x[d] = v < p->lo[d] ? p->lo[d] : (v > p->hi[d] ? p->hi[d] : v);
    }
}

static double nl_objective(unsigned n, const double *u, double *grad, void *data) {
    acq_state *st = data;
    (void)n;
    (void)grad;  /* BOBYQA is derivative-free */
    double x[TN_MAX_DIM], mu[TN_MAX_OUTPUTS], var[TN_MAX_OUTPUTS];
    to_design(st, u, x);
    int rc = st->p->predict(st->p->user, st->ctx, 1, x, mu, var);
    if (rc) {
        if (!st->rc) st->rc = rc;
        return -HUGE_VAL;
    }
    double v = acq_value(st, mu, var);
    return isfinite(v) ? v : -HUGE_VAL;
}

/* Appends a value to the front (ehvi: only one that dominates the reference). */
static int front_add(acq_state *st, const double *f) {
    const int m = st->p->m;
    if (st->p->strategy != TN_ACQ_PAREGO)
        for (int j = 0; j < m; j++)
            if (!(f[j] < st->p->ref[j])) return 0;
    if (st->nfront == st->capfront) {
        int cap = st->capfront ? 2 * st->capfront : 64;
        double *nf = realloc(st->front, (size_t)cap * m * sizeof *nf);
        if (!nf) return TN_ERR_NOMEM;
        st->front = nf;
        st->capfront = cap;
    }
    memcpy(st->front + (size_t)st->nfront * m, f, (size_t)m * sizeof *f);
    st->nfront++;
    return 0;
}

/* parego: new weights on the simplex and the least scalarisation of the values so far. */
static void parego_weights(acq_state *st, tn_rng *rng) {
    const int m = st->p->m;
    double s = 0;
    for (int j = 0; j < m; j++) {
        st->w[j] = -log(1.0 - tn_rng_uniform(rng));
        s += st->w[j];
    }
    for (int j = 0; j < m; j++) st->w[j] /= s;
    st->best = INFINITY;
    for (int i = 0; i < st->nfront; i++) {
        double v = tn_acq_tcheby(m, st->front + (size_t)i * m, st->w, st->lo, st->hi);
        if (v < st->best) st->best = v;
    }
}

/* The local search from candidate u0 (unit coordinates); writes the best point into u0 and
 * returns its acquisition. */
static double local_search(acq_state *st, double *u0, double start_value) {
    const tn_acq_problem *p = st->p;
    char err[TN_NLOPT_ERR_SIZE];
    const tn_nlopt_fns *nl = tn_nlopt(err, sizeof err);
    if (!nl) {
        st->rc = tn_error(st->ctx, TN_ERR, "acquisition: %s", err);
        return start_value;
    }
    nlopt_opt opt = nl->create(st->nfree >= 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_COBYLA, (unsigned)st->nfree);
    if (!opt) return start_value;
    double lb[TN_MAX_DIM], ub[TN_MAX_DIM], u[TN_MAX_DIM];
    for (int i = 0; i < st->nfree; i++) {
        lb[i] = 0.0;
        ub[i] = 1.0;
        u[i] = u0[i];
    }
    nl->set_lower_bounds(opt, lb);
    nl->set_upper_bounds(opt, ub);
    nl->set_max_objective(opt, nl_objective, st);
    nl->set_maxeval(opt, p->max_evals);
    nl->set_xtol_abs1(opt, 1e-6);
    nl->set_initial_step1(opt, 0.05);
    double val = -HUGE_VAL;
    nlopt_result r = nl->optimize(opt, u, &val);
    nl->destroy(opt);
    if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED && r != NLOPT_FORCED_STOP) return start_value;
    if (!(val > start_value)) return start_value;
    memcpy(u0, u, (size_t)st->nfree * sizeof *u);
    return val;
}

/* The squared unit-box distance from u to the nearest observed or already chosen design. */
static double nearest2(const acq_state *st, const double *u, int nchosen, const double *out) {
    const tn_acq_problem *p = st->p;
    double best = INFINITY;
    for (int r = 0; r < p->nobs + nchosen; r++) {
        const double *x = r < p->nobs ? p->xobs + (size_t)r * p->dim : out + (size_t)(r - p->nobs) * p->dim;
        double d2 = 0;
        for (int i = 0; i < st->nfree; i++) {
            int d = st->freeidx[i];
            double t = u[i] - (x[d] - p->lo[d]) / (p->hi[d] - p->lo[d]);
            d2 += t * t;
        }
        if (d2 < best) best = d2;
    }
    return best;
}

/* Two designs closer than this in the unit box count as one. */
#define ACQ_SAME2 1e-12

int tn_acq_batch(const tn_acq_problem *p, tn_context *ctx, tn_rng *rng, int batch, double *out) {
    const int dim = p->dim, m = p->m;
    if (m < 1 || m > TN_MAX_OUTPUTS || dim < 1 || dim > TN_MAX_DIM || batch < 1)
        return tn_error(ctx, TN_ERR_INVALID, "acquisition: %d objectives and %d variables (at most %d and %d)", m, dim,
                        TN_MAX_OUTPUTS, TN_MAX_DIM);
    if (m < 2 && p->strategy == TN_ACQ_EHVI)
        return tn_error(ctx, TN_ERR_INVALID, "acquisition: ehvi needs 2 or more objectives, the study has %d", m);
    acq_state st;
    memset(&st, 0, sizeof st);
    st.p = p;
    st.ctx = ctx;
    for (int d = 0; d < dim; d++)
        if (p->hi[d] > p->lo[d]) st.freeidx[st.nfree++] = d;
    if (st.nfree == 0) {
        for (int b = 0; b < batch; b++) memcpy(out + (size_t)b * dim, p->lo, (size_t)dim * sizeof *out);
        return 0;
    }
    int nc = p->candidates, rc = 0;
    /* the observed non-dominated designs (ehvi's front) */
    int *nd = malloc((size_t)(p->nobs > 0 ? p->nobs : 1) * sizeof *nd);
    int nnd = nd ? tn_pareto_nondominated(p->nobs, m, p->fobs, 1, nd) : TN_ERR_NOMEM;
    if (nnd < 0) {
        free(nd);
        return tn_error(ctx, TN_ERR_NOMEM, "acquisition: out of memory");
    }
    for (int j = 0; j < m; j++) {
        st.lo[j] = INFINITY;
        st.hi[j] = -INFINITY;
    }
    for (int i = 0; i < p->nobs; i++)
        for (int j = 0; j < m; j++) {
            double v = p->fobs[(size_t)i * m + j];
            if (v < st.lo[j]) st.lo[j] = v;
            if (v > st.hi[j]) st.hi[j] = v;
        }
    if (p->strategy == TN_ACQ_PAREGO)
        for (int i = 0; !rc && i < p->nobs; i++) rc = front_add(&st, p->fobs + (size_t)i * m);
    else
        for (int i = 0; !rc && i < nnd; i++) rc = front_add(&st, p->fobs + (size_t)nd[i] * m);
    /* the candidates: a shifted Sobol set and the front's designs, in unit coordinates */
    int ntot = nc + nnd;
    double *u = malloc((size_t)ntot * st.nfree * sizeof *u);
    double *x = malloc((size_t)ntot * dim * sizeof *x);
    double *mu = malloc((size_t)ntot * m * sizeof *mu), *var = malloc((size_t)ntot * m * sizeof *var);
    double *val = malloc((size_t)ntot * sizeof *val);
    char *used = calloc((size_t)ntot, 1);
    st.ns = p->mc_samples > 0 ? p->mc_samples : 1;
    double *e = malloc((size_t)st.ns * m * sizeof *e);
    gsl_qrng *q = st.nfree <= 40 ? gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)st.nfree)
                                 : gsl_qrng_alloc(gsl_qrng_halton, (unsigned)st.nfree);
    if (!rc && (!u || !x || !mu || !var || !val || !used || !e || !q)) rc = tn_error(ctx, TN_ERR_NOMEM, "acquisition: out of memory");
    if (!rc) {
        double shift[TN_MAX_DIM], qv[TN_MAX_DIM];
        for (int i = 0; i < st.nfree; i++) shift[i] = tn_rng_uniform(rng);
        for (int c = 0; c < nc; c++) {
            gsl_qrng_get(q, qv);
            for (int i = 0; i < st.nfree; i++) {
                double v = qv[i] + shift[i];
                u[(size_t)c * st.nfree + i] = v - floor(v);
            }
        }
        for (int c = 0; c < nnd; c++)
            for (int i = 0; i < st.nfree; i++) {
                int d = st.freeidx[i];
                u[(size_t)(nc + c) * st.nfree + i] = (p->xobs[(size_t)nd[c] * dim + d] - p->lo[d]) / (p->hi[d] - p->lo[d]);
            }
        for (int c = 0; c < ntot; c++) to_design(&st, u + (size_t)c * st.nfree, x + (size_t)c * dim);
        rc = p->predict(p->user, ctx, ntot, x, mu, var);
        tn_acq_draws(rng, st.ns, m, e);
        st.e = e;
    }
    for (int b = 0; !rc && b < batch; b++) {
        if (p->strategy == TN_ACQ_PAREGO) parego_weights(&st, rng);
        for (int c = 0; c < ntot; c++) val[c] = used[c] ? -HUGE_VAL : acq_value(&st, mu + (size_t)c * m, var + (size_t)c * m);
        /* the best starts, by value then index */
        double bestv = -HUGE_VAL, bu[TN_MAX_DIM];
        int bestc = -1;
        for (int s = 0; s < p->starts; s++) {
            int pick = -1;
            for (int c = 0; c < ntot; c++)
                if (val[c] > 0 && (pick < 0 || val[c] > val[pick])) pick = c;
            if (pick < 0) break;
            double us[TN_MAX_DIM];
            memcpy(us, u + (size_t)pick * st.nfree, (size_t)st.nfree * sizeof *us);
            double v = local_search(&st, us, val[pick]);
            if (st.rc) {
                rc = st.rc;
                break;
            }
            if (v > bestv) {
                bestv = v;
                bestc = pick;
                memcpy(bu, us, (size_t)st.nfree * sizeof *bu);
            }
            val[pick] = -HUGE_VAL;
        }
        if (rc) break;
        if (bestc >= 0 && nearest2(&st, bu, b, out) < ACQ_SAME2) bestc = -1;
        if (bestc < 0) {
            /* nothing improves anywhere, or only a design already simulated or chosen: the
             * unused Sobol candidate farthest from every such design */
            double dmax = -1;
            for (int c = 0; c < nc; c++) {
                if (used[c]) continue;
                double d2 = nearest2(&st, u + (size_t)c * st.nfree, b, out);
                if (d2 > dmax) {
                    dmax = d2;
                    bestc = c;
                }
            }
            if (bestc < 0) bestc = 0;
            memcpy(bu, u + (size_t)bestc * st.nfree, (size_t)st.nfree * sizeof *bu);
        }
        used[bestc] = 1;
        double *xb = out + (size_t)b * dim, fm[TN_MAX_OUTPUTS], fv[TN_MAX_OUTPUTS];
        to_design(&st, bu, xb);
        rc = p->predict(p->user, ctx, 1, xb, fm, fv);
        if (!rc) rc = front_add(&st, fm);
    }
    if (q) gsl_qrng_free(q);
    free(e);
    free(used);
    free(val);
    free(var);
    free(mu);
    free(x);
    free(u);
    free(nd);
    free(st.front);
    return rc;
}
