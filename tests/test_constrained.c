/* A constrained study end to end ([study] constraints = velocity_cms>=0 power_mW<=500 on a quick
 * study): every design on the final front is feasible by simulation, infeasible designs are
 * stored as simulated with their violation, report and plot name the constraints, a run killed
 * part way and resumed ends with the same files; an optimizer that cannot honour constraints
 * (built for ABI 2.0, or nlopt with an algorithm that takes none) is refused with status 2
 * before anything is written. */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <jansson.h>

#include <tentacle/host/constraints.h>

#include "testutil.h"

#define QUICK "--set sampler.levels=3 --set model.t_end=5 --set active.batch=8 --set active.max_iterations=4 " \
              "--set active.patience=2 --set active.verify=6 --set surrogate.hidden='12 12' --set surrogate.max_epochs=150 " \
              "--set optimizer.population=32 --set optimizer.generations=25 --set study.progress=false"
#define CONS "--set 'study.constraints=velocity_cms>=0 power_mW<=500'"

static void run_study(const char *dir, const char *extra) {
    char cmd[4096], *err = NULL;
    snprintf(cmd, sizeof cmd, "%s run " QUICK " " CONS " %s -o %s", TN_TEST_BIN, extra, dir);
    int rc = tt_run(cmd, NULL, &err);
    ck_assert_msg(rc == 0, "%s: %d: %s", cmd, rc, err);
    free(err);
}

/* The index of a header's column in a CSV's first line, or -1. */
static int column(const char *csv, const char *name) {
    int col = 0;
    size_t n = strlen(name);
    for (const char *p = csv; *p && *p != '\n'; col++) {
        const char *e = p + strcspn(p, ",\n");
        if ((size_t)(e - p) == n && strncmp(p, name, n) == 0) return col;
        p = *e == ',' ? e + 1 : e;
    }
    return -1;
}

/* The value in column col of a CSV line. */
static double field(const char *line, int col) {
    for (int c = 0; c < col; c++) line = strchr(line, ',') + 1;
    return strtod(line, NULL);
}

static char *read_in(const char *dir, const char *name) {
    char p[2048];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    char *t = tt_read_file(p);
    ck_assert_msg(t != NULL, "no %s", p);
    return t;
}

/* Every row of pareto.csv meets velocity >= 0 and power <= 500 by its simulated outputs, and
 * the count matches summary.json's verified_feasible. */
static int check_front(const char *dir) {
    char *csv = read_in(dir, "pareto.csv");
    int cv = column(csv, "velocity_cms_sim"), cp = column(csv, "power_mW_sim");
    ck_assert_msg(cv >= 0 && cp >= 0, "%s", csv);
    int rows = 0;
    for (char *line = strchr(csv, '\n'); line && line[1]; line = strchr(line + 1, '\n')) {
        double v = field(line + 1, cv), p = field(line + 1, cp);
        ck_assert_msg(v >= 0 && p <= 500, "front row %d infeasible by simulation: velocity %g, power %g", rows, v, p);
        rows++;
    }
    free(csv);
    return rows;
}

