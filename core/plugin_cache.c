/* The plugin cache (plugin_cache.h): one line per plugin file,
 * "PATH<TAB>DEV INO SIZE MTIME_S MTIME_NS CTIME_S CTIME_NS<TAB>KIND:NAME KIND:NAME...", then
 * optionally "<TAB>SNAPSHOT" (plugin_snapshot.h) and "<TAB>NAME=HASH NAME=HASH..." (the init
 * verdicts, hex hashes), after a first line naming the core's version and ABI (another core's
 * cache is ignored). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tentacle/plugin.h>

#include "plugin_cache.h"

typedef struct pc_entry {
    char *path, *plugins;
    char *snapshot; /* NULL: none */
    char *verdicts; /* "NAME=HASH ..." or NULL */
    tn_pcache_key key;
    int used;       /* looked up or put by this process: written first, never dropped */
} pc_entry;

/* The entries read from the file point into text, the file's contents read in one piece (one
 * read and no copies: fewer heap pages touched at each start, issue 17); the strings put later
 * are allocated, and freed through pc_free. */
struct tn_pcache {
    char file[PATH_MAX];
    char *text;
    size_t text_len;
    pc_entry *e;
    int n, cap, dirty;
};

static int in_text(const tn_pcache *c, const char *s) {
    uintptr_t p = (uintptr_t)s, t = (uintptr_t)c->text;
    return c->text && p >= t && p < t + c->text_len;
}

static void pc_free(const tn_pcache *c, char *s) {
    if (!in_text(c, s)) free(s);
}

/* "snapshots 2": the snapshots' format (plugin_snapshot.c); a cache of another format, as of
 * another core, is ignored and rewritten */
#define PC_HEAD_FMT "# tentacle %s plugin cache, ABI %d.%d, snapshots 2\n"

static int cache_file(char *out, size_t size) {
    const char *env = getenv("TENTACLE_PLUGIN_CACHE");
    if (env) {
        if (!*env || strcmp(env, "off") == 0) return -1;
        return snprintf(out, size, "%s", env) < (int)size ? 0 : -1;
    }
    const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
    int n;
    if (xdg && xdg[0] == '/') n = snprintf(out, size, "%s/tentacle/plugins.tsv", xdg);
    else if (home && *home) n = snprintf(out, size, "%s/.cache/tentacle/plugins.tsv", home);
    else return -1;
    return n > 0 && (size_t)n < size ? 0 : -1;
}

int tn_pcache_key_of(const char *path, tn_pcache_key *k) {
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISREG(st.st_mode)) return -1;
    memset(k, 0, sizeof *k);
    k->dev = (unsigned long long)st.st_dev;
    k->ino = (unsigned long long)st.st_ino;
    k->size = (unsigned long long)st.st_size;
    k->mtime_s = (long long)st.st_mtim.tv_sec;
    k->mtime_ns = (long long)st.st_mtim.tv_nsec;
    k->ctime_s = (long long)st.st_ctim.tv_sec;
    k->ctime_ns = (long long)st.st_ctim.tv_nsec;
    return 0;
}

static int key_eq(const tn_pcache_key *a, const tn_pcache_key *b) {
    return a->dev == b->dev && a->ino == b->ino && a->size == b->size && a->mtime_s == b->mtime_s &&
           a->mtime_ns == b->mtime_ns && a->ctime_s == b->ctime_s && a->ctime_ns == b->ctime_ns;
}

static pc_entry *find_in(const tn_pcache *c, const char *path) {
    for (int i = 0; i < c->n; i++)
        if (strcmp(c->e[i].path, path) == 0) return &c->e[i];
    return NULL;
}

/* The entry of path, marked used (the cache keeps what its users use; the mark is not part of
 * what a lookup reads). */
static pc_entry *find(const tn_pcache *c, const char *path) {
    pc_entry *e = find_in(c, path);
    if (e) e->used = 1;
    return e;
}

/* Appends an entry; its strings are copied, or taken as they are when they lie in c->text. */
static int add(tn_pcache *c, char *path, const tn_pcache_key *k, char *plugins, char *snapshot, char *verdicts) {
    if (c->n == c->cap) {
        int cap = c->cap ? 2 * c->cap : 32;
        pc_entry *e = realloc(c->e, (size_t)cap * sizeof *e);
        if (!e) return -1;
        c->e = e;
        c->cap = cap;
    }
    pc_entry *e = &c->e[c->n];
    int take = in_text(c, path);
    e->path = take ? path : strdup(path);
    e->plugins = take ? plugins : strdup(plugins);
    e->snapshot = !snapshot || !*snapshot ? NULL : take ? snapshot : strdup(snapshot);
    e->verdicts = !verdicts || !*verdicts ? NULL : take ? verdicts : strdup(verdicts);
    e->key = *k;
    e->used = 0;
    if (!e->path || !e->plugins || (snapshot && *snapshot && !e->snapshot) || (verdicts && *verdicts && !e->verdicts)) {
        pc_free(c, e->path);
        pc_free(c, e->plugins);
        pc_free(c, e->snapshot);
        pc_free(c, e->verdicts);
        return -1;
    }
    c->n++;
    return 0;
}

