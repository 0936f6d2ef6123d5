/* Kill and resume: a small study on the faulty model is killed (SIGKILL) at 20 seeded random
 * moments, five of them as soon as its store starts to be created, and each is then finished
 * with --resume; every one ends with the samples, history and front of the uninterrupted run
 * (wall times aside). */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <sqlite3.h>

#include "testutil.h"

#define STUDY "run --plugin-path " TN_TEST_FIXTURE_DIR "/faults --set model.plugin=fx-faulty --set sampler.levels=3 " \
    "--set study.progress=false --set active.batch=4 --set active.max_iterations=3 --set active.verify=2 "           \
    "--set surrogate.hidden=4 --set surrogate.max_epochs=20 --set optimizer.population=8 --set optimizer.generations=4"

/* The results of a study folder without their wall times, into prefix.{samples,history,pareto}. */
static void results(const char *dir, const char *prefix) {
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "cut -d, -f1-11,13 '%s/samples.csv' > '%s.samples' && cut -d, -f1-7 '%s/history.csv' > '%s.history' && "
             "cp '%s/pareto.csv' '%s.pareto'",
             dir, prefix, dir, prefix, dir, prefix);
    ck_assert_int_eq(tt_run(cmd, NULL, NULL), 0);
}

static int store_appeared(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return 0;
    struct dirent *e;
    int found = 0;
    while (!found && (e = readdir(d))) found = strncmp(e->d_name, "samples.db", 10) == 0;
    closedir(d);
    return found;
}

static void sleep_us(long us) {
    struct timespec ts = { us / 1000000, (us % 1000000) * 1000 };
    nanosleep(&ts, NULL);
}

/* Kills the study (STUDY with extra settings) at nkill moments (the first five as its store
 * appears) and resumes each: every one ends with the uninterrupted run's results, left in
 * BASE/ref. */
static void kill_and_resume_with(const char *tmp, const char *extra, int nkill, char *refout, size_t refsize) {
    char base[1024], ref[1200], cmd[8192], *err = NULL;
    snprintf(base, sizeof base, "%s", tt_tmpdir(tmp));
    snprintf(ref, sizeof ref, "%s/ref", base);
    if (refout) snprintf(refout, refsize, "%s", ref);
    snprintf(cmd, sizeof cmd, "%s " STUDY " %s -o %s", TN_TEST_BIN, extra, ref);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    int rc = tt_run(cmd, NULL, &err);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    ck_assert_msg(rc == 0, "%d: %s", rc, err);
    /* the kill moments are seeded fractions of the uninterrupted run's length, so that they
     * fall inside the run on a fast machine and a loaded one alike */
    const long span_us = (long)((t1.tv_sec - t0.tv_sec) * 1000000L + (t1.tv_nsec - t0.tv_nsec) / 1000) * 9 / 10;
    free(err);
    char refp[1300];
    snprintf(refp, sizeof refp, "%s/ref", base);
    results(ref, refp);
    unsigned long long seed = 13;
    int early = 0, killed = 0;
    for (int i = 0; i < nkill; i++) {
        char dir[1200];
        snprintf(dir, sizeof dir, "%s/k%02d", base, i);
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        long delay = (long)((double)((seed >> 33) % 1000000) / 1e6 * (double)span_us);
        pid_t pid = fork();
        ck_assert_int_ge(pid, 0);
        if (pid == 0) {
            char c[8192];
            snprintf(c, sizeof c, "exec %s " STUDY " %s -o %s >/dev/null 2>&1", TN_TEST_BIN, extra, dir);
            execl("/bin/sh", "sh", "-c", c, (char *)NULL);
            _exit(127);
        }
        if (i < 5) {
            /* during the store's creation: as soon as a samples.db* file appears */
            while (!store_appeared(dir) && waitpid(pid, NULL, WNOHANG) == 0) sleep_us(50);
            early++;
        } else {
            sleep_us(delay);
        }
        kill(pid, SIGKILL);
        int ws;
        waitpid(pid, &ws, 0);
        killed += WIFSIGNALED(ws);
        snprintf(cmd, sizeof cmd, "%s " STUDY " %s --resume -o %s", TN_TEST_BIN, extra, dir);
        rc = tt_run(cmd, NULL, &err);
        ck_assert_msg(rc == 0, "kill #%d after %ld us: resume exit %d: %s", i, delay, rc, err);
        free(err);
        char p[1300];
        snprintf(p, sizeof p, "%s/k%02d", base, i);
        results(dir, p);
        snprintf(cmd, sizeof cmd, "cmp '%s.samples' '%s.samples' && cmp '%s.history' '%s.history' && cmp '%s.pareto' '%s.pareto'",
                 refp, p, refp, p, refp, p);
        ck_assert_msg(tt_run(cmd, NULL, NULL) == 0, "kill #%d after %ld us: the results differ from the uninterrupted run", i,
                      delay);
    }
    ck_assert_int_eq(early, nkill < 5 ? nkill : 5);
    ck_assert_int_ge(killed, nkill / 2);
}

