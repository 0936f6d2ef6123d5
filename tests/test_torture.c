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

START_TEST(kill_and_resume) {
    char base[1024], ref[1200], cmd[8192], *err = NULL;
    snprintf(base, sizeof base, "%s", tt_tmpdir("torture"));
    snprintf(ref, sizeof ref, "%s/ref", base);
    snprintf(cmd, sizeof cmd, "%s " STUDY " -o %s", TN_TEST_BIN, ref);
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
    for (int i = 0; i < 20; i++) {
        char dir[1200];
        snprintf(dir, sizeof dir, "%s/k%02d", base, i);
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        long delay = (long)((double)((seed >> 33) % 1000000) / 1e6 * (double)span_us);
        pid_t pid = fork();
        ck_assert_int_ge(pid, 0);
        if (pid == 0) {
            char c[8192];
            snprintf(c, sizeof c, "exec %s " STUDY " -o %s >/dev/null 2>&1", TN_TEST_BIN, dir);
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
        snprintf(cmd, sizeof cmd, "%s " STUDY " --resume -o %s", TN_TEST_BIN, dir);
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
    ck_assert_int_eq(early, 5);
    ck_assert_int_ge(killed, 10);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("torture");
    TCase *tc = tcase_create("torture");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, kill_and_resume);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
