/* The torque at the base pivot O from the chain's angular-momentum balance (base_torque.h).
 * Four passes, so that the two with the arithmetic vectorise: the segments' tangential and
 * normal accelerations, the joints' positions and accelerations by prefix sums, each segment's
 * moment about O, and their sum. Every value is computed by the same operations, in the same
 * order, as one loop over the segments would: the sums run from the base to the tip. */
#include "base_torque.h"

#include <math.h>

/* Element-wise passes in AVX2 or AVX-512 too (chosen at load time); the build contracts no
 * multiply-add (-std=c11), so each clone rounds as the others. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define BT_WIDE __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define BT_WIDE
#endif

/* r x v in the sense of theta (e = (-cos theta, sin theta), n = (sin theta, cos theta)). */
static inline double cross(double rx, double ry, double vx, double vy) { return ry * vx - rx * vy; }

/* Segment i's centre acceleration relative to its joint, over L/2: alpha n - omega^2 e. */
BT_WIDE static void rel_accel(int n, const double *restrict cs, const double *restrict sn,
                           const double *restrict y, const double *restrict alpha,
                           double *restrict tx, double *restrict ty) {
    for (int i = 0; i < n; i++) {
        const double c = cs[i], s = sn[i], w = y[2 * i + 1], al = alpha[i];
        tx[i] = al * s - w * w * -c;
        ty[i] = al * c - w * w * s;
    }
}

/* Each segment's term of tau_O: I alpha + m (r x a) - (r x F) + M_hydro, with r and a its
 * centre's position and acceleration from the joint's (px, py, qx, qy). */
BT_WIDE static void moments(const tent_eqs *e, const double *restrict y, const double *restrict tx,
                         const double *restrict ty, const double *restrict px,
                         const double *restrict py, const double *restrict qx,
                         const double *restrict qy, double *restrict term) {
    const int n = e->n;
    const double h = 0.5 * e->L, rho = e->p.rho_water, cd = e->p.cd;
    const double *restrict cs = e->cs, *restrict sn = e->sn, *restrict al = e->alpha,
                           *restrict Uv = e->U, *restrict Wv = e->W, *restrict a = e->a,
                           *restrict ma = e->ma, *restrict cm = e->cm, *restrict I = e->I,
                           *restrict m = e->m;
    for (int i = 0; i < n; i++) {
        const double c = cs[i], s = sn[i], w = y[2 * i + 1], U = Uv[i], W = Wv[i];
        const double ex = -c, ey = s, nx = s, ny = c;
        double rx = px[i] + h * ex, ry = py[i] + h * ey;
        double ax = qx[i] + h * tx[i], ay = qy[i] + h * ty[i];
        double P = ax * nx + ay * ny; /* MODEL.md's P_i: the normal acceleration */
        /* the water's force: drag along n, the added mass's reaction -d/dt(ma U n) with
         * dU/dt = P - omega W and dn/dt = -omega e */
        double D = -0.5 * rho * cd * a[i] * U * fabs(U);
        double Fn = D - ma[i] * (P - w * W), Fe = ma[i] * U * w;
        double Fx = Fn * nx + Fe * ex, Fy = Fn * ny + Fe * ey;
        double Mh = cm[i] * w * fabs(U);
        term[i] = I[i] * al[i] + m[i] * cross(rx, ry, ax, ay) - cross(rx, ry, Fx, Fy) + Mh;
    }
}

double tent_base_torque(const tent_eqs *e, const double *y) {
    const int n = e->n;
    const double L = e->L;
    double *tx = e->bt, *ty = tx + n, *px = ty + n, *py = px + n, *qx = py + n, *qy = qx + n,
           *term = qy + n;
    rel_accel(n, e->cs, e->sn, y, e->alpha, tx, ty);
    /* joint i's position (joint 0 is O) and acceleration */
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    for (int i = 0; i < n; i++) {
        px[i] = x0;
        py[i] = y0;
        qx[i] = x1;
        qy[i] = y1;
        x0 += L * -e->cs[i];
        y0 += L * e->sn[i];
        x1 += L * tx[i];
        y1 += L * ty[i];
    }
    moments(e, y, tx, ty, px, py, qx, qy, term);
    double tau = 0;
    for (int i = 0; i < n; i++) tau += term[i];
    return tau;
}
