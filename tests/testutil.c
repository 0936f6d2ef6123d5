#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <sqlite3.h>

#include <signal.h>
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

const char *tt_copy_study(const char *tag) {
    static char dir[1024];
    const char *t = tt_tmpdir(tag);
    ck_assert_ptr_nonnull(t);
    snprintf(dir, sizeof dir, "%s", t);
    char cmd[2400];
    snprintf(cmd, sizeof cmd, "cp '%s'/*.csv '%s'/*.json '%s'/*.ini '%s'/", TT_STUDY, TT_STUDY,
             TT_STUDY, dir);
    ck_assert_int_eq(tt_run(cmd, NULL, NULL), 0);
    return dir;
}

tn_space tt_space(int dim, int nmodel, const char *const *names, const double *lo, const double *hi) {
    tn_space s;
    memset(&s, 0, sizeof s);
    s.dim = dim;
    s.nmodel = nmodel;
    for (int i = 0; i < dim; i++) {
        s.name[i] = names[i];
        s.unit[i] = "-";
        s.lo[i] = lo[i];
        s.hi[i] = hi[i];
    }
    return s;
}

const tn_plugin_desc *tt_plugin(tn_registry *reg, tn_context *ctx, const char *file, tn_kind kind,
                                const char *name) {
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", TN_TEST_PLUGIN_DIR, file);
    ck_assert_msg(tn_registry_load(reg, ctx, path) == 0, "%s: %s", path, tn_errmsg(ctx));
    const tn_plugin_desc *d = tn_registry_find(reg, kind, name);
    ck_assert_msg(d != NULL, "%s: no %s", path, name);
    return d;
}

int tt_run_kill_at(const char *cmd, const char *prefix)
{
    int fd[2];
    if (pipe(fd) != 0)
        return 0;
    pid_t pid = fork();
    if (pid < 0) {
        close(fd[0]);
        close(fd[1]);
        return 0;
    }
    if (pid == 0) {
        dup2(fd[1], 2);
        close(fd[0]);
        close(fd[1]);
        size_t n = strlen(cmd) + 32;
        char *line = malloc(n);
        if (!line)
            _exit(127);
        snprintf(line, n, "exec %s >/dev/null", cmd);
        execl("/bin/sh", "sh", "-c", line, (char *)NULL);
        _exit(127);
    }
    close(fd[1]);
    FILE *f = fdopen(fd[0], "r");
    char line[4096];
    int killed = 0;
    size_t pl = strlen(prefix);
    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, prefix, pl) == 0) {
            kill(pid, SIGKILL);
            killed = 1;
            break;
        }
    if (f)
        fclose(f);
    else
        close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    return killed && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

/* The query's first row, or an assertion. */
static sqlite3_stmt *db_row(const char *dir, const char *sql, sqlite3 **h)
{
    char db[2048];
    snprintf(db, sizeof db, "%s/samples.db", dir);
    ck_assert_int_eq(sqlite3_open_v2(db, h, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    sqlite3_stmt *q;
    ck_assert_msg(sqlite3_prepare_v2(*h, sql, -1, &q, NULL) == SQLITE_OK, "%s: %s", sql, sqlite3_errmsg(*h));
    ck_assert_msg(sqlite3_step(q) == SQLITE_ROW, "%s: no row", sql);
    return q;
}

long tt_db_long(const char *dir, const char *sql)
{
    sqlite3 *h;
    sqlite3_stmt *q = db_row(dir, sql, &h);
    long v = (long)sqlite3_column_int64(q, 0);
    sqlite3_finalize(q);
    sqlite3_close(h);
    return v;
}

double tt_db_double(const char *dir, const char *sql)
{
    sqlite3 *h;
    sqlite3_stmt *q = db_row(dir, sql, &h);
    double v = sqlite3_column_double(q, 0);
    sqlite3_finalize(q);
    sqlite3_close(h);
    return v;
}
