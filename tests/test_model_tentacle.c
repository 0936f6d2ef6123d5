/* The `tentacle` model: MODEL.md's checks (A -> 0, the rigid symmetric limit, the n = 1 damped
 * rotor, halving the tolerances, the added-mass impulse), its Jacobian against differences,
 * the actuation outputs (the accumulation, the motor's torque tau_O by hand, the rigid rotor
 * about the pivot, the one-segment energy balance, the forward efficiency, the servo) and
 * `tentacle simulate` on the command line. The equations are compiled in. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/instance.h>
#include <tentacle/integrator.h>
#include <tentacle/model.h>
#include <tentacle/host/registry.h>
#include <tentacle/waveform.h>

#include "../plugins/model/tentacle/actuation.c"
#include "../plugins/model/tentacle/base_torque.c"
#include "../plugins/model/tentacle/servo.c"
#include "../plugins/model/tentacle/tentacle_eqs.c"
#include "testutil.h"

static tn_registry *reg;
static tn_context *ctx;

static void setup(void) {
    ctx = tn_context_new(1);
    reg = tn_registry_new();
    ck_assert_int_gt(tn_registry_scan(reg, ctx, TN_TEST_PLUGIN_DIR), 0);
}
static void teardown(void) {
    tn_registry_free(reg);
    tn_context_free(ctx);
}

static const tent_params DEFAULTS = { 1000, 1070, 4.25e4, 8.0e3, 0.10, 0.05, 2.0, 1.0,
                                      0.020, 0.005, 0.025, 0.5, 0.01, TENT_THRUST_ALL };

typedef struct drv {
    tent_eqs e;
    tn_instance *wave;
    tn_waveform_ref w;
} drv;

static int drv_rhs(void *u, double t, const double *y, double *ydot) {
    drv *d = u;
    double b[3];
    d->w.ops->eval(d->w.self, t, b);
    tent_rhs(&d->e, b, y, ydot);
    return 0;
}
static int drv_jac(void *u, double t, const double *y, const double *f, double *J, int ld) {
    drv *d = u;
    double b[3];
    (void)f;
    d->w.ops->eval(d->w.self, t, b);
    tent_jac(&d->e, b, y, J, ld);
    return 0;
}

/* Integrates the design to t_end; y (2n + 3) holds the final state. */
static void simulate(const tent_params *p, double l, double c, const char *wname, double f, double A,
                     double t_end, double rtol, double *y) {
    drv d;
    memset(&d, 0, sizeof d);
    ck_assert_int_eq(tent_build(&d.e, p, l, c), 0);
    const tn_plugin_desc *wd = tn_registry_find(reg, TN_KIND_WAVEFORM, wname);
    ck_assert_int_eq(tn_instance_create(ctx, wd, NULL, &d.wave), 0);
    d.w.ops = d.wave->ops;
    d.w.self = d.wave->state;
    double v[2] = { f, A };
    ck_assert_int_eq(d.w.ops->setup(d.wave->state, ctx, v), 0);
    int n = d.e.n;
    double b[3];
    d.w.ops->eval(d.w.self, 0, b);
    memset(y, 0, (size_t)(2 * n + 3) * sizeof *y);
    for (int i = 0; i < n; i++) y[2 * i] = b[0];
    char rt[32], at[32];
    snprintf(rt, sizeof rt, "%g", rtol);
    snprintf(at, sizeof at, "%g", rtol / 100);
    const char *kv[] = { "rtol", rt, "atol", at, NULL };
    tn_instance *in = NULL;
    ck_assert_int_eq(tn_instance_create(ctx, tn_registry_find(reg, TN_KIND_INTEGRATOR, "cvode-bdf"), kv, &in), 0);
    const tn_integrator_ops *ops = in->ops;
    tn_ode ode = { 2 * n + 3, &d, drv_rhs, drv_jac, 2, 3, 0, 0 };
    tn_integ_stats st;
    int r = ops->solve(in->state, ctx, &ode, 0.0, y, 1, &t_end, NULL, NULL, &st);
    ck_assert_msg(r == 0, "%s", tn_errmsg(ctx));
    tn_instance_free(in);
    tn_instance_free(d.wave);
    tent_free(&d.e);
}

START_TEST(geometry) {
    tent_eqs e;
    memset(&e, 0, sizeof e);
    ck_assert_int_eq(tent_segments(0.0625, 0.025), 3); /* 2.5 rounds away from zero */
    ck_assert_int_eq(tent_segments(0.01, 0.025), 1);
    ck_assert_int_eq(tent_build(&e, &DEFAULTS, 0.1, 0.5), 0);
    ck_assert_int_eq(e.n, 4);
    /* segment 1: frustum from 20 to 16.25 mm over 25 mm */
    double d0 = 0.020, d1 = 0.01625, L = 0.025;
    tt_assert_rel(e.m[0], 1070 * M_PI * L / 12 * (d0 * d0 + d0 * d1 + d1 * d1), 1e-12);
    tt_assert_rel(e.I[0], e.m[0] * L * L / 12, 1e-12);
    double dm = 0.5 * (d0 + d1), J = M_PI * pow(dm, 4) / 64;
    tt_assert_rel(e.k[0], 3 * 4.25e4 * J / (4 * L), 1e-12);
    /* c = 0.5 of 0.1 m: the centres at 12.5 and 37.5 mm are stiff, 62.5 and 87.5 soft */
    tt_assert_rel(e.b[1], 0.10, 1e-12);
    tt_assert_rel(e.b[2], 0.05, 1e-12);
    tt_assert_close(e.k[4], 0.0, 0);
    tt_assert_rel(e.ma[0], 1000 * M_PI * dm * dm / 4 * L, 1e-12);
    tent_free(&e);
}
END_TEST

