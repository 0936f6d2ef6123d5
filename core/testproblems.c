/* ZDT1, ZDT2, ZDT3 and DTLZ2, with gradients, sampled true fronts and true hypervolumes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tentacle/pareto.h"
#include "tentacle/status.h"
#include "tentacle/host/testproblems.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

int tn_testproblem_init(tn_testproblem *tp, const char *name, int dim) {
    static const struct { const char *name; int id, nobj, defdim, mindim; } tab[] = {
        { "zdt1", TN_TP_ZDT1, 2, 30, 2 },
        { "zdt2", TN_TP_ZDT2, 2, 30, 2 },
        { "zdt3", TN_TP_ZDT3, 2, 30, 2 },
        { "dtlz2", TN_TP_DTLZ2, 3, 12, 3 },
    };
    memset(tp, 0, sizeof *tp);
    for (size_t t = 0; t < sizeof tab / sizeof tab[0]; t++) {
        if (!name || strcmp(name, tab[t].name) != 0) continue;
        if (dim == 0) dim = tab[t].defdim;
        if (dim < tab[t].mindim || dim > TN_TESTPROBLEM_MAXDIM) return TN_ERR_INVALID;
        tp->id = tab[t].id;
        tp->name = tab[t].name;
        tp->dim = dim;
        tp->nobj = tab[t].nobj;
        for (int i = 0; i < dim; i++) {
            tp->lo[i] = 0.0;
            tp->hi[i] = 1.0;
        }
        for (int j = 0; j < 3; j++) tp->ref[j] = 1.1;
        tp->problem.dim = dim;
        tp->problem.nobj = tp->nobj;
        tp->problem.lo = tp->lo;
        tp->problem.hi = tp->hi;
        tp->problem.eval = tn_testproblem_eval;
        tp->problem.user = tp;
        tp->problem.has_grad = 1;
        tp->problem.ref = tp->ref;
        return 0;
    }
    return TN_ERR_INVALID;
}

/* One ZDT point: f (2), and grad (2 x n) if not NULL. */
static void zdt(int id, int n, const double *x, double *f, double *grad) {
    double s = 0.0;
    for (int i = 1; i < n; i++) s += x[i];
    const double dg = 9.0 / (n - 1);
    double g = 1.0 + dg * s;
    double f1 = x[0], f2, d1, dgf; /* d1 = df2/dx1, dgf = df2/dg */
    double f1d = f1 > 1e-12 ? f1 : 1e-12; /* the slope of sqrt at 0 is infinite */
    switch (id) {
    case TN_TP_ZDT1:
        f2 = g - sqrt(f1 * g);
        d1 = -0.5 * sqrt(g / f1d);
        dgf = 1.0 - 0.5 * sqrt(f1 / g);
        break;
    case TN_TP_ZDT2:
        f2 = g - f1 * f1 / g;
        d1 = -2.0 * f1 / g;
        dgf = 1.0 + f1 * f1 / (g * g);
        break;
    default: { /* ZDT3 */
        double sn = sin(10.0 * M_PI * f1), cs = cos(10.0 * M_PI * f1);
        f2 = g - sqrt(f1 * g) - f1 * sn;
        d1 = -0.5 * sqrt(g / f1d) - sn - 10.0 * M_PI * f1 * cs;
        dgf = 1.0 - 0.5 * sqrt(f1 / g);
        break;
    }
    }
    f[0] = f1;
    f[1] = f2;
    if (grad) {
        double *g0 = grad, *g1 = grad + n;
        memset(grad, 0, 2 * (size_t)n * sizeof *grad);
        g0[0] = 1.0;
        g1[0] = d1;
        for (int i = 1; i < n; i++) g1[i] = dgf * dg;
    }
}

