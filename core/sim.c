/* One simulation: a model, a waveform and an integrator instantiated from the runtime, run on
 * design points (sim.h). */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tentacle/integrator.h"
#include "tentacle/host/sim.h"

/* The waveform as the model sees it: the last evaluation remembered. CVODE evaluates the
 * right-hand side several times at one t (each Newton iteration, the Jacobian), and the
 * waveform's harmonics cost a tenth of a simulation. The values are the waveform's own. */
typedef struct wave_memo {
    const tn_waveform_ops *ops;
    const void *self;
    uint64_t tbits; /* t's bit pattern: -0.0 and 0.0 kept apart */
    int valid;
    double out[3];
} wave_memo;

static void memo_eval(const void *self, double t, double out[3]) {
    wave_memo *m = (wave_memo *)(uintptr_t)self; /* the sim's own, per thread */
    uint64_t bits;
    memcpy(&bits, &t, sizeof bits);
    if (!m->valid || bits != m->tbits) {
        m->ops->eval(m->self, t, m->out);
        m->tbits = bits;
        m->valid = 1;
    }
    out[0] = m->out[0];
    out[1] = m->out[1];
    out[2] = m->out[2];
}

struct tn_sim {
    const tn_runtime *rt;
    tn_context *ctx;
    tn_instance *model, *wave, *integ;
    const tn_model_ops *mops;
    const tn_waveform_ops *wops;
    const tn_integrator_ops *iops;
    tn_waveform_ops memo_ops;
    wave_memo memo;
    int nmodel, dim;
    double timeout, deadline;
    unsigned long nrhs;
    int stop;        /* TN_ERR_TIMEOUT, TN_ERR_INTERRUPTED or TN_ERR_NONFINITE once it happened */
    double bad_t;    /* where the right-hand side went non-finite */
    int bad_i;
    int neq;
    double *y;
    int ycap;
    /* the quadratures (the last nquad components) at the start and at the last observation */
    int nquad;
    double q0[TN_SIM_MAX_QUAD], q1[TN_SIM_MAX_QUAD];
    /* observation schedule of the current solve */
    const double *tobs;
    int nobs;
    /* time series: merged times, the model's observation index (or -1) and a row flag */
    double *tm;
    int *tm_obs;
    char *tm_row;
    int tm_cap;
    FILE *csv;
    tn_sim_trace_fn trace;
    void *trace_user;
    int nseen, nexpect;       /* output times observed so far in this solve, and how many */
    double t0, t1, mean_from; /* of the last setup */
    double row[64];
    int ncols;
    int series_err;
};

/* 1 if no element is NaN or infinite: their exponents' bits, a chain of one-cycle ORs
 * rather than of additions (and no finite value can overflow it). */
static int all_finite(int n, const double *v) {
    uint64_t bad = 0;
    for (int i = 0; i < n; i++) {
        uint64_t u;
        memcpy(&u, v + i, sizeof u);
        bad |= (u & 0x7ff0000000000000u) == 0x7ff0000000000000u;
    }
    return !bad;
}

static int sim_rhs(void *user, double t, const double *y, double *ydot) {
    tn_sim *s = user;
    if ((++s->nrhs & 63u) == 0) {
        if (s->timeout > 0 && tn_now() > s->deadline) {
            s->stop = TN_ERR_TIMEOUT;
            return TN_ERR_TIMEOUT;
        }
        if (tn_interrupted()) {
            s->stop = TN_ERR_INTERRUPTED;
            return TN_ERR_INTERRUPTED;
        }
    }
    int r = s->mops->rhs(s->model->state, t, y, ydot);
    if (r == 0 && !all_finite(s->neq, ydot)) {
        /* a model gone wrong fails at once with its reason instead of shrinking steps to the
         * budget */
        int bad = 0;
        while (bad < s->neq && isfinite(ydot[bad])) bad++;
        s->stop = TN_ERR_NONFINITE;
        s->bad_t = t;
        s->bad_i = bad;
        return TN_ERR_NONFINITE;
    }
    return r;
}

