/* Pareto tools: dominance, non-dominated sorting, crowding distance (in one set, or within
 * each front), the non-dominated set and a spread of picks along a front. The hypervolume is
 * in pareto_hv.c, constrained domination in pareto_constrained.c. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tentacle/pareto.h"
#include "tentacle/status.h"

int tn_pareto_dominates(int m, const double *a, const double *b) {
    int better = 0;
    for (int j = 0; j < m; j++) {
        if (a[j] > b[j]) return 0;
        if (a[j] < b[j]) better = 1;
    }
    return better;
}

/* A point in lexicographic order: its objectives, its index and the number of objectives. */
typedef struct lexpt {
    const double *p;
    int i, m;
} lexpt;

static int lex_cmp(const void *va, const void *vb) {
    const lexpt *a = va, *b = vb;
    for (int j = 0; j < a->m; j++) {
        if (a->p[j] < b->p[j]) return -1;
        if (a->p[j] > b->p[j]) return 1;
    }
    return (a->i > b->i) - (a->i < b->i);
}

/* The n points in lexicographic order (ties by index); NULL on no memory. */
static lexpt *lex_sorted(int n, int m, const double *f) {
    lexpt *s = malloc((size_t)(n > 0 ? n : 1) * sizeof *s);
    if (!s) return NULL;
    for (int i = 0; i < n; i++) {
        s[i].p = f + (size_t)i * m;
        s[i].i = i;
        s[i].m = m;
    }
    qsort(s, (size_t)n, sizeof *s, lex_cmp);
    return s;
}

/* Two objectives: in lexicographic order a point is dominated by a front exactly when that
 * front's last member is, and domination is monotone over the fronts, so a binary search
 * finds the point's front (ENS-BS). */
static int rank2(int n, const lexpt *s, int *rank) {
    const double **last = malloc((size_t)n * sizeof *last);
    if (!last) return TN_ERR_NOMEM;
    int nf = 0;
    for (int t = 0; t < n; t++) {
        const double *p = s[t].p;
        int lo = 0, hi = nf;
        while (lo < hi) {
            int mid = (lo + hi) / 2;
            const double *q = last[mid];
            int dom = q[1] < p[1] || (q[1] == p[1] && q[0] < p[0]);
            if (dom) lo = mid + 1;
            else hi = mid;
        }
        if (lo == nf) nf++;
        last[lo] = p;
        rank[s[t].i] = lo;
    }
    free(last);
    return nf;
}

/* Any number of objectives: a point can only be dominated by points before it in
 * lexicographic order, where "no worse everywhere and not identical" is domination; the
 * fronts are searched in order (ENS-SS), each from its newest member. */
static int rankm(int n, int m, const lexpt *s, int *rank) {
    int *head = malloc((size_t)n * sizeof *head);
    int *prev = malloc((size_t)n * sizeof *prev);
    if (!head || !prev) {
        free(head);
        free(prev);
        return TN_ERR_NOMEM;
    }
    int nf = 0;
    for (int t = 0; t < n; t++) {
        const double *p = s[t].p;
        int k = 0;
        for (; k < nf; k++) {
            int dominated = 0;
            for (int u = head[k]; u >= 0 && !dominated; u = prev[u]) {
                const double *q = s[u].p;
                int le = 1, eq = 1;
                for (int j = 0; j < m; j++) {
                    if (q[j] > p[j]) { le = 0; break; }
                    if (q[j] != p[j]) eq = 0;
                }
                dominated = le && !eq;
            }
            if (!dominated) break;
        }
        if (k == nf) {
            head[nf++] = -1;
        }
        prev[t] = head[k];
        head[k] = t;
        rank[s[t].i] = k;
    }
    free(head);
    free(prev);
    return nf;
}

int tn_pareto_rank(int n, int m, const double *f, int *rank) {
    if (n <= 0) return 0;
    lexpt *s = lex_sorted(n, m, f);
    if (!s) return TN_ERR_NOMEM;
    int nf = m == 2 ? rank2(n, s, rank) : rankm(n, m, s, rank);
    free(s);
    return nf;
}

typedef struct valpos {
    double v;
    int i;
} valpos;

static int valpos_cmp(const void *va, const void *vb) {
    const valpos *a = va, *b = vb;
    if (a->v < b->v) return -1;
    if (a->v > b->v) return 1;
    return (a->i > b->i) - (a->i < b->i);
}