/* The features (tn_model_ops.features): u[0] wraps exactly where the segments' count steps,
 * u[1] is the stiff fraction tent_build makes, and their values at known designs. */
static int stiff_count(const tent_eqs *e) {
    int k = 0;
    for (int i = 0; i < e->n; i++) k += e->b[i] == DEFAULTS.b_stiff;
    return k;
}

START_TEST(features_wrap_where_the_outputs_step) {
    double u[2] = { -1, -1 };
    ck_assert_int_eq(tent_features(0.025, 0.2, 0.5, 2, u), 2);
    tt_assert_close(u[0], 0.5, 1e-12); /* 8 segments, l mid-way */
    tt_assert_close(u[1], 0.5, 0);     /* 4 of 8 stiff */
    ck_assert_int_eq(tent_features(0.025, 0.1875, 0.0, 2, u), 2);
    tt_assert_close(u[0], 0.0, 1e-12); /* 7.5 rounds up to 8: the phase restarts */
    tt_assert_close(u[1], 0.0, 0);
    ck_assert_int_eq(tent_features(0.025, 0.005, 1.0, 0, NULL), 2); /* the count only */
    ck_assert_int_eq(tent_features(0.025, 0.005, 1.0, 2, u), 2);
    tt_assert_close(u[0], 0.0, 0); /* 1 segment of 0.2: clamped */
    tt_assert_close(u[1], 1.0, 0);
    tent_eqs e;
    memset(&e, 0, sizeof e);
    int wraps = 0, pn = 0;
    double prev = 0;
    for (int i = 0; i <= 4000; i++) { /* l from 0.1 to 0.6 m at c = 0.37 */
        double l = 0.1 + 0.5 * i / 4000.0;
        ck_assert_int_eq(tent_features(0.025, l, 0.37, 2, u), 2);
        ck_assert(u[0] >= 0 && u[0] <= 1);
        int n = tent_segments(l, 0.025);
        if (i > 0) {
            ck_assert_msg((n != pn) == (u[0] < prev), "l = %.6f: n %d -> %d, phase %g -> %g", l, pn, n, prev, u[0]);
            wraps += u[0] < prev;
        }
        pn = n;
        prev = u[0];
    }
    ck_assert_int_eq(wraps, 20); /* 4 to 24 segments */
    int steps = 0, pk = 0;
    for (int i = 0; i <= 2400; i++) { /* c from 0 to 1 at l = 0.3 m (12 segments), the ties included */
        double c = i / 2400.0;
        ck_assert_int_eq(tent_build(&e, &DEFAULTS, 0.3, c), 0);
        ck_assert_int_eq(tent_features(0.025, 0.3, c, 2, u), 2);
        int k = stiff_count(&e);
        ck_assert_msg(u[1] == (double)k / 12, "c = %.6f: %d stiff, feature %.17g", c, k, u[1]);
        steps += i > 0 && k != pk;
        pk = k;
    }
    ck_assert_int_eq(steps, 12);
    tent_free(&e);
}
END_TEST

START_TEST(jacobian_against_differences) {
    tent_eqs e;
    memset(&e, 0, sizeof e);
    tent_build(&e, &DEFAULTS, 0.2, 0.3);
    int n = e.n, N = 2 * n + 3;
    double y[64], f0[64], f1[64], f2[64], J[64 * 64], b[3] = { 0.3, 1.5, -2.0 };
    for (int i = 0; i < n; i++) {
        y[2 * i] = 0.3 + 0.1 * sin(i + 1.0);
        y[2 * i + 1] = 1.0 + 0.5 * cos(2.0 * i);
    }
    y[2 * n] = 0.05;
    y[2 * n + 1] = y[2 * n + 2] = 0.0;
    memset(J, 0, sizeof J);
    tent_jac(&e, b, y, J, N);
    tent_rhs(&e, b, y, f0);
    /* every row but v's and Q_T's (the thrust's dependence is left out on purpose) matches
     * central differences; of v's row, the drag's derivative in v */
    for (int j = 0; j < N; j++) {
        double h = 1e-5 * fmax(1.0, fabs(y[j])), s = y[j];
        y[j] = s + h; tent_rhs(&e, b, y, f1);
        y[j] = s - h; tent_rhs(&e, b, y, f2);
        y[j] = s;
        for (int i = 0; i < N; i++) {
            if (i == 2 * n + 1 || (i == 2 * n && j != 2 * n)) continue;
            double fd = (f1[i] - f2[i]) / (2 * h), an = J[j * N + i];
            ck_assert_msg(fabs(fd - an) <= 1e-4 * fmax(1.0, fabs(fd)),
                          "J[%d][%d] = %g, differences %g", i, j, an, fd);
        }
    }
    tent_free(&e);
}
END_TEST

START_TEST(zero_amplitude) {
    tent_params p = DEFAULTS;
    double y[64];
    simulate(&p, 0.3, 0.5, "sine", 1.0, 1e-9, 5.0, 1e-6, y);
    int n = tent_segments(0.3, 0.025);
    tt_assert_close(y[2 * n + 1], 0.0, 1e-15); /* Q_T */
    tt_assert_close(y[2 * n], 0.0, 1e-15);     /* v */
    /* and the same design with A = 60 does move */
    simulate(&p, 0.3, 0.5, "sine", 1.0, 60, 5.0, 1e-6, y);
    ck_assert(fabs(y[2 * n + 1]) > 1e-4);
}
END_TEST