START_TEST(constrained_study_end_to_end) {
    char ref[1024], dir[1024], cmd[4096];
    snprintf(ref, sizeof ref, "%s", tt_tmpdir("con_ref"));
    run_study(ref, "");
    int rows = check_front(ref);
    ck_assert_int_ge(rows, 1);
    /* summary.json: the constraints and how many verified designs really are feasible */
    char p[2048];
    snprintf(p, sizeof p, "%s/summary.json", ref);
    json_error_t je;
    json_t *s = json_load_file(p, 0, &je);
    ck_assert_ptr_nonnull(s);
    json_t *c0 = json_array_get(json_object_get(s, "constraints"), 0);
    ck_assert_str_eq(json_string_value(json_object_get(c0, "output")), "velocity_cms");
    ck_assert_str_eq(json_string_value(json_object_get(c0, "op")), ">=");
    ck_assert(json_real_value(json_object_get(c0, "value")) == 0.0);
    long vf = (long)json_integer_value(json_object_get(s, "verified_feasible"));
    long nv = (long)json_integer_value(json_object_get(s, "verified"));
    ck_assert_int_eq(vf, rows);
    ck_assert_int_le(vf, nv);
    /* the best designs are feasible ones */
    for (size_t j = 0; j < 2; j++) {
        json_t *out = json_object_get(json_array_get(json_object_get(s, "best"), j), "outputs");
        ck_assert(json_real_value(json_object_get(out, "velocity_cms")) >= 0);
        ck_assert(json_real_value(json_object_get(out, "power_mW")) <= 500);
    }
    json_decref(s);
    /* samples.csv: a violation column, infeasible designs stored as simulated ("ok"), and the
     * violation is what the outputs give */
    char *csv = read_in(ref, "samples.csv");
    int cv = column(csv, "velocity_cms"), cp = column(csv, "power_mW"), cx = column(csv, "violation");
    ck_assert_int_eq(cx, column(csv, "efficiency") + 1); /* after the model's last output */
    int infeasible = 0;
    for (char *line = strchr(csv, '\n'); line && line[1]; line = strchr(line + 1, '\n')) {
        double v = field(line + 1, cv), pw = field(line + 1, cp), x = field(line + 1, cx);
        double want = (v < 0 ? -v : 0) + (pw > 500 ? pw - 500 : 0);
        ck_assert_msg(x == want || fabs(x - want) <= 1e-12 * fabs(want), "violation %.17g, expected %.17g", x, want);
        if (x > 0) {
            infeasible++;
            ck_assert_ptr_nonnull(strstr(line, ",ok,"));
        }
    }
    ck_assert_int_gt(infeasible, 0);
    free(csv);
    /* report and plot */
    char *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s report %s", TN_TEST_BIN, ref);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    ck_assert_msg(strstr(out, "Table 3: best feasible design per objective (simulated; velocity [cm/s] >= 0, power [mW] <= 500)"),
                  "%s", out);
    ck_assert_msg(strstr(out, "Table 4: feasible Pareto front statistics (simulated front designs; velocity [cm/s] >= 0, power [mW] <= 500)"),
                  "%s", out);
    char want[128];
    snprintf(want, sizeof want, "feasible by simulation: %ld of %ld verified front designs\n", vf, nv);
    ck_assert_msg(strstr(out, want), "%s", out);
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "%s plot %s", TN_TEST_BIN, ref);
    ck_assert_int_eq(tt_run(cmd, NULL, NULL), 0);
    snprintf(p, sizeof p, "%s/figures/fig5.svg", ref);
    char *svg = tt_read_file(p);
    ck_assert_ptr_nonnull(svg);
    free(svg);
    /* killed part way twice, then resumed: the same files */
    snprintf(dir, sizeof dir, "%s", tt_tmpdir("con_kill"));
    const long delays_ms[] = { 1200, 900 };
    for (int round = 0; round < 2; round++) {
        pid_t pid = fork();
        if (pid == 0) {
            snprintf(cmd, sizeof cmd, "exec %s run " QUICK " " CONS " -o %s %s >/dev/null 2>&1", TN_TEST_BIN, dir,
                     round ? "--resume" : "");
            execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
            _exit(127);
        }
        struct timespec ts = { delays_ms[round] / 1000, (delays_ms[round] % 1000) * 1000000L };
        nanosleep(&ts, NULL);
        kill(pid, SIGKILL);
        waitpid(pid, NULL, 0);
    }
    run_study(dir, "--resume");
    const char *names[] = { "pareto.csv", "sweeps.csv" };
    for (int i = 0; i < 2; i++) {
        char *a = read_in(ref, names[i]), *b = read_in(dir, names[i]);
        ck_assert_msg(strcmp(a, b) == 0, "%s differs after the kills and --resume", names[i]);
        free(a);
        free(b);
    }
    ck_assert_int_eq(check_front(dir), rows);
}
END_TEST

/* The shipped three-objective constrained study (examples/studies/efficiency.ini: thrust,
 * velocity and efficiency under a servo's torque and speed limits, nsga3), made small: it runs
 * end to end, every design of its final front meets both limits by its simulated outputs, and a
 * run killed part way and resumed ends with the same front and sweeps. */
#define EFF "-c " TN_TEST_SOURCE_DIR "/../examples/studies/efficiency.ini --set sampler.levels=3 --set model.t_end=5 " \
            "--set active.batch=8 --set active.max_iterations=3 --set active.verify=8 --set surrogate.hidden='12 12' " \
            "--set surrogate.max_epochs=150 --set optimizer.population=40 --set optimizer.generations=20 " \
            "--set optimizer.archive=60 --set study.progress=false"

