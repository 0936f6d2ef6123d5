/* The sample store: samples.db in an output folder (SQLite, WAL). One row per simulated design;
 * each result is committed as it arrives. Rows are identified by the configuration's hash and the
 * design's exact bits, so that a design is never simulated twice under one configuration. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tentacle/host/store.h>

#define TN_STORE_FORMAT "1"

struct tn_store {
    sqlite3 *db;
    char path[1024];
    int dim, nout;
    char *names[TN_MAX_DIM];
    char *outnames[TN_MAX_OUTPUTS];
    char hash[32];
    char plugins[3][128];
    sqlite3_stmt *lookup, *insert;
};

static int db_error(tn_context *ctx, tn_store *st, const char *what) {
    return tn_error(ctx, TN_ERR_STORE, "%s: %s: %s", st->path, what, sqlite3_errmsg(st->db));
}

static int exec(tn_context *ctx, tn_store *st, const char *sql) {
    char *err = NULL;
    if (sqlite3_exec(st->db, sql, NULL, NULL, &err) != SQLITE_OK) {
        int rc = tn_error(ctx, TN_ERR_STORE, "%s: %s", st->path, err ? err : sqlite3_errmsg(st->db));
        sqlite3_free(err);
        return rc;
    }
    return 0;
}

static int meta_get(tn_store *st, const char *key, char *buf, size_t size) {
    sqlite3_stmt *s;
    buf[0] = 0;
    if (sqlite3_prepare_v2(st->db, "SELECT value FROM meta WHERE key = ?", -1, &s, NULL) != SQLITE_OK) return -1;
    sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
    int found = 0;
    if (sqlite3_step(s) == SQLITE_ROW) {
        const unsigned char *v = sqlite3_column_text(s, 0);
        snprintf(buf, size, "%s", v ? (const char *)v : "");
        found = 1;
    }
    sqlite3_finalize(s);
    return found;
}

int tn_store_meta_get(tn_store *st, const char *key, char *buf, size_t size) {
    return meta_get(st, key, buf, size);
}

int tn_store_meta_set(tn_store *st, tn_context *ctx, const char *key, const char *value) {
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(st->db, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)", -1, &s, NULL) != SQLITE_OK)
        return db_error(ctx, st, "cannot write its metadata");
    sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 2, value, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s) == SQLITE_DONE ? 0 : db_error(ctx, st, "cannot write its metadata");
    sqlite3_finalize(s);
    return rc;
}

/* Splits a comma-separated list into malloc'd names. */
static int split_names(const char *list, char **out, int max) {
    int n = 0;
    const char *p = list;
    while (*p && n < max) {
        const char *q = strchr(p, ',');
        size_t l = q ? (size_t)(q - p) : strlen(p);
        out[n] = malloc(l + 1);
        memcpy(out[n], p, l);
        out[n][l] = 0;
        n++;
        if (!q) break;
        p = q + 1;
    }
    return n;
}

static void join_names(char *buf, size_t size, char *const *names, int n) {
    size_t k = 0;
    buf[0] = 0;
    for (int i = 0; i < n && k < size; i++) k += (size_t)snprintf(buf + k, size - k, "%s%s", i ? "," : "", names[i]);
}

static int create_schema(tn_context *ctx, tn_store *st) {
    char sql[8192];
    size_t k = (size_t)snprintf(sql, sizeof sql,
        "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT);"
        "CREATE TABLE samples(id INTEGER PRIMARY KEY, iteration INTEGER NOT NULL,"
        " config_hash TEXT NOT NULL, x BLOB NOT NULL");
    for (int i = 0; i < st->dim; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\" REAL", st->names[i]);
    for (int i = 0; i < st->nout; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\" REAL", st->outnames[i]);
    snprintf(sql + k, sizeof sql - k,
             ", status INTEGER NOT NULL, message TEXT, steps INTEGER, rhs_evals INTEGER, jac_evals INTEGER,"
             " wall_s REAL, model TEXT, waveform TEXT, integrator TEXT, created TEXT DEFAULT CURRENT_TIMESTAMP,"
             " UNIQUE(config_hash, x));");
    return exec(ctx, st, sql);
}

