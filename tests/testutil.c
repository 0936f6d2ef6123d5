#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

char *tt_read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    size_t k;
    while (buf && (k = fread(buf + n, 1, cap - n - 1, f)) > 0) {
        n += k;
        if (cap - n - 1 == 0) {
            char *b = realloc(buf, cap *= 2);
            if (!b) { free(buf); buf = NULL; }
            else buf = b;
        }
    }
    fclose(f);
    if (buf) buf[n] = 0;
    return buf;
}

int tt_write_file(const char *path, const char *text) {
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    int ok = fputs(text, f) >= 0;
    return (fclose(f) == 0 && ok) ? 0 : -1;
}

int tt_run(const char *cmd, char **out, char **err) {
    static int seq = 0;
    char o[512], e[512];
    size_t fl = strlen(cmd) + 1200;
    char *full = malloc(fl);
    if (!full) return -1;
    snprintf(o, sizeof o, "%s/run_%d_%d.out", TN_TEST_TMP, (int)getpid(), seq);
    snprintf(e, sizeof e, "%s/run_%d_%d.err", TN_TEST_TMP, (int)getpid(), seq++);
    snprintf(full, fl, "( %s ) >'%s' 2>'%s' </dev/null", cmd, o, e);
    int rc = system(full);
    free(full);
    if (out) *out = tt_read_file(o);
    if (err) *err = tt_read_file(e);
    unlink(o);
    unlink(e);
    if (rc == -1 || !WIFEXITED(rc)) return -1;
    return WEXITSTATUS(rc);
}

const char *tt_tmpdir(const char *tag) {
    static char path[1024];
    char cmd[2 * sizeof path + 64];
    snprintf(path, sizeof path, "%s/%s_%d", TN_TEST_TMP, tag, (int)getpid());
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", path, path);
    if (system(cmd) != 0) return NULL;
    return path;
}