/* The key's seven numbers, separated by blanks, as "%llu %llu %llu %lld %lld %lld %lld" reads
 * them (strtoull and strtoll: a seventh of sscanf's instructions); -1 if one is missing. */
static int parse_key(const char *s, tn_pcache_key *k) {
    unsigned long long *u[3] = { &k->dev, &k->ino, &k->size };
    long long *v[4] = { &k->mtime_s, &k->mtime_ns, &k->ctime_s, &k->ctime_ns };
    char *end;
    for (int i = 0; i < 3; i++, s = end)
        if (*u[i] = strtoull(s, &end, 10), end == s) return -1;
    for (int i = 0; i < 4; i++, s = end)
        if (*v[i] = strtoll(s, &end, 10), end == s) return -1;
    return 0;
}

/* One line (its newline replaced by a NUL) into an entry; a malformed line is skipped. */
static void parse_line(tn_pcache *c, char *line) {
    char *t1 = strchr(line, '\t');
    char *t2 = t1 ? strchr(t1 + 1, '\t') : NULL;
    if (!t2) return;
    *t1 = *t2 = 0;
    char *t3 = strchr(t2 + 1, '\t'), *t4 = NULL;
    if (t3) {
        *t3 = 0;
        if ((t4 = strchr(t3 + 1, '\t'))) *t4 = 0;
    }
    tn_pcache_key k;
    if (parse_key(t1 + 1, &k) || line[0] != '/' || !t2[1]) return;
    if (!find_in(c, line)) add(c, line, &k, t2 + 1, t3 ? t3 + 1 : NULL, t4 ? t4 + 1 : NULL);
}

tn_pcache *tn_pcache_open(void) {
    tn_pcache *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    if (cache_file(c->file, sizeof c->file)) {
        free(c);
        return NULL;
    }
    int fd = open(c->file, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return c;
    struct stat st;
    char want[256];
    int head = snprintf(want, sizeof want, PC_HEAD_FMT, tn_version(), TN_ABI_MAJOR, TN_ABI_MINOR);
    if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > head && (c->text = malloc((size_t)st.st_size + 1))) {
        size_t len = 0;
        ssize_t r;
        while (len < (size_t)st.st_size && ((r = read(fd, c->text + len, (size_t)st.st_size - len)) > 0 ||
                                            (r < 0 && errno == EINTR)))
            if (r > 0) len += (size_t)r;
        c->text[len] = 0;
        c->text_len = len + 1;
        /* a file of another core or truncated in its first line gives an empty cache; a line that
         * a NUL, a truncation or garbage cut is skipped by parse_line */
        if ((size_t)head <= len && memcmp(c->text, want, (size_t)head) == 0)
            for (char *line = c->text + head, *end = c->text + len; line < end;) {
                char *nl = memchr(line, '\n', (size_t)(end - line));
                if (nl) *nl = 0;
                parse_line(c, line);
                line = nl ? nl + 1 : end;
            }
    }
    close(fd);
    return c;
}

const char *tn_pcache_lookup(const tn_pcache *c, const char *path, const tn_pcache_key *k) {
    if (!c) return NULL;
    const pc_entry *e = find(c, path);
    return e && key_eq(&e->key, k) ? e->plugins : NULL;
}

const char *tn_pcache_snapshot(const tn_pcache *c, const char *path, const tn_pcache_key *k) {
    if (!c) return NULL;
    const pc_entry *e = find(c, path);
    return e && key_eq(&e->key, k) ? e->snapshot : NULL;
}

void tn_pcache_put(tn_pcache *c, const char *path, const tn_pcache_key *k, const char *plugins,
                   const char *snapshot) {
    if (!c || path[0] != '/' || strpbrk(path, "\t\n") || !*plugins || strpbrk(plugins, "\t\n")) return;
    if (snapshot && strpbrk(snapshot, "\t\n")) snapshot = NULL;
    pc_entry *e = find(c, path);
    if (e) {
        char *p = strdup(plugins), *sn = snapshot ? strdup(snapshot) : NULL;
        if (!p || (snapshot && !sn)) {
            free(p);
            free(sn);
            return;
        }
        pc_free(c, e->plugins);
        pc_free(c, e->snapshot);
        pc_free(c, e->verdicts);
        e->plugins = p;
        e->snapshot = sn;
        e->verdicts = NULL;
        e->key = *k;
    } else if (add(c, (char *)path, k, (char *)plugins, (char *)snapshot, NULL)) {
        return;
    } else {
        c->e[c->n - 1].used = 1;
    }
    c->dirty = 1;
}

