/* The optimizer result: its final front and its destructor. */
#include <stdlib.h>
#include <string.h>

#include "tentacle/optimizer.h"
#include "tentacle/pareto.h"
#include "tentacle/status.h"

void tn_opt_result_free(tn_opt_result *res) {
    if (!res) return;
    free(res->x);
    free(res->f);
    free(res->hv);
    free(res->evals);
    memset(res, 0, sizeof *res);
}

int tn_opt_result_front(tn_opt_result *res, int n, int dim, int nobj, const double *x,
                        const double *f) {
    const int d = dim, m = nobj;
    const size_t room = (size_t)(n > 0 ? n : 1);
    int *nd = malloc(room * sizeof *nd), *ord = malloc(room * sizeof *ord);
    double *fs = malloc(room * m * sizeof *fs);
    int k = -1;
    if (nd && ord && fs) k = tn_pareto_nondominated(n, m, f, 1, nd);
    if (k >= 0) {
        for (int t = 0; t < k; t++) memcpy(fs + (size_t)t * m, f + (size_t)nd[t] * m, (size_t)m * sizeof *f);
        k = tn_pareto_spread(k, m, fs, k, ord); /* with k = n: all, sorted on the objectives */
    }
    if (k >= 0) {
        res->x = malloc((size_t)(k > 0 ? k : 1) * d * sizeof *res->x);
        res->f = malloc((size_t)(k > 0 ? k : 1) * m * sizeof *res->f);
        if (!res->x || !res->f) k = -1;
    }
    if (k >= 0) {
        for (int t = 0; t < k; t++) {
            int i = nd[ord[t]];
            memcpy(res->x + (size_t)t * d, x + (size_t)i * d, (size_t)d * sizeof *x);
            memcpy(res->f + (size_t)t * m, f + (size_t)i * m, (size_t)m * sizeof *f);
        }
        res->n = k;
    }
    free(nd);
    free(ord);
    free(fs);
    return k < 0 ? TN_ERR_NOMEM : 0;
}
