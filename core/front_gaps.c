/* The widest untried gap of a two-objective front (front_gaps.h). */
#include <stdlib.h>

#include "front_gaps.h"

typedef struct point {
    double f0, f1;
    int i;
} point;

/* By the first objective, then the second, then the index: a total order. */
static int by_first(const void *pa, const void *pb) {
    const point *a = pa, *b = pb;
    if (a->f0 != b->f0) return a->f0 < b->f0 ? -1 : 1;
    if (a->f1 != b->f1) return a->f1 < b->f1 ? -1 : 1;
    return (a->i > b->i) - (a->i < b->i);
}

static int was_tried(int ntried, const double *tried, double c0, double c1) {
    for (int i = 0; i < ntried; i++)
        if (tried[2 * i] == c0 && tried[2 * i + 1] == c1) return 1;
    return 0;
}

int tn_front_gap_pick(int n, const double *f, const double *ref, int ntried, const double *tried, int *a, int *b,
                      double corner[2]) {
    point *p = malloc((size_t)(n > 0 ? n : 1) * sizeof *p);
    if (!p) return -1;
    int k = 0;
    for (int i = 0; i < n; i++)
        if (f[2 * i] < ref[0] && f[2 * i + 1] < ref[1]) p[k++] = (point){ f[2 * i], f[2 * i + 1], i };
    qsort(p, (size_t)k, sizeof *p, by_first);
    /* the staircase: ascending in the first objective, each point strictly below the last kept
     * in the second (the rest are dominated or repeat a kept point's values) */
    int m = 0;
    for (int i = 0; i < k; i++)
        if (m == 0 || p[i].f1 < p[m - 1].f1) p[m++] = p[i];
    int found = 0;
    double best = 0;
    for (int i = 0; i + 1 < m; i++) {
        double area = (p[i + 1].f0 - p[i].f0) * (p[i].f1 - p[i + 1].f1);
        if (!(area > best) || was_tried(ntried, tried, p[i + 1].f0, p[i].f1)) continue;
        best = area;
        *a = p[i].i;
        *b = p[i + 1].i;
        corner[0] = p[i + 1].f0;
        corner[1] = p[i].f1;
        found = 1;
    }
    free(p);
    return found;
}
