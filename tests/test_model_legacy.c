/* `tentacle-legacy`: its geometry quirks and post-processing on hand-computed values, and a
 * short simulation through the plugin. The numerics are compiled in. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../plugins/model/tentacle/legacy_eqs.c"
#include "testutil.h"

static const leg_params P = { 1000, 1070, 4.25e4, 8.0e3, 0.10, 0.05, 2.0, 0.020, 0.005, 0.025 };

START_TEST(geometry) {
    ck_assert_int_eq(leg_segments(0.0625, 0.025), 2); /* 2.5 rounds half to even */
    ck_assert_int_eq(leg_segments(1.75, 0.5), 4);     /* 3.5 to even: 4 */
    leg_eqs e;
    memset(&e, 0, sizeof e);
    ck_assert_int_eq(leg_build(&e, &P, 0.1, 0.5), 0);
    ck_assert_int_eq(e.n, 4);
    tt_assert_rel(e.L, 0.02, 1e-14);                   /* l / (n + 1) */
    tt_assert_rel(e.dm[0], (0.020 + 0.01625) / 2, 1e-14); /* nodes spaced (d_tip - d_base) / n */
    tt_assert_rel(e.m[0], 1070 * M_PI * pow(e.dm[0] / 2, 2) * 0.02, 1e-12);
    /* x = c l / L = 2.5: segments 0, 1 stiff, segment 2 half and half, 3 soft */
    tt_assert_rel(e.b[1], 0.10, 1e-14);
    tt_assert_rel(e.b[2], 0.075, 1e-14);
    tt_assert_rel(e.b[3], 0.05, 1e-14);
    double J2 = M_PI * pow(e.dm[2], 4) / 64;
    tt_assert_rel(e.k[2], 0.5 * 3 * 4.25e4 * J2 / (4 * 0.02) + 0.5 * 3 * 8.0e3 * J2 / (4 * 0.02), 1e-12);
    leg_free(&e);
}
END_TEST

START_TEST(thrust_by_hand) {
    leg_eqs e;
    memset(&e, 0, sizeof e);
    leg_build(&e, &P, 0.1, 0.0);
    /* theta = 0.1, 0.2, 0.3, 0.4; omega = 1, 2, 4, 8: U = 0.02, 0.04, 0.08, 0.16;
     * numpy.gradient(U, 0.02) = (0.04-0.02)/0.02, (0.08-0.02)/0.04, (0.16-0.04)/0.04,
     * (0.16-0.08)/0.02 = 1, 1.5, 3, 4 */
    double y[8] = { 0.1, 1, 0.2, 2, 0.3, 4, 0.4, 8 };
    const double U[4] = { 0.02, 0.04, 0.08, 0.16 }, Pg[4] = { 1, 1.5, 3, 4 };
    double T = 0;
    for (int i = 0; i < 4; i++) {
        double a = M_PI * e.dm[i] * 0.02;
        T += (-0.5 * 1000 * 2.0 * a * U[i] * U[i] - 1000 * a * 0.02 * Pg[i]) * sin(y[2 * i]);
    }
    tt_assert_rel(leg_thrust(&e, y), T, 1e-12);
    leg_free(&e);
}
END_TEST

START_TEST(velocity_by_hand) {
    leg_eqs e;
    memset(&e, 0, sizeof e);
    leg_build(&e, &P, 0.1, 0.0);
    double m = e.mtot, q = 0.5 * 1000 * 2.0 * 0.1 * (0.020 + 0.005) / 2;
    tt_assert_rel(e.body_drag, q, 1e-14);
    const double T[4] = { 0.0, 0.01, -0.02, 0.03 }, dt = 0.5;
    double v[4] = { 0 };
    for (int k = 1; k < 4; k++) v[k] = v[k - 1] + dt * (T[k] - q * v[k - 1] * fabs(v[k - 1])) / m;
    double mT, mv;
    leg_means(&e, T, 4, dt, &mT, &mv);
    tt_assert_rel(mT, 0.005, 1e-14);
    tt_assert_rel(mv, (v[0] + v[1] + v[2] + v[3]) / 4, 1e-12);
    ck_assert(fabs(mv) > 1e-6);
    leg_free(&e);
}
END_TEST

START_TEST(cli_legacy) {
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s simulate --set model.plugin=tentacle-legacy --set model.t_end=1 "
             "--set model.samples=1000 --set integrator.max_step=1e-3 l=0.3 c=0.5 f=1 A=60 --json",
             TN_TEST_BIN);
    char *out = NULL, *err = NULL;
    int rc = tt_run(cmd, &out, &err);
    ck_assert_msg(rc == 0, "rc %d: %s", rc, err ? err : "");
    ck_assert_ptr_nonnull(strstr(out, "\"model\": \"tentacle-legacy\""));
    ck_assert_ptr_nonnull(strstr(out, "\"status\": \"ok\""));
    free(out);
    free(err);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("model_legacy");
    TCase *tc = tcase_create("legacy");
    tcase_add_test(tc, geometry);
    tcase_add_test(tc, thrust_by_hand);
    tcase_add_test(tc, velocity_by_hand);
    tcase_add_test(tc, cli_legacy);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