static int prepare(tn_context *ctx, tn_store *st) {
    char sql[8192];
    if (sqlite3_prepare_v2(st->db,
                           "SELECT status, message, steps, rhs_evals, jac_evals, wall_s, * FROM samples WHERE config_hash = ? AND x = ?",
                           -1, &st->lookup, NULL) != SQLITE_OK)
        return db_error(ctx, st, "not a tentacle store of these design variables");
    size_t k = (size_t)snprintf(sql, sizeof sql, "INSERT OR IGNORE INTO samples(iteration, config_hash, x");
    for (int i = 0; i < st->dim; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", st->names[i]);
    for (int i = 0; i < st->nout; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", st->outnames[i]);
    k += (size_t)snprintf(sql + k, sizeof sql - k,
                          ", status, message, steps, rhs_evals, jac_evals, wall_s, model, waveform, integrator) VALUES (?, ?, ?");
    for (int i = 0; i < st->dim + st->nout + 9; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", ?");
    snprintf(sql + k, sizeof sql - k, ")");
    if (sqlite3_prepare_v2(st->db, sql, -1, &st->insert, NULL) != SQLITE_OK)
        return db_error(ctx, st, "not a tentacle store of these design variables and outputs");
    return 0;
}

void tn_store_close(tn_store *st) {
    if (!st) return;
    sqlite3_finalize(st->lookup);
    sqlite3_finalize(st->insert);
    sqlite3_close(st->db);
    for (int i = 0; i < st->dim; i++) free(st->names[i]);
    for (int i = 0; i < st->nout; i++) free(st->outnames[i]);
    free(st);
}

static int read_meta(tn_context *ctx, tn_store *st) {
    char buf[4096];
    int r = meta_get(st, "format", buf, sizeof buf);
    if (r < 0) return tn_error(ctx, TN_ERR_STORE, "%s: not a tentacle store (%s)", st->path, sqlite3_errmsg(st->db));
    if (r == 0) return tn_error(ctx, TN_ERR_STORE, "%s: not a tentacle store (no format in its metadata)", st->path);
    if (strcmp(buf, TN_STORE_FORMAT) != 0)
        return tn_error(ctx, TN_ERR_VERSION, "%s: store format %s, this tentacle reads format %s", st->path, buf, TN_STORE_FORMAT);
    meta_get(st, "design", buf, sizeof buf);
    st->dim = split_names(buf, st->names, TN_MAX_DIM);
    meta_get(st, "outputs", buf, sizeof buf);
    st->nout = split_names(buf, st->outnames, TN_MAX_OUTPUTS);
    meta_get(st, "sim_hash", st->hash, sizeof st->hash);
    if (st->dim == 0) return tn_error(ctx, TN_ERR_STORE, "%s: not a tentacle store (no design variables)", st->path);
    return 0;
}

int tn_store_open(tn_context *ctx, const char *dir, tn_store_mode mode, const tn_runtime *rt,
                  const tn_output_desc *outputs, int nout, tn_store **out) {
    *out = NULL;
    tn_store *st = calloc(1, sizeof *st);
    if (!st) return tn_error(ctx, TN_ERR_NOMEM, "out of memory");
    snprintf(st->path, sizeof st->path, "%s/samples.db", dir);
    struct stat sb;
    int exists = stat(st->path, &sb) == 0;
    int rc = 0;
    if (mode == TN_STORE_READ && !exists) {
        rc = tn_error(ctx, TN_ERR_IO, "%s: no such store (run `tentacle doe` or `tentacle run` first)", st->path);
        goto fail;
    }
    if (mode != TN_STORE_READ && !exists && mkdir(dir, 0777) != 0 && errno != EEXIST) {
        rc = tn_error(ctx, TN_ERR_IO, "cannot create output folder '%s': %s", dir, strerror(errno));
        goto fail;
    }
    int flags = mode == TN_STORE_READ ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    if (sqlite3_open_v2(st->path, &st->db, flags | SQLITE_OPEN_NOMUTEX, NULL) != SQLITE_OK) {
        rc = tn_error(ctx, mode == TN_STORE_READ ? TN_ERR_STORE : TN_ERR_IO, "%s: cannot open: %s", st->path,
                      st->db ? sqlite3_errmsg(st->db) : "out of memory");
        goto fail;
    }
    sqlite3_busy_timeout(st->db, 10000);
    if (exists) {
        if ((rc = read_meta(ctx, st))) goto fail;
        if (mode != TN_STORE_READ && (rc = exec(ctx, st, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;"))) goto fail;
    }
    if (mode != TN_STORE_READ) {
        char hash[32];
        snprintf(hash, sizeof hash, "%016" PRIx64, tn_runtime_sim_hash(rt));
        const tn_space *sp = tn_runtime_space(rt);
        if (exists) {
            int same = st->dim == sp->dim && st->nout == nout && strcmp(st->hash, hash) == 0;
            for (int i = 0; same && i < sp->dim; i++) same = strcmp(st->names[i], sp->name[i]) == 0;
            if (!same) {
                rc = tn_error(ctx, TN_ERR_STORE,
                              "%s holds samples of another configuration (hash %s, this one %s); choose another output folder (-o) or the configuration in %s/study.ini",
                              st->path, st->hash, hash, dir);
                goto fail;
            }
        } else {
            st->dim = sp->dim;
            st->nout = nout;
            for (int i = 0; i < sp->dim; i++) st->names[i] = strdup(sp->name[i]);
            for (int i = 0; i < nout; i++) st->outnames[i] = strdup(outputs[i].name);
            snprintf(st->hash, sizeof st->hash, "%s", hash);
            char list[4096];
            if ((rc = exec(ctx, st, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL; BEGIN;"))) goto fail;
            if ((rc = create_schema(ctx, st))) goto fail;
            rc = tn_store_meta_set(st, ctx, "format", TN_STORE_FORMAT);
            join_names(list, sizeof list, st->names, st->dim);
            if (!rc) rc = tn_store_meta_set(st, ctx, "design", list);
            join_names(list, sizeof list, st->outnames, st->nout);
            if (!rc) rc = tn_store_meta_set(st, ctx, "outputs", list);
            if (!rc) rc = tn_store_meta_set(st, ctx, "sim_hash", st->hash);
            if (!rc) rc = exec(ctx, st, "COMMIT;");
            if (rc) goto fail;
        }
        const int kinds[3] = { TN_KIND_MODEL, TN_KIND_WAVEFORM, TN_KIND_INTEGRATOR };
        for (int i = 0; i < 3; i++) snprintf(st->plugins[i], sizeof st->plugins[i], "%s", tn_runtime_plugin(rt, kinds[i])->name);
    }
    if ((rc = prepare(ctx, st))) goto fail;
    *out = st;
    return 0;
fail:
    tn_store_close(st);
    return rc;
}

int tn_store_lookup(tn_store *st, const double *x, tn_sim_result *res) {
    sqlite3_stmt *s = st->lookup;
    sqlite3_reset(s);
    sqlite3_bind_text(s, 1, st->hash, -1, SQLITE_STATIC);
    sqlite3_bind_blob(s, 2, x, (int)(st->dim * sizeof(double)), SQLITE_STATIC);
    if (sqlite3_step(s) != SQLITE_ROW) return 0;
    memset(res, 0, sizeof *res);
    res->status = sqlite3_column_int(s, 0);
    const unsigned char *m = sqlite3_column_text(s, 1);
    snprintf(res->message, sizeof res->message, "%s", m ? (const char *)m : "");
    res->steps = sqlite3_column_int64(s, 2);
    res->rhs_evals = sqlite3_column_int64(s, 3);
    res->jac_evals = sqlite3_column_int64(s, 4);
    res->wall_s = sqlite3_column_double(s, 5);
    /* After the six, "*": id, iteration, config_hash, x, the variables, the outputs. */
    res->n_outputs = st->nout;
    for (int i = 0; i < st->nout; i++) {
        int col = 6 + 4 + st->dim + i;
        res->outputs[i] = sqlite3_column_type(s, col) == SQLITE_NULL ? NAN : sqlite3_column_double(s, col);
    }
    sqlite3_reset(s);
    return 1;
}

int tn_store_put(tn_store *st, tn_context *ctx, const double *x, const tn_sim_result *res, int iteration, long *id) {
    sqlite3_stmt *s = st->insert;
    sqlite3_reset(s);
    int k = 1;
    sqlite3_bind_int(s, k++, iteration);
    sqlite3_bind_text(s, k++, st->hash, -1, SQLITE_STATIC);
    sqlite3_bind_blob(s, k++, x, (int)(st->dim * sizeof(double)), SQLITE_STATIC);
    for (int i = 0; i < st->dim; i++) sqlite3_bind_double(s, k++, x[i]);
    for (int i = 0; i < st->nout; i++) {
        double v = i < res->n_outputs ? res->outputs[i] : NAN;
        if (isfinite(v)) sqlite3_bind_double(s, k++, v);
        else sqlite3_bind_null(s, k++);
    }
    sqlite3_bind_int(s, k++, res->status);
    sqlite3_bind_text(s, k++, res->message, -1, SQLITE_STATIC);
    sqlite3_bind_int64(s, k++, res->steps);
    sqlite3_bind_int64(s, k++, res->rhs_evals);
    sqlite3_bind_int64(s, k++, res->jac_evals);
    sqlite3_bind_double(s, k++, res->wall_s);
    for (int i = 0; i < 3; i++) sqlite3_bind_text(s, k++, st->plugins[i], -1, SQLITE_STATIC);
    if (sqlite3_step(s) != SQLITE_DONE) return db_error(ctx, st, "cannot store a result");
    if (id) *id = (long)sqlite3_last_insert_rowid(st->db);
    sqlite3_reset(s);
    return 0;
}

void tn_samples_free(tn_samples *s) {
    for (int i = 0; i < s->dim && s->names; i++) free(s->names[i]);
    for (int i = 0; i < s->nout && s->outnames; i++) free(s->outnames[i]);
    for (int i = 0; i < s->n && s->message; i++) free(s->message[i]);
    free(s->names);
    free(s->outnames);
    free(s->message);
    free(s->id);
    free(s->x);
    free(s->y);
    free(s->status);
    free(s->iteration);
    memset(s, 0, sizeof *s);
}

/* Rows in their deterministic order: by iteration, then by the design variables, so that the
 * order does not depend on which thread or rank finished first. */
static void order_sql(const tn_store *st, char *buf, size_t size) {
    size_t k = (size_t)snprintf(buf, size, " FROM samples ORDER BY iteration");
    for (int i = 0; i < st->dim && k < size; i++) k += (size_t)snprintf(buf + k, size - k, ", \"%s\"", st->names[i]);
    if (k < size) snprintf(buf + k, size - k, ", x");
}

int tn_store_read(tn_store *st, tn_context *ctx, tn_samples *out) {
    memset(out, 0, sizeof *out);
    sqlite3_stmt *s;
    char sql[8192];
    size_t k = (size_t)snprintf(sql, sizeof sql, "SELECT count(*) FROM samples");
    if (sqlite3_prepare_v2(st->db, sql, -1, &s, NULL) != SQLITE_OK) return db_error(ctx, st, "cannot read");
    long n = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int64(s, 0) : 0;
    sqlite3_finalize(s);
    k = (size_t)snprintf(sql, sizeof sql, "SELECT id, iteration, status, message");
    for (int i = 0; i < st->dim; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", st->names[i]);
    for (int i = 0; i < st->nout; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", st->outnames[i]);
    order_sql(st, sql + k, sizeof sql - k);
    if (sqlite3_prepare_v2(st->db, sql, -1, &s, NULL) != SQLITE_OK) return db_error(ctx, st, "cannot read");
    out->dim = st->dim;
    out->nout = st->nout;
    out->names = calloc((size_t)st->dim, sizeof(char *));
    out->outnames = calloc((size_t)st->nout, sizeof(char *));
    for (int i = 0; i < st->dim; i++) out->names[i] = strdup(st->names[i]);
    for (int i = 0; i < st->nout; i++) out->outnames[i] = strdup(st->outnames[i]);
    size_t nn = (size_t)(n ? n : 1);
    out->id = malloc(nn * sizeof(long));
    out->x = malloc(nn * (size_t)st->dim * sizeof(double));
    out->y = malloc(nn * (size_t)(st->nout ? st->nout : 1) * sizeof(double));
    out->status = malloc(nn * sizeof(int));
    out->iteration = malloc(nn * sizeof(int));
    out->message = calloc(nn, sizeof(char *));
    int i = 0;
    while (i < n && sqlite3_step(s) == SQLITE_ROW) {
        out->id[i] = (long)sqlite3_column_int64(s, 0);
        out->iteration[i] = sqlite3_column_int(s, 1);
        out->status[i] = sqlite3_column_int(s, 2);
        const unsigned char *m = sqlite3_column_text(s, 3);
        out->message[i] = strdup(m ? (const char *)m : "");
        for (int d = 0; d < st->dim; d++) out->x[(size_t)i * st->dim + d] = sqlite3_column_double(s, 4 + d);
        for (int o = 0; o < st->nout; o++) {
            int col = 4 + st->dim + o;
            out->y[(size_t)i * st->nout + o] = sqlite3_column_type(s, col) == SQLITE_NULL ? NAN : sqlite3_column_double(s, col);
        }
        i++;
    }
    out->n = i;
    sqlite3_finalize(s);
    return 0;
}

int tn_samples_ok(const tn_samples *s, double **x, double **y) {
    size_t nn = (size_t)(s->n ? s->n : 1);
    *x = malloc(nn * (size_t)s->dim * sizeof(double));
    *y = malloc(nn * (size_t)(s->nout ? s->nout : 1) * sizeof(double));
    int k = 0;
    for (int i = 0; i < s->n; i++) {
        if (s->status[i] != 0) continue;
        int finite = 1;
        for (int o = 0; o < s->nout; o++) finite &= isfinite(s->y[(size_t)i * s->nout + o]);
        if (!finite) continue;
        memcpy(*x + (size_t)k * s->dim, s->x + (size_t)i * s->dim, (size_t)s->dim * sizeof(double));
        memcpy(*y + (size_t)k * s->nout, s->y + (size_t)i * s->nout, (size_t)s->nout * sizeof(double));
        k++;
    }
    return k;
}

static void csv_text(FILE *f, const char *t) {
    if (!strpbrk(t, ",\"\n")) {
        fputs(t, f);
        return;
    }
    fputc('"', f);
    for (; *t; t++) {
        if (*t == '"') fputc('"', f);
        fputc(*t, f);
    }
    fputc('"', f);
}

int tn_store_export_csv(tn_store *st, tn_context *ctx, const char *path) {
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f) return tn_error(ctx, TN_ERR_IO, "cannot write '%s': %s", tmp, strerror(errno));
    char sql[8192];
    size_t k = (size_t)snprintf(sql, sizeof sql, "SELECT iteration, status, message, steps, rhs_evals, wall_s");
    for (int i = 0; i < st->dim; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", st->names[i]);
    for (int i = 0; i < st->nout; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", st->outnames[i]);
    order_sql(st, sql + k, sizeof sql - k);
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(st->db, sql, -1, &s, NULL) != SQLITE_OK) {
        fclose(f);
        unlink(tmp);
        return db_error(ctx, st, "cannot read");
    }
    fprintf(f, "id");
    for (int i = 0; i < st->dim; i++) fprintf(f, ",%s", st->names[i]);
    for (int i = 0; i < st->nout; i++) fprintf(f, ",%s", st->outnames[i]);
    fprintf(f, ",status,message,steps,rhs_evals,wall_s,iteration\n");
    long id = 0;
    while (sqlite3_step(s) == SQLITE_ROW) {
        fprintf(f, "%ld", ++id);
        for (int i = 0; i < st->dim; i++) fprintf(f, ",%.17g", sqlite3_column_double(s, 6 + i));
        for (int i = 0; i < st->nout; i++) {
            int col = 6 + st->dim + i;
            if (sqlite3_column_type(s, col) == SQLITE_NULL) fprintf(f, ",nan");
            else fprintf(f, ",%.17g", sqlite3_column_double(s, col));
        }
        const unsigned char *m = sqlite3_column_text(s, 2);
        fprintf(f, ",%s,", tn_status_name(sqlite3_column_int(s, 1)));
        csv_text(f, m ? (const char *)m : "");
        fprintf(f, ",%lld,%lld,%.6g,%d\n", (long long)sqlite3_column_int64(s, 3), (long long)sqlite3_column_int64(s, 4),
                sqlite3_column_double(s, 5), sqlite3_column_int(s, 0));
    }
    sqlite3_finalize(s);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        unlink(tmp);
        return tn_error(ctx, TN_ERR_IO, "cannot write '%s'", tmp);
    }
    if (rename(tmp, path) != 0) return tn_error(ctx, TN_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
    return 0;
}

long tn_store_print_failures(tn_store *st, FILE *out, const char *prefix) {
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(st->db, "SELECT status, count(*), min(message) FROM samples WHERE status != 0 GROUP BY status ORDER BY 2 DESC",
                           -1, &s, NULL) != SQLITE_OK)
        return 0;
    long total = 0;
    while (sqlite3_step(s) == SQLITE_ROW) {
        long n = (long)sqlite3_column_int64(s, 1);
        const unsigned char *m = sqlite3_column_text(s, 2);
        fprintf(out, "%s%ld failed (%s), for example: %s\n", prefix, n, tn_status_name(sqlite3_column_int(s, 0)),
                m ? (const char *)m : "");
        total += n;
    }
    sqlite3_finalize(s);
    return total;
}