START_TEST(rigid_symmetric) {
    /* c = 1 with a very stiff, very damped material: the tentacle turns as a rigid rod; a sine
     * is symmetric in time, so the mean thrust over whole periods vanishes; the sawtooth's not */
    tent_params p = DEFAULTS;
    p.e_stiff = 1e9;
    p.b_stiff = 10;
    double y[64];
    int n = tent_segments(0.3, 0.025);
    simulate(&p, 0.3, 1.0, "sawtooth", 1.0, 60, 10.0, 1e-7, y);
    double saw = y[2 * n + 1] / 10.0;
    simulate(&p, 0.3, 1.0, "sine", 1.0, 60, 10.0, 1e-7, y);
    double sine = y[2 * n + 1] / 10.0;
    ck_assert_msg(fabs(saw) > 1e-3, "sawtooth mean thrust %g N", saw);
    ck_assert_msg(fabs(sine) < 1e-2 * fabs(saw), "sine mean thrust %g N vs sawtooth %g N", sine, saw);
}
END_TEST

START_TEST(damped_rotor) {
    /* n = 1, no water: I theta'' + b theta' + k theta = k theta0 + b omega0 with the sine
     * theta0 = A/2 (1 + sin wt); the solution: the particular one plus two exponentials */
    tent_params p = DEFAULTS;
    p.cd = 0;
    p.ca = 0;
    p.b_stiff = 1e-5; /* lightly damped, so that the transient shows */
    double l = 0.025, f = 2.0, A = 40, t_end = 0.1;
    tent_eqs e;
    memset(&e, 0, sizeof e);
    tent_build(&e, &p, l, 1.0);
    ck_assert_int_eq(e.n, 1);
    double I = e.I[0], k = e.k[0], b = e.b[0], w = 2 * M_PI * f, a = 0.5 * A * M_PI / 180;
    tent_free(&e);
    /* particular: a + a Im(H e^{iwt}), H = (k + i b w) / (k - I w^2 + i b w) */
    double hr, hi;
    {
        double nr = k, ni = b * w, dr = k - I * w * w, di = b * w, dd = dr * dr + di * di;
        hr = (nr * dr + ni * di) / dd;
        hi = (ni * dr - nr * di) / dd;
    }
    /* theta_p = a + a (hr sin wt + hi cos wt) */
    double thp0 = a + a * hi, omp0 = a * hr * w;
    /* homogeneous: roots of I s^2 + b s + k (complex here: underdamped) */
    double sr = -b / (2 * I), si = sqrt(4 * I * k - b * b) / (2 * I);
    double c1 = a - thp0;                  /* theta(0) = a */
    double c2 = (0.0 - omp0 - sr * c1) / si; /* omega(0) = 0 */
    double th = a + a * (hr * sin(w * t_end) + hi * cos(w * t_end))
              + exp(sr * t_end) * (c1 * cos(si * t_end) + c2 * sin(si * t_end));
    double y[8];
    simulate(&p, l, 1.0, "sine", f, A, t_end, 1e-9, y);
    tt_assert_close(y[0], th, 1e-6);
    tt_assert_close(y[3], 0.0, 1e-15); /* no water, no thrust */
}
END_TEST

START_TEST(halving_tolerances) {
    tent_params p = DEFAULTS;
    double y1[64], y2[64];
    int n = tent_segments(0.4, 0.025);
    simulate(&p, 0.4, 0.4, "sawtooth", 0.5, 60, 10.0, 1e-6, y1);
    simulate(&p, 0.4, 0.4, "sawtooth", 0.5, 60, 10.0, 5e-7, y2);
    tt_assert_rel(y2[2 * n + 1], y1[2 * n + 1], 1e-3); /* mean thrust */
    tt_assert_rel(y2[2 * n + 2], y1[2 * n + 2], 1e-3); /* mean velocity */
}
END_TEST

START_TEST(added_mass_impulse) {
    /* the added-mass thrust integrates to minus the change of the forward impulse */
    tent_params p = DEFAULTS;
    p.thrust_terms = TENT_THRUST_ADDED_MASS;
    double y[64];
    /* the quadrature of the stiff added-mass force converges slowly with the tolerance
     * (relative error 1e-1, 5e-4, 6e-5 at rtol 1e-6, 1e-8, 1e-10): check at 1e-10 */
    simulate(&p, 0.35, 0.6, "sawtooth", 1.3, 90, 2.3, 1e-10, y);
    tent_eqs e;
    memset(&e, 0, sizeof e);
    tent_build(&e, &p, 0.35, 0.6);
    double b[3] = { 0, 0, 0 };
    double g_end = tent_impulse(&e, b, y); /* the impulse at t = 0 is 0 (omega = 0) */
    int n = e.n;
    ck_assert(fabs(g_end) > 1e-4);
    tt_assert_rel(y[2 * n + 1], -g_end, 3e-4);
    tent_free(&e);
}
END_TEST

static char *run_cli(const char *args, int *rc, char **err) {
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s simulate %s", TN_TEST_BIN, args);
    char *out = NULL;
    *rc = tt_run(cmd, &out, err);
    return out;
}