static int sim_jac(void *user, double t, const double *y, const double *f, double *J, int ld) {
    tn_sim *s = user;
    return s->mops->jac(s->model->state, t, y, f, J, ld);
}

static void note_quadratures(tn_sim *s, int k, const double *y) {
    for (int i = 0; i < s->nquad; i++) {
        double q = y[s->neq - s->nquad + i];
        if (k == 0 && s->nobs > 1) s->q0[i] = q; /* the window opens at the first observation */
        s->q1[i] = q;
    }
}

/* An integrator's observer call k: the next output time, in order (a plugin's k indexes the
 * model's and the schedule's arrays); TN_ERR_SOLVER otherwise. */
static int next_output(tn_sim *s, int k) {
    if (k == s->nseen && k < s->nexpect) {
        s->nseen++;
        return 0;
    }
    s->stop = TN_ERR_SOLVER;
    s->bad_i = k;
    return TN_ERR_SOLVER;
}

static int sim_observe(void *user, int k, double t, const double *y) {
    tn_sim *s = user;
    if (next_output(s, k)) return TN_ERR_SOLVER;
    note_quadratures(s, k, y);
    return s->mops->observe(s->model->state, k, t, y);
}

/* The time series could not be written: TN_ERR_IO with the system's reason (a full disk). */
static int series_write_error(tn_sim *s) {
    int err = errno ? errno : EIO;
    return tn_error(s->ctx, TN_ERR_IO, "cannot write the time series: %s", strerror(err));
}

static int write_row(tn_sim *s, double t, const double *y) {
    int r = s->ncols > 0 ? s->mops->series(s->model->state, t, y, s->row) : 0;
    if (r) return r;
    if (s->trace) return s->trace(s->trace_user, t, y, s->row) ? TN_ERR_INTERRUPTED : 0;
    int bad = fprintf(s->csv, "%.9g", t) < 0;
    for (int i = 0; i < s->ncols && !bad; i++) bad = fprintf(s->csv, ",%.9g", s->row[i]) < 0;
    if (bad || fputc('\n', s->csv) == EOF) return series_write_error(s);
    return 0;
}

/* The model's ops when they have the shape op (ABI 2.1), else NULL. */
static const tn_model_ops *shape_ops(const tn_sim *s) {
    return TN_HAS_OP(s->mops, shape) ? s->mops : NULL;
}

static int series_observe(void *user, int k, double t, const double *y) {
    tn_sim *s = user;
    int r = 0;
    if (next_output(s, k)) return TN_ERR_SOLVER;
    if (s->tm_obs[k] >= 0) r = s->mops->observe(s->model->state, s->tm_obs[k], t, y);
    if (!r && s->tm_row[k]) r = write_row(s, t, y);
    return r;
}

int tn_sim_new_with(const tn_runtime *rt, tn_context *ctx, const char *integrator,
                    const char *const *kv, tn_sim **out) {
    *out = NULL;
    /* Simulations call no BLAS. The core sets no OpenBLAS threads on anyone's behalf: the
     * plugins that call BLAS (mlp, gp) set one thread around their own calls and restore the
     * caller's setting, so OpenBLAS's pool never runs and never spins beside a simulation. */
    tn_sim *s = calloc(1, sizeof *s);
    if (!s) return tn_error(ctx, TN_ERR_NOMEM, "no memory for a simulator");
    s->rt = rt;
    s->ctx = ctx;
    int r = tn_runtime_instance(rt, ctx, TN_KIND_MODEL, &s->model);
    if (!r) r = tn_runtime_instance(rt, ctx, TN_KIND_WAVEFORM, &s->wave);
    if (!r) {
        if (integrator || kv)
            r = tn_runtime_instance_named(rt, ctx, TN_KIND_INTEGRATOR,
                                          integrator ? integrator
                                                     : tn_runtime_plugin(rt, TN_KIND_INTEGRATOR)->name,
                                          kv, &s->integ);
        else
            r = tn_runtime_instance(rt, ctx, TN_KIND_INTEGRATOR, &s->integ);
    }
    if (r) {
        tn_sim_free(s);
        return r;
    }
    s->mops = s->model->ops;
    s->wops = s->wave->ops;
    s->memo_ops = (tn_waveform_ops){ .struct_size = sizeof s->memo_ops, .setup = NULL,
                                     .eval = memo_eval };
    s->iops = s->integ->ops;
    const tn_space *sp = tn_runtime_space(rt);
    s->nmodel = sp->nmodel;
    s->dim = sp->dim;
    const tn_study_opts *st = tn_runtime_study(rt);
    s->timeout = st ? st->sim_timeout : 0;
    if (s->mops->n_outputs < 1 || s->mops->n_outputs > TN_MAX_OUTPUTS) {
        r = tn_error(ctx, TN_ERR_PLUGIN, "model %s declares %d outputs, expected 1 to %d",
                     s->model->desc->name, s->mops->n_outputs, TN_MAX_OUTPUTS);
        tn_sim_free(s);
        return r;
    }
    *out = s;
    return 0;
}

