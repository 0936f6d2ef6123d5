/* The exact hypervolume (see tentacle/pareto.h for the algorithms): a 2-D sweep, the 3-D
 * dimension sweep of Fonseca, Paquete and Lopez-Ibanez (2006), and slicing on the last
 * objective (HSO) for four objectives and more. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "tentacle/pareto.h"

typedef struct pt2 {
    double x, y;
} pt2;

/* A key whose unsigned order is the order of the double (finite values and infinities),
 * and back. */
static uint64_t order_key(double v) {
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    return (b >> 63) ? ~b : b ^ 0x8000000000000000ULL;
}

static double key_value(uint64_t k) {
    uint64_t b = (k >> 63) ? k ^ 0x8000000000000000ULL : ~k;
    double v;
    memcpy(&v, &b, sizeof v);
    return v;
}

typedef struct kpt {
    uint64_t key; /* order_key(x) */
    double y;
} kpt;

/* Area dominated by the 2-D points of f (n rows of m, objectives 0 and 1) that lie inside the
 * box up to (rx, ry): a stable LSD radix sort on x (11-bit digits, passes whose digit is the
 * same everywhere skipped), then a sweep. Within a run of equal x the order does not matter:
 * the sweep adds up to the lowest y. NaN on no memory. */
static double area2_rows(int n, const double *const *rows, double rx, double ry) {
    kpt *a = malloc((size_t)n * sizeof *a), *b = malloc((size_t)n * sizeof *b);
    size_t count[2048];
    if (!a || !b) {
        free(a);
        free(b);
        return NAN;
    }
    for (int i = 0; i < n; i++) {
        a[i].key = order_key(rows[i][0]);
        a[i].y = rows[i][1];
    }
    for (int shift = 0; shift < 64; shift += 11) {
        memset(count, 0, sizeof count);
        for (int i = 0; i < n; i++) count[(a[i].key >> shift) & 2047]++;
        if (count[(a[0].key >> shift) & 2047] == (size_t)n) continue;
        size_t sum = 0;
        for (int d = 0; d < 2048; d++) {
            size_t c = count[d];
            count[d] = sum;
            sum += c;
        }
        for (int i = 0; i < n; i++) b[count[(a[i].key >> shift) & 2047]++] = a[i];
        kpt *t = a;
        a = b;
        b = t;
    }
    double area = 0.0, ylast = ry;
    for (int i = 0; i < n; i++) {
        if (a[i].y < ylast) {
            area += (rx - key_value(a[i].key)) * (ylast - a[i].y);
            ylast = a[i].y;
        }
    }
    free(a);
    free(b);
    return area;
}

typedef struct pt3 {
    double x, y, z;
} pt3;

static int pt3_cmp(const void *va, const void *vb) {
    const pt3 *a = va, *b = vb;
    if (a->z < b->z) return -1;
    if (a->z > b->z) return 1;
    if (a->x < b->x) return -1;
    if (a->x > b->x) return 1;
    return (a->y > b->y) - (a->y < b->y);
}

/* Volume dominated by the n points p (inside the box) up to r: sweep on z, keeping the 2-D
 * front of the points seen (x increasing, y decreasing) and its area. Sorts p. Returns NaN on
 * no memory. */
