/* Nothing lost or mixed in an output folder: a damaged store is refused untouched, a refused
 * store keeps its bytes, a folder holding a store is reused only with --resume, a store left
 * empty by a kill is rebuilt, a second process is refused while the first holds the folder,
 * failures while running exit 1, and --resume removes the temporary files of dead processes. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sqlite3.h>

#include <tentacle/host/fileguard.h>
#include <tentacle/host/store.h>

#include "testutil.h"

#define FX "--plugin-path " TN_TEST_FIXTURE_DIR "/faults --set model.plugin=fx-faulty --set sampler.levels=3 --set study.progress=false"

/* The SHA-256 of a file, as sha256sum prints it (a static buffer per slot). */
static const char *sha(const char *path, int slot) {
    static char h[4][80];
    char cmd[2200], *out = NULL;
    snprintf(cmd, sizeof cmd, "sha256sum '%s' | cut -c1-64", path);
    ck_assert_int_eq(tt_run(cmd, &out, NULL), 0);
    snprintf(h[slot], sizeof h[slot], "%s", out ? out : "");
    free(out);
    return h[slot];
}

/* Runs tentacle with args; returns the exit status, stderr in *err (malloc'd). */
static int tentacle(const char *args, char **err) {
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "%s %s", TN_TEST_BIN, args);
    return tt_run(cmd, NULL, err);
}

static const char *fresh(const char *tag) {
    static char dir[1024];
    snprintf(dir, sizeof dir, "%s", tt_tmpdir(tag));
    return dir;
}

/* A complete doe of the faulty model (81 designs) in dir. */
static void doe(const char *dir) {
    char args[2048], *err = NULL;
    snprintf(args, sizeof args, "doe " FX " -o %s", dir);
    int rc = tentacle(args, &err);
    ck_assert_msg(rc == 0, "%d: %s", rc, err);
    free(err);
}