/* Asserts that the uninterrupted runs A and B (kill_and_resume_with's refout) wrote different
 * histories: WHAT changed the fits. */
static void histories_differ(const char *a, const char *b, const char *what) {
    char p[1300];
    snprintf(p, sizeof p, "%s.history", a);
    char *ha = tt_read_file(p);
    snprintf(p, sizeof p, "%s.history", b);
    char *hb = tt_read_file(p);
    ck_assert(ha && hb);
    ck_assert_msg(strcmp(ha, hb) != 0, "%s: the same history as without it:\n%s", what, ha);
    free(ha);
    free(hb);
}

START_TEST(kill_and_resume) {
    kill_and_resume_with("torture", "", 20, NULL, 0);
}
END_TEST

/* With [surrogate] warm_start = true each fit starts from the last, whose weights the store
 * keeps: a resumed study ends as the uninterrupted one; and warm starting changes the fits
 * (the epochs of the history differ from the cold run's). */
START_TEST(kill_and_resume_warm_start) {
    char warm[1200], cold[1200];
    kill_and_resume_with("torture_warm", "--set surrogate.warm_start=true --set surrogate.patience=5", 12, warm, sizeof warm);
    kill_and_resume_with("torture_cold", "--set surrogate.patience=5", 0, cold, sizeof cold);
    histories_differ(warm, cold, "warm_start");
    char p[1300];
    /* the store keeps the models of the last two iterations, one of each parity */
    snprintf(p, sizeof p, "%s/samples.db", warm);
    sqlite3 *h;
    ck_assert_int_eq(sqlite3_open_v2(p, &h, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    sqlite3_stmt *q;
    ck_assert_int_eq(sqlite3_prepare_v2(h, "SELECT group_concat(key || '=' || substr(value, 1, instr(value, char(10)) - 1), ' ') "
                                           "FROM (SELECT * FROM meta WHERE key LIKE 'warm_start.%' ORDER BY key)", -1, &q, NULL),
                     SQLITE_OK);
    ck_assert_int_eq(sqlite3_step(q), SQLITE_ROW);
    const char *keys = (const char *)sqlite3_column_text(q, 0);
    ck_assert_msg(keys && (strcmp(keys, "warm_start.0=2 warm_start.1=3") == 0), "meta: %s", keys ? keys : "(none)");
    sqlite3_finalize(q);
    sqlite3_close(h);
}
END_TEST

/* The float32 fit (precision = single) with warm starts: a resumed study ends as the
 * uninterrupted one too, and the fits are not the double ones (the histories differ). */
START_TEST(kill_and_resume_single) {
    char single[1200], dbl[1200];
    const char *warm = "--set surrogate.warm_start=true --set surrogate.patience=5";
    char extra[512];
    snprintf(extra, sizeof extra, "%s --set surrogate.mlp.precision=single", warm);
    kill_and_resume_with("torture_single", extra, 8, single, sizeof single);
    kill_and_resume_with("torture_single_dbl", warm, 0, dbl, sizeof dbl);
    histories_differ(single, dbl, "precision = single");
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("torture");
    TCase *tc = tcase_create("torture");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, kill_and_resume);
    tcase_add_test(tc, kill_and_resume_warm_start);
    tcase_add_test(tc, kill_and_resume_single);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
