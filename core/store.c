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

#include <tentacle/host/fileguard.h>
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
    int lock;       /* the output folder's lock (a descriptor), or -1 */
    int wal;        /* opened for writing in WAL mode: closed back in rollback mode */
    const tn_constraints *con; /* samples.csv's violation column; NULL: none */
};

void tn_store_set_constraints(tn_store *st, const tn_constraints *c) { st->con = c && c->n ? c : NULL; }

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
        return tn_error(ctx, TN_ERR_STORE, "%s: not a tentacle store of these design variables: %s", st->path,
                        sqlite3_errmsg(st->db));
    size_t k = (size_t)snprintf(sql, sizeof sql, "INSERT OR IGNORE INTO samples(iteration, config_hash, x");
    for (int i = 0; i < st->dim; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", st->names[i]);
    for (int i = 0; i < st->nout; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", st->outnames[i]);
    k += (size_t)snprintf(sql + k, sizeof sql - k,
                          ", status, message, steps, rhs_evals, jac_evals, wall_s, model, waveform, integrator) VALUES (?, ?, ?");
    for (int i = 0; i < st->dim + st->nout + 9; i++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", ?");
    snprintf(sql + k, sizeof sql - k, ")");
    if (sqlite3_prepare_v2(st->db, sql, -1, &st->insert, NULL) != SQLITE_OK)
        return tn_error(ctx, TN_ERR_STORE, "%s: not a tentacle store of these design variables and outputs: %s",
                        st->path, sqlite3_errmsg(st->db));
    return 0;
}

void tn_store_close(tn_store *st) {
    if (!st) return;
    sqlite3_finalize(st->lookup);
    sqlite3_finalize(st->insert);
    /* A writer leaves the store in rollback mode (its WAL merged and removed): a read-only
     * connection to a WAL store would add samples.db-wal and -shm to a finished study's
     * folder. A killed writer leaves the WAL, which the next writer merges. Refused (another
     * connection still open), the store stays in WAL mode, as good a store. */
    if (st->wal) sqlite3_exec(st->db, "PRAGMA journal_mode=DELETE", NULL, NULL, NULL);
    sqlite3_close(st->db);
    if (st->lock >= 0) close(st->lock);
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

/* PRAGMA quick_check on an existing store: 0 when it says "ok", else TN_ERR_STORE. */
static int check_integrity(tn_context *ctx, tn_store *st) {
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(st->db, "PRAGMA quick_check(1)", -1, &s, NULL) != SQLITE_OK)
        return tn_error(ctx, TN_ERR_STORE, "%s: %s (%s); it is left untouched", st->path,
                        sqlite3_errcode(st->db) == SQLITE_NOTADB ? "not a tentacle store" : "damaged, or not a tentacle store",
                        sqlite3_errmsg(st->db));
    int r = sqlite3_step(s);
    const unsigned char *v = r == SQLITE_ROW ? sqlite3_column_text(s, 0) : NULL;
    char what[512];
    snprintf(what, sizeof what, "%s", v ? (const char *)v : sqlite3_errmsg(st->db));
    sqlite3_finalize(s);
    if (r == SQLITE_ROW && strcmp(what, "ok") == 0) return 0;
    return tn_error(ctx, TN_ERR_STORE, "%s is damaged (quick_check: %s); it is left untouched: restore it from a copy or choose another output folder (-o DIR)",
                    st->path, what);
}

/* A new store: its schema is committed in DIR/samples.db.tmp.PID, which is then renamed into
 * place, so that a kill at any moment leaves either no store or a complete empty one. */
static int create_store(tn_context *ctx, tn_store *st, const tn_runtime *rt, const tn_output_desc *outputs, int nout,
                        const char *hash) {
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp.%d", st->path, (int)getpid());
    unlink(tmp);
    const tn_space *sp = tn_runtime_space(rt);
    st->dim = sp->dim;
    st->nout = nout;
    for (int i = 0; i < sp->dim; i++) st->names[i] = strdup(sp->name[i]);
    for (int i = 0; i < nout; i++) st->outnames[i] = strdup(outputs[i].name);
    snprintf(st->hash, sizeof st->hash, "%s", hash);
    if (sqlite3_open_v2(tmp, &st->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, NULL) != SQLITE_OK)
        return tn_error(ctx, TN_ERR_STORE, "%s: cannot create: %s", st->path, st->db ? sqlite3_errmsg(st->db) : "out of memory");
    char list[4096];
    int rc = exec(ctx, st, "PRAGMA journal_mode=DELETE; BEGIN;");
    if (!rc) rc = create_schema(ctx, st);
    if (!rc) rc = tn_store_meta_set(st, ctx, "format", TN_STORE_FORMAT);
    join_names(list, sizeof list, st->names, st->dim);
    if (!rc) rc = tn_store_meta_set(st, ctx, "design", list);
    join_names(list, sizeof list, st->outnames, st->nout);
    if (!rc) rc = tn_store_meta_set(st, ctx, "outputs", list);
    if (!rc) rc = tn_store_meta_set(st, ctx, "sim_hash", st->hash);
    if (!rc) rc = exec(ctx, st, "COMMIT;");
    sqlite3_close(st->db);
    st->db = NULL;
    if (!rc && rename(tmp, st->path) != 0)
        rc = tn_error(ctx, TN_ERR_STORE, "%s: cannot create: %s", st->path, strerror(errno));
    if (rc) unlink(tmp);
    return rc;
}

int tn_store_open(tn_context *ctx, const char *dir, tn_store_mode mode, const tn_runtime *rt,
                  const tn_output_desc *outputs, int nout, tn_store **out) {
    *out = NULL;
    tn_store *st = calloc(1, sizeof *st);
    if (!st) return tn_error(ctx, TN_ERR_NOMEM, "out of memory");
    st->lock = -1;
    int n = snprintf(st->path, sizeof st->path, "%s/samples.db", dir);
    int rc = 0;
    if (n >= (int)sizeof st->path) {
        rc = tn_error(ctx, TN_ERR_INVALID, "the output folder's path is %zu characters long, more than %zu: '%.200s...'",
                      strlen(dir), sizeof st->path - 12, dir);
        goto fail;
    }
    if (mode != TN_STORE_READ && mkdir(dir, 0777) != 0 && errno != EEXIST) {
        rc = tn_error(ctx, TN_ERR_IO, "cannot create output folder '%s': %s", dir, strerror(errno));
        goto fail;
    }
    if (mode != TN_STORE_READ && (st->lock = tn_dir_lock(ctx, dir)) < 0) {
        rc = TN_ERR_STORE;
        goto fail;
    }
    struct stat sb;
    int exists = stat(st->path, &sb) == 0;
    if (exists && !S_ISREG(sb.st_mode)) {
        rc = tn_error(ctx, TN_ERR_STORE, "%s is not a regular file, not a tentacle store", st->path);
        goto fail;
    }
    /* An empty file is what an older tentacle killed while creating the store left: no data. */
    if (mode != TN_STORE_READ && exists && sb.st_size == 0 && unlink(st->path) == 0) exists = 0;
    if (mode == TN_STORE_READ && !exists) {
        rc = tn_error(ctx, TN_ERR_IO, "%s: no such store (run `tentacle doe` or `tentacle run` first)", st->path);
        goto fail;
    }
    if (mode != TN_STORE_READ && exists && access(st->path, W_OK) != 0) {
        rc = tn_error(ctx, TN_ERR_STORE, "%s cannot be written (%s); nothing was simulated", st->path, strerror(errno));
        goto fail;
    }
    char hash[32] = "";
    if (mode != TN_STORE_READ) snprintf(hash, sizeof hash, "%016" PRIx64, tn_runtime_sim_hash(rt));
    if (mode != TN_STORE_READ && !exists && (rc = create_store(ctx, st, rt, outputs, nout, hash))) goto fail;
    if (!exists) {
        for (int i = 0; i < st->dim; i++) free(st->names[i]);
        for (int i = 0; i < st->nout; i++) free(st->outnames[i]);
        st->dim = st->nout = 0;
    }
    int flags = mode == TN_STORE_READ ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
    char name[3200];
    snprintf(name, sizeof name, "%s", st->path);
    if (mode == TN_STORE_READ && access(dir, W_OK) != 0) {
        /* SQLite writes a WAL index next to the store even to read it: in a folder one cannot
         * write, a store closed cleanly (no samples.db-wal with data) is read as immutable. */
        char wal[1100];
        snprintf(wal, sizeof wal, "%s-wal", st->path);
        if (stat(wal, &sb) == 0 && sb.st_size > 0) {
            rc = tn_error(ctx, TN_ERR_STORE,
                          "%s cannot be read: its folder cannot be written and it has results in %s that SQLite must merge; make the folder writable, or copy it",
                          st->path, wal);
            goto fail;
        }
        size_t k = (size_t)snprintf(name, sizeof name, "file:");
        for (const char *c = st->path; *c && k + 4 < sizeof name; c++)
            k += *c == '%' || *c == '?' || *c == '#' ? (size_t)snprintf(name + k, sizeof name - k, "%%%02X", (unsigned char)*c)
                                                     : (size_t)snprintf(name + k, sizeof name - k, "%c", *c);
        snprintf(name + k, sizeof name - k, "?immutable=1");
        flags |= SQLITE_OPEN_URI;
    }
    if (sqlite3_open_v2(name, &st->db, flags | SQLITE_OPEN_NOMUTEX, NULL) != SQLITE_OK) {
        rc = tn_error(ctx, TN_ERR_STORE, "%s: cannot open: %s", st->path, st->db ? sqlite3_errmsg(st->db) : "out of memory");
        goto fail;
    }
    sqlite3_busy_timeout(st->db, 10000);
    /* Every check reads only: a refused store keeps its bytes. */
    if ((rc = check_integrity(ctx, st))) goto fail;
    if ((rc = read_meta(ctx, st))) goto fail;
    if (mode != TN_STORE_READ) {
        const tn_space *sp = tn_runtime_space(rt);
        int same = st->dim == sp->dim && st->nout == nout && strcmp(st->hash, hash) == 0;
        for (int i = 0; same && i < sp->dim; i++) same = strcmp(st->names[i], sp->name[i]) == 0;
        if (!same) {
            rc = tn_error(ctx, TN_ERR_STORE,
                          "%s holds samples of another configuration (hash %s, this one %s); choose another output folder (-o) or the configuration in %s/study.ini",
                          st->path, st->hash, hash, dir);
            goto fail;
        }
    }
    if ((rc = prepare(ctx, st))) goto fail;
    if (mode != TN_STORE_READ) {
        sqlite3_finalize(st->lookup);
        sqlite3_finalize(st->insert);
        st->lookup = st->insert = NULL;
        if ((rc = exec(ctx, st, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;"))) goto fail;
        st->wal = 1;
        if (sqlite3_db_readonly(st->db, "main") == 1) {
            rc = tn_error(ctx, TN_ERR_STORE, "%s cannot be written (read-only); nothing was simulated", st->path);
            goto fail;
        }
        if ((rc = prepare(ctx, st))) goto fail;
        const int kinds[3] = { TN_KIND_MODEL, TN_KIND_WAVEFORM, TN_KIND_INTEGRATOR };
        for (int i = 0; i < 3; i++) snprintf(st->plugins[i], sizeof st->plugins[i], "%s", tn_runtime_plugin(rt, kinds[i])->name);
    }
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

/* The records of an existing CSV file after its header (quoted newlines inside a field do not
 * count), or -1 when there is none. */
static long csv_rows(const char *path) {
    size_t len;
    int rc;
    tn_context *quiet = tn_context_new(1);
    char *text = quiet ? tn_file_read(quiet, path, TN_MAX_TABLE_BYTES, &len, &rc) : NULL;
    tn_context_free(quiet);
    if (!text) return -1;
    long lines = 0;
    int quoted = 0;
    for (size_t i = 0; i < len; i++) {
        if (text[i] == '"') quoted = !quoted;
        else if (text[i] == '\n' && !quoted) lines++;
    }
    free(text);
    return lines > 0 ? lines - 1 : 0;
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
    if (st->con) fprintf(f, ",violation");
    fprintf(f, ",status,message,steps,rhs_evals,wall_s,iteration\n");
    long id = 0;
    while (sqlite3_step(s) == SQLITE_ROW) {
        fprintf(f, "%ld", ++id);
        for (int i = 0; i < st->dim; i++) fprintf(f, ",%.17g", sqlite3_column_double(s, 6 + i));
        double y[TN_MAX_OUTPUTS];
        for (int i = 0; i < st->nout; i++) {
            int col = 6 + st->dim + i;
            y[i] = sqlite3_column_type(s, col) == SQLITE_NULL ? NAN : sqlite3_column_double(s, col);
            if (sqlite3_column_type(s, col) == SQLITE_NULL) fprintf(f, ",nan");
            else fprintf(f, ",%.17g", sqlite3_column_double(s, col));
        }
        if (st->con && sqlite3_column_int(s, 1) != 0) fprintf(f, ",");
        else if (st->con) fprintf(f, ",%.17g", tn_constraints_violation(st->con, y));
        const unsigned char *m = sqlite3_column_text(s, 2);
        fprintf(f, ",%s,", tn_status_name(sqlite3_column_int(s, 1)));
        csv_text(f, m ? (const char *)m : "");
        fprintf(f, ",%lld,%lld,%.6g,%d\n", (long long)sqlite3_column_int64(s, 3), (long long)sqlite3_column_int64(s, 4),
                sqlite3_column_double(s, 5), sqlite3_column_int(s, 0));
    }
    int step = sqlite3_errcode(st->db);
    sqlite3_finalize(s);
    int bad = ferror(f);
    bad |= fflush(f) != 0;
    bad |= fsync(fileno(f)) != 0;
    if (fclose(f) != 0 || bad) {
        unlink(tmp);
        return tn_error(ctx, TN_ERR_IO, "cannot write '%s'", tmp);
    }
    if (step != SQLITE_DONE && step != SQLITE_OK && step != SQLITE_ROW) {
        unlink(tmp);
        return db_error(ctx, st, "cannot read its samples; samples.csv is left as it was");
    }
    /* Never fewer rows than the table the user already has, without a word. */
    long before = csv_rows(path);
    if (before > id) {
        unlink(tmp);
        return tn_error(ctx, TN_ERR_STORE, "%s holds %ld samples and the store %s only %ld: %s is left as it was",
                        path, before, st->path, id, path);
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
