/* [active] refine = N on Branin-Currin (no ODE, so a study takes seconds): the search on the
 * model reaches Branin's known minimum (0.397887357729738) and Currin's (at the corner x = (0,
 * 1): 3 (1 - exp(-1/2)) = 1.180408020862955) within 1e-4 in at most N simulations each, stored
 * under their own iterations; the same bits on 1 and 2 threads; a study killed (SIGKILL) in the
 * refine phase and resumed ends with the files of an uninterrupted one; a failed simulation is
 * stored with its reason and stops its search; refine = 0 adds nothing;
 * the combination with [study] constraints is refused with exit status 2 before anything is
 * written. refine_gaps: the widest gap of a fixed front, exactly; on Branin-Currin each gap search
 * targets the widest gap of the samples before it (computed here from the store) and the
 * hypervolume it reports is the store's; killed in a gap search and resumed, the same files;
 * refused without refine and with other than 2 objectives. refine_starts: the starts taken and
 * the budget kept. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>
#include <sqlite3.h>

#include "front_gaps.h"
#include "testutil.h"

#define BC "--set model.plugin=branin-currin --set waveform.plugin=none --set sampler.plugin=lhs " \
           "--set sampler.lhs.count=8 --set surrogate.plugin=gp --set optimizer.plugin=nsga2 " \
           "--set optimizer.nsga2.population=24 --set optimizer.nsga2.generations=20 " \
           "--set active.strategy=ehvi --set active.batch=4 --set active.max_iterations=100 " \
           "--set active.patience=100 --set active.verify=2 --set active.polish=false " \
           "--set active.hv_reference='18 6' --set active.hv_scale=1 --set active.acq_candidates=256 " \
           "--set active.budget=12 --set study.progress=false"

#define BRANIN_MIN 0.397887357729738
#define CURRIN_MIN 1.180408020862955

static void run_bc(const char *dir, const char *extra) {
    char cmd[4096], *err = NULL;
    snprintf(cmd, sizeof cmd, "%s run " BC " %s -o %s", TN_TEST_BIN, extra, dir);
    int rc = tt_run(cmd, NULL, &err);
    ck_assert_msg(rc == 0, "%s: %d: %s", cmd, rc, err);
    free(err);
}

/* The sorted dump of the samples' values (the designs' bits, outputs, status, iteration). */
static char *db_dump(const char *dir) {
    char cmd[4096], *out = NULL;
    snprintf(cmd, sizeof cmd, "sqlite3 %s/samples.db \"select iteration, hex(x), hex(f1), hex(f2), status from samples "
             "order by iteration, hex(x)\"", dir);
    ck_assert_int_eq(tt_run(cmd, &out, NULL), 0);
    ck_assert_ptr_nonnull(out);
    return out;
}

/* A file of the folder, its lines cut at the first wall-time column (samples.csv, history.csv:
 * wall_s is before the last column), or whole. */
static char *file_text(const char *dir, const char *name) {
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *t = tt_read_file(path);
    ck_assert_msg(t != NULL, "no %s", path);
    return t;
}

/* summary.json without its wall_s. */
static char *summary_text(const char *dir) {
    char *s = file_text(dir, "summary.json");
    char *w = strstr(s, "\"wall_s\"");
    ck_assert_ptr_nonnull(w);
    *w = 0;
    return s;
}

static void same_results(const char *a, const char *b, const char *what) {
    const char *names[] = { "pareto.csv", "sweeps.csv" };
    for (int i = 0; i < 2; i++) {
        char *x = file_text(a, names[i]), *y = file_text(b, names[i]);
        ck_assert_msg(strcmp(x, y) == 0, "%s differs %s", names[i], what);
        free(x);
        free(y);
    }
    char *x = db_dump(a), *y = db_dump(b);
    ck_assert_msg(strcmp(x, y) == 0, "samples.db differs %s", what);
    free(x);
    free(y);
    x = summary_text(a);
    y = summary_text(b);
    ck_assert_msg(strcmp(x, y) == 0, "summary.json differs %s", what);
    free(x);
    free(y);
}