/* One DTLZ2 point with three objectives: f (3), and grad (3 x n) if not NULL. */
static void dtlz2(int n, const double *x, double *f, double *grad) {
    double g = 0.0;
    for (int i = 2; i < n; i++) g += (x[i] - 0.5) * (x[i] - 0.5);
    const double h = 0.5 * M_PI;
    double c0 = cos(h * x[0]), s0 = sin(h * x[0]), c1 = cos(h * x[1]), s1 = sin(h * x[1]);
    double r = 1.0 + g;
    f[0] = r * c0 * c1;
    f[1] = r * c0 * s1;
    f[2] = r * s0;
    if (grad) {
        memset(grad, 0, 3 * (size_t)n * sizeof *grad);
        double *a = grad, *b = grad + n, *c = grad + 2 * n;
        a[0] = -r * h * s0 * c1;
        a[1] = -r * h * c0 * s1;
        b[0] = -r * h * s0 * s1;
        b[1] = r * h * c0 * c1;
        c[0] = r * h * c0;
        for (int i = 2; i < n; i++) {
            double dgi = 2.0 * (x[i] - 0.5);
            a[i] = dgi * c0 * c1;
            b[i] = dgi * c0 * s1;
            c[i] = dgi * s0;
        }
    }
}

int tn_testproblem_eval(void *user, int n, const double *x, double *f, double *grad) {
    tn_testproblem *tp = user;
    const int d = tp->dim, m = tp->nobj;
    for (int k = 0; k < n; k++) {
        const double *xk = x + (size_t)k * d;
        double *gk = grad ? grad + (size_t)k * m * d : NULL;
        if (tp->id == TN_TP_DTLZ2) dtlz2(d, xk, f + (size_t)k * m, gk);
        else zdt(tp->id, d, xk, f + (size_t)k * m, gk);
    }
    tp->evals += n;
    return 0;
}

/* f2 on the ZDT front (g = 1). */
static double zdt_front_f2(int id, double f1) {
    switch (id) {
    case TN_TP_ZDT1: return 1.0 - sqrt(f1);
    case TN_TP_ZDT2: return 1.0 - f1 * f1;
    default: return 1.0 - sqrt(f1) - f1 * sin(10.0 * M_PI * f1);
    }
}

int tn_testproblem_front(const tn_testproblem *tp, int npts, double *f) {
    if (npts < 2) return TN_ERR_INVALID;
    if (tp->id == TN_TP_DTLZ2) {
        /* a triangular grid on the octant of the unit sphere, by the angles */
        int s = 1;
        while ((s + 1) * (s + 2) / 2 <= npts) s++;
        int k = 0;
        for (int i = 0; i < s; i++) {
            double t0 = s > 1 ? (double)i / (s - 1) : 0.0;
            for (int j = 0; j <= i; j++) {
                double t1 = i > 0 ? (double)j / i : 0.0;
                double a = 0.5 * M_PI * t0, b = 0.5 * M_PI * t1;
                f[3 * k + 0] = cos(a) * cos(b);
                f[3 * k + 1] = cos(a) * sin(b);
                f[3 * k + 2] = sin(a);
                k++;
            }
        }
        return k;
    }
    /* f1 increasing: a point is on the front when its f2 is below every earlier one */
    int k = 0;
    double best = INFINITY;
    for (int i = 0; i < npts; i++) {
        double f1 = (double)i / (npts - 1), f2 = zdt_front_f2(tp->id, f1);
        if (f2 < best) {
            f[2 * k] = f1;
            f[2 * k + 1] = f2;
            best = f2;
            k++;
        }
    }
    return k;
}

double tn_testproblem_true_hv(const tn_testproblem *tp, const double *ref) {
    if (!ref) ref = tp->ref;
    int big = 1;
    for (int j = 0; j < tp->nobj; j++) big = big && ref[j] >= 1.0;
    if (big) {
        if (tp->id == TN_TP_ZDT1) return ref[0] * ref[1] - 1.0 / 3.0;
        if (tp->id == TN_TP_ZDT2) return ref[0] * ref[1] - 2.0 / 3.0;
        if (tp->id == TN_TP_DTLZ2) return ref[0] * ref[1] * ref[2] - M_PI / 6.0;
    }
    int npts = tp->nobj == 2 ? 1000000 : 200000;
    double *f = malloc((size_t)npts * tp->nobj * sizeof *f);
    if (!f) return NAN;
    int k = tn_testproblem_front(tp, npts, f);
    double hv = k > 0 ? tn_pareto_hv(k, tp->nobj, f, ref) : NAN;
    free(f);
    return hv;
}
