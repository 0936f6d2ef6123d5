/* Constrained domination (Deb 2000, "An efficient constraint handling method for genetic
 * algorithms"; NSGA-III Part II keeps it): total violations, the domination rule, and the
 * non-dominated sorting under it that the evolutionary optimizers rank by. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tentacle/pareto.h"
#include "tentacle/status.h"

/* A violation as the rule reads it: 0 feasible (and for a negative one), +inf for NaN. */
static double violation(double v) {
    if (isnan(v)) return INFINITY;
    return v > 0 ? v : 0;
}

void tn_pareto_violations(int n, int ncon, const double *g, double *viol) {
    for (int i = 0; i < n; i++) {
        double s = 0;
        for (int c = 0; c < ncon; c++) {
            double v = g[(size_t)i * ncon + c];
            if (isnan(v)) s = INFINITY;
            else if (v > 0) s += v;
        }
        viol[i] = s;
    }
}

int tn_pareto_cdominates(int m, const double *fa, double va, const double *fb, double vb) {
    va = violation(va);
    vb = violation(vb);
    if (va == 0 && vb == 0) return tn_pareto_dominates(m, fa, fb) ? 1 : tn_pareto_dominates(m, fb, fa) ? -1 : 0;
    if (va == 0) return 1;
    if (vb == 0) return -1;
    return va < vb ? 1 : vb < va ? -1 : 0;
}

/* An infeasible point, sorted by violation, then index (deterministic). */
typedef struct vi {
    double v;
    int i;
} vi;

static int vi_cmp(const void *pa, const void *pb) {
    const vi *a = pa, *b = pb;
    if (a->v < b->v) return -1;
    if (a->v > b->v) return 1;
    return (a->i > b->i) - (a->i < b->i);
}

int tn_pareto_rank_constrained(int n, int m, const double *f, const double *viol, int *rank) {
    if (n <= 0) return 0;
    int ninf = 0;
    if (viol)
        for (int i = 0; i < n; i++) ninf += violation(viol[i]) > 0;
    if (ninf == 0) return tn_pareto_rank(n, m, f, rank);
    /* the feasible points, gathered in index order, ranked by Pareto dominance */
    const int nfeas = n - ninf;
    double *ff = malloc((size_t)(nfeas > 0 ? nfeas : 1) * m * sizeof *ff);
    int *fi = malloc((size_t)(nfeas > 0 ? nfeas : 1) * sizeof *fi);
    int *fr = malloc((size_t)(nfeas > 0 ? nfeas : 1) * sizeof *fr);
    vi *inf = malloc((size_t)ninf * sizeof *inf);
    int nf = ff && fi && fr && inf ? 0 : TN_ERR_NOMEM;
    if (nf == 0) {
        for (int i = 0, k = 0, t = 0; i < n; i++) {
            double v = violation(viol[i]);
            if (v > 0) {
                inf[t++] = (vi){ v, i };
                continue;
            }
            memcpy(ff + (size_t)k * m, f + (size_t)i * m, (size_t)m * sizeof *f);
            fi[k++] = i;
        }
        nf = nfeas > 0 ? tn_pareto_rank(nfeas, m, ff, fr) : 0;
    }
    if (nf >= 0) {
        for (int k = 0; k < nfeas; k++) rank[fi[k]] = fr[k];
        /* the infeasible ones: one front per distinct violation, the smallest first */
        qsort(inf, (size_t)ninf, sizeof *inf, vi_cmp);
        for (int t = 0; t < ninf; t++) {
            if (t == 0 || inf[t].v > inf[t - 1].v) nf++;
            rank[inf[t].i] = nf - 1;
        }
    }
    free(ff);
    free(fi);
    free(fr);
    free(inf);
    return nf;
}