/* summary.json's refined[j]: its best value and its simulations. */
static void refined(const char *dir, int j, const char *name, double *best, long *sims, long *iteration) {
    char path[2048];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    json_error_t e;
    json_t *root = json_load_file(path, 0, &e);
    ck_assert_msg(root != NULL, "%s: %s", path, e.text);
    json_t *o = json_array_get(json_object_get(root, "refined"), (size_t)j);
    ck_assert_ptr_nonnull(o);
    ck_assert_str_eq(json_string_value(json_object_get(o, "objective")), name);
    ck_assert_str_eq(json_string_value(json_object_get(o, "algorithm")), "bobyqa");
    *best = json_real_value(json_object_get(o, "best"));
    *sims = (long)json_integer_value(json_object_get(o, "simulations"));
    *iteration = (long)json_integer_value(json_object_get(o, "iteration"));
    json_decref(root);
}

START_TEST(reaches_known_minima) {
    char d[1024], q[256];
    snprintf(d, sizeof d, "%s", tt_tmpdir("refine_min"));
    run_bc(d, "--set active.refine=30");
    /* 8 + 4: the budget; the end's verification is iteration 3, the refinements 4 and 5 */
    double best;
    long sims, it;
    refined(d, 0, "f1", &best, &sims, &it);
    ck_assert_int_eq(it, 4);
    ck_assert_msg(fabs(best - BRANIN_MIN) < 1e-4, "Branin refined to %.10g, its minimum is %.10g", best, BRANIN_MIN);
    ck_assert_int_le(sims, 30);
    ck_assert_int_le(tt_db_long(d, "select count(*) from samples where iteration = 4"), 30);
    ck_assert_int_ge(tt_db_long(d, "select count(*) from samples where iteration = 4"), 10);
    ck_assert_double_eq_tol(tt_db_double(d, "select min(f1) from samples"), best, 1e-9);
    refined(d, 1, "f2", &best, &sims, &it);
    ck_assert_int_eq(it, 5);
    ck_assert_msg(fabs(best - CURRIN_MIN) < 1e-4, "Currin refined to %.10g, its minimum is %.10g", best, CURRIN_MIN);
    ck_assert_int_le(sims, 30);
    snprintf(q, sizeof q, "select count(*) from samples where iteration = 5");
    ck_assert_int_le(tt_db_long(d, q), 30);
    ck_assert_int_eq(tt_db_long(d, "select count(*) from samples where iteration > 5 or status != 0"), 0);
    /* summary.json's best designs are the refined ones */
    char *s = file_text(d, "summary.json");
    ck_assert_ptr_nonnull(strstr(s, "\"source\": \"refined\""));
    free(s);
}
END_TEST

START_TEST(threads_same_bits) {
    char a[1024], b[1024];
    snprintf(a, sizeof a, "%s", tt_tmpdir("refine_threads1"));
    snprintf(b, sizeof b, "%s", tt_tmpdir("refine_threads2"));
    run_bc(a, "--set active.refine=15 --set study.threads=1");
    run_bc(b, "--set active.refine=15 --set study.threads=2");
    same_results(a, b, "between 1 and 2 threads");
}
END_TEST

START_TEST(refine_zero_adds_nothing) {
    char d[1024];
    snprintf(d, sizeof d, "%s", tt_tmpdir("refine_zero"));
    run_bc(d, "--set active.refine=0");
    /* the budget's 12 and the verification's 2 at most (iteration 3) */
    ck_assert_int_eq(tt_db_long(d, "select max(iteration) from samples"), 3);
    char *s = file_text(d, "summary.json");
    ck_assert_ptr_null(strstr(s, "\"refined\""));
    free(s);
}
END_TEST

/* Killed as it reports the end of the first objective's search (the second's starts), then
 * resumed: the first search replays from the store, the second goes on; the same files. */
