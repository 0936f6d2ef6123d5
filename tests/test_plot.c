/* The figures of an output folder: the eight files (fig4 to fig7, PNG and SVG) for a copy of the
 * hand-built folder tests/data/study, each a real PNG (signature) or SVG, with no temporary
 * file left; fronts of one point, empty histories and NaNs drawn without a crash; refusal of
 * a folder without pareto.csv (nothing written); the command's exit codes. */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tentacle/host/report.h>

#include "testutil.h"

#define STUDY TT_STUDY

/* Checks the eight figures of dir and that figures/ holds nothing else. */
static void check_figures(const char *dir) {
    static const unsigned char png_sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    for (int k = 4; k <= 7; k++) {
        char path[1400];
        struct stat st;
        snprintf(path, sizeof path, "%s/figures/fig%d.png", dir, k);
        ck_assert_msg(stat(path, &st) == 0, "no %s", path);
        ck_assert_msg(st.st_size > 1000, "%s has %ld bytes", path, (long)st.st_size);
        FILE *f = fopen(path, "rb");
        ck_assert_ptr_nonnull(f);
        unsigned char head[8] = { 0 };
        ck_assert_uint_eq(fread(head, 1, 8, f), 8);
        fclose(f);
        ck_assert_msg(memcmp(head, png_sig, 8) == 0, "%s lacks the PNG signature", path);

        snprintf(path, sizeof path, "%s/figures/fig%d.svg", dir, k);
        ck_assert_msg(stat(path, &st) == 0, "no %s", path);
        ck_assert_msg(st.st_size > 1000, "%s has %ld bytes", path, (long)st.st_size);
        char *svg = tt_read_file(path);
        ck_assert_ptr_nonnull(svg);
        ck_assert_msg(strstr(svg, "<svg") != NULL && strstr(svg, "</svg>") != NULL,
                      "%s is not a whole SVG", path);
        free(svg);
    }
    char fd[1200];
    snprintf(fd, sizeof fd, "%s/figures", dir);
    DIR *d = opendir(fd);
    ck_assert_ptr_nonnull(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        if (e->d_name[0] != '.') {
            ck_assert_msg(strstr(e->d_name, ".tmp") == NULL, "left over: %s", e->d_name);
            n++;
        }
    closedir(d);
    ck_assert_int_eq(n, 8);
}

START_TEST(test_eight_figures) {
    const char *dir = tt_copy_study("plot");
    tn_context *ctx = tn_context_new(1);
    int rc = tn_plot_folder(ctx, dir);
    ck_assert_msg(rc == 0, "tn_plot_folder: %d %s", rc, tn_errmsg(ctx));
    check_figures(dir);
    /* again, over the existing figures */
    rc = tn_plot_folder(ctx, dir);
    ck_assert_msg(rc == 0, "second tn_plot_folder: %d %s", rc, tn_errmsg(ctx));
    check_figures(dir);
    tn_context_free(ctx);
}
END_TEST

/* A front of one point, an empty history, NaN sweeps and no study.ini. */
START_TEST(test_degenerate) {
    const char *dir = tt_copy_study("plot_edge");
    char p[1200];
    snprintf(p, sizeof p, "%s/history.csv", dir);
    ck_assert_int_eq(tt_write_file(p, "iteration,samples,hv_mW,delta_hv_mW,train_loss,val_loss,"
                                      "epochs,wall_s\n"), 0);
    snprintf(p, sizeof p, "%s/pareto.csv", dir);
    ck_assert_int_eq(tt_write_file(p, "l,c,f,A,duty,thrust_mN_pred,velocity_cms_pred,"
                                      "thrust_mN_sim,velocity_cms_sim,power_mW\n"
                                      "0.2,0.5,1,60,0.5,10,5,nan,nan,0.5\n"), 0);
    snprintf(p, sizeof p, "%s/sweeps.csv", dir);
    ck_assert_int_eq(tt_write_file(p, "optimum,variable,value,thrust_mN,velocity_cms\n"
                                      "thrust,l,0.1,nan,nan\nvelocity,duty,0.5,nan,3\n"), 0);
    snprintf(p, sizeof p, "%s/study.ini", dir);
    ck_assert_int_eq(unlink(p), 0);
    tn_context *ctx = tn_context_new(1);
    tn_context_set_log(ctx, NULL, NULL, TN_LOG_ERROR);
    int rc = tn_plot_folder(ctx, dir);
    ck_assert_msg(rc == 0, "tn_plot_folder: %d %s", rc, tn_errmsg(ctx));
    check_figures(dir);

    /* every front value NaN, a history of one row with NaNs */
    snprintf(p, sizeof p, "%s/pareto.csv", dir);
    ck_assert_int_eq(tt_write_file(p, "l,thrust_mN_pred,velocity_cms_pred\nnan,nan,nan\n"), 0);
    snprintf(p, sizeof p, "%s/history.csv", dir);
    ck_assert_int_eq(tt_write_file(p, "iteration,samples,hv_mW,delta_hv_mW,train_loss,val_loss,"
                                      "epochs,wall_s\n1,8,0,nan,nan,0,1,0.1\n"), 0);
    rc = tn_plot_folder(ctx, dir);
    ck_assert_msg(rc == 0, "tn_plot_folder: %d %s", rc, tn_errmsg(ctx));
    check_figures(dir);
    tn_context_free(ctx);
}
END_TEST

START_TEST(test_refusals) {
    const char *dir = tt_copy_study("plot_bad");
    char p[1200];
    snprintf(p, sizeof p, "%s/pareto.csv", dir);
    ck_assert_int_eq(unlink(p), 0);
    tn_context *ctx = tn_context_new(1);
    ck_assert_int_eq(tn_plot_folder(ctx, dir), TN_ERR_IO);
    ck_assert_ptr_nonnull(strstr(tn_errmsg(ctx), "pareto.csv"));
    snprintf(p, sizeof p, "%s/figures", dir);
    ck_assert_int_ne(access(p, F_OK), 0);

    /* a pareto.csv without the predicted objectives */
    snprintf(p, sizeof p, "%s/pareto.csv", dir);
    ck_assert_int_eq(tt_write_file(p, "l,c,thrust_mN\n1,2,3\n"), 0);
    ck_assert_int_eq(tn_plot_folder(ctx, dir), TN_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(tn_errmsg(ctx), "thrust_mN_pred"));
    tn_context_free(ctx);

    char cmd[2400], *err = NULL;
    snprintf(cmd, sizeof cmd, "'%s' plot '%s'", TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 2);
    ck_assert_msg(err && strstr(err, "pareto.csv"), "stderr: %s", err ? err : "");
    free(err);
    snprintf(cmd, sizeof cmd, "'%s' plot '%s/nowhere'", TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, NULL, NULL), 2);
    snprintf(cmd, sizeof cmd, "'%s' plot", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(cmd, NULL, NULL), 2);
}
END_TEST