static int check_limits(const char *dir) {
    char *csv = read_in(dir, "pareto.csv");
    int ct = column(csv, "peak_torque_Nm_sim"), cs = column(csv, "peak_speed_rads_sim"), ce = column(csv, "efficiency_sim");
    ck_assert_msg(ct >= 0 && cs >= 0 && ce >= 0, "%s", csv);
    int rows = 0;
    for (char *line = strchr(csv, '\n'); line && line[1]; line = strchr(line + 1, '\n')) {
        double t = field(line + 1, ct), v = field(line + 1, cs);
        ck_assert_msg(t <= 1.108 && v <= 5.24, "front row %d breaks the servo's limits: %g N m, %g rad/s", rows, t, v);
        rows++;
    }
    free(csv);
    return rows;
}

START_TEST(three_objective_constrained_study) {
    char ref[1024], dir[1024], cmd[4096], *err = NULL;
    snprintf(ref, sizeof ref, "%s", tt_tmpdir("eff_ref"));
    snprintf(cmd, sizeof cmd, "%s run " EFF " -o %s", TN_TEST_BIN, ref);
    ck_assert_msg(tt_run(cmd, NULL, &err) == 0, "%s: %s", cmd, err);
    free(err);
    int rows = check_limits(ref);
    ck_assert_int_ge(rows, 1);
    snprintf(cmd, sizeof cmd, "%s report %s", TN_TEST_BIN, ref);
    char *out = NULL;
    ck_assert_int_eq(tt_run(cmd, &out, NULL), 0);
    ck_assert_msg(strstr(out, "peak_torque [N m] <= 1.108, peak_speed [rad/s] <= 5.24"), "%s", out);
    ck_assert_msg(strstr(out, "  efficiency "), "%s", out);
    free(out);
    snprintf(cmd, sizeof cmd, "%s plot %s", TN_TEST_BIN, ref);
    ck_assert_int_eq(tt_run(cmd, NULL, NULL), 0);
    snprintf(dir, sizeof dir, "%s", tt_tmpdir("eff_kill"));
    pid_t pid = fork();
    if (pid == 0) {
        snprintf(cmd, sizeof cmd, "exec %s run " EFF " -o %s >/dev/null 2>&1", TN_TEST_BIN, dir);
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    struct timespec ts = { 1, 0 };
    nanosleep(&ts, NULL);
    kill(pid, SIGKILL);
    waitpid(pid, NULL, 0);
    snprintf(cmd, sizeof cmd, "%s run " EFF " -o %s --resume", TN_TEST_BIN, dir);
    err = NULL;
    ck_assert_msg(tt_run(cmd, NULL, &err) == 0, "%s: %s", cmd, err);
    free(err);
    const char *names[] = { "pareto.csv", "sweeps.csv" };
    for (int i = 0; i < 2; i++) {
        char *a = read_in(ref, names[i]), *b = read_in(dir, names[i]);
        ck_assert_msg(strcmp(a, b) == 0, "%s differs after the kill and --resume", names[i]);
        free(a);
        free(b);
    }
    ck_assert_int_eq(check_limits(dir), rows);
}
END_TEST

/* Exit 2, nothing on stdout, the message on stderr, and no output folder made. */
static void refused(const char *extra, const char *msg) {
    char cmd[4096], dir[1024], *out = NULL, *err = NULL;
    snprintf(dir, sizeof dir, "%s/out", tt_tmpdir("con_refused"));
    snprintf(cmd, sizeof cmd, "%s run --plugin-path %s/abi --set sampler.levels=3 %s -o %s", TN_TEST_BIN, TN_TEST_FIXTURE_DIR,
             extra, dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    ck_assert_msg(strstr(err, msg) != NULL, "expected: %s\ngot: %s", msg, err);
    ck_assert_str_eq(out, "");
    struct stat sb;
    ck_assert_msg(stat(dir, &sb) != 0, "%s was created", dir);
    free(out);
    free(err);
}

START_TEST(refuses_optimizers_without_constraints) {
    refused("--set optimizer.plugin=fx-opt20 " CONS,
            "[study] constraints = velocity_cms>=0 power_mW<=500: the optimizer 'fx-opt20' (built for plugin ABI 2.0) does not "
            "handle constraints (it has no 'constraints' op, ABI 2.2) and would ignore them");
    refused("--set optimizer.plugin=nlopt --set optimizer.local=bobyqa " CONS,
            "[optimizer]: nlopt: local = bobyqa (NLopt's ");
    refused("--set optimizer.plugin=nlopt --set optimizer.global=mlsl " CONS, "global = mlsl (NLopt's ");
    /* without constraints the same plugin is accepted */
    char cmd[4096], *out = NULL;
    snprintf(cmd, sizeof cmd, "%s config --plugin-path %s/abi --set optimizer.plugin=fx-opt20", TN_TEST_BIN, TN_TEST_FIXTURE_DIR);
    ck_assert_int_eq(tt_run(cmd, &out, NULL), 0);
    ck_assert_ptr_nonnull(strstr(out, "constraints = \n"));
    free(out);
}
END_TEST

/* g's sign and the violation on fixed values; the formatted list reads back; refusals. */
START_TEST(constraint_values) {
    static const tn_output_desc outs[] = { { "thrust_mN", "mN", 1 }, { "velocity_cms", "cm/s", 1 }, { "power_mW", "mW", 0 } };
    tn_context *ctx = tn_context_new(1);
    tn_constraints c;
    ck_assert_int_eq(tn_constraints_resolve(ctx, outs, 3, "power_mW<=400, velocity_cms>=2.5 power_mW>=-1", &c), 0);
    ck_assert_int_eq(c.n, 3);
    ck_assert(c.out[0] == 2 && c.upper[0] && c.value[0] == 400 && c.out[1] == 1 && !c.upper[1] && c.value[1] == 2.5);
    const double y[3] = { 1000, 2.0, 450 }, ok[3] = { 1000, 2.5, 400 };
    double g[3];
    tn_constraints_g(&c, y, g);
    ck_assert(g[0] == 50 && g[1] == 0.5 && g[2] == -451);
    ck_assert(tn_constraints_violation(&c, y) == 50.5);
    ck_assert(tn_constraints_violation(&c, ok) == 0);  /* on the bounds: met */
    const double bad[3] = { 1000, NAN, 0 };
    ck_assert(isinf(tn_constraints_violation(&c, bad)));
    char buf[256];
    tn_constraints_format(&c, buf, sizeof buf);
    ck_assert_str_eq(buf, "power_mW<=400 velocity_cms>=2.5 power_mW>=-1");
    tn_constraints back;
    ck_assert_int_eq(tn_constraints_resolve(ctx, outs, 3, buf, &back), 0);
    ck_assert(back.n == 3 && back.value[2] == -1 && !back.upper[2]);
    ck_assert_int_eq(tn_constraints_resolve(ctx, outs, 3, "", &c), 0);
    ck_assert_int_eq(c.n, 0);
    ck_assert(tn_constraints_violation(&c, y) == 0);
    static const struct { const char *list, *msg; } refusals[] = {
        { "power<=1", "'power<=1': the model has no output 'power' (outputs: thrust_mN, velocity_cms, power_mW)" },
        { "power_mW=1", "'power_mW=1': expected OUTPUT<=VALUE or OUTPUT>=VALUE" },
        { "<=1", "'<=1': expected OUTPUT<=VALUE or OUTPUT>=VALUE" },
        { "power_mW<=", "'power_mW<=': the bound '' is not a number" },
        { "power_mW>=nan", "'power_mW>=nan': the bound nan is not finite" },
        { "power_mW<=0x1p-1", "'power_mW<=0x1p-1': the bound 0x1p-1 is not a decimal number" },
        { "power_mW<=1 power_mW<=2", "'power_mW<=2': output 'power_mW' is bounded with <= twice" },
    };
    for (size_t i = 0; i < sizeof refusals / sizeof refusals[0]; i++) {
        ck_assert_int_eq(tn_constraints_resolve(ctx, outs, 3, refusals[i].list, &c), TN_ERR_INVALID);
        ck_assert_msg(strstr(tn_errmsg(ctx), refusals[i].msg), "%s: %s", refusals[i].list, tn_errmsg(ctx));
    }
    tn_context_free(ctx);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("constrained");
    TCase *tc = tcase_create("constrained");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, constrained_study_end_to_end);
    tcase_add_test(tc, refuses_optimizers_without_constraints);
    tcase_add_test(tc, three_objective_constrained_study);
    suite_add_tcase(s, tc);
    TCase *tv = tcase_create("values");
    tcase_add_test(tv, constraint_values);
    suite_add_tcase(s, tv);
    return s;
}

TT_MAIN(suite)