START_TEST(resume_after_kill_in_refine) {
    char ref[1024], dir[1024], cmd[4096];
    const char *opts = "--set active.refine=25";
    snprintf(ref, sizeof ref, "%s", tt_tmpdir("refine_ref"));
    snprintf(dir, sizeof dir, "%s", tt_tmpdir("refine_kill"));
    run_bc(ref, opts);
    snprintf(cmd, sizeof cmd, "%s run " BC " %s -o %s", TN_TEST_BIN, opts, dir);
    ck_assert_msg(tt_run_kill_at(cmd, "run: refined f1:"), "the study was not killed");
    /* killed in the refine phase: the first search's simulations stored, no summary yet */
    char path[2048];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    ck_assert_int_ne(access(path, F_OK), 0);
    long first = tt_db_long(dir, "select count(*) from samples where iteration = 4");
    ck_assert_int_gt(first, 10);
    ck_assert_int_lt(tt_db_long(dir, "select count(*) from samples"), tt_db_long(ref, "select count(*) from samples"));
    char *err = NULL;
    snprintf(cmd, sizeof cmd, "%s run " BC " %s --resume -o %s", TN_TEST_BIN, opts, dir);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 0);
    /* the first search took its simulations from the store: none new under iteration 4 */
    ck_assert_int_eq(tt_db_long(dir, "select count(*) from samples where iteration = 4"), first);
    ck_assert_ptr_nonnull(strstr(err, "run: refined f1:"));
    free(err);
    same_results(ref, dir, "after a kill in the refine phase and --resume");
}
END_TEST

START_TEST(refuses_constraints) {
    char d[1024], cmd[4096], *err = NULL;
    snprintf(d, sizeof d, "%s/never", tt_tmpdir("refine_cons"));
    snprintf(cmd, sizeof cmd, "%s run --set model.plugin=branin-currin --set waveform.plugin=none "
             "--set 'study.constraints=f1<=100' --set active.refine=10 -o %s", TN_TEST_BIN, d);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 2);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, "--set #4: [active] refine = 10 does not take [study] constraints (its search on the model "
                              "would ignore them; expected refine = 0 in a constrained study)"), "%s", err);
    free(err);
    struct stat st;
    ck_assert_int_ne(stat(d, &st), 0);  /* nothing written */
}
END_TEST

START_TEST(refuses_bobyqa_in_1d) {
    char d[1024], cmd[4096], *err = NULL;
    snprintf(d, sizeof d, "%s/never", tt_tmpdir("refine_1d"));
    snprintf(cmd, sizeof cmd, "%s run " BC " --set design.x1=0.5 --set active.refine=10 -o %s", TN_TEST_BIN, d);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 2);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, "[active] refine_algorithm = bobyqa needs at least 2 free design variables, and [design] "
                              "leaves 1 (expected cobyla, neldermead or sbplx)"), "%s", err);
    free(err);
    struct stat st;
    ck_assert_int_ne(stat(d, &st), 0);
}
END_TEST

/* cobyla where one variable is fixed: Branin's minimum along x1 = 0.5428 (its middle minimum's
 * x1, 15 x1 - 5 = pi) is the global one. */
START_TEST(cobyla_with_a_fixed_variable) {
    char d[1024];
    snprintf(d, sizeof d, "%s", tt_tmpdir("refine_fixed"));
    run_bc(d, "--set design.x1=0.5427728435726529 --set active.refine=20 --set active.refine_algorithm=cobyla");
    double best;
    long sims, it;
    char path[2048];
    snprintf(path, sizeof path, "%s/summary.json", d);
    json_error_t e;
    json_t *root = json_load_file(path, 0, &e);
    ck_assert_ptr_nonnull(root);
    json_t *o = json_array_get(json_object_get(root, "refined"), 0);
    ck_assert_str_eq(json_string_value(json_object_get(o, "algorithm")), "cobyla");
    best = json_real_value(json_object_get(o, "best"));
    sims = (long)json_integer_value(json_object_get(o, "simulations"));
    it = (long)json_integer_value(json_object_get(o, "iteration"));
    json_decref(root);
    ck_assert_int_eq(it, 4);
    ck_assert_int_le(sims, 20);
    ck_assert_msg(fabs(best - BRANIN_MIN) < 1e-4, "Branin refined to %.10g on x1 = 0.5428, its minimum is %.10g", best,
                  BRANIN_MIN);
    /* every stored design keeps x1 */
    ck_assert_int_eq(tt_db_long(d, "select count(*) from samples where x1 != 0.5427728435726529"), 0);
}
END_TEST