START_TEST(cli_simulate) {
    int rc;
    char *err = NULL, *out = run_cli("--set model.t_end=2 l=0.4 c=0.4 f=0.5 A=60 --json", &rc, &err);
    ck_assert_msg(rc == 0, "rc %d: %s", rc, err ? err : "");
    ck_assert_ptr_nonnull(strstr(out, "\"thrust_mN\""));
    ck_assert_ptr_nonnull(strstr(out, "\"status\": \"ok\""));
    ck_assert_ptr_nonnull(strstr(out, "\"jac_evals\""));
    free(out); free(err); err = NULL;
    out = run_cli("l=0.4 c=0.4 f=0.5", &rc, &err);
    ck_assert_int_eq(rc, 2);
    ck_assert_msg(err && strstr(err, "missing design variable A"), "%s", err ? err : "");
    free(out); free(err); err = NULL;
    out = run_cli("l=0.7 c=0.4 f=0.5 A=60", &rc, &err);
    ck_assert_int_eq(rc, 2);
    ck_assert_msg(err && strstr(err, "l = 0.7") && strstr(err, "[0.1, 0.6]"), "%s", err ? err : "");
    free(out); free(err); err = NULL;
    out = run_cli("--set integrator.max_steps=10 l=0.4 c=0.4 f=0.5 A=60", &rc, &err);
    ck_assert_int_eq(rc, 1);
    ck_assert_msg(err && strstr(err, "CV_TOO_MUCH_WORK"), "%s", err ? err : "");
    free(out); free(err); err = NULL;
    const char *dir = tt_tmpdir("simulate_series");
    char args[1024];
    snprintf(args, sizeof args, "--set model.t_end=1 l=0.2 c=0.5 f=1 A=30 --timeseries %s/ts.csv", dir);
    out = run_cli(args, &rc, &err);
    ck_assert_msg(rc == 0, "%s", err ? err : "");
    char path[1100];
    snprintf(path, sizeof path, "%s/ts.csv", dir);
    char *csv = tt_read_file(path);
    ck_assert_ptr_nonnull(csv);
    ck_assert_msg(strncmp(csv, "t,theta_base,theta_tip,tip_x,tip_y,thrust,velocity\n", 50) == 0, "%.80s", csv);
    int lines = 0;
    for (char *c = csv; *c; c++) lines += *c == '\n';
    ck_assert_int_eq(lines, 1 + 1000); /* header and 1000 rows for one second */
    free(csv); free(out); free(err);
}
END_TEST

/* The mean thrust printed by `simulate --json` with the given settings. */
static double cli_thrust(const char *args) {
    int rc;
    char *err = NULL, *out = run_cli(args, &rc, &err);
    ck_assert_msg(rc == 0, "%s: rc %d: %s", args, rc, err ? err : "");
    const char *p = strstr(out, "\"thrust_mN\": ");
    ck_assert_ptr_nonnull(p);
    double v = strtod(p + strlen("\"thrust_mN\": "), NULL);
    free(out);
    free(err);
    return v;
}

/* A design whose mean thrust (2.49e-3 mN, cvode-bdf at rtol 1e-10, atol 1e-12) integrates to
 * a Q_T of 1.5e-7 N s: at the paper's atol 1e-6 the quadrature is hardly controlled and the
 * mean is off by a factor of three; the quadratures' own atol brings it within 5 %, while the
 * state keeps the paper's tolerances. */
START_TEST(quadrature_tolerance) {
    const double ref = 2.49328e-3;
    double plain = cli_thrust("l=0.1 c=0 f=0.1 A=20 --json");
    double tight = cli_thrust("--set integrator.atol_quadrature=1e-11 l=0.1 c=0 f=0.1 A=20 --json");
    ck_assert_msg(fabs(plain - ref) > 1.0 * ref, "plain %g", plain);
    tt_assert_rel(tight, ref, 0.05);
    /* the same with arkode-dirk, which reads the same option */
    double dirk = cli_thrust("--set integrator.plugin=arkode-dirk --set integrator.atol_quadrature=1e-11 "
                             "l=0.1 c=0 f=0.1 A=20 --json");
    tt_assert_rel(dirk, ref, 0.05);
}
END_TEST

/* An output printed by `simulate --json` with the given settings. */
static double cli_output(const char *args, const char *name) {
    int rc;
    char *err = NULL, *out = run_cli(args, &rc, &err), key[64];
    ck_assert_msg(rc == 0, "%s: rc %d: %s", args, rc, err ? err : "");
    snprintf(key, sizeof key, "\"%s\": ", name);
    const char *p = strstr(out, key);
    ck_assert_msg(p != NULL, "no %s in %s", name, out);
    double v = strtod(p + strlen(key), NULL);
    free(out);
    free(err);
    return v;
}

/* The accumulation on its own: P = cos^2 t over [0.5, 0.5 + 2 pi] (mean 1/2, positive part the
 * same), sampled at uneven times, with a rejected step (a sample later replaced by an earlier
 * time) and samples outside the window; a sign change inside a piece (P = t - 1 on [0, 2]:
 * mean 0, positive part 1/4). */
START_TEST(actuation_accumulation) {
    tent_act a;
    double out[4], ta = 0.5, te = 0.5 + 2 * M_PI;
    tent_act_start(&a, ta, te);
    for (double t = 0; t < te + 0.01; t += 1e-3 * (1.5 + sin(7 * t))) {
        tent_act_sample(&a, t + 0.004, 99.0, 99.0); /* a step that is rejected... */
        tent_act_sample(&a, t, 2 * cos(t), 0.5 * cos(t)); /* ...and redone shorter */
    }
    tent_act_finish(&a, out);
    tt_assert_close(out[0], 0.5, 2e-6);
    tt_assert_close(out[1], 0.5, 2e-6);
    tt_assert_close(out[2], 2.0, 1e-5);
    tt_assert_close(out[3], 0.5, 1e-5);
    tent_act_start(&a, 0, 2);
    tent_act_sample(&a, 0, -1, 1);
    tent_act_sample(&a, 2, 1, 1);
    tent_act_sample(&a, 3, 5, 5); /* commits the node at 2; the piece beyond is outside */
    tent_act_sample(&a, 1, 7, 7); /* before the committed node: ignored */
    tent_act_finish(&a, out);
    tt_assert_close(out[0], 0.0, 1e-15);
    tt_assert_close(out[1], 0.25, 1e-15);
}
END_TEST