START_TEST(test_cli) {
    const char *dir = tt_copy_study("plot_cli");
    char cmd[2400];
    snprintf(cmd, sizeof cmd, "'%s' plot '%s'", TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, NULL, NULL), 0);
    check_figures(dir);
}
END_TEST

typedef struct plot_job {
    char dir[1024];
    int rc;
    char msg[512];
} plot_job;

static void *plot_thread(void *arg) {
    plot_job *j = arg;
    tn_context *ctx = tn_context_new(1);
    j->rc = tn_plot_folder(ctx, j->dir);
    snprintf(j->msg, sizeof j->msg, "%s", tn_errmsg(ctx));
    tn_context_free(ctx);
    return NULL;
}

/* Two threads drawing at once (PLplot's global state is behind the lock). */
START_TEST(test_threads) {
    plot_job job[2];
    for (int i = 0; i < 2; i++) {
        snprintf(job[i].dir, sizeof job[i].dir, "%s", tt_copy_study(i ? "plot_t1" : "plot_t0"));
        job[i].rc = -100;
    }
    pthread_t th[2];
    for (int i = 0; i < 2; i++) ck_assert_int_eq(pthread_create(&th[i], NULL, plot_thread, &job[i]), 0);
    for (int i = 0; i < 2; i++) pthread_join(th[i], NULL);
    for (int i = 0; i < 2; i++) {
        ck_assert_msg(job[i].rc == 0, "thread %d: %d %s", i, job[i].rc, job[i].msg);
        check_figures(job[i].dir);
    }
}
END_TEST

static Suite *plot_suite(void) {
    Suite *s = suite_create("plot");
    TCase *tc = tcase_create("plot");
    tcase_add_test(tc, test_eight_figures);
    tcase_add_test(tc, test_degenerate);
    tcase_add_test(tc, test_refusals);
    tcase_add_test(tc, test_cli);
    tcase_add_test(tc, test_threads);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(plot_suite)