static double volume3(int n, pt3 *p, const double *r) {
    if (n == 0) return 0.0;
    qsort(p, (size_t)n, sizeof *p, pt3_cmp);
    pt2 *fr = malloc((size_t)n * sizeof *fr);
    if (!fr) return NAN;
    int k = 0;
    double area = 0.0, vol = 0.0, zlast = p[0].z;
    const double rx = r[0], ry = r[1];
    for (int i = 0; i < n; i++) {
        double x = p[i].x, y = p[i].y;
        vol += area * (p[i].z - zlast);
        zlast = p[i].z;
        /* s = the first front point with fr.x > x (those before it have fr.x <= x) */
        int lo = 0, hi = k;
        while (lo < hi) {
            int mid = (lo + hi) / 2;
            if (fr[mid].x <= x) lo = mid + 1;
            else hi = mid;
        }
        int s = lo;
        if (s > 0 && fr[s - 1].y <= y) continue; /* dominated (or a duplicate) */
        /* a point before s with fr.x == x has fr.y > y: p dominates it */
        int a = s;
        if (a > 0 && fr[a - 1].x == x) a--;
        int e = s;
        while (e < k && fr[e].y >= y) e++;
        /* area terms (next.x - x_i) * (ry - y_i) for the affected run, before and after */
        double before = 0.0, after = 0.0;
        double xnext = e < k ? fr[e].x : rx;
        for (int t = a; t < e; t++) {
            double xn = t + 1 < e ? fr[t + 1].x : xnext;
            before += (xn - fr[t].x) * (ry - fr[t].y);
        }
        if (a > 0) {
            double xa = a < e ? fr[a].x : xnext;
            before += (xa - fr[a - 1].x) * (ry - fr[a - 1].y);
            after += (x - fr[a - 1].x) * (ry - fr[a - 1].y);
        }
        after += (xnext - x) * (ry - y);
        area += after - before;
        /* replace fr[a..e) by p */
        int removed = e - a;
        if (removed != 1)
            memmove(fr + a + 1, fr + e, (size_t)(k - e) * sizeof *fr);
        fr[a].x = x;
        fr[a].y = y;
        k += 1 - removed;
    }
    vol += area * (r[2] - zlast);
    free(fr);
    return vol;
}

/* Context for sorting rows on their last objective. */
typedef struct row {
    const double *p;
    int m;
} row;

static int last_cmp(const void *va, const void *vb) {
    const row *a = va, *b = vb;
    double x = a->p[a->m - 1], y = b->p[b->m - 1];
    return (x > y) - (x < y);
}

/* Hypervolume of n rows (inside the box) of m >= 1 objectives. NaN on no memory. */
static double hv_rows(int n, int m, const double *const *rows, const double *r) {
    if (n == 0) return 0.0;
    if (m == 1) {
        double best = rows[0][0];
        for (int i = 1; i < n; i++)
            if (rows[i][0] < best) best = rows[i][0];
        return r[0] - best;
    }
    if (m == 2) return area2_rows(n, rows, r[0], r[1]);
    if (m == 3) {
        pt3 *p = malloc((size_t)n * sizeof *p);
        if (!p) return NAN;
        for (int i = 0; i < n; i++) {
            p[i].x = rows[i][0];
            p[i].y = rows[i][1];
            p[i].z = rows[i][2];
        }
        double v = volume3(n, p, r);
        free(p);
        return v;
    }
    /* HSO: slices between successive values of the last objective; each slab is the
     * (m-1)-volume of the points at or below it times its thickness. */
    row *s = malloc((size_t)n * sizeof *s);
    const double **sub = malloc((size_t)n * sizeof *sub);
    if (!s || !sub) {
        free(s);
        free(sub);
        return NAN;
    }
    for (int i = 0; i < n; i++) {
        s[i].p = rows[i];
        s[i].m = m;
    }
    qsort(s, (size_t)n, sizeof *s, last_cmp);
    double vol = 0.0;
    for (int i = 0; i < n; i++) {
        sub[i] = s[i].p;
        double znext = i + 1 < n ? s[i + 1].p[m - 1] : r[m - 1];
        double dz = znext - s[i].p[m - 1];
        if (dz <= 0) continue;
        double a = hv_rows(i + 1, m - 1, sub, r);
        if (isnan(a)) {
            vol = NAN;
            break;
        }
        vol += a * dz;
    }
    free(s);
    free(sub);
    return vol;
}

double tn_pareto_hv(int n, int m, const double *f, const double *ref) {
    if (m < 1) return NAN;
    if (n <= 0) return 0.0;
    const double **rows = malloc((size_t)n * sizeof *rows);
    if (!rows) return NAN;
    int k = 0;
    for (int i = 0; i < n; i++) {
        const double *p = f + (size_t)i * m;
        int inside = 1;
        for (int j = 0; j < m && inside; j++) inside = p[j] < ref[j];
        if (inside) rows[k++] = p;
    }
    double v = hv_rows(k, m, rows, ref);
    free(rows);
    return v;
}