/* A rigid rotor with damping only: one segment (l = 0.025 m, uniform 20 mm), no water, a
 * negligible spring (e_stiff = 1e-3 Pa) and damper b to the base, the base on a sine theta_0 =
 * a (1 + sin wt). The segment turns about the pivot O, so the torque there is that of its
 * inertia about O, tau_O = I_O alpha_1 with I_O = I + m (L/2)^2 (= 4 I, a uniform rod). In the
 * steady state theta_1 = H theta_0 with H = (k + i b w) / (k - I w^2 + i b w) (MODEL.md's
 * alpha_1, whose inertia is I), so tau_O has the phasor -I_O w^2 H a and
 *   <tau_O omega_0> = (1/2) Re(tau_O conj(i w a)) = (I_O / I) (b/2) (a w)^2 (I w)^2 / (b^2 + (I w)^2)
 * (k -> 0): I_O / I times the damper's dissipation, since tau_O = (I_O / I) x joint 1's moment.
 * The positive part of P = c + d cos(2wt + phi) is (c acos(-c/d) + sqrt(d^2 - c^2)) / pi, the
 * peak |tau_O| = |tau_O|, the peak speed a w. A wrong sign of the torque makes the mean
 * negative, a wrong factor (the inertia about the centre only: the factor 4) moves it. */
START_TEST(actuation_rigid_rotor) {
    const char *set = "--set model.cd=0 --set model.ca=0 --set model.e_stiff=1e-3 --set model.b_stiff=5e-6 "
                      "--set model.d_tip=0.02 --set model.t_end=8 --set model.average_from=4 "
                      "--set waveform.plugin=sine --set integrator.rtol=1e-8 --set integrator.atol=1e-10 "
                      "--set 'design.l=0.01 0.6' l=0.025 c=1 f=2 A=40 --json";
    tent_params p = DEFAULTS;
    p.cd = p.ca = 0;
    p.e_stiff = 1e-3;
    p.b_stiff = 5e-6;
    p.d_tip = 0.02;
    tent_eqs e;
    memset(&e, 0, sizeof e);
    tent_build(&e, &p, 0.025, 1.0);
    ck_assert_int_eq(e.n, 1);
    double I = e.I[0], k = e.k[0], b = e.b[0], w = 2 * M_PI * 2, a = 20 * M_PI / 180;
    double IO = I + e.m[0] * 0.25 * e.L * e.L;
    tt_assert_rel(IO, 4 * I, 1e-15);
    tent_free(&e);
    ck_assert(k < 1e-3 * b * w); /* the spring is negligible beside the damper */
    /* complex arithmetic by hand: D = k - I w^2 + i b w, H = (k + i b w) / D */
    double dr = k - I * w * w, di = b * w, dd = dr * dr + di * di;
    double hr = (k * dr + b * w * di) / dd, hi = (b * w * dr - k * di) / dd; /* H */
    double tr = -IO * w * w * a * hr, ti = -IO * w * w * a * hi;           /* tau_O's phasor */
    double W = a * w, mean = 0.5 * ti * W; /* (1/2) Re(tau conj(i W)) */
    double closed = (IO / I) * 0.5 * b * W * W * (I * w) * (I * w) / (b * b + (I * w) * (I * w));
    tt_assert_rel(mean, closed, 1e-5); /* the phasor and the formula of docs/model.md agree */
    double amp = sqrt(tr * tr + ti * ti), d = 0.5 * amp * W;
    double pos = (mean * acos(-mean / d) + sqrt(d * d - mean * mean)) / M_PI;
    tt_assert_rel(cli_output(set, "power_act_mW"), 1e3 * mean, 1e-4);
    tt_assert_rel(cli_output(set, "power_pos_mW"), 1e3 * pos, 1e-3);
    tt_assert_rel(cli_output(set, "peak_torque_Nm"), amp, 1e-5);
    tt_assert_rel(cli_output(set, "peak_speed_rads"), W, 1e-9);
    tt_assert_close(cli_output(set, "efficiency"), 0.0, 0.0); /* no water, no thrust */
}
END_TEST

/* tau_O at a state by hand: one segment at rest at theta = 0 (along -x) turning at omega with
 * acceleration alpha, in water: U = (L/2) omega, the drag D = -(1/2) rho cd a U |U| along n at
 * L/2 from O, the added mass's normal force -ma P (P = (L/2) alpha) and its tangential one
 * ma U omega (along e, through O: no moment), the moment M = cm omega |U|:
 *   tau_O = (I + m L^2/4) alpha - (L/2)(D - ma P) + M. */