int tn_sim_new(const tn_runtime *rt, tn_context *ctx, tn_sim **out) {
    return tn_sim_new_with(rt, ctx, NULL, NULL, out);
}

void tn_sim_free(tn_sim *s) {
    if (!s) return;
    tn_instance_free(s->integ);
    tn_instance_free(s->model);
    tn_instance_free(s->wave);
    free(s->y);
    free(s->tm);
    free(s->tm_obs);
    free(s->tm_row);
    free(s);
}

int tn_sim_quadratures(const tn_sim *s, double *span) {
    for (int i = 0; i < s->nquad; i++) span[i] = s->q1[i] - s->q0[i];
    return s->nquad;
}

const tn_output_desc *tn_sim_outputs(const tn_sim *s, int *n) {
    if (n) *n = s->mops->n_outputs;
    return s->mops->outputs;
}

static int fail(tn_sim *s, tn_sim_result *res, int status) {
    res->status = status;
    if (!*tn_errmsg(s->ctx)) /* a plugin that failed without tn_error */
        tn_error(s->ctx, status, "model %s: the simulation failed with status %d (%s) and no message",
                 s->model->desc->name, status, tn_status_message(status));
    snprintf(res->message, sizeof res->message, "%s", tn_errmsg(s->ctx));
    for (int i = 0; i < res->n_outputs; i++) res->outputs[i] = NAN;
    return status;
}

/* Builds the merged schedule of the model's observations and npoints uniform rows. */
static int build_schedule(tn_sim *s, const tn_ode_shape *sh, int npoints) {
    int cap = sh->nobs + npoints;
    if (cap > s->tm_cap) {
        double *tm = realloc(s->tm, (size_t)cap * sizeof *tm);
        if (tm) s->tm = tm;
        int *to = realloc(s->tm_obs, (size_t)cap * sizeof *to);
        if (to) s->tm_obs = to;
        char *tr = realloc(s->tm_row, (size_t)cap);
        if (tr) s->tm_row = tr;
        if (!tm || !to || !tr) return tn_error(s->ctx, TN_ERR_NOMEM, "no memory for %d output times", cap);
        s->tm_cap = cap;
    }
    double span = sh->t1 - sh->t0, eps = 1e-12 * fabs(span);
    int i = 0, k = 1, m = 0; /* row 0 (t0) is written before the solve */
    while (i < sh->nobs || k < npoints) {
        double tr = k < npoints ? sh->t0 + span * k / (npoints - 1) : INFINITY;
        double to = i < sh->nobs ? sh->tobs[i] : INFINITY;
        if (fabs(tr - to) <= eps) {
            s->tm[m] = to; s->tm_obs[m] = i++; s->tm_row[m] = 1; k++;
        } else if (to < tr) {
            s->tm[m] = to; s->tm_obs[m] = i++; s->tm_row[m] = 0;
        } else {
            s->tm[m] = tr; s->tm_obs[m] = -1; s->tm_row[m] = 1; k++;
        }
        m++;
    }
    return m;
}

