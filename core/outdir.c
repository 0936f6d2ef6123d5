/* The output folder: its creation, the check that it holds this configuration, study.ini. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tentacle/host/fileguard.h>
#include <tentacle/host/outdir.h>

#define TN_MAX_OUTDIR_PATH 480

int tn_write_file_atomic(tn_context *ctx, const char *dir, const char *name, const char *text) {
    char path[2048], tmp[2100];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    snprintf(tmp, sizeof tmp, "%s.tmp.%d", path, (int)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f) return tn_error(ctx, TN_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
    int bad = fputs(text, f) < 0;
    bad |= fflush(f) != 0;
    bad |= fsync(fileno(f)) != 0;
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        int e = errno;
        unlink(tmp);
        return tn_error(ctx, TN_ERR_IO, "cannot write '%s': %s", path, strerror(e));
    }
    return 0;
}

static char *resolved_ini(const tn_runtime *rt) {
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return NULL;
    tn_runtime_write_ini(rt, f);
    fclose(f);
    return buf;
}

/* Removes the NAME.tmp.PID files a killed process left in folder (PID not alive). */
static void remove_stale_tmp(const char *folder) {
    DIR *d = opendir(folder);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d))) {
        const char *t = strstr(e->d_name, ".tmp.");
        if (!t || t == e->d_name) continue;
        char *end;
        long pid = strtol(t + 5, &end, 10);
        if (*end || pid <= 0 || end == t + 5) continue;
        if (pid != (long)getpid() && kill((pid_t)pid, 0) == 0) continue;
        char path[4400];
        snprintf(path, sizeof path, "%s/%s", folder, e->d_name);
        unlink(path);
    }
    closedir(d);
}

/* Whether a line of study.ini takes part in the comparison: not comments, and not the [study]
 * keys that do not change results. */
static int significant(const char *line, const char *section) {
    if (line[0] == '#' || line[0] == ';' || line[0] == '\n' || line[0] == 0) return 0;
    if (strcmp(section, "study") == 0)
        for (const char *k = "threads\0progress\0output\0"; *k; k += strlen(k) + 1)
            if (strncmp(line, k, strlen(k)) == 0 && (line[strlen(k)] == ' ' || line[strlen(k)] == '=')) return 0;
    return 1;
}

/* The next significant line of text at *p into line (empty at the end), tracking its section. */
static void next_line(const char **p, char *section, char *line, size_t size) {
    line[0] = 0;
    while (**p) {
        const char *e = strchr(*p, '\n');
        size_t l = e ? (size_t)(e - *p) : strlen(*p);
        snprintf(line, size, "%.*s", (int)l, *p);
        *p += l + (e ? 1 : 0);
        if (line[0] == '[') {
            sscanf(line, "[%63[^]]", section);
            /* [KIND.NAME] continues [KIND]: a folder written before plugins had their own
             * sections (options straight under [KIND]) compares equal. */
            char *dot = strchr(section, '.');
            if (dot) {
                *dot = 0;
                line[0] = 0;
                continue;
            }
        }
        if (significant(line, section)) return;
        line[0] = 0;
    }
}

/* Compares two resolved configurations; on a difference, describes the first one. */
static int same_config(const char *a, const char *b, char *diff, size_t size) {
    char sa[64] = "", sb[64] = "";
    for (;;) {
        char la[4096], lb[4096];
        next_line(&a, sa, la, sizeof la);
        next_line(&b, sb, lb, sizeof lb);
        if (strcmp(la, lb) != 0) {
            snprintf(diff, size, "[%s] '%s' in the folder, '%s' now", sa, la, lb);
            return 0;
        }
        if (!la[0]) return 1;
    }
}

int tn_outdir_open(const tn_runtime *rt, tn_context *ctx, const char *dir, int resume, int require_new,
                   const tn_output_desc *outputs, int nout, tn_store **st) {
    *st = NULL;
    /* SQLite's file names (samples.db-wal) are at most 512 bytes: say so before it fails. */
    if (strlen(dir) > TN_MAX_OUTDIR_PATH)
        return tn_error(ctx, TN_ERR_INVALID,
                        "the output folder's path is %zu characters long, more than %d (SQLite's limit for its files): '%.200s...': choose a shorter -o DIR",
                        strlen(dir), TN_MAX_OUTDIR_PATH, dir);
    struct stat sb;
    if (stat(dir, &sb) == 0 && !S_ISDIR(sb.st_mode))
        return tn_error(ctx, TN_ERR_IO, "output folder '%s' exists and is not a folder", dir);
    /* another process may create it between the stat and the mkdir: EEXIST is no error */
    if (stat(dir, &sb) != 0 && mkdir(dir, 0777) != 0 && errno != EEXIST)
        return tn_error(ctx, TN_ERR_IO, "cannot create output folder '%s': %s", dir, strerror(errno));
    if (access(dir, W_OK) != 0)
        return tn_error(ctx, TN_ERR_IO, "output folder '%s' cannot be written: %s", dir, strerror(errno));
    char path[2048], db[2048];
    snprintf(path, sizeof path, "%s/study.ini", dir);
    snprintf(db, sizeof db, "%s/samples.db", dir);
    char *now = resolved_ini(rt);
    if (!now) return tn_error(ctx, TN_ERR_NOMEM, "out of memory");
    struct stat ib;
    int has_ini = lstat(path, &ib) == 0, has_db = access(db, F_OK) == 0;
    char *before = NULL;
    if (has_ini) {
        size_t len;
        int rc;
        before = tn_file_read(ctx, path, TN_MAX_CONFIG_BYTES, &len, &rc);
        if (!before) {
            free(now);
            return rc;
        }
        if (strlen(before) != len) {
            free(before);
            free(now);
            return tn_error(ctx, TN_ERR_INVALID, "%s holds a NUL byte: not a study.ini this tentacle wrote", path);
        }
    }
    if (before) {
        char diff[9000];
        if (!same_config(before, now, diff, sizeof diff)) {
            free(before);
            free(now);
            return tn_error(ctx, TN_ERR_INVALID,
                            "%s holds another configuration (%s); it is left untouched: choose another output folder (-o DIR)",
                            path, diff);
        }
    }
    /* A folder holding a study (a store, or the history) is continued only with --resume; the
     * store's own configuration hash decides whether it is this study's (tn_store_open). */
    char hist[2048];
    snprintf(hist, sizeof hist, "%s/history.csv", dir);
    if (require_new && !resume && (has_db || access(hist, F_OK) == 0)) {
        free(before);
        free(now);
        return tn_error(ctx, TN_ERR_INVALID,
                        "%s already holds a study; add --resume to continue it, or choose another output folder (-o DIR)", dir);
    }
    if (resume) {
        char figs[2100];
        snprintf(figs, sizeof figs, "%s/figures", dir);
        remove_stale_tmp(dir);
        remove_stale_tmp(figs);
    }
    int rc = tn_store_open(ctx, dir, resume ? TN_STORE_RESUME : TN_STORE_CREATE, rt, outputs, nout, st);
    if (!rc && !before) rc = tn_write_file_atomic(ctx, dir, "study.ini", now);
    if (rc) {
        tn_store_close(*st);
        *st = NULL;
    }
    free(before);
    free(now);
    return rc;
}