START_TEST(base_torque_by_hand) {
    tent_eqs e;
    memset(&e, 0, sizeof e);
    tent_build(&e, &DEFAULTS, 0.025, 1.0);
    ck_assert_int_eq(e.n, 1);
    double y[5] = { 0.0, 3.0, 0, 0, 0 }, ydot[5], base[3] = { 0.2, 5.0, 0 };
    tent_rhs(&e, base, y, ydot);
    double L = e.L, al = ydot[1], U = 0.5 * L * 3.0, P = 0.5 * L * al;
    double D = -0.5 * 1000 * 2.0 * e.a[0] * U * fabs(U);
    double hand = (e.I[0] + 0.25 * e.m[0] * L * L) * al - 0.5 * L * (D - e.ma[0] * P) + e.cm[0] * 3.0 * fabs(U);
    tt_assert_rel(tent_base_torque(&e, y), hand, 1e-13);
    /* two segments, the second's centre at (L/2) e_2 + L e_1 and its acceleration's parts */
    tent_build(&e, &DEFAULTS, 0.05, 1.0);
    ck_assert_int_eq(e.n, 2);
    double z[7] = { 0.3, 2.0, -0.4, -1.0, 0, 0, 0 }, zd[7], bb[3] = { 0.5, 4.0, 0 };
    tent_rhs(&e, bb, z, zd);
    double tau = 0, Lh = 0.5 * e.L, Lf = e.L;
    double th[2] = { z[0], z[2] }, om[2] = { z[1], z[3] }, alv[2] = { zd[1], zd[3] };
    double jx = 0, jy = 0, qx = 0, qy = 0;
    for (int i = 0; i < 2; i++) { /* in components, from MODEL.md's U_i, W_i, P_i */
        double c = cos(th[i]), s = sin(th[i]);
        double Ui = (i ? Lf * om[0] * cos(th[1] - th[0]) : 0) + Lh * om[i];
        double Wi = i ? Lf * om[0] * sin(th[1] - th[0]) : 0;
        double Pi = (i ? Lf * (alv[0] * cos(th[1] - th[0]) + om[0] * om[0] * sin(th[1] - th[0])) : 0) + Lh * alv[i];
        double rx = jx - Lh * c, ry = jy + Lh * s;
        double ax = qx + Lh * (alv[i] * s + om[i] * om[i] * c), ay = qy + Lh * (alv[i] * c - om[i] * om[i] * s);
        double Di = -0.5 * 1000 * 2.0 * e.a[i] * Ui * fabs(Ui);
        double Fn = Di - e.ma[i] * (Pi - om[i] * Wi), Fe = e.ma[i] * Ui * om[i];
        double Fx = Fn * s - Fe * c, Fy = Fn * c + Fe * s;
        tt_assert_rel(ax * s + ay * c, Pi, 1e-12); /* the acceleration's normal part is P_i */
        tau += e.I[i] * alv[i] + e.m[i] * (ry * ax - rx * ay) - (ry * Fx - rx * Fy) + e.cm[i] * om[i] * fabs(Ui);
        jx -= Lf * c;
        jy += Lf * s;
        qx += Lf * (alv[i] * s + om[i] * om[i] * c);
        qy += Lf * (alv[i] * c - om[i] * om[i] * s);
    }
    tt_assert_rel(tent_base_torque(&e, z), tau, 1e-12);
    tent_free(&e);
}
END_TEST

/* The energy balance of one segment in water, with the work integrals as quadratures of the
 * test's own ODE (the model's state, then E_act, E_damp, E_fluid, E_corr). The segment turns
 * about O at omega_1, so tau_O omega_1 = d/dt((1/2) I_O omega_1^2) - F.v + M omega_1 exactly;
 * and tau_O = tau_J + m (L/2)^2 alpha_1 - (L/2) F.n (tau_J joint 1's moment, by MODEL.md's
 * alpha_1), so with dw = omega_0 - omega_1, tau_J dw = d/dt((1/2) k dtheta^2) + b dw^2:
 *   int tau_O omega_0 = [(1/2) I_O omega_1^2 + (1/2) k dtheta^2] + int b dw^2
 *                       + int (-F.v + M omega_1) + int (m (L/2)^2 alpha_1 - (L/2) F.n) dw.
 * The last term is where MODEL.md's segment (inertia I about its centre, no joint force) and
 * the chain about O differ; it vanishes as the joint stiffens (dw -> 0). With the stiff
 * silicone's damper (b = 0.1) it is under 1e-3 of the work, so the motor's mean power is the
 * damper's plus the water's; a wrong sign of the fluid forces' moment in tau_O moves the mean
 * by 2 <F.v>, most of it. */
typedef struct edrv {
    drv d;
} edrv;
static int edrv_rhs(void *u, double t, const double *y, double *ydot) {
    edrv *q = u;
    tent_eqs *e = &q->d.e;
    double b[3];
    q->d.w.ops->eval(q->d.w.self, t, b);
    tent_rhs(e, b, y, ydot);
    double tau = tent_base_torque(e, y);
    double L = e->L, w1 = y[1], al = ydot[1], dw = b[1] - w1;
    double U = 0.5 * L * w1, P = 0.5 * L * al; /* W = 0 for one segment */
    double D = -0.5 * e->p.rho_water * e->p.cd * e->a[0] * U * fabs(U), Fn = D - e->ma[0] * P;
    ydot[5] = tau * b[1];
    ydot[6] = e->b[0] * dw * dw;
    ydot[7] = -0.5 * L * w1 * Fn + e->cm[0] * w1 * fabs(U) * w1;
    ydot[8] = (e->m[0] * 0.25 * L * L * al - 0.5 * L * Fn) * dw;
    return 0;
}
static int edrv_jac(void *u, double t, const double *y, const double *f, double *J, int ld) {
    return drv_jac(&((edrv *)u)->d, t, y, f, J, ld);
}
static double obs_y[2][9];
static int edrv_obs(void *u, int k, double t, const double *y) {
    (void)u;
    (void)t;
    memcpy(obs_y[k], y, sizeof obs_y[k]);
    return 0;
}