static int run(tn_sim *s, const double *design, int npoints, FILE *csv, tn_sim_result *res) {
    memset(res, 0, sizeof *res);
    res->n_outputs = s->mops->n_outputs;
    double t_start = tn_now();
    s->deadline = t_start + s->timeout;
    s->nrhs = 0;
    s->stop = 0;
    tn_error_clear(s->ctx);
    int r = s->wops->setup(s->wave->state, s->ctx, design + s->nmodel);
    if (r) {
        if (!*tn_errmsg(s->ctx)) tn_error(s->ctx, r < 0 ? r : TN_ERR_INVALID, "setup returned %d without a message", r);
        tn_error_prefix(s->ctx, "waveform %s", s->wave->desc->name);
        return fail(s, res, r < 0 ? r : TN_ERR_INVALID);
    }
    s->memo = (wave_memo){ .ops = s->wops, .self = s->wave->state };
    tn_waveform_ref wref = { &s->memo_ops, &s->memo };
    tn_ode_shape sh;
    memset(&sh, 0, sizeof sh);
    sh.jac_mu = sh.jac_ml = -1;
    sh.mean_from = NAN;
    r = s->mops->setup(s->model->state, s->ctx, design, wref, &sh);
    if (r && !*tn_errmsg(s->ctx))
        tn_error(s->ctx, r < 0 ? r : TN_ERR_INVALID, "model %s: setup returned %d without a message", s->model->desc->name, r);
    if (r) return fail(s, res, r < 0 ? r : TN_ERR_INVALID);
    s->t0 = sh.t0;
    s->t1 = sh.t1;
    s->mean_from = sh.mean_from >= sh.t0 && sh.mean_from < sh.t1 ? sh.mean_from : sh.t0;
    if (sh.neq < 1 || sh.nobs < 1 || !sh.tobs || !(sh.t1 > sh.t0) || !isfinite(sh.t0) || !isfinite(sh.t1) ||
        sh.nquad < 0 || sh.nquad > sh.neq) {
        tn_error(s->ctx, TN_ERR_PLUGIN, "model %s: setup gave neq = %d, nobs = %d, span [%g, %g], nquad = %d",
                 s->model->desc->name, sh.neq, sh.nobs, sh.t0, sh.t1, sh.nquad);
        return fail(s, res, TN_ERR_PLUGIN);
    }
    /* the observation times: strictly increasing within (t0, t1] (model.h) */
    for (int i = 0; i < sh.nobs; i++)
        if (!(sh.tobs[i] > (i ? sh.tobs[i - 1] : sh.t0) && sh.tobs[i] <= sh.t1)) {
            tn_error(s->ctx, TN_ERR_PLUGIN, "model %s: setup gave observation time %d = %g, expected above %g and at most t1 = %g",
                     s->model->desc->name, i, sh.tobs[i], i ? sh.tobs[i - 1] : sh.t0, sh.t1);
            return fail(s, res, TN_ERR_PLUGIN);
        }
    if (sh.neq > s->ycap) {
        double *y = realloc(s->y, (size_t)sh.neq * sizeof *y);
        if (!y) {
            tn_error(s->ctx, TN_ERR_NOMEM, "no memory for %d equations", sh.neq);
            return fail(s, res, TN_ERR_NOMEM);
        }
        s->y = y;
        s->ycap = sh.neq;
    }
    r = s->mops->initial(s->model->state, s->y);
    if (r) {
        tn_error(s->ctx, r < 0 ? r : TN_ERR_INVALID, "model %s: initial state failed", s->model->desc->name);
        return fail(s, res, r < 0 ? r : TN_ERR_INVALID);
    }
    s->neq = sh.neq;
    s->nquad = sh.nquad < TN_SIM_MAX_QUAD ? sh.nquad : 0;
    s->nobs = sh.nobs;
    for (int i = 0; i < s->nquad; i++) s->q0[i] = s->q1[i] = s->y[sh.neq - sh.nquad + i];
    tn_ode ode = { sh.neq, s, sim_rhs, TN_HAS_OP(s->mops, jac) ? sim_jac : NULL, sh.jac_mu, sh.jac_ml, sh.max_step, sh.nquad };
    tn_integ_stats st;
    memset(&st, 0, sizeof st);
    if (csv || s->trace) {
        if (!s->trace && (!TN_HAS_OP(s->mops, series) || !TN_HAS_OP(s->mops, series_columns))) {
            tn_error(s->ctx, TN_ERR_UNSUPPORTED, "model %s has no time series", s->model->desc->name);
            return fail(s, res, TN_ERR_UNSUPPORTED);
        }
        if (npoints <= 0) npoints = (int)lround(1000.0 * (sh.t1 - sh.t0));
        if (npoints < 2) npoints = 2;
        s->csv = csv;
        s->ncols = 0;
        int bad = csv && fputs("t", csv) == EOF;
        for (const char *const *c = TN_HAS_OP(s->mops, series) && TN_HAS_OP(s->mops, series_columns) ? s->mops->series_columns : NULL; c && *c && s->ncols < 64;
             c++, s->ncols++)
            if (csv && !bad) bad = fprintf(csv, ",%s", *c) < 0;
        if (csv && !bad) bad = fputc('\n', csv) == EOF;
        r = bad ? series_write_error(s) : write_row(s, sh.t0, s->y);
        int m = r ? r : build_schedule(s, &sh, npoints);
        if (m < 0) return fail(s, res, m);
        s->nseen = 0;
        s->nexpect = m;
        r = s->iops->solve(s->integ->state, s->ctx, &ode, sh.t0, s->y, m, s->tm, series_observe, s,
                           &st);
    } else {
        s->nseen = 0;
        s->nexpect = sh.nobs;
        r = s->iops->solve(s->integ->state, s->ctx, &ode, sh.t0, s->y, sh.nobs, sh.tobs, sim_observe,
                           s, &st);
    }
    res->steps = st.steps;
    res->rhs_evals = st.rhs_evals;
    res->jac_evals = st.jac_evals;
    res->t_reached = st.t_reached;
    if (r) {
        if (s->stop == TN_ERR_TIMEOUT) {
            r = tn_error(s->ctx, TN_ERR_TIMEOUT,
                         "simulation exceeded the wall-time limit sim_timeout = %g s at t = %g s",
                         s->timeout, st.t_reached);
        } else if (s->stop == TN_ERR_INTERRUPTED) {
            r = tn_error(s->ctx, TN_ERR_INTERRUPTED, "simulation interrupted at t = %g s", st.t_reached);
        } else if (s->stop == TN_ERR_NONFINITE) {
            r = tn_error(s->ctx, TN_ERR_NONFINITE,
                         "model %s: the right-hand side gave a NaN or infinite value (state component %d) at t = %g s",
                         s->model->desc->name, s->bad_i, s->bad_t);
        } else if (s->stop == TN_ERR_SOLVER) {
            r = tn_error(s->ctx, TN_ERR_SOLVER, "integrator %s: observed output time %d where %d was due (of %d)",
                         s->integ->desc->name, s->bad_i, s->nseen, s->nexpect);
        } else if (r > 0) {
            r = tn_error(s->ctx, TN_ERR_SOLVER, "the observer stopped the integration at t = %g s",
                         st.t_reached);
        } else if (!*tn_errmsg(s->ctx)) {
            r = tn_error(s->ctx, r, "integrator %s: solve returned %d (%s) without a message",
                         s->integ->desc->name, r, tn_status_message(r));
        }
        res->wall_s = tn_now() - t_start;
        return fail(s, res, r);
    }
    if (s->nseen != s->nexpect) {
        tn_error(s->ctx, TN_ERR_SOLVER, "integrator %s: returned 0 after observing %d of %d output times",
                 s->integ->desc->name, s->nseen, s->nexpect);
        res->wall_s = tn_now() - t_start;
        return fail(s, res, TN_ERR_SOLVER);
    }
    r = s->mops->finish(s->model->state, s->ctx, res->outputs);
    res->wall_s = tn_now() - t_start;
    if (r > 0 || (r < 0 && !*tn_errmsg(s->ctx)))
        tn_error(s->ctx, r < 0 ? r : TN_ERR, "model %s: finish returned %d %s", s->model->desc->name, r,
                 r > 0 ? "(positive: finish returns 0 or a negative status)" : "without a message");
    if (r) return fail(s, res, r < 0 ? r : TN_ERR);
    for (int i = 0; i < res->n_outputs; i++) {
        if (!isfinite(res->outputs[i])) {
            tn_error(s->ctx, TN_ERR_NONFINITE, "output %s is %g (not finite)",
                     s->mops->outputs[i].name, res->outputs[i]);
            return fail(s, res, TN_ERR_NONFINITE);
        }
    }
    res->t_reached = sh.t1;
    return 0;
}