/* "NAME=HASH" into buf; -1 if it does not fit or the name has a space, '=', a tab or a newline. */
static int verdict_word(char *buf, size_t size, const char *name, unsigned long long hash) {
    if (!*name || strpbrk(name, " =\t\n")) return -1;
    int n = snprintf(buf, size, "%s=%llx", name, hash);
    return n > 0 && (size_t)n < size ? 0 : -1;
}

int tn_pcache_verdict(const tn_pcache *c, const char *path, const tn_pcache_key *k, const char *name,
                      unsigned long long hash) {
    if (!c) return 0;
    const pc_entry *e = find(c, path);
    char w[512];
    if (!e || !key_eq(&e->key, k) || !e->verdicts || verdict_word(w, sizeof w, name, hash)) return 0;
    size_t n = strlen(w);
    for (const char *p = strstr(e->verdicts, w); p; p = strstr(p + 1, w))
        if ((p == e->verdicts || p[-1] == ' ') && (p[n] == 0 || p[n] == ' ')) return 1;
    return 0;
}

void tn_pcache_put_verdict(tn_pcache *c, const char *path, const tn_pcache_key *k, const char *name,
                           unsigned long long hash) {
    char w[512];
    if (!c || tn_pcache_verdict(c, path, k, name, hash) || verdict_word(w, sizeof w, name, hash)) return;
    pc_entry *e = find(c, path);
    if (!e || !key_eq(&e->key, k)) return;
    /* the last TN_PCACHE_MAX_VERDICTS - 1 words, then the new one */
    const char *keep = e->verdicts ? e->verdicts : "";
    int words = *keep ? 1 : 0;
    for (const char *p = keep; *p; p++) words += *p == ' ';
    while (words-- >= TN_PCACHE_MAX_VERDICTS) {
        const char *sp = strchr(keep, ' ');
        keep = sp ? sp + 1 : "";
    }
    size_t len = strlen(keep) + strlen(w) + 2;
    char *v = malloc(len);
    if (!v) return;
    snprintf(v, len, "%s%s%s", keep, *keep ? " " : "", w);
    pc_free(c, e->verdicts);
    e->verdicts = v;
    c->dirty = 1;
}

/* mkdir -p of the folder holding file. */
static void make_parent(const char *file) {
    char d[PATH_MAX];
    snprintf(d, sizeof d, "%s", file);
    char *slash = strrchr(d, '/');
    if (!slash || slash == d) return;
    *slash = 0;
    for (char *p = d + 1; *p; p++)
        if (*p == '/') {
            *p = 0;
            mkdir(d, 0700);
            *p = '/';
        }
    mkdir(d, 0700);
}

static void write_entry(FILE *f, const pc_entry *e) {
    fprintf(f, "%s\t%llu %llu %llu %lld %lld %lld %lld\t%s", e->path, e->key.dev, e->key.ino, e->key.size,
            e->key.mtime_s, e->key.mtime_ns, e->key.ctime_s, e->key.ctime_ns, e->plugins);
    if (e->snapshot) fprintf(f, "\t%s%s%s", e->snapshot, e->verdicts ? "\t" : "", e->verdicts ? e->verdicts : "");
    fputc('\n', f);
}

/* The entries this process used first, then the others in their order, at most
 * TN_PCACHE_MAX_ENTRIES in all but for the used ones (every build tree a user ever ran would
 * otherwise stay in the file that each start reads); those of files gone are dropped. */
static void write_cache(const tn_pcache *c) {
    char tmp[PATH_MAX + 32];
    if (snprintf(tmp, sizeof tmp, "%s.tmp.%ld", c->file, (long)getpid()) >= (int)sizeof tmp) return;
    make_parent(c->file);
    FILE *f = fopen(tmp, "w");
    if (!f) return;
    fprintf(f, PC_HEAD_FMT, tn_version(), TN_ABI_MAJOR, TN_ABI_MINOR);
    int kept = 0;
    for (int pass = 1; pass >= 0; pass--)
        for (int i = 0; i < c->n; i++) {
            const pc_entry *e = &c->e[i];
            if (e->used != pass || (!pass && kept >= TN_PCACHE_MAX_ENTRIES) || access(e->path, F_OK) != 0) continue;
            write_entry(f, e);
            kept++;
        }
    if (fclose(f) != 0 || rename(tmp, c->file) != 0) unlink(tmp);
}

void tn_pcache_flush(tn_pcache *c) {
    if (!c || !c->dirty) return;
    write_cache(c);
    c->dirty = 0;
}

void tn_pcache_close(tn_pcache *c) {
    if (!c) return;
    tn_pcache_flush(c);
    for (int i = 0; i < c->n; i++) {
        pc_free(c, c->e[i].path);
        pc_free(c, c->e[i].plugins);
        pc_free(c, c->e[i].snapshot);
        pc_free(c, c->e[i].verdicts);
    }
    free(c->e);
    free(c->text);
    free(c);
}