static long sql_long(const char *db, const char *sql) {
    sqlite3 *h;
    ck_assert_int_eq(sqlite3_open_v2(db, &h, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    sqlite3_stmt *s;
    ck_assert_int_eq(sqlite3_prepare_v2(h, sql, -1, &s, NULL), SQLITE_OK);
    ck_assert_int_eq(sqlite3_step(s), SQLITE_ROW);
    long v = (long)sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    sqlite3_close(h);
    return v;
}

static void integrity_ok(const char *db) {
    sqlite3 *h;
    ck_assert_int_eq(sqlite3_open_v2(db, &h, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    sqlite3_stmt *s;
    ck_assert_int_eq(sqlite3_prepare_v2(h, "PRAGMA integrity_check", -1, &s, NULL), SQLITE_OK);
    ck_assert_int_eq(sqlite3_step(s), SQLITE_ROW);
    ck_assert_str_eq((const char *)sqlite3_column_text(s, 0), "ok");
    sqlite3_finalize(s);
    sqlite3_close(h);
}

/* 1: a page of zeros in the store: refused with exit 1, the store and samples.csv untouched. */
START_TEST(damaged_store_refused_untouched) {
    const char *dir = fresh("safe_damaged");
    doe(dir);
    char db[2048], csv[2048], args[2200], *err = NULL;
    snprintf(db, sizeof db, "%s/samples.db", dir);
    snprintf(csv, sizeof csv, "%s/samples.csv", dir);
    integrity_ok(db);
    ck_assert_int_eq(sql_long(db, "SELECT count(*) FROM samples"), 81);
    snprintf(args, sizeof args, "dd if=/dev/zero of='%s' bs=4096 seek=5 count=1 conv=notrunc 2>/dev/null", db);
    ck_assert_int_eq(tt_run(args, NULL, NULL), 0);
    char hdb[80], hcsv[80];
    snprintf(hdb, sizeof hdb, "%s", sha(db, 0));
    snprintf(hcsv, sizeof hcsv, "%s", sha(csv, 1));
    snprintf(args, sizeof args, "doe " FX " -o %s", dir);
    ck_assert_int_eq(tentacle(args, &err), 1);
    ck_assert_msg(strstr(err, "/samples.db is damaged (quick_check: ") && strstr(err, "it is left untouched"), "%s", err);
    free(err);
    ck_assert_str_eq(sha(db, 0), hdb);
    ck_assert_str_eq(sha(csv, 1), hcsv);
}
END_TEST

/* 1: samples.csv is never rewritten with fewer rows than it holds without a word. */
START_TEST(csv_never_shrinks_silently) {
    const char *dir = fresh("safe_shrink");
    doe(dir);
    char db[2048], csv[2048];
    snprintf(db, sizeof db, "%s/samples.db", dir);
    snprintf(csv, sizeof csv, "%s/samples.csv", dir);
    sqlite3 *h;
    ck_assert_int_eq(sqlite3_open(db, &h), SQLITE_OK);
    ck_assert_int_eq(sqlite3_exec(h, "DELETE FROM samples WHERE id > 70", NULL, NULL, NULL), SQLITE_OK);
    sqlite3_close(h);
    char hcsv[80];
    snprintf(hcsv, sizeof hcsv, "%s", sha(csv, 1));
    tn_context *ctx = tn_context_new(1);
    tn_store *st;
    ck_assert_int_eq(tn_store_open(ctx, dir, TN_STORE_READ, NULL, NULL, 0, &st), 0);
    ck_assert_int_eq(tn_store_export_csv(st, ctx, csv), TN_ERR_STORE);
    ck_assert_msg(strstr(tn_errmsg(ctx), "/samples.csv holds 81 samples and the store ") &&
                  strstr(tn_errmsg(ctx), " only 70: "), "%s", tn_errmsg(ctx));
    tn_store_close(st);
    tn_context_free(ctx);
    ck_assert_str_eq(sha(csv, 1), hcsv);
}
END_TEST

/* 2: without study.ini, a folder holding a store is still not reused without --resume. */
START_TEST(store_without_study_ini_not_reused) {
    const char *dir = fresh("safe_noini");
    doe(dir);
    char p[2048], args[2400], *err = NULL;
    snprintf(p, sizeof p, "%s/study.ini", dir);
    ck_assert_int_eq(unlink(p), 0);
    snprintf(p, sizeof p, "%s/samples.db", dir);
    char h[80];
    snprintf(h, sizeof h, "%s", sha(p, 0));
    snprintf(args, sizeof args, "run " FX " --set optimizer.population=12 -o %s", dir);
    ck_assert_int_eq(tentacle(args, &err), 2);
    ck_assert_msg(strstr(err, " already holds a study; add --resume to continue it"), "%s", err);
    free(err);
    ck_assert_str_eq(sha(p, 0), h);
    snprintf(p, sizeof p, "%s/history.csv", dir);
    ck_assert_int_ne(access(p, F_OK), 0);
    /* and with --resume the store's own hash decides: another model's is refused */
    snprintf(args, sizeof args, "doe " FX " --set model.t_end=2 --resume -o %s", dir);
    ck_assert_int_eq(tentacle(args, &err), 1);
    ck_assert_msg(strstr(err, "/samples.db holds samples of another configuration"), "%s", err);
    free(err);
}
END_TEST

/* 3: a refused store keeps its bytes: another configuration's store in rollback-journal mode,
 * and a store with a valid meta table but other columns. */
START_TEST(refused_store_keeps_bytes) {
    const char *dir = fresh("safe_bytes");
    doe(dir);
    char db[2048], args[2400], *err = NULL;
    snprintf(db, sizeof db, "%s/samples.db", dir);
    sqlite3 *h;
    ck_assert_int_eq(sqlite3_open(db, &h), SQLITE_OK);
    ck_assert_int_eq(sqlite3_exec(h, "PRAGMA journal_mode=DELETE", NULL, NULL, NULL), SQLITE_OK);
    sqlite3_close(h);
    char hdb[80], p[2048];
    snprintf(p, sizeof p, "%s/study.ini", dir);
    ck_assert_int_eq(unlink(p), 0);
    snprintf(hdb, sizeof hdb, "%s", sha(db, 0));
    snprintf(args, sizeof args, "doe " FX " --set model.t_end=2 -o %s", dir);
    ck_assert_int_eq(tentacle(args, &err), 1);
    ck_assert_msg(strstr(err, "holds samples of another configuration"), "%s", err);
    free(err);
    ck_assert_str_eq(sha(db, 0), hdb);
    /* other columns */
    ck_assert_int_eq(sqlite3_open(db, &h), SQLITE_OK);
    ck_assert_int_eq(sqlite3_exec(h, "DROP TABLE samples; CREATE TABLE samples(id INTEGER PRIMARY KEY, other TEXT);", NULL, NULL, NULL),
                     SQLITE_OK);
    sqlite3_close(h);
    snprintf(hdb, sizeof hdb, "%s", sha(db, 0));
    snprintf(args, sizeof args, "doe " FX " -o %s", dir);
    ck_assert_int_eq(tentacle(args, &err), 1);
    ck_assert_msg(strstr(err, "not a tentacle store of these design variables"), "%s", err);
    free(err);
    ck_assert_str_eq(sha(db, 0), hdb);
}
END_TEST

/* 4: the empty samples.db a kill during creation used to leave is rebuilt; a store is created
 * under a temporary name, so none is left behind. */
START_TEST(empty_store_rebuilt) {
    const char *dir = fresh("safe_empty");
    char db[2048], args[2400], *err = NULL;
    snprintf(db, sizeof db, "%s/samples.db", dir);
    ck_assert_int_eq(tt_write_file(db, ""), 0);
    snprintf(args, sizeof args, "doe " FX " --resume -o %s", dir);
    int rc = tentacle(args, &err);
    ck_assert_msg(rc == 0, "%d: %s", rc, err);
    free(err);
    integrity_ok(db);
    ck_assert_int_eq(sql_long(db, "SELECT count(*) FROM samples"), 81);
    snprintf(args, sizeof args, "ls -a '%s' | grep -c tmp", dir);
    char *out = NULL;
    tt_run(args, &out, NULL);
    ck_assert_str_eq(out, "0\n");
    free(out);
}
END_TEST

/* 5: while a process holds the folder, a second is refused at once with exit 1, naming the
 * folder and the PID, and creates nothing. */
START_TEST(second_process_refused) {
    const char *dir = fresh("safe_lock");
    char d[1024];
    snprintf(d, sizeof d, "%s", dir);
    tn_context *ctx = tn_context_new(1);
    int fd = tn_dir_lock(ctx, d);
    ck_assert_int_ge(fd, 0);
    char args[2400], want[1400], *err = NULL;
    snprintf(args, sizeof args, "doe " FX " -o %s", d);
    ck_assert_int_eq(tentacle(args, &err), 1);
    snprintf(want, sizeof want, "output folder '%s' is in use by process %d", d, (int)getpid());
    ck_assert_msg(strstr(err, want), "%s", err);
    free(err);
    char db[2048];
    snprintf(db, sizeof db, "%s/samples.db", d);
    ck_assert_int_ne(access(db, F_OK), 0);
    close(fd);
    doe(d);
    ck_assert_int_eq(sql_long(db, "SELECT count(*) FROM samples"), 81);
    tn_context_free(ctx);
}
END_TEST

/* 5: two processes started together on a new folder, five times: never exit 2, never a
 * damaged store; the one that finds the folder held is refused with exit 1 and the PID. */
START_TEST(two_at_once) {
    for (int k = 0; k < 5; k++) {
        const char *dir = fresh("safe_two");
        char d[1024], cmd[8192], *out = NULL;
        snprintf(d, sizeof d, "%s", dir);
        snprintf(cmd, sizeof cmd,
                 "%s doe " FX " -o %s/o >/dev/null 2>%s/e1 & p1=$!; %s doe " FX " -o %s/o >/dev/null 2>%s/e2 & p2=$!; "
                 "wait $p1; r1=$?; wait $p2; r2=$?; echo $r1 $r2",
                 TN_TEST_BIN, d, d, TN_TEST_BIN, d, d);
        ck_assert_int_eq(tt_run(cmd, &out, NULL), 0);
        ck_assert_msg(strcmp(out, "0 0\n") == 0 || strcmp(out, "0 1\n") == 0 || strcmp(out, "1 0\n") == 0, "%s", out);
        if (strcmp(out, "0 0\n") != 0) {
            char e[1200];
            snprintf(e, sizeof e, "%s/e%d", d, out[0] == '1' ? 1 : 2);
            char *text = tt_read_file(e);
            ck_assert_msg(strstr(text, "/o' is in use by process "), "%s", text);
            free(text);
        }
        free(out);
        char db[1200];
        snprintf(db, sizeof db, "%s/o/samples.db", d);
        integrity_ok(db);
        ck_assert_int_eq(sql_long(db, "SELECT count(*) FROM samples"), 81);
    }
}
END_TEST

/* 10: a store that cannot grow (a file-size limit stands for a full disk) is a failure while
 * running: exit 1, not 2. */
START_TEST(full_disk_exits_1) {
    const char *dir = fresh("safe_full");
    char cmd[4096], *err = NULL;
    snprintf(cmd, sizeof cmd, "trap '' XFSZ; ulimit -f 64; %s doe " FX " --set sampler.levels=9 -o %s", TN_TEST_BIN, dir);
    int rc = tt_run(cmd, NULL, &err);
    ck_assert_msg(rc == 1, "%d: %s", rc, err);
    ck_assert_msg(strstr(err, "samples.db: cannot store a result"), "%s", err);
    free(err);
}
END_TEST

/* 10, 16: a read-only store is found before simulating (exit 1), and fit reads a store in a
 * folder it cannot write, then fails to write its model with exit 1. Run as another user
 * (nobody) when the test runs as root, whom permissions do not stop. */
START_TEST(read_only_store_and_folder) {
    const char *as = getuid() == 0 ? "runuser -u nobody -- " : "";
    if (getuid() == 0 && tt_run("runuser -u nobody -- true", NULL, NULL) != 0) return; /* no other user here */
    const char *dir = fresh("safe_ro");
    char d[1024], cmd[8192], db[1200], csv[1200], *err = NULL, *out = NULL;
    snprintf(d, sizeof d, "%s", dir);
    doe(d);
    snprintf(db, sizeof db, "%s/samples.db", d);
    snprintf(csv, sizeof csv, "%s/samples.csv", d);
    snprintf(cmd, sizeof cmd, "chmod 777 '%s' && chmod 666 '%s' '%s/study.ini' '%s/.lock' && chmod 444 '%s'", d, csv, d, d, db);
    ck_assert_int_eq(tt_run(cmd, NULL, NULL), 0);
    char h[80];
    snprintf(h, sizeof h, "%s", sha(csv, 1));
    snprintf(cmd, sizeof cmd, "%s%s doe " FX " -o %s", as, TN_TEST_BIN, d);
    int rc = tt_run(cmd, NULL, &err);
    if (rc == 126 || rc == 127) { free(err); return; } /* nobody cannot reach the build tree */
    ck_assert_msg(rc == 1, "%d: %s", rc, err);
    ck_assert_msg(strstr(err, "/samples.db cannot be written (Permission denied); nothing was simulated"), "%s", err);
    free(err);
    ck_assert_str_eq(sha(csv, 1), h);
    snprintf(cmd, sizeof cmd, "chmod 755 '%s' && chmod 644 '%s'", d, db);
    ck_assert_int_eq(tt_run(cmd, NULL, NULL), 0);
    snprintf(cmd, sizeof cmd, "%s%s fit %s --plugin-path %s/faults", as, TN_TEST_BIN, d, TN_TEST_FIXTURE_DIR);
    rc = tt_run(cmd, &out, &err);
    ck_assert_msg(rc == 1, "%d: %s", rc, err);
    ck_assert_msg(strstr(err, "fit: fitting on ") && strstr(err, "surrogate.mlp.model: cannot create a temporary file"),
                  "%s", err);
    free(out);
    free(err);
}
END_TEST

/* 10: run exits 1 when its figures cannot be written (DIR/figures a regular file). */
START_TEST(figures_unwritable_exits_1) {
    const char *dir = fresh("safe_figs");
    char p[2048], args[4096], *err = NULL;
    snprintf(p, sizeof p, "%s/figures", dir);
    ck_assert_int_eq(tt_write_file(p, "not a folder"), 0);
    snprintf(args, sizeof args,
             "run " FX " --set active.batch=4 --set active.max_iterations=1 --set active.verify=2 --set surrogate.hidden=4 "
             "--set surrogate.max_epochs=20 --set optimizer.population=8 --set optimizer.generations=4 -o %s", dir);
    ck_assert_int_eq(tentacle(args, &err), 1);
    ck_assert_msg(strstr(err, "but its figures could not be made: cannot write '"), "%s", err);
    free(err);
    snprintf(p, sizeof p, "%s/summary.json", dir);
    ck_assert_int_eq(access(p, F_OK), 0);
}
END_TEST

/* 11: --resume removes the NAME.tmp.PID files of processes that are gone, not of live ones. */
START_TEST(resume_removes_stale_tmp) {
    const char *dir = fresh("safe_tmp");
    char d[1024];
    snprintf(d, sizeof d, "%s", dir);
    doe(d);
    char figs[2048], dead[2100], live[2100], top[2100], args[2400], *err = NULL;
    snprintf(figs, sizeof figs, "%s/figures", d);
    ck_assert_int_eq(mkdir(figs, 0777), 0);
    snprintf(dead, sizeof dead, "%s/fig4.png.tmp.999999999", figs);
    snprintf(live, sizeof live, "%s/fig5.png.tmp.%d", figs, (int)getpid());
    snprintf(top, sizeof top, "%s/samples.csv.tmp.999999998", d);
    ck_assert_int_eq(tt_write_file(dead, "x"), 0);
    ck_assert_int_eq(tt_write_file(live, "x"), 0);
    ck_assert_int_eq(tt_write_file(top, "x"), 0);
    snprintf(args, sizeof args, "doe " FX " --resume -o %s", d);
    ck_assert_int_eq(tentacle(args, &err), 0);
    free(err);
    ck_assert_int_ne(access(dead, F_OK), 0);
    ck_assert_int_ne(access(top, F_OK), 0);
    ck_assert_int_eq(access(live, F_OK), 0);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("store_safety");
    TCase *tc = tcase_create("store_safety");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, damaged_store_refused_untouched);
    tcase_add_test(tc, csv_never_shrinks_silently);
    tcase_add_test(tc, store_without_study_ini_not_reused);
    tcase_add_test(tc, refused_store_keeps_bytes);
    tcase_add_test(tc, empty_store_rebuilt);
    tcase_add_test(tc, second_process_refused);
    tcase_add_test(tc, two_at_once);
    tcase_add_test(tc, full_disk_exits_1);
    tcase_add_test(tc, figures_unwritable_exits_1);
    tcase_add_test(tc, read_only_store_and_folder);
    tcase_add_test(tc, resume_removes_stale_tmp);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