int tn_sim_run(tn_sim *s, const double *design, tn_sim_result *res) {
    return run(s, design, 0, NULL, res);
}

int tn_sim_series(tn_sim *s, const double *design, int npoints, FILE *csv, tn_sim_result *res) {
    if (!csv) {
        memset(res, 0, sizeof *res);
        tn_error(s->ctx, TN_ERR_INVALID, "no file for the time series");
        return fail(s, res, TN_ERR_INVALID);
    }
    return run(s, design, npoints, csv, res);
}

int tn_sim_trace(tn_sim *s, const double *design, int npoints, tn_sim_trace_fn fn, void *user,
                 tn_sim_result *res) {
    if (!fn) {
        memset(res, 0, sizeof *res);
        tn_error(s->ctx, TN_ERR_INVALID, "no function for the trace");
        return fail(s, res, TN_ERR_INVALID);
    }
    s->trace = fn;
    s->trace_user = user;
    int r = run(s, design, npoints, NULL, res);
    s->trace = NULL;
    s->trace_user = NULL;
    return r;
}

const char *const *tn_sim_series_columns(const tn_sim *s, int *n) {
    int k = 0;
    const char *const *c = TN_HAS_OP(s->mops, series) && TN_HAS_OP(s->mops, series_columns) ? s->mops->series_columns : NULL;
    while (c && c[k] && k < 64) k++;
    if (n) *n = k;
    return k ? c : NULL;
}

