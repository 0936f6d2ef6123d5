/* The active-learning step's choices: which designs to simulate next, and when to stop. */
#include <math.h>
#include <stdlib.h>


#include <tentacle/pareto.h>
#include <tentacle/host/study_select.h>

int tn_study_select(const tn_space *s, int nf, const double *x, const double *f, int m, int batch,
                    const double *sigma, tn_rng *rng, double *out) {
    return tn_study_select_from(s, nf, x, f, m, batch, sigma, rng, out, NULL);
}

void tn_study_perturb(const tn_space *s, const double *src, const double *sigma, tn_rng *rng, double *out) {
    for (int i = 0; i < s->dim; i++) {
        double v = src[i] + (sigma[i] > 0 ? tn_rng_gaussian(rng, sigma[i]) : 0.0);
        out[i] = v < s->lo[i] ? s->lo[i] : (v > s->hi[i] ? s->hi[i] : v);
    }
}

int tn_study_select_from(const tn_space *s, int nf, const double *x, const double *f, int m, int batch,
                         const double *sigma, tn_rng *rng, double *out, int *from) {
    if (nf <= 0 || batch <= 0) return TN_ERR_INVALID;
    int *idx = malloc((size_t)nf * sizeof *idx);
    if (!idx) return TN_ERR_NOMEM;
    int k = tn_pareto_spread(nf, m, f, batch < nf ? batch : nf, idx);
    if (k <= 0) {
        free(idx);
        return k < 0 ? k : TN_ERR_INVALID;
    }
    for (int b = 0; b < batch; b++) {
        tn_study_perturb(s, x + (size_t)idx[b % k] * s->dim, sigma, rng, out + (size_t)b * s->dim);
        if (from) from[b] = idx[b % k];
    }
    free(idx);
    return 0;
}

int tn_study_should_stop(int n, const double *hv, double tol, int patience) {
    return tn_study_stalled(n, hv, NULL, tol, patience);
}

int tn_study_stalled(int n, const double *hv, const int *added, double tol, int patience) {
    if (patience <= 0) return 1;
    if (n < patience + 1) return 0;
    for (int i = n - patience; i < n; i++)
        if (!(fabs(hv[i] - hv[i - 1]) < tol) && !(added && added[i - 1] == 0)) return 0;
    return 1;
}
