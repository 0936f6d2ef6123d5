/* The end of a study: simulate the final front (or a spread subset), polish its two ends with
 * the nlopt optimizer on the surrogate and simulate them, refine each end on the model with
 * [active] refine (study_refine.c), then write pareto.csv, sweeps.csv, summary.json and the
 * surrogate's model file. Best designs are simulated, not predicted. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_lazy.h"

#include <tentacle/pareto.h>

#include "space_problem.h"
#include "study_impl.h"

/* Grows a text buffer with printf. */
typedef struct sbuf { char *s; size_t n, cap; } sbuf;
static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...) {
    va_list ap;
    for (;;) {
        va_start(ap, fmt);
        int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
        va_end(ap);
        if (k < 0) return;
        if (b->s && b->n + (size_t)k < b->cap) {
            b->n += (size_t)k;
            return;
        }
        size_t cap = (b->cap + (size_t)k + 1) * 2;
        char *s = realloc(b->s, cap);
        if (!s) return;
        b->s = s;
        b->cap = cap;
    }
}

/* Polishes objective j with nlopt on the surrogate; writes the design into x. */
static int polish(study *S, int j, double *x) {
    char obj[16];
    snprintf(obj, sizeof obj, "%d", j);
    const char *const kv[] = { "mode", "single", "objective", obj, NULL };
    tn_instance *in;
    int rc = tn_runtime_instance_named(S->rt, S->ctx, TN_KIND_OPTIMIZER, "nlopt", kv, &in);
    if (rc) return rc;
    double ref[TN_MAX_OUTPUTS] = { 0 }, f[TN_MAX_OUTPUTS], g[TN_MAX_DIM * TN_MAX_OUTPUTS];
    int has_grad = tn_surr_predict(S->surr, S->ctx, 1, S->sp->lo, f, NULL, g) == 0;
    tn_error_clear(S->ctx);
    tn_problem p = { S->sp->dim, S->nobj, S->sp->lo, S->sp->hi, tn_study_objectives, S, has_grad, ref,
                     S->C->n, S->C->n ? tn_study_constraints : NULL };
    const tn_optimizer_ops *oo = in->ops;
    if (S->C->n && !TN_HAS_OP(oo, constraints)) {
        tn_instance_free(in);
        return tn_error(S->ctx, TN_ERR_UNSUPPORTED, "the nlopt optimizer does not handle constraints");
    }
    tn_free_problem fp;  /* the free variables' box */
    tn_rng *rng = tn_rng_new(S->ctx, "polish", (uint64_t)j);
    tn_opt_result r;
    memset(&r, 0, sizeof r);
    rc = ((const tn_optimizer_ops *)in->ops)->minimize(in->state, S->ctx, tn_free_problem_init(&fp, S->sp, &p), rng, &r);
    if (!rc) rc = tn_free_problem_result(&fp, S->ctx, &r);
    tn_rng_free(rng);
    tn_instance_free(in);
    if (!rc && r.n < 1) rc = tn_error(S->ctx, TN_ERR_SOLVER, "nlopt returned no point");
    if (!rc) memcpy(x, r.x, (size_t)S->sp->dim * sizeof(double));
    tn_opt_result_free(&r);
    return rc;
}

static json_t *design_json(const study *S, const double *x) {
    json_t *d = json_object();
    for (int i = 0; i < S->sp->dim; i++) json_object_set_new(d, S->sp->name[i], json_real(x[i]));
    return d;
}

