/* NSGA-II's assessment (fronts and crowding) and its elitist (mu + lambda) survival. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/pareto.h>

#include "nsga2.h"

int nsga2_work_alloc(nsga2_work *w, int n, int dim, int nobj) {
    memset(w, 0, sizeof *w);
    size_t n2 = 2 * (size_t)n;
    w->rank2 = malloc(n2 * sizeof *w->rank2);
    w->order = malloc(n2 * sizeof *w->order);
    w->sel = malloc(n2 * sizeof *w->sel);
    w->fstart = malloc((n2 + 1) * sizeof *w->fstart);
    w->crowd2 = malloc(n2 * sizeof *w->crowd2);
    w->dtmp = malloc(n2 * sizeof *w->dtmp);
    w->xtmp = malloc((size_t)n * dim * sizeof *w->xtmp);
    w->ftmp = malloc((size_t)n * nobj * sizeof *w->ftmp);
    w->vtmp = malloc((size_t)n * sizeof *w->vtmp);
    if (!w->rank2 || !w->order || !w->sel || !w->fstart || !w->crowd2 || !w->dtmp || !w->xtmp ||
        !w->ftmp || !w->vtmp) {
        nsga2_work_free(w);
        return TN_ERR_NOMEM;
    }
    return 0;
}

void nsga2_work_free(nsga2_work *w) {
    free(w->rank2);
    free(w->order);
    free(w->sel);
    free(w->fstart);
    free(w->crowd2);
    free(w->dtmp);
    free(w->xtmp);
    free(w->ftmp);
    free(w->vtmp);
    memset(w, 0, sizeof *w);
}

/* Ranks the n points (constrained domination when viol is given), fills the crowding within
 * each front, and groups their indices by front into w->order (front r is
 * order[fstart[r] .. fstart[r+1]), in index order). Returns the number of fronts or
 * TN_ERR_NOMEM. */
static int fronts(int n, int m, const double *f, const double *viol, int *rank, double *crowd,
                  nsga2_work *w) {
    int nf = tn_pareto_rank_constrained(n, m, f, viol, rank);
    if (nf < 0) return nf;
    int st = tn_pareto_crowding_fronts(n, m, f, rank, crowd);
    if (st < 0) return st;
    int *fs = w->fstart;
    memset(fs, 0, ((size_t)nf + 1) * sizeof *fs);
    for (int i = 0; i < n; i++) fs[rank[i] + 1]++;
    for (int r = 0; r < nf; r++) fs[r + 1] += fs[r];
    int *fill = w->sel; /* next free slot per front */
    for (int r = 0; r < nf; r++) fill[r] = fs[r];
    for (int i = 0; i < n; i++) w->order[fill[rank[i]]++] = i;
    return nf;
}

int nsga2_assess(int n, int m, const double *f, const double *viol, int *rank, double *crowd) {
    int nf = tn_pareto_rank_constrained(n, m, f, viol, rank);
    if (nf < 0) return nf;
    return tn_pareto_crowding_fronts(n, m, f, rank, crowd);
}

/* A member of the last front taken, sorted by crowding, largest first (ties by index). */
typedef struct cw {
    double c;
    int i;
} cw;

static int cw_cmp(const void *va, const void *vb) {
    const cw *a = va, *b = vb;
    if (a->c > b->c) return -1;
    if (a->c < b->c) return 1;
    return (a->i > b->i) - (a->i < b->i);
}

int nsga2_survive(int n, int dim, int m, double *x, double *f, double *viol, int *rank,
                  double *crowd, nsga2_work *w) {
    const int n2 = 2 * n;
    int nf = fronts(n2, m, f, viol, w->rank2, w->crowd2, w);
    if (nf < 0) return nf;
    int k = 0;
    for (int r = 0; r < nf && k < n; r++) {
        int a = w->fstart[r], sz = w->fstart[r + 1] - a;
        if (k + sz <= n) {
            memcpy(w->sel + k, w->order + a, (size_t)sz * sizeof *w->sel);
            k += sz;
            continue;
        }
        cw *c = malloc((size_t)sz * sizeof *c);
        if (!c) return TN_ERR_NOMEM;
        for (int t = 0; t < sz; t++) {
            c[t].i = w->order[a + t];
            c[t].c = w->crowd2[c[t].i];
        }
        qsort(c, (size_t)sz, sizeof *c, cw_cmp);
        for (int t = 0; k < n; t++) w->sel[k++] = c[t].i;
        free(c);
    }
    for (int t = 0; t < n; t++) {
        int i = w->sel[t];
        memcpy(w->xtmp + (size_t)t * dim, x + (size_t)i * dim, (size_t)dim * sizeof *x);
        memcpy(w->ftmp + (size_t)t * m, f + (size_t)i * m, (size_t)m * sizeof *f);
        w->dtmp[t] = w->crowd2[i];
        w->order[t] = w->rank2[i];
        if (viol) w->vtmp[t] = viol[i];
    }
    if (viol) memcpy(viol, w->vtmp, (size_t)n * sizeof *viol);
    memcpy(x, w->xtmp, (size_t)n * dim * sizeof *x);
    memcpy(f, w->ftmp, (size_t)n * m * sizeof *f);
    memcpy(rank, w->order, (size_t)n * sizeof *rank);
    memcpy(crowd, w->dtmp, (size_t)n * sizeof *crowd);
    return 0;
}