int tn_pareto_crowding(int n, int m, const double *f, const int *idx, double *dist) {
    if (n <= 0) return 0;
    if (n <= 2) {
        for (int i = 0; i < n; i++) dist[i] = INFINITY;
        return 0;
    }
    valpos *vp = malloc((size_t)n * sizeof *vp);
    if (!vp) return TN_ERR_NOMEM;
    for (int i = 0; i < n; i++) dist[i] = 0.0;
    for (int j = 0; j < m; j++) {
        for (int i = 0; i < n; i++) {
            size_t row = idx ? (size_t)idx[i] : (size_t)i;
            vp[i].v = f[row * m + j];
            vp[i].i = i;
        }
        qsort(vp, (size_t)n, sizeof *vp, valpos_cmp);
        double range = vp[n - 1].v - vp[0].v;
        if (!(range > 0)) continue; /* a constant objective has no extremes */
        dist[vp[0].i] = INFINITY;
        dist[vp[n - 1].i] = INFINITY;
        if (!isfinite(range)) continue;
        for (int t = 1; t < n - 1; t++)
            dist[vp[t].i] += (vp[t + 1].v - vp[t - 1].v) / range;
    }
    free(vp);
    return 0;
}

int tn_pareto_crowding_fronts(int n, int m, const double *f, const int *rank, double *crowd) {
    if (n <= 0) return 0;
    int nf = 0;
    for (int i = 0; i < n; i++) nf = rank[i] + 1 > nf ? rank[i] + 1 : nf;
    /* the indices grouped by front, in index order: front r is idx[start[r] .. start[r + 1]) */
    int *idx = malloc((size_t)n * sizeof *idx), *start = calloc((size_t)nf + 1, sizeof *start);
    double *dist = malloc((size_t)n * sizeof *dist);
    int rc = idx && start && dist ? 0 : TN_ERR_NOMEM;
    if (rc == 0) {
        for (int i = 0; i < n; i++) start[rank[i] + 1]++;
        for (int r = 0; r < nf; r++) start[r + 1] += start[r];
        int *fill = malloc((size_t)nf * sizeof *fill);
        if (!fill) rc = TN_ERR_NOMEM;
        else {
            memcpy(fill, start, (size_t)nf * sizeof *fill);
            for (int i = 0; i < n; i++) idx[fill[rank[i]]++] = i;
            free(fill);
        }
    }
    for (int r = 0; rc == 0 && r < nf; r++) {
        int sz = start[r + 1] - start[r];
        const int *front = idx + start[r];
        rc = tn_pareto_crowding(sz, m, f, front, dist);
        for (int t = 0; rc == 0 && t < sz; t++) crowd[front[t]] = dist[t];
    }
    free(idx);
    free(start);
    free(dist);
    return rc;
}

static int int_cmp(const void *va, const void *vb) {
    int a = *(const int *)va, b = *(const int *)vb;
    return (a > b) - (a < b);
}

int tn_pareto_nondominated(int n, int m, const double *f, int unique, int *idx) {
    if (n <= 0) return 0;
    int *rank = malloc((size_t)n * sizeof *rank);
    if (!rank) return TN_ERR_NOMEM;
    int st = tn_pareto_rank(n, m, f, rank);
    if (st < 0) {
        free(rank);
        return st;
    }
    int k = 0;
    if (unique) {
        lexpt *s = lex_sorted(n, m, f);
        if (!s) {
            free(rank);
            return TN_ERR_NOMEM;
        }
        /* identical vectors are adjacent in this order, the smallest index first */
        for (int t = 0; t < n; t++) {
            if (rank[s[t].i] != 0) continue;
            if (t > 0 && memcmp(s[t].p, s[t - 1].p, (size_t)m * sizeof(double)) == 0) continue;
            idx[k++] = s[t].i;
        }
        free(s);
        qsort(idx, (size_t)k, sizeof *idx, int_cmp);
    } else {
        for (int i = 0; i < n; i++)
            if (rank[i] == 0) idx[k++] = i;
    }
    free(rank);
    return k;
}

int tn_pareto_spread(int n, int m, const double *f, int k, int *idx) {
    if (k < 0) return TN_ERR_INVALID;
    if (n <= 0 || k == 0) return 0;
    lexpt *s = lex_sorted(n, m, f);
    if (!s) return TN_ERR_NOMEM;
    int npick;
    if (k >= n) {
        for (int t = 0; t < n; t++) idx[t] = s[t].i;
        npick = n;
    } else if (k == 1) {
        idx[0] = s[0].i;
        npick = 1;
    } else {
        /* position j*(n-1)/(k-1) rounded half up, in integers; spacing >= 1 keeps them distinct */
        for (int j = 0; j < k; j++) {
            long long num = 2LL * j * (n - 1) + (k - 1);
            long long pos = num / (2LL * (k - 1));
            idx[j] = s[pos].i;
        }
        npick = k;
    }
    free(s);
    return npick;
}