START_TEST(base_torque_energy) {
    edrv q;
    memset(&q, 0, sizeof q);
    tent_params p = DEFAULTS;
    p.d_tip = 0.02;
    ck_assert_int_eq(tent_build(&q.d.e, &p, 0.025, 1.0), 0);
    ck_assert_int_eq(q.d.e.n, 1);
    ck_assert_int_eq(tn_instance_create(ctx, tn_registry_find(reg, TN_KIND_WAVEFORM, "sine"), NULL, &q.d.wave), 0);
    q.d.w.ops = q.d.wave->ops;
    q.d.w.self = q.d.wave->state;
    double fa[2] = { 2.0, 40.0 }, b0[3], y[9] = { 0 };
    ck_assert_int_eq(q.d.w.ops->setup(q.d.wave->state, ctx, fa), 0);
    q.d.w.ops->eval(q.d.w.self, 0, b0);
    y[0] = b0[0];
    const char *kv[] = { "rtol", "1e-11", "atol", "1e-14", NULL };
    tn_instance *in = NULL;
    ck_assert_int_eq(tn_instance_create(ctx, tn_registry_find(reg, TN_KIND_INTEGRATOR, "cvode-bdf"), kv, &in), 0);
    const tn_integrator_ops *ops = in->ops;
    tn_ode ode = { 9, &q, edrv_rhs, edrv_jac, 2, 3, 0, 0 };
    tn_integ_stats st;
    double tout[2] = { 4.0, 8.0 }; /* 8 whole periods of the 2 Hz sine */
    ck_assert_msg(ops->solve(in->state, ctx, &ode, 0.0, y, 2, tout, edrv_obs, NULL, &st) == 0, "%s", tn_errmsg(ctx));
    tn_instance_free(in);
    const tent_eqs *e = &q.d.e;
    double IO = e->I[0] + 0.25 * e->m[0] * e->L * e->L, ends[2];
    for (int k = 0; k < 2; k++) {
        double bk[3];
        q.d.w.ops->eval(q.d.w.self, tout[k], bk);
        double dth = bk[0] - obs_y[k][0];
        ends[k] = 0.5 * IO * obs_y[k][1] * obs_y[k][1] + 0.5 * e->k[0] * dth * dth;
    }
    double span = tout[1] - tout[0], E[4];
    for (int i = 0; i < 4; i++) E[i] = (obs_y[1][5 + i] - obs_y[0][5 + i]) / span;
    double stored = (ends[1] - ends[0]) / span;
    /* the exact balance, within the integration's error */
    tt_assert_rel(E[0], stored + E[1] + E[2] + E[3], 1e-6);
    /* in this consistent (stiff-joint) case: <tau_O omega_0> = <b dw^2> + <fluid power> */
    ck_assert_msg(fabs(E[3]) < 1e-3 * E[0] && fabs(stored) < 1e-3 * E[0], "corr %g, stored %g of %g", E[3],
                  stored, E[0]);
    tt_assert_rel(E[0], E[1] + E[2], 2e-3);
    ck_assert_msg(E[2] > 0.9 * E[0], "the water takes %g of %g", E[2], E[0]);
    tent_free(&q.d.e);
    tn_instance_free(q.d.wave);
}
END_TEST

/* The efficiency is a forward one: <T> <v> / <max(P, 0)> only when the mean thrust and the mean
 * velocity are both positive. A backward swimmer with a negative thrust has a positive
 * power_mW (0.29 of power_pos_mW here, which the old ratio reported), one with a positive
 * thrust a negative velocity: both 0. A forward one: the ratio, well below 1 now that the
 * motor pays for the water's work (it was 11.2 with joint 1's moment). */
START_TEST(efficiency_forward_only) {
    const char *back = "--set model.t_end=20 l=0.6 c=0 f=0.01 A=135 --json";
    ck_assert_double_lt(cli_output(back, "thrust_mN"), -0.5);
    ck_assert_double_lt(cli_output(back, "velocity_cms"), -0.4);
    ck_assert_double_gt(cli_output(back, "power_mW"), 0.25 * cli_output(back, "power_pos_mW"));
    tt_assert_close(cli_output(back, "efficiency"), 0.0, 0.0);
    const char *slip = "--set model.t_end=20 l=0.6 c=0 f=3 A=135 --json";
    ck_assert_double_gt(cli_output(slip, "thrust_mN"), 1000);
    ck_assert_double_lt(cli_output(slip, "velocity_cms"), -2);
    tt_assert_close(cli_output(slip, "efficiency"), 0.0, 0.0);
    const char *fwd = "--set model.t_end=20 l=0.35 c=0.6 f=1.3 A=90 --json";
    double eta = cli_output(fwd, "efficiency");
    tt_assert_rel(eta, cli_output(fwd, "power_mW") / cli_output(fwd, "power_pos_mW"), 1e-9);
    tt_assert_rel(eta, 0.02822569311, 1e-9);
}
END_TEST

/* The servo: with limits far beyond what the design needs (and a negligible rotor) the outputs
 * converge to the ideal motor's; with real limits the torque stays within max_torque and the
 * speed within max_speed, and the thrust drops (to -0.25 mN from 1352 mN here: with tau_O as
 * its load, 0.01 N m barely moves the tentacle in water; 42 % with joint 1's moment). */
START_TEST(servo_limits) {
    const char *d = "--set model.t_end=4 --set integrator.rtol=1e-7 --set integrator.atol=1e-9 "
                    "l=0.35 c=0.6 f=1.3 A=90 --json";
    char args[1024];
    const char *names[] = { "thrust_mN", "velocity_cms", "power_act_mW", "power_pos_mW", "peak_torque_Nm",
                            "peak_speed_rads" };
    const double rel[] = { 2e-3, 2e-3, 2e-3, 2e-3, 2e-3, 1e-5 };
    double ideal[6];
    for (int i = 0; i < 6; i++) ideal[i] = cli_output(d, names[i]);
    snprintf(args, sizeof args, "--set model.max_torque=1e6 --set model.max_speed=1e6 "
             "--set model.motor_inertia=1e-9 %s", d);
    for (int i = 0; i < 6; i++) tt_assert_rel(cli_output(args, names[i]), ideal[i], rel[i]);
    snprintf(args, sizeof args, "--set model.max_torque=0.01 --set model.max_speed=10 %s", d);
    double torque = cli_output(args, "peak_torque_Nm"), speed = cli_output(args, "peak_speed_rads");
    ck_assert_msg(ideal[4] > 0.012 && torque <= 0.01 * (1 + 1e-12), "peak torque %g (ideal %g)", torque, ideal[4]);
    ck_assert_msg(ideal[5] > 12 && speed <= 10 * (1 + 1e-3), "peak speed %g (ideal %g)", speed, ideal[5]);
    ck_assert_double_lt(cli_output(args, "thrust_mN"), 0.7 * ideal[0]);
}
END_TEST

