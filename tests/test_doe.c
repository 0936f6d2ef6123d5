/* The design of experiments through the command: the same table whatever the threads (and
 * MPI ranks), a folder of another configuration refused and left untouched, and a run killed
 * with SIGKILL part way then resumed ending with the same table as an uninterrupted run. */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <time.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sqlite3.h>

#include "testutil.h"

/* The rows of DIR/samples.db so far (0 if it cannot be read yet). */
static long rows_in(const char *dir) {
    char p[2048];
    snprintf(p, sizeof p, "%s/samples.db", dir);
    sqlite3 *db;
    long n = 0;
    if (sqlite3_open_v2(p, &db, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK) {
        sqlite3_stmt *st;
        if (sqlite3_prepare_v2(db, "SELECT count(*) FROM samples", -1, &st, NULL) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
            n = sqlite3_column_int64(st, 0);
        sqlite3_finalize(st);
    }
    sqlite3_close(db);
    return n;
}

/* Waits until the store holds more than n rows (or 60 s pass). */
static void wait_rows(const char *dir, long n) {
    for (int i = 0; i < 6000 && rows_in(dir) <= n; i++) {
        struct timespec ts = { 0, 10000000L };
        nanosleep(&ts, NULL);
    }
}

/* The designs of DIR/samples.db in the order they were stored (rowid), as hex, one a line. */
static char *store_order(const char *dir) {
    char p[2048];
    snprintf(p, sizeof p, "%s/samples.db", dir);
    sqlite3 *db;
    ck_assert_int_eq(sqlite3_open_v2(p, &db, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    sqlite3_stmt *st;
    ck_assert_int_eq(sqlite3_prepare_v2(db, "SELECT hex(x) FROM samples ORDER BY rowid", -1, &st, NULL), SQLITE_OK);
    size_t cap = 1 << 16, len = 0;
    char *out = malloc(cap);
    out[0] = 0;
    while (sqlite3_step(st) == SQLITE_ROW) {
        const char *h = (const char *)sqlite3_column_text(st, 0);
        size_t k = strlen(h);
        if (len + k + 2 > cap) out = realloc(out, cap = 2 * (len + k + 2));
        memcpy(out + len, h, k);
        len += k;
        out[len++] = '\n';
        out[len] = 0;
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
    return out;
}

/* The first line (from 1) where a and b differ, 0 when they are equal. */
static int first_difference(const char *a, const char *b) {
    int line = 1;
    for (; *a && *a == *b; a++, b++) line += *a == '\n';
    return *a == *b ? 0 : line;
}

#define SMALL "--set sampler.levels=3 --set model.t_end=5 --set study.progress=false"

/* samples.csv without its wall_s column (the second last), which is a timing. */
static char *table(const char *dir) {
    char path[2048];
    snprintf(path, sizeof path, "%s/samples.csv", dir);
    char *t = tt_read_file(path);
    ck_assert_msg(t != NULL, "no %s", path);
    char *out = malloc(strlen(t) + 1), *o = out;
    for (char *line = t; *line;) {
        char *end = strchr(line, '\n');
        size_t len = end ? (size_t)(end - line) : strlen(line);
        char *last = NULL, *prev = NULL;
        for (char *p = line; p < line + len; p++)
            if (*p == ',') { prev = last; last = p; }
        if (prev) {
            memcpy(o, line, (size_t)(prev - line));
            o += prev - line;
            memcpy(o, last, (size_t)(line + len - last));
            o += line + len - last;
        }
        *o++ = '\n';
        line += len + (end ? 1 : 0);
    }
    *o = 0;
    free(t);
    return out;
}

static int count_lines(const char *t) {
    int n = 0;
    for (; *t; t++) n += *t == '\n';
    return n;
}

static void doe(const char *dir, const char *extra, int want_rc) {
    char cmd[4096], *err = NULL;
    snprintf(cmd, sizeof cmd, "%s doe " SMALL " %s -o %s", TN_TEST_BIN, extra, dir);
    int rc = tt_run(cmd, NULL, &err);
    ck_assert_msg(rc == want_rc, "%s: exit %d: %s", cmd, rc, err ? err : "");
    free(err);
}

/* The same table and the same order of rows in the store with 1 and 2 threads. */
START_TEST(threads_do_not_change_results) {
    char a[1024], b[1024];
    snprintf(a, sizeof a, "%s", tt_tmpdir("doe_t1"));
    snprintf(b, sizeof b, "%s", tt_tmpdir("doe_t2"));
    doe(a, "--set study.threads=1", 0);
    doe(b, "--set study.threads=2", 0);
    char *ta = table(a), *tb = table(b);
    ck_assert_int_eq(count_lines(ta), 82);
    ck_assert_str_eq(ta, tb);
    free(ta);
    free(tb);
    /* The store's rows come in the batch's order, whatever order the threads finish in. */
    char *oa = store_order(a), *ob = store_order(b);
    ck_assert_int_eq(count_lines(oa), 81);
    ck_assert_msg(first_difference(oa, ob) == 0, "the store's rows differ in order from row %d", first_difference(oa, ob));
    free(oa);
    free(ob);
}
END_TEST

START_TEST(refuses_other_configuration) {
    char a[1024], cmd[4096];
    snprintf(a, sizeof a, "%s", tt_tmpdir("doe_other"));
    doe(a, "", 0);
    char *before = table(a), *err = NULL, *out = NULL;
    snprintf(cmd, sizeof cmd, "%s doe " SMALL " --set integrator.rtol=1e-6 -o %s", TN_TEST_BIN, a);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    ck_assert_msg(strstr(err, "/study.ini holds another configuration ([integrator] 'rtol = 0.0001' in the folder, 'rtol = 1e-06' now)") != NULL, "%s", err);
    char *after = table(a);
    ck_assert_str_eq(before, after);
    free(before);
    free(after);
    free(err);
    free(out);
    /* The same configuration again: nothing simulated, nothing lost. */
    snprintf(cmd, sizeof cmd, "%s doe " SMALL " -o %s", TN_TEST_BIN, a);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    ck_assert_msg(strstr(out, "(0 simulated, 81 already in the store, 0 failed)") != NULL, "%s", out);
    free(err);
    free(out);
}
END_TEST

START_TEST(kill_and_resume) {
    const char *big = "--set sampler.levels=4 --set model.t_end=20 --set study.threads=2";
    char ref[1024], dir[1024], cmd[4096];
    snprintf(ref, sizeof ref, "%s", tt_tmpdir("doe_ref"));
    snprintf(dir, sizeof dir, "%s", tt_tmpdir("doe_kill"));
    doe(ref, big, 0);
    /* Start the same design, kill it with SIGKILL part way, twice, then resume it. */
    for (int round = 0; round < 2; round++) {
        pid_t pid = fork();
        if (pid == 0) {
            snprintf(cmd, sizeof cmd, "exec %s doe " SMALL " %s -o %s %s >/dev/null 2>&1", TN_TEST_BIN, big, dir,
                     round ? "--resume" : "");
            execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
            _exit(127);
        }
        /* Part way: after some designs are stored, before all are. */
        wait_rows(dir, round ? 120 : 40);
        kill(pid, SIGKILL);
        int st;
        waitpid(pid, &st, 0);
        ck_assert(WIFSIGNALED(st));
    }
    char *err = NULL, *out = NULL;
    snprintf(cmd, sizeof cmd, "%s doe " SMALL " %s -o %s --resume", TN_TEST_BIN, big, dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    long simulated = -1, cached = -1;
    const char *p = strstr(out, "designs (");
    ck_assert_ptr_nonnull(p);
    sscanf(p, "designs (%ld simulated, %ld already", &simulated, &cached);
    ck_assert_msg(cached > 0 && simulated > 0 && simulated + cached == 256, "the kill fell part way: %s", out);
    char *tr = table(ref), *tk = table(dir);
    ck_assert_int_eq(count_lines(tk), 257);
    ck_assert_str_eq(tr, tk);
    free(tr);
    free(tk);
    free(out);
    free(err);
}
END_TEST

/* Ctrl-C: the run stops with status 1, what finished is stored, nothing in flight is stored as a
 * failure, and --resume completes it. */
START_TEST(interrupt_keeps_what_finished) {
    const char *big = "--set sampler.levels=4 --set model.t_end=20";
    char dir[1024], cmd[4096];
    snprintf(dir, sizeof dir, "%s", tt_tmpdir("doe_int"));
    pid_t pid = fork();
    if (pid == 0) {
        snprintf(cmd, sizeof cmd, "exec %s doe " SMALL " %s -o %s >/dev/null 2>&1", TN_TEST_BIN, big, dir);
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    wait_rows(dir, 30);
    kill(pid, SIGINT);
    int st;
    waitpid(pid, &st, 0);
    ck_assert(WIFEXITED(st));
    ck_assert_int_eq(WEXITSTATUS(st), 1);
    long kept = rows_in(dir);
    ck_assert(kept > 30 && kept < 256);
    char *t = table(dir);
    ck_assert_msg(strstr(t, ",interrupted,") == NULL, "an interrupted simulation was stored as a failure");
    free(t);
    char *err = NULL, *out = NULL;
    snprintf(cmd, sizeof cmd, "%s doe " SMALL " %s -o %s --resume", TN_TEST_BIN, big, dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    char want[128];
    snprintf(want, sizeof want, "(%ld simulated, %ld already in the store, 0 failed)", 256 - kept, kept);
    ck_assert_msg(strstr(out, want) != NULL, "%s", out);
    free(out);
    free(err);
}
END_TEST

#ifdef TN_TEST_MPI
START_TEST(mpi_two_ranks) {
    char a[1024], b[1024], cmd[4096];
    snprintf(a, sizeof a, "%s", tt_tmpdir("doe_mpi"));
    snprintf(b, sizeof b, "%s", tt_tmpdir("doe_mpi_threads"));
    doe(b, "--set study.threads=2", 0);
    char *err = NULL, *out = NULL;
    snprintf(cmd, sizeof cmd, TT_MPIRUN " %s doe " SMALL " -o %s", TN_TEST_BIN, a);
    int rc = tt_run(cmd, &out, &err);
    ck_assert_msg(rc == 0, "mpirun: %d: %s", rc, err);
    ck_assert_msg(strstr(out, "thread x 2 ranks") != NULL, "%s", out);
    char *ta = table(a), *tb = table(b);
    ck_assert_str_eq(ta, tb);
    free(ta);
    free(tb);
    char *oa = store_order(a), *ob = store_order(b);
    ck_assert_int_eq(count_lines(oa), 81);
    ck_assert_msg(first_difference(oa, ob) == 0, "the store's rows differ in order from row %d", first_difference(oa, ob));
    free(oa);
    free(ob);
    free(out);
    free(err);
}
END_TEST

/* Under mpirun, a refusal of rank 0 (a folder of another configuration) ends every rank at
 * once with its message, instead of leaving the others waiting for a batch. */
START_TEST(mpi_refusal_ends_every_rank) {
    char a[1024], cmd[4096];
    snprintf(a, sizeof a, "%s", tt_tmpdir("doe_mpi_other"));
    doe(a, "", 0);
    char *before = table(a), *err = NULL;
    snprintf(cmd, sizeof cmd, TT_MPIRUN " %s doe " SMALL
             " --set integrator.rtol=1e-6 -o %s", TN_TEST_BIN, a);
    int rc = tt_run(cmd, NULL, &err);
    ck_assert_msg(rc == 2, "mpirun: exit %d (124: it hung): %s", rc, err);
    ck_assert_msg(strstr(err, "/study.ini holds another configuration") != NULL, "%s", err);
    char *after = table(a);
    ck_assert_str_eq(before, after);
    free(before);
    free(after);
    free(err);
}
END_TEST
#endif

static Suite *suite(void) {
    Suite *s = suite_create("doe");
    TCase *tc = tcase_create("doe");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, threads_do_not_change_results);
    tcase_add_test(tc, refuses_other_configuration);
    tcase_add_test(tc, kill_and_resume);
    tcase_add_test(tc, interrupt_keeps_what_finished);
#ifdef TN_TEST_MPI
    tcase_add_test(tc, mpi_two_ranks);
    tcase_add_test(tc, mpi_refusal_ends_every_rank);
#endif
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