/* A failed simulation in a search is stored with its reason under the search's iteration, and
 * stops that search: the fault fixture's thrust_mN = l fails above l = 0.35, so the thrust
 * search from the best design (l = 0.35) fails at its first step up. */
START_TEST(failed_simulation_stops_the_search) {
    char d[1024], cmd[4096], *err = NULL;
    snprintf(d, sizeof d, "%s", tt_tmpdir("refine_fail"));
    snprintf(cmd, sizeof cmd,
             "%s run --plugin-path " TN_TEST_FIXTURE_DIR "/faults --set model.plugin=fx-faulty --set model.mode=fatal "
             "--set sampler.levels=3 --set study.progress=false --set active.batch=6 --set active.max_iterations=2 "
             "--set active.verify=4 --set surrogate.hidden=8 --set surrogate.max_epochs=50 --set optimizer.population=16 "
             "--set optimizer.generations=10 --set active.refine=10 -o %s", TN_TEST_BIN, d);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 0);
    ck_assert_ptr_nonnull(err);
    const char *line = strstr(err, "run: refined thrust_mN: 0.35 [mN] (+0 %) after ");
    ck_assert_msg(line && strstr(line, " counted as simulations (1 failed) in ") &&
                  strstr(line, "; a simulation failed (cvode-bdf failed with CV_RHSFUNC_FAIL"), "%s", err);
    free(err);
    /* iteration 4: the thrust search's simulations, the last failed with its reason: it
     * stopped there */
    ck_assert_int_le(tt_db_long(d, "select count(*) from samples where iteration = 4"), 2);
    ck_assert_int_eq(tt_db_long(d, "select max(id) from samples where iteration = 4"),
                     tt_db_long(d, "select id from samples where iteration = 4 and status != 0"));
    ck_assert_int_eq(tt_db_long(d, "select count(*) from samples where iteration = 4 and status != 0 and length(message) > 0 "
                                "and l > 0.35"), 1);
}
END_TEST

/* The widest gap of a fixed front: dominated points, repeats and points outside the reference
 * are left out; a tried corner is skipped; of equal areas the first wins; none left: 0. */
START_TEST(gap_pick_exact) {
    /* the staircase (1,9) (2,5) (4,4) (7,1): gaps of areas 4, 2 and 9 */
    const double f[] = { 4, 4, 1, 9, 3, 6, 7, 1, 2, 5, 8, 0.5, 2, 5, 0.5, 10 };
    const double ref[2] = { 8, 10 };
    double corner[2], tried[6] = { 0 };
    int a = -1, b = -1;
    ck_assert_int_eq(tn_front_gap_pick(8, f, ref, 0, tried, &a, &b, corner), 1);
    ck_assert_int_eq(a, 0);
    ck_assert_int_eq(b, 3);
    ck_assert(corner[0] == 7 && corner[1] == 4);
    tried[0] = 7;
    tried[1] = 4;
    ck_assert_int_eq(tn_front_gap_pick(8, f, ref, 1, tried, &a, &b, corner), 1);
    ck_assert_int_eq(a, 1);
    ck_assert_int_eq(b, 4);  /* the first of the two (2, 5) */
    ck_assert(corner[0] == 2 && corner[1] == 9);
    tried[2] = 2;
    tried[3] = 9;
    tried[4] = 4;
    tried[5] = 5;
    ck_assert_int_eq(tn_front_gap_pick(8, f, ref, 3, tried, &a, &b, corner), 0);
    /* equal areas: the first in the first objective's order */
    const double g[] = { 2, 0, 0, 2, 1, 1 };
    ck_assert_int_eq(tn_front_gap_pick(3, g, (const double[]){ 3, 3 }, 0, tried, &a, &b, corner), 1);
    ck_assert_int_eq(a, 1);
    ck_assert_int_eq(b, 2);
    ck_assert(corner[0] == 1 && corner[1] == 2);
    /* one point: no gap */
    ck_assert_int_eq(tn_front_gap_pick(1, g, (const double[]){ 3, 3 }, 0, tried, &a, &b, corner), 0);
}
END_TEST