int tn_study_finish(study *S) {
    const int dim = S->sp->dim, m = S->nobj, nf = S->front.n, ny = S->ny, nc = S->C->n;
    const int tag = S->niter + 1;
    if (nf < 1) return tn_error(S->ctx, TN_ERR_SOLVER, "the optimizer returned an empty front");
    /* The front's predictions, in output units (the objectives, then any constrained output). */
    double *pred = malloc((size_t)nf * ny * sizeof *pred);
    int rc = tn_surr_predict(S->surr, S->ctx, nf, S->front.x, pred, NULL, NULL);
    /* Which front points to simulate: all, or a spread subset. */
    int nv = S->ao->verify <= 0 || S->ao->verify > nf ? nf : S->ao->verify;
    int *vidx = malloc((size_t)nf * sizeof *vidx);
    if (!rc) nv = tn_pareto_spread(nf, m, S->front.f, nv, vidx);
    int npol = S->ao->polish ? m : 0;
    const int nrmax = S->ao->refine > 0 ? m : 0;  /* the refined ends' slots */
    double *vx = malloc((size_t)(nv + npol + nrmax + 1) * dim * sizeof *vx);
    tn_sim_result *vr = calloc((size_t)(nv + npol + nrmax + 1), sizeof *vr);
    for (int i = 0; !rc && i < nv; i++) memcpy(vx + (size_t)i * dim, S->front.x + (size_t)vidx[i] * dim, (size_t)dim * sizeof(double));
    int polished = 0;
    for (int j = 0; !rc && j < npol; j++) {
        if (polish(S, j, vx + (size_t)(nv + polished) * dim) == 0) polished++;
        else {
            fprintf(stderr, "run: polishing %s skipped: %s\n", S->objname[j], tn_errmsg(S->ctx));
            tn_error_clear(S->ctx);
        }
    }
    tn_eval_stats es = { 0, 0, 0, 0, 0 };
    if (!rc) rc = tn_evaluate(S->ev, S->ctx, S->st, nv + polished, vx, tag, vr, NULL, &es);
    if (!rc)
        fprintf(stderr, "run: verified %d front designs and %d polished ends with the model (%ld failed) in %.1f s\n", nv,
                polished, es.failed, es.wall_s);
    /* With constraints: which simulated designs really are feasible; the rest leave the front. */
    int *feas = calloc((size_t)(nv + npol + nrmax + 1), sizeof *feas);
    int nfeas = 0, pfeas = 0;
    for (int i = 0; !rc && feas && i < nv + polished; i++) {
        feas[i] = vr[i].status == 0 && (nc == 0 || tn_constraints_violation(S->C, vr[i].outputs) == 0);
        if (i < nv) nfeas += feas[i];
        else pfeas += feas[i];
    }
    if (!rc && !feas) rc = tn_error(S->ctx, TN_ERR_NOMEM, "out of memory");
    char cons[TN_STR_MAX * 2] = "";
    tn_constraints_format(S->C, cons, sizeof cons);
    if (!rc && nc)
        fprintf(stderr, "run: %d of the %d verified front designs are feasible by simulation (%s); %d of %d polished ends; "
                "pareto.csv keeps the feasible ones\n", nfeas, nv, cons, pfeas, polished);
    /* [active] refine: each objective's end searched on the model, after the verification; the
     * best designs join the candidates for summary.json's best. */
    const int nref = S->ao->refine > 0 ? m : 0;
    double *rx = nref ? malloc((size_t)nref * dim * sizeof *rx) : NULL;
    tn_sim_result *rr = nref ? calloc((size_t)nref, sizeof *rr) : NULL;
    int rhave[TN_MAX_OUTPUTS] = { 0 }, nrefined = 0;
    json_t *jref = nref ? json_array() : NULL;
    if (!rc && nref && (!rx || !rr)) rc = tn_error(S->ctx, TN_ERR_NOMEM, "out of memory");
    if (!rc && nref) rc = tn_study_refine(S, tag + 1, rx, rr, rhave, jref);
    for (int j = 0; !rc && j < nref; j++)
        if (rhave[j]) {
            memcpy(vx + (size_t)(nv + polished + nrefined) * dim, rx + (size_t)j * dim, (size_t)dim * sizeof(double));
            vr[nv + polished + nrefined] = rr[j];
            feas[nv + polished + nrefined] = 1;
            nrefined++;
        }
    free(rx);
    free(rr);
    /* pareto.csv: the front sorted by the first objective's output, descending for a maximised one. */
    sbuf b = { NULL, 0, 0 };
    int *order = malloc((size_t)nf * sizeof *order);
    int *simrow = malloc((size_t)nf * sizeof *simrow);
    for (int i = 0; i < nf; i++) {
        order[i] = i;
        simrow[i] = -1;
    }
    for (int i = 0; i < nv; i++) simrow[vidx[i]] = i;
    for (int i = 1; i < nf; i++)
        for (int k = i; k > 0 && S->front.f[(size_t)order[k] * m] < S->front.f[(size_t)order[k - 1] * m]; k--) {
            int t = order[k];
            order[k] = order[k - 1];
            order[k - 1] = t;
        }
    /* the columns: the variables, the objectives predicted, every output simulated (the
     * objectives first, then the reported-only outputs in the model's order) */
    const int nout = S->nout;
    int ocol[TN_MAX_OUTPUTS], no = 0;
    for (int j = 0; j < m; j++) ocol[no++] = S->obj[j];
    for (int k = 0; k < nout; k++) {
        int isobj = 0;
        for (int j = 0; j < m; j++) isobj |= S->obj[j] == k;
        if (!isobj) ocol[no++] = k;
    }
    for (int i = 0; i < dim; i++) sb_printf(&b, "%s,", S->sp->name[i]);
    for (int j = 0; j < m; j++) sb_printf(&b, "%s_pred,", S->objname[j]);
    for (int j = 0; j < no; j++) sb_printf(&b, "%s_sim%s", S->outs[ocol[j]].name, j + 1 < no ? "," : "\n");
    double stat_min[TN_MAX_OUTPUTS], stat_max[TN_MAX_OUTPUTS], stat_sum[TN_MAX_OUTPUTS];
    int nstat = 0;
    for (int j = 0; j < nout; j++) {
        stat_min[j] = INFINITY;
        stat_max[j] = -INFINITY;
        stat_sum[j] = 0;
    }
    for (int r = 0; r < nf && !rc; r++) {
        int i = order[r];
        if (nc && !(simrow[i] >= 0 && feas[simrow[i]])) continue;  /* the feasible front, by simulation */
        for (int d = 0; d < dim; d++) sb_printf(&b, "%.10g,", S->front.x[(size_t)i * dim + d]);
        for (int j = 0; j < m; j++) sb_printf(&b, "%.10g,", pred[(size_t)i * ny + j]);
        const tn_sim_result *sr = simrow[i] >= 0 ? &vr[simrow[i]] : NULL;
        int ok = sr && sr->status == 0;
        for (int j = 0; j < no; j++) {
            int k = ocol[j];
            double v = ok ? sr->outputs[k] : NAN;
            sb_printf(&b, "%.10g%s", v, j + 1 < no ? "," : "\n");
            if (ok) {
                if (v < stat_min[k]) stat_min[k] = v;
                if (v > stat_max[k]) stat_max[k] = v;
                stat_sum[k] += v;
            }
        }
        if (ok) nstat++;
    }
    if (!rc) rc = tn_write_file_atomic(S->ctx, S->dir, "pareto.csv", b.s);
    /* Best by objective, among the simulated designs (front and polished ends). */
    json_t *root = json_object();
    json_t *jo = json_array(), *jout = json_array(), *jvar = json_array(), *jbest = json_array();
    for (int j = 0; j < m; j++) {
        json_t *o = json_object();
        json_object_set_new(o, "name", json_string(S->objname[j]));
        json_object_set_new(o, "unit", json_string(S->O->unit[j] ? S->O->unit[j] : ""));
        json_object_set_new(o, "sense", json_string(S->sign[j] < 0 ? "max" : "min"));
        json_array_append_new(jo, o);
    }
    for (int k = 0; k < nout; k++) {
        json_t *o = json_object();
        json_object_set_new(o, "name", json_string(S->outs[k].name));
        json_object_set_new(o, "unit", json_string(S->outs[k].unit ? S->outs[k].unit : ""));
        json_array_append_new(jout, o);
    }
    for (int i = 0; i < dim; i++) {
        json_t *o = json_object();
        json_object_set_new(o, "name", json_string(S->sp->name[i]));
        json_object_set_new(o, "unit", json_string(S->sp->unit[i] ? S->sp->unit[i] : ""));
        json_object_set_new(o, "lo", json_real(S->sp->lo[i]));
        json_object_set_new(o, "hi", json_real(S->sp->hi[i]));
        json_array_append_new(jvar, o);
    }
    json_object_set_new(root, "objectives", jo);
    json_object_set_new(root, "outputs", jout);
    json_object_set_new(root, "variables", jvar);
    int best_of[TN_MAX_OUTPUTS];     /* the best simulated design per objective, or -1 */
    for (int j = 0; !rc && j < m; j++) {
        int best = -1;
        for (int i = 0; i < nv + polished + nrefined; i++) {
            if (!feas[i]) continue;
            double v = -S->sign[j] * vr[i].outputs[S->obj[j]];
            if (best < 0 || v > -S->sign[j] * vr[best].outputs[S->obj[j]]) best = i;
        }
        best_of[j] = best;
        json_t *o = json_object();
        json_object_set_new(o, "objective", json_string(S->objname[j]));
        if (best < 0) json_object_set_new(o, "design", json_null());
        else {
            json_object_set_new(o, "design", design_json(S, vx + (size_t)best * dim));
            json_t *ov = json_object();
            for (int k = 0; k < nout; k++) json_object_set_new(ov, S->outs[k].name, json_real(vr[best].outputs[k]));
            json_object_set_new(o, "outputs", ov);
            json_object_set_new(o, "source", json_string(best >= nv + polished ? "refined" : best >= nv ? "polished" : "front"));
        }
        json_array_append_new(jbest, o);
    }
    json_object_set_new(root, "best", jbest);
    json_t *ps = json_object();
    for (int k = 0; k < nout; k++) {
        json_t *o = json_object();
        json_object_set_new(o, "min", nstat ? json_real(stat_min[k]) : json_null());
        json_object_set_new(o, "max", nstat ? json_real(stat_max[k]) : json_null());
        json_object_set_new(o, "mean", nstat ? json_real(stat_sum[k] / nstat) : json_null());
        json_object_set_new(ps, S->outs[k].name, o);
    }
    json_object_set_new(root, "pareto_stats", ps);
    json_object_set_new(root, "pareto_stats_source", json_string("simulated front designs"));
    json_object_set_new(root, "front_size", json_integer(nf));
    json_object_set_new(root, "verified", json_integer(nv));
    if (nc) {
        json_t *jc = json_array();
        for (int c = 0; c < nc; c++) {
            json_t *o = json_object();
            json_object_set_new(o, "output", json_string(S->C->name[c]));
            json_object_set_new(o, "unit", json_string(S->C->unit[c] ? S->C->unit[c] : ""));
            json_object_set_new(o, "op", json_string(S->C->upper[c] ? "<=" : ">="));
            json_object_set_new(o, "value", json_real(S->C->value[c]));
            json_array_append_new(jc, o);
        }
        json_object_set_new(root, "constraints", jc);
        json_object_set_new(root, "verified_feasible", json_integer(nfeas));
        json_object_set_new(root, "polished_feasible", json_integer(pfeas));
    }
    if (jref) json_object_set_new(root, "refined", jref);
    jref = NULL;
    json_object_set_new(root, "iterations", json_integer(S->niter));
    tn_samples all;
    long nsamples = 0, nfailed = 0, ntimeout = 0;
    if (!rc && tn_store_read(S->st, S->ctx, &all) == 0) {
        nsamples = all.n;
        for (int i = 0; i < all.n; i++) {
            nfailed += all.status[i] != 0;
            ntimeout += all.status[i] == TN_ERR_TIMEOUT;
        }
        tn_samples_free(&all);
    }
    json_object_set_new(root, "samples", json_integer(nsamples));
    json_object_set_new(root, "failed", json_integer(nfailed));
    json_object_set_new(root, "timed_out", json_integer(ntimeout));
    if (ntimeout)
        fprintf(stderr, "run: study.sim_timeout stopped %ld simulations: a wall-time limit makes the results depend on the machine's "
                "speed and load (integrator.max_steps is a deterministic budget)\n", ntimeout);
    json_object_set_new(root, "hv", S->niter ? json_real(S->hist[S->niter - 1].hv) : json_null());
    json_object_set_new(root, "hv_unit", json_string(S->hv_unit));
    json_object_set_new(root, "stop_reason", json_string(S->stop_reason[0] ? S->stop_reason : "resumed after the stop"));
    json_object_set_new(root, "surrogate", json_string(tn_surr_plugin_name(S->surr)));
    json_object_set_new(root, "seed", json_integer(tn_runtime_study(S->rt)->seed));
    json_object_set_new(root, "wall_s", json_real(tn_now() - S->t0));
    char *js = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    if (!rc) {
        size_t l = strlen(js);
        char *j2 = malloc(l + 2);
        memcpy(j2, js, l);
        j2[l] = '\n';
        j2[l + 1] = 0;
        rc = tn_write_file_atomic(S->ctx, S->dir, "summary.json", j2);
        free(j2);
    }
    free(js);
    /* sweeps.csv: each variable alone through each best design, predicted (figure 7). */
    b.n = 0;
    if (b.s) b.s[0] = 0;
    sb_printf(&b, "optimum,variable,value");
    for (int j = 0; j < m; j++) sb_printf(&b, ",%s", S->objname[j]);
    sb_printf(&b, "\n");
    int np = S->ao->sweep_points;
    double *sx = malloc((size_t)np * dim * sizeof *sx), *sy = malloc((size_t)np * ny * sizeof *sy);
    for (int j = 0; !rc && j < m; j++) {
        if (best_of[j] < 0) continue;
        const double *base = vx + (size_t)best_of[j] * dim;
        for (int v = 0; v < dim && !rc; v++) {
            for (int p = 0; p < np; p++) {
                memcpy(sx + (size_t)p * dim, base, (size_t)dim * sizeof(double));
                double u = (double)p / (np - 1);
                sx[(size_t)p * dim + v] = S->sp->lo[v] * (1 - u) + S->sp->hi[v] * u;
            }
            rc = tn_surr_predict(S->surr, S->ctx, np, sx, sy, NULL, NULL);
            for (int p = 0; !rc && p < np; p++) {
                sb_printf(&b, "%s,%s,%.10g", S->objname[j], S->sp->name[v], sx[(size_t)p * dim + v]);
                for (int k = 0; k < m; k++) sb_printf(&b, ",%.10g", sy[(size_t)p * ny + k]);
                sb_printf(&b, "\n");
            }
        }
    }
    if (!rc) rc = tn_write_file_atomic(S->ctx, S->dir, "sweeps.csv", b.s);
    if (!rc) {
        char path[2048];
        snprintf(path, sizeof path, "%s/surrogate.model", S->dir);
        rc = tn_surr_save(S->surr, S->ctx, path);
    }
    if (!rc && nv + polished > 0 && es.failed == nv + polished)
        rc = tn_error(S->ctx, TN_ERR_SOLVER, "all %d verification simulations failed: no simulated design to stand on "
                      "(the files are written, summary.json has no best design)", nv + polished);
    json_decref(root);
    json_decref(jref);
    free(sx);
    free(sy);
    free(b.s);
    free(order);
    free(simrow);
    free(pred);
    free(vidx);
    free(vx);
    free(vr);
    free(feas);
    return rc;
}