/* The servo's Jacobian (tentacle.c's jac with a limit set) against central differences of its
 * rhs, through the plugin, in each of the servo's regimes: tracking freely, at the speed bound,
 * at the torque limit. The rows of v and Q_T are left out (the thrust's dependence, as above). */
static void servo_jacobian(const char *max_torque, const char *max_speed, double thb, double wb,
                           int mode) {
    const char *kv[] = { "max_torque", max_torque, "max_speed", max_speed, NULL };
    tn_instance *mi = NULL, *wi = NULL;
    ck_assert_int_eq(tn_instance_create(ctx, tn_registry_find(reg, TN_KIND_MODEL, "tentacle"), kv, &mi), 0);
    ck_assert_int_eq(tn_instance_create(ctx, tn_registry_find(reg, TN_KIND_WAVEFORM, "sine"), NULL, &wi), 0);
    const tn_waveform_ops *wo = wi->ops;
    const tn_model_ops *mo = mi->ops;
    double fa[2] = { 1.0, 60.0 }, lc[2] = { 0.15, 0.5 }, t = 0.1;
    ck_assert_int_eq(wo->setup(wi->state, ctx, fa), 0);
    tn_waveform_ref w = { wo, wi->state };
    tn_ode_shape sh;
    memset(&sh, 0, sizeof sh);
    ck_assert_int_eq(mo->setup(mi->state, ctx, lc, w, &sh), 0);
    int N = sh.neq, n = (N - 5) / 2;
    ck_assert_int_eq(N, 2 * 6 + 5); /* the servo's pair first */
    double y[64], f0[64], f1[64], f2[64], J[64 * 64], ref[3];
    wo->eval(wi->state, t, ref);
    y[0] = thb;
    y[1] = wb;
    for (int i = 0; i < n; i++) {
        y[2 + 2 * i] = ref[0] - 0.05 * (i + 1);
        y[3 + 2 * i] = 0.3 * cos(i + 1.0);
    }
    y[2 * n + 2] = 0.05;
    y[2 * n + 3] = y[2 * n + 4] = 0.0;
    /* the regime at y, from the law itself */
    tent_servo sv = { strtod(max_torque, NULL), strtod(max_speed, NULL), 1e-5, 2 * M_PI * 20 };
    tent_eqs e;
    memset(&e, 0, sizeof e);
    tent_build(&e, &DEFAULTS, 0.15, 0.5);
    double acc;
    int md;
    double bs[3] = { thb, wb, 0 }, fs[64];
    tent_rhs(&e, bs, y + 2, fs);
    tent_servo_torque(&sv, ref, thb, wb, tent_base_torque(&e, y + 2), &acc, &md); /* its load: tau_O */
    tent_free(&e);
    ck_assert_int_eq(md, mode);
    memset(J, 0, sizeof J);
    ck_assert_int_eq(mo->jac(mi->state, t, y, f0, J, N), 0);
    for (int j = 0; j < N; j++) {
        double h = 1e-6 * fmax(1.0, fabs(y[j])), s = y[j];
        y[j] = s + h; mo->rhs(mi->state, t, y, f1);
        y[j] = s - h; mo->rhs(mi->state, t, y, f2);
        y[j] = s;
        for (int i = 0; i < N; i++) {
            if (i == 2 * n + 3 || (i == 2 * n + 2 && j != 2 * n + 2)) continue;
            double fd = (f1[i] - f2[i]) / (2 * h), an = J[j * N + i];
            ck_assert_msg(fabs(fd - an) <= 1e-4 * fmax(1.0, fabs(fd)),
                          "mode %d: J[%d][%d] = %g, differences %g", mode, i, j, an, fd);
        }
    }
    tn_instance_free(mi);
    tn_instance_free(wi);
}

START_TEST(servo_jacobian_regimes) {
    double ref[3];
    tn_instance *wi = NULL;
    ck_assert_int_eq(tn_instance_create(ctx, tn_registry_find(reg, TN_KIND_WAVEFORM, "sine"), NULL, &wi), 0);
    const tn_waveform_ops *wo = wi->ops;
    double fa[2] = { 1.0, 60.0 };
    wo->setup(wi->state, ctx, fa);
    wo->eval(wi->state, 0.1, ref);
    tn_instance_free(wi);
    servo_jacobian("1e6", "0", ref[0] - 0.01, ref[1] - 0.1, TENT_SERVO_FREE);
    servo_jacobian("0", "1", ref[0] - 0.2, 0.9, TENT_SERVO_SPEED);
    servo_jacobian("1e-3", "0", ref[0] - 0.3, ref[1], TENT_SERVO_TORQUE);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("model_tentacle");
    TCase *tc = tcase_create("checks");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, geometry);
    tcase_add_test(tc, features_wrap_where_the_outputs_step);
    tcase_add_test(tc, jacobian_against_differences);
    tcase_add_test(tc, zero_amplitude);
    tcase_add_test(tc, rigid_symmetric);
    tcase_add_test(tc, damped_rotor);
    tcase_add_test(tc, halving_tolerances);
    tcase_add_test(tc, added_mass_impulse);
    tcase_add_test(tc, cli_simulate);
    tcase_add_test(tc, quadrature_tolerance);
    tcase_add_test(tc, actuation_accumulation);
    tcase_add_test(tc, actuation_rigid_rotor);
    tcase_add_test(tc, base_torque_by_hand);
    tcase_add_test(tc, base_torque_energy);
    tcase_add_test(tc, efficiency_forward_only);
    tcase_add_test(tc, servo_limits);
    tcase_add_test(tc, servo_jacobian_regimes);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