const char *const *tn_sim_shape_materials(const tn_sim *s) {
    const tn_model_ops *o = shape_ops(s);
    return o ? o->shape_materials : NULL;
}

int tn_sim_shape(tn_sim *s, double t, const double *y, int max_points, double *xy, int *material) {
    const tn_model_ops *o = shape_ops(s);
    if (!o)
        return tn_error(s->ctx, TN_ERR_UNSUPPORTED, "model %s has no shape op (ABI 1.2)",
                        s->model->desc->name);
    int n = o->shape(s->model->state, t, y, max_points, xy, material);
    if (n < 0) return n;
    if (n < 2)
        return tn_error(s->ctx, TN_ERR_PLUGIN, "model %s: its shape has %d points, expected >= 2",
                        s->model->desc->name, n);
    return n;
}

void tn_sim_span(const tn_sim *s, double *t0, double *t1, double *mean_from) {
    if (t0) *t0 = s->t0;
    if (t1) *t1 = s->t1;
    if (mean_from) *mean_from = s->mean_from;
}

int tn_sim_waveform(tn_sim *s, const double *design, int n, const double *t, double *out) {
    int r = s->wops->setup(s->wave->state, s->ctx, design + s->nmodel);
    if (r) {
        if (!*tn_errmsg(s->ctx)) tn_error(s->ctx, r < 0 ? r : TN_ERR_INVALID, "setup returned %d without a message", r);
        tn_error_prefix(s->ctx, "waveform %s", s->wave->desc->name);
        return r < 0 ? r : TN_ERR_INVALID;
    }
    for (int i = 0; i < n; i++) s->wops->eval(s->wave->state, t[i], out + 3 * i);
    return 0;
}

const char *tn_sim_plugin_name(const tn_sim *s, int kind) {
    const tn_instance *in = kind == TN_KIND_MODEL ? s->model : kind == TN_KIND_WAVEFORM ? s->wave
                            : kind == TN_KIND_INTEGRATOR ? s->integ : NULL;
    return in ? in->desc->name : NULL;
}