/* The successful samples' (f1, f2) of the iterations below it, in the store's order. */
static int store_points(const char *dir, int it, double **f) {
    char path[2048], q[256];
    snprintf(path, sizeof path, "%s/samples.db", dir);
    sqlite3 *db = NULL;
    ck_assert_int_eq(sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    snprintf(q, sizeof q, "select f1, f2 from samples where status = 0 and iteration < %d order by id", it);
    sqlite3_stmt *st = NULL;
    ck_assert_int_eq(sqlite3_prepare_v2(db, q, -1, &st, NULL), SQLITE_OK);
    int n = 0, cap = 64;
    *f = malloc((size_t)cap * 2 * sizeof **f);
    while (sqlite3_step(st) == SQLITE_ROW) {
        if (n == cap) *f = realloc(*f, (size_t)(cap *= 2) * 2 * sizeof **f);
        (*f)[2 * n] = sqlite3_column_double(st, 0);
        (*f)[2 * n + 1] = sqlite3_column_double(st, 1);
        n++;
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
    return n;
}

/* The exact 2-D hypervolume of the points against ref, by brute force: the union of the boxes
 * [f, ref], summed over the sorted distinct first coordinates. */
static double hv_brute(int n, const double *f, const double *ref) {
    double total = 0;
    for (int i = 0; i < n; i++) {
        double x0 = f[2 * i];
        if (!(x0 < ref[0])) continue;
        double x1 = ref[0];  /* the next distinct first coordinate above x0 */
        for (int k = 0; k < n; k++)
            if (f[2 * k] > x0 && f[2 * k] < x1) x1 = f[2 * k];
        int first = 1;  /* count each strip once: its first point of that coordinate */
        for (int k = 0; k < i; k++) first &= f[2 * k] != x0;
        if (!first) continue;
        double low = ref[1];  /* the lowest second coordinate of points with f0 <= x0 */
        for (int k = 0; k < n; k++)
            if (f[2 * k] <= x0 && f[2 * k + 1] < low) low = f[2 * k + 1];
        total += (x1 - x0) * (ref[1] - low);
    }
    return total;
}

static json_t *refined_entry(const char *dir, int j) {
    char path[2048];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    json_error_t e;
    json_t *root = json_load_file(path, 0, &e);
    ck_assert_msg(root != NULL, "%s: %s", path, e.text);
    json_t *o = json_incref(json_array_get(json_object_get(root, "refined"), (size_t)j));
    json_decref(root);
    ck_assert_msg(o != NULL, "no refined[%d] in %s", j, path);
    return o;
}

#define GAPS "--set active.refine=10 --set active.refine_gaps=2"

START_TEST(gaps_on_branin_currin) {
    char d[1024];
    snprintf(d, sizeof d, "%s", tt_tmpdir("refine_gaps"));
    run_bc(d, GAPS);
    const double ref[2] = { 18, 6 };
    double prev_after = -1, prev_corner[2] = { NAN, NAN };
    for (int g = 0; g < 2; g++) {
        json_t *o = refined_entry(d, 2 + g);
        ck_assert_str_eq(json_string_value(json_object_get(o, "objective")), "gap");
        const int it = 6 + g;  /* after the verification (3) and the ends (4, 5) */
        ck_assert_int_eq(json_integer_value(json_object_get(o, "iteration")), it);
        ck_assert_int_le(json_integer_value(json_object_get(o, "simulations")), 10);
        ck_assert_int_eq(json_integer_value(json_object_get(o, "starts")), 1);
        char q[128];
        snprintf(q, sizeof q, "select count(*) from samples where iteration = %d", it);
        long sims = tt_db_long(d, q);
        ck_assert_int_ge(sims, 1);
        ck_assert_int_le(sims, 10);
        /* the corner is the widest gap of the store's samples before the search */
        double *f = NULL, corner[2];
        int n = store_points(d, it, &f), a, b;
        ck_assert_int_eq(tn_front_gap_pick(n, f, ref, g, prev_corner, &a, &b, corner), 1);
        json_t *c = json_object_get(o, "corner");
        /* (summary.json's reals carry 10 significant digits) */
        ck_assert_double_eq_tol(json_real_value(json_array_get(c, 0)), corner[0], 1e-9 * fabs(corner[0]));
        ck_assert_double_eq_tol(json_real_value(json_array_get(c, 1)), corner[1], 1e-9 * fabs(corner[1]));
        /* widest: the non-dominated points inside the reference (by pairwise dominance, the first
         * of repeats), in the first objective's order; no untried neighbours' box is larger */
        int *nd = malloc((size_t)n * sizeof *nd), m = 0;
        for (int i = 0; i < n; i++) {
            int keep = f[2 * i] < ref[0] && f[2 * i + 1] < ref[1];
            for (int p = 0; p < n && keep; p++) {
                int weak = f[2 * p] <= f[2 * i] && f[2 * p + 1] <= f[2 * i + 1];
                int same = f[2 * p] == f[2 * i] && f[2 * p + 1] == f[2 * i + 1];
                keep = !(weak && !same) && !(same && p < i);
            }
            if (keep) nd[m++] = i;
        }
        for (int i = 1; i < m; i++)
            for (int k = i; k > 0 && f[2 * nd[k]] < f[2 * nd[k - 1]]; k--) {
                int t = nd[k];
                nd[k] = nd[k - 1];
                nd[k - 1] = t;
            }
        double area = 0;
        for (int i = 0; i + 1 < m; i++) {
            double c0 = f[2 * nd[i + 1]], c1 = f[2 * nd[i] + 1];
            if (g == 1 && c0 == prev_corner[0] && c1 == prev_corner[1]) continue;
            double ar = (c0 - f[2 * nd[i]]) * (c1 - f[2 * nd[i + 1] + 1]);
            area = ar > area ? ar : area;
        }
        free(nd);
        ck_assert_double_gt(area, 0);
        ck_assert_double_eq_tol((corner[0] - f[2 * a]) * (f[2 * a + 1] - f[2 * b + 1]), area, 1e-12 * (1 + area));
        /* the hypervolumes it reports are the store's, before and after */
        double before = hv_brute(n, f, ref);
        free(f);
        n = store_points(d, it + 1, &f);
        double after = hv_brute(n, f, ref);
        free(f);
        double hb = json_real_value(json_object_get(o, "hv_before")), ha = json_real_value(json_object_get(o, "hv_after"));
        ck_assert_double_eq_tol(hb, before, 1e-9 * before);
        ck_assert_double_eq_tol(ha, after, 1e-9 * after);
        ck_assert(ha >= hb);
        if (g == 1) ck_assert_double_eq_tol(hb, prev_after, 1e-12 * hb);
        prev_after = ha;
        prev_corner[0] = corner[0];
        prev_corner[1] = corner[1];
        json_decref(o);
    }
    ck_assert_int_eq(tt_db_long(d, "select count(*) from samples where iteration > 7"), 0);
}
END_TEST

/* Killed as the first gap search reports, then resumed: the same files as an uninterrupted run. */
START_TEST(resume_after_kill_in_gaps) {
    char ref[1024], dir[1024], cmd[4096];
    const char *opts = GAPS " --set active.refine_starts=2";
    snprintf(ref, sizeof ref, "%s", tt_tmpdir("gaps_ref"));
    snprintf(dir, sizeof dir, "%s", tt_tmpdir("gaps_kill"));
    run_bc(ref, opts);
    snprintf(cmd, sizeof cmd, "%s run " BC " %s -o %s", TN_TEST_BIN, opts, dir);
    ck_assert_msg(tt_run_kill_at(cmd, "run: refined gap 1:"), "the study was not killed");
    long first = tt_db_long(dir, "select count(*) from samples where iteration = 6");
    ck_assert_int_ge(first, 1);
    char *err = NULL;
    snprintf(cmd, sizeof cmd, "%s run " BC " %s --resume -o %s", TN_TEST_BIN, opts, dir);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 0);
    ck_assert_int_eq(tt_db_long(dir, "select count(*) from samples where iteration = 6"), first);
    free(err);
    same_results(ref, dir, "after a kill in a gap search and --resume");
}
END_TEST

/* refine_starts = 3: three starts share the 30 simulations; the best is the store's best. */
START_TEST(starts_share_the_budget) {
    char d[1024];
    snprintf(d, sizeof d, "%s", tt_tmpdir("refine_starts"));
    run_bc(d, "--set active.refine=30 --set active.refine_starts=3");
    json_t *o = refined_entry(d, 0);
    ck_assert_int_eq(json_integer_value(json_object_get(o, "starts")), 3);
    ck_assert_int_le(json_integer_value(json_object_get(o, "simulations")), 30);
    double best = json_real_value(json_object_get(o, "best"));
    json_decref(o);
    ck_assert_int_le(tt_db_long(d, "select count(*) from samples where iteration = 4"), 30);
    ck_assert_double_eq_tol(tt_db_double(d, "select min(f1) from samples where iteration <= 4"), best, 1e-9 * best);
}
END_TEST

START_TEST(refuses_gaps_without_refine) {
    char d[1024], cmd[4096], *err = NULL;
    snprintf(d, sizeof d, "%s/never", tt_tmpdir("gaps_norefine"));
    snprintf(cmd, sizeof cmd, "%s run " BC " --set active.refine_gaps=2 -o %s", TN_TEST_BIN, d);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 2);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, "[active] refine_gaps = 2 needs refine > 0, the simulations of each search (expected "
                              "refine = N with N > 0, or refine_gaps = 0)"), "%s", err);
    free(err);
    struct stat st;
    ck_assert_int_ne(stat(d, &st), 0);
}
END_TEST

