/* core/json_lazy.c, compiled into this test with TN_JANSSON_SONAME naming a library that does
 * not exist: the first JSON call ends the process with exit status 1 and a message naming the
 * library and the loader's reason. (The table with the real library is what every JSON output
 * of the command and the host goes through: ctest startup, report, study, bench_*.) */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "json_lazy.h"
#include "testutil.h"

START_TEST(missing_library_exits_1_naming_it) {
    char path[] = TN_TEST_TMP "/json_lazy_stderr.XXXXXX";
    int fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    fflush(stderr);
    pid_t pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        dup2(fd, 2);
        json_t *o = json_object(); /* the first JSON call */
        _exit(o ? 3 : 4);
    }
    int st = 0;
    ck_assert_int_eq(waitpid(pid, &st, 0), pid);
    ck_assert(WIFEXITED(st));
    ck_assert_int_eq(WEXITSTATUS(st), 1);
    char msg[512] = "";
    FILE *f = fopen(path, "r");
    ck_assert_ptr_nonnull(f);
    size_t n = fread(msg, 1, sizeof msg - 1, f);
    msg[n] = 0;
    fclose(f);
    close(fd);
    unlink(path);
    const char *want = "tentacle: the JSON library libtn-no-such-jansson.so.4 cannot be loaded: "
                       "libtn-no-such-jansson.so.4: cannot open shared object file: No such file or directory\n";
    ck_assert_str_eq(msg, want);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("json_lazy");
    TCase *tc = tcase_create("json_lazy");
    tcase_add_test(tc, missing_library_exits_1_naming_it);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