START_TEST(refuses_gaps_with_three_objectives) {
    char d[1024], cmd[4096], *err = NULL;
    snprintf(d, sizeof d, "%s/never", tt_tmpdir("gaps_three"));
    snprintf(cmd, sizeof cmd, "%s run --set 'study.objectives=thrust_mN:max velocity_cms:max power_mW:min' "
             "--set 'active.hv_reference=0 0 100000' --set active.refine=10 --set active.refine_gaps=1 -o %s", TN_TEST_BIN, d);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 2);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, "[active] refine_gaps = 1 searches the gaps of a two-objective front, and the study has 3 "
                              "objectives (expected refine_gaps = 0)"), "%s", err);
    free(err);
    struct stat st;
    ck_assert_int_ne(stat(d, &st), 0);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("study_refine");
    TCase *t = tcase_create("study_refine");
    tcase_set_timeout(t, 600);
    tcase_add_test(t, reaches_known_minima);
    tcase_add_test(t, threads_same_bits);
    tcase_add_test(t, refine_zero_adds_nothing);
    tcase_add_test(t, resume_after_kill_in_refine);
    tcase_add_test(t, refuses_constraints);
    tcase_add_test(t, refuses_bobyqa_in_1d);
    tcase_add_test(t, cobyla_with_a_fixed_variable);
    tcase_add_test(t, failed_simulation_stops_the_search);
    tcase_add_test(t, gap_pick_exact);
    tcase_add_test(t, gaps_on_branin_currin);
    tcase_add_test(t, resume_after_kill_in_gaps);
    tcase_add_test(t, starts_share_the_budget);
    tcase_add_test(t, refuses_gaps_without_refine);
    tcase_add_test(t, refuses_gaps_with_three_objectives);
    suite_add_tcase(s, t);
    return s;
}

TT_MAIN(suite)
