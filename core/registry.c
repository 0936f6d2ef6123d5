/* The plugin loader: dlopen, the entry symbol, the checks of the ABI, the search path. A file
 * of the search path that the plugin cache (plugin_cache.c) knows, unchanged, is listed by its
 * plugins' kinds and names without being loaded; it is loaded, with every check, when one of
 * its plugins is looked up (tn_registry_find) or when the whole registry is read
 * (tn_registry_count, tn_registry_at). tn_registry_peek reads such a plugin's descriptor from
 * the cache's snapshot (plugin_snapshot.c) instead, loading nothing. */
#define _GNU_SOURCE
#include <dirent.h>
#include <sys/stat.h>
#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <tentacle/host/registry.h>

#include "host_module.h"
#include "plugin_cache.h"
#include "plugin_snapshot.h"

typedef struct reg_entry {
    const tn_plugin_desc *desc; /* NULL: listed from the cache, not loaded yet */
    const tn_plugin_desc *snap; /* listed: its snapshot once read (tn_registry_peek), else NULL */
    int snap_init;              /* whether the snapshot's plugin has an init */
    int snap_texts;             /* whether snap has its summary and help texts */
    int kind;
    char *name;
    char *file;
    char *dir;  /* the folder it was found in, for "first match wins" */
    tn_pcache_key key;          /* the file's, when keyed */
    int keyed;
} reg_entry;

typedef struct reg_refusal {
    int kind;     /* 0 if the file was refused before a descriptor was read */
    char *name;   /* NULL likewise */
    char *file;
    char *reason; /* the whole message, "FILE: refused: ..." */
} reg_refusal;

struct tn_registry {
    reg_entry *e;
    int n, cap;
    reg_refusal *r;
    int nr, capr;
    void **handles;
    int nh, caph;
    int nlazy;          /* entries listed from the cache, not loaded yet */
    tn_pcache *cache;   /* from the scan of the search path until the registry is freed */
    tn_snapshot **snaps; /* every snapshot read, freed with the registry */
    int nsnaps, capsnaps;
    tn_context *log;    /* the scan's logger, for files loaded later (a clone) */
};

tn_registry *tn_registry_new(void) { return calloc(1, sizeof(tn_registry)); }

void tn_registry_free(tn_registry *reg) {
    if (!reg) return;
    for (int i = 0; i < reg->n; i++) {
        free(reg->e[i].name);
        free(reg->e[i].file);
        free(reg->e[i].dir);
    }
    free(reg->e);
    for (int i = 0; i < reg->nr; i++) {
        free(reg->r[i].name);
        free(reg->r[i].file);
        free(reg->r[i].reason);
    }
    free(reg->r);
    for (int i = 0; i < reg->nh; i++) dlclose(reg->handles[i]);
    free(reg->handles);
    for (int i = 0; i < reg->nsnaps; i++) tn_snapshot_free(reg->snaps[i]);
    free(reg->snaps);
    tn_pcache_close(reg->cache);
    tn_context_free(reg->log);
    free(reg);
}

static void load_listed(tn_registry *reg, const char *file);
static void load_all_listed(tn_registry *reg);
static void cache_loaded(tn_registry *reg, const char *path, const tn_pcache_key *key, int first);

/* The registry is logically const for its readers: loading a listed file on demand changes
 * only what is loaded, not which plugins it holds. */
int tn_registry_count(const tn_registry *reg) {
    load_all_listed((tn_registry *)reg);
    return reg->n;
}

const tn_plugin_desc *tn_registry_at(const tn_registry *reg, int i, const char **file) {
    load_all_listed((tn_registry *)reg);
    if (file) *file = reg->e[i].file;
    return reg->e[i].desc;
}

const char *tn_registry_file(const tn_registry *reg, const tn_plugin_desc *desc) {
    for (int i = 0; desc && i < reg->n; i++)
        if (reg->e[i].desc == desc || reg->e[i].snap == desc) return reg->e[i].file;
    return NULL;
}

const tn_plugin_desc *tn_registry_find_any(const tn_registry *reg, const char *name) {
    for (int i = 0; i < reg->n; i++)
        if (strcmp(reg->e[i].name, name) == 0) return tn_registry_find(reg, reg->e[i].kind, name);
    return NULL;
}

static const reg_entry *find_entry(const tn_registry *reg, int kind, const char *name) {
    for (int i = 0; i < reg->n; i++)
        if (reg->e[i].kind == kind && strcmp(reg->e[i].name, name) == 0)
            return &reg->e[i];
    return NULL;
}

/* Remembers a refusal (the message in ctx) for `tentacle plugins` and the runtime. */
static void note_refusal(tn_registry *reg, const tn_context *ctx, const tn_plugin_desc *d, const char *file) {
    if (reg->nr == reg->capr) {
        int cap = reg->capr ? 2 * reg->capr : 8;
        reg_refusal *r = realloc(reg->r, (size_t)cap * sizeof *r);
        if (!r) return;
        reg->r = r;
        reg->capr = cap;
    }
    int named = d && d->struct_size >= TN_PLUGIN_DESC_MIN_SIZE && d->name;
    reg_refusal *r = &reg->r[reg->nr++];
    r->kind = named ? (int)d->kind : 0;
    r->name = named ? strdup(d->name) : NULL;
    r->file = strdup(file);
    r->reason = strdup(tn_errmsg(ctx));
}

int tn_registry_refused_count(const tn_registry *reg) { return reg->nr; }

const char *tn_registry_refused_at(const tn_registry *reg, int i, int *kind, const char **name,
                                   const char **file) {
    if (kind) *kind = reg->r[i].kind;
    if (name) *name = reg->r[i].name;
    if (file) *file = reg->r[i].file;
    return reg->r[i].reason;
}

const char *tn_registry_refusal(const tn_registry *reg, int kind, const char *name) {
    for (int i = 0; i < reg->nr; i++)
        if (reg->r[i].kind == kind && reg->r[i].name && strcmp(reg->r[i].name, name) == 0)
            return reg->r[i].reason;
    return NULL;
}

/* The size of the state field an option of this type writes. */
static size_t field_size(tn_opt_type t) {
    switch (t) {
    case TN_OPT_BOOL: case TN_OPT_INT: case TN_OPT_ENUM: return sizeof(int);
    case TN_OPT_DOUBLE: return sizeof(double);
    case TN_OPT_STRING: return TN_STR_MAX;
    case TN_OPT_DLIST: return sizeof(tn_dlist);
    }
    return 0;
}

/* Checks a descriptor's option table as the core will use it: unique names, known types,
 * fields inside the state, every default parsing and in range. The message names the option
 * and says that the fault is the plugin's. */
static int check_options(tn_context *ctx, const tn_plugin_desc *d, const char *kname) {
    if (!d->options) return 0;
    char *scratch = calloc(1, d->state_size ? d->state_size : 1);
    if (!scratch) return tn_error(ctx, TN_ERR_NOMEM, "out of memory checking plugin '%s'", d->name);
    int rc = 0;
    for (const tn_option *o = d->options; o->name && !rc; o++) {
        for (const tn_option *p = d->options; p < o; p++)
            if (strcmp(p->name, o->name) == 0) {
                rc = tn_error(ctx, TN_ERR_PLUGIN, "option '%s' is declared twice", o->name);
                break;
            }
        if (rc) break;
        size_t fs = field_size(o->type);
        if (!fs) rc = tn_error(ctx, TN_ERR_PLUGIN, "option '%s' has an unknown type %d", o->name, (int)o->type);
        else if (o->offset + fs > d->state_size)
            rc = tn_error(ctx, TN_ERR_PLUGIN, "option '%s' writes bytes %zu to %zu, outside the state of %zu bytes",
                          o->name, o->offset, o->offset + fs, d->state_size);
        else if (o->def && tn_option_parse(ctx, o, scratch, o->def))
            rc = tn_error_prefix(ctx, "option '%s' has the default '%s'", o->name, o->def);
    }
    free(scratch);
    if (!rc) return 0;
    char why[1024];
    snprintf(why, sizeof why, "%s", tn_errmsg(ctx));
    return tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' has a faulty option table (a fault of the plugin, not of the configuration): %s",
                    kname, d->name, why);
}

/* Checks one descriptor; on refusal records "FILE: refused: reason". */
static int check_desc(const tn_registry *reg, tn_context *ctx, const tn_plugin_desc *d,
                      const char *file) {
    if (d->abi_major != TN_ABI_MAJOR)
        return tn_error(ctx, TN_ERR_PLUGIN, "%s: refused: built for plugin ABI %u.%u, this core has ABI %d.%d (another major version)",
                        file, d->abi_major, d->abi_minor, TN_ABI_MAJOR, TN_ABI_MINOR);
    if (d->abi_minor > TN_ABI_MINOR)
        return tn_error(ctx, TN_ERR_PLUGIN, "%s: refused: built for plugin ABI %u.%u, newer than this core's %d.%d",
                        file, d->abi_major, d->abi_minor, TN_ABI_MAJOR, TN_ABI_MINOR);
    if (d->struct_size < TN_PLUGIN_DESC_MIN_SIZE)
        return tn_error(ctx, TN_ERR_PLUGIN, "%s: refused: its descriptor is %u bytes, smaller than the %zu bytes of ABI %d.0",
                        file, d->struct_size, (size_t)TN_PLUGIN_DESC_MIN_SIZE, TN_ABI_MAJOR);
    const char *kname = tn_kind_name((int)d->kind);
    if (!kname)
        return tn_error(ctx, TN_ERR_PLUGIN, "%s: refused: unknown plugin kind %u (known: model, waveform, integrator, sampler, surrogate, optimizer)",
                        file, d->kind);
    if (!d->name || !*d->name)
        return tn_error(ctx, TN_ERR_PLUGIN, "%s: refused: the %s plugin has no name", file, kname);
    if (tn_kind_check_ops(ctx, d) || check_options(ctx, d, kname)) return tn_error_prefix(ctx, "%s: refused", file);
    const reg_entry *dup = find_entry(reg, (int)d->kind, d->name);
    if (dup)
        return tn_error(ctx, TN_ERR_PLUGIN, "%s: refused: a %s plugin named '%s' is already loaded from %s",
                        file, kname, d->name, dup->file);
    return 0;
}

const tn_plugin_desc *tn_registry_find(const tn_registry *reg, int kind, const char *name) {
    const reg_entry *e = find_entry(reg, kind, name);
    if (e && !e->desc) {
        load_listed((tn_registry *)reg, e->file);
        e = find_entry(reg, kind, name);
    }
    return e ? e->desc : NULL;
}

static int push_entry(tn_registry *reg, const tn_plugin_desc *d, int kind, const char *name, const char *file,
                      const char *dir) {
    if (reg->n == reg->cap) {
        int cap = reg->cap ? 2 * reg->cap : 32;
        reg_entry *e = realloc(reg->e, (size_t)cap * sizeof *e);
        if (!e) return TN_ERR_NOMEM;
        reg->e = e;
        reg->cap = cap;
    }
    reg_entry *e = &reg->e[reg->n];
    memset(e, 0, sizeof *e);
    e->desc = d;
    e->kind = kind;
    e->name = strdup(name);
    e->file = strdup(file);
    e->dir = strdup(dir ? dir : "");
    if (!e->name || !e->file || !e->dir) {
        free(e->name);
        free(e->file);
        free(e->dir);
        return TN_ERR_NOMEM;
    }
    reg->n++;
    return 0;
}

static int push(tn_registry *reg, const tn_plugin_desc *d, const char *file, const char *dir) {
    return push_entry(reg, d, (int)d->kind, d->name, file, dir);
}

static void drop_entry(tn_registry *reg, int i) {
    free(reg->e[i].name);
    free(reg->e[i].file);
    free(reg->e[i].dir);
    memmove(&reg->e[i], &reg->e[i + 1], (size_t)(reg->n - i - 1) * sizeof reg->e[0]);
    reg->n--;
}

int tn_registry_add(tn_registry *reg, tn_context *ctx, const tn_plugin_desc *desc, const char *origin) {
    int rc = check_desc(reg, ctx, desc, origin);
    if (rc) note_refusal(reg, ctx, desc, origin);
    return rc ? rc : push(reg, desc, origin, NULL);
}

static int load_in(tn_registry *reg, tn_context *ctx, const char *path, const char *dir) {
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        tn_error(ctx, TN_ERR_PLUGIN, "%s: refused: cannot be loaded: %s", path, dlerror());
        note_refusal(reg, ctx, NULL, path);
        return TN_ERR_PLUGIN;
    }
    void *sym = dlsym(h, TN_PLUGIN_ENTRY_NAME);
    if (!sym) {
        /* A C++ plugin without extern "C" exports the entry under its mangled name. */
        int mangled = dlsym(h, "_Z15tn_plugin_entryv") != NULL;
        dlclose(h);
        if (mangled)
            tn_error(ctx, TN_ERR_PLUGIN, "%s: refused: no entry symbol '%s', but a C++-mangled '_Z15tn_plugin_entryv' (define it with TN_PLUGIN_DEFINE, or declare it extern \"C\")",
                     path, TN_PLUGIN_ENTRY_NAME);
        else
            tn_error(ctx, TN_ERR_PLUGIN, "%s: refused: no entry symbol '%s'", path, TN_PLUGIN_ENTRY_NAME);
        note_refusal(reg, ctx, NULL, path);
        return TN_ERR_PLUGIN;
    }
    tn_plugin_entry_fn entry;
    memcpy(&entry, &sym, sizeof entry);
    const tn_plugin_desc *const *list = entry();
    if (!list || !list[0]) {
        dlclose(h);
        tn_error(ctx, TN_ERR_PLUGIN, "%s: refused: its entry returned no descriptor", path);
        note_refusal(reg, ctx, NULL, path);
        return TN_ERR_PLUGIN;
    }
    /* First match wins: a file whose plugin was already found in an earlier folder is skipped. */
    if (dir) {
        for (int i = 0; list[i]; i++) {
            const tn_plugin_desc *d = list[i];
            if (d->abi_major != TN_ABI_MAJOR || d->struct_size < TN_PLUGIN_DESC_MIN_SIZE || !d->name) continue;
            const reg_entry *dup = find_entry(reg, (int)d->kind, d->name);
            if (dup && strcmp(dup->dir, dir) != 0) {
                dlclose(h);
                return 1;
            }
        }
    }
    int first = reg->n, rc = 0;
    for (int i = 0; list[i] && !rc; i++) {
        rc = check_desc(reg, ctx, list[i], path);
        if (rc) note_refusal(reg, ctx, list[i], path);
        else rc = push(reg, list[i], path, dir);
    }
    if (rc) {
        while (reg->n > first) drop_entry(reg, reg->n - 1);
        dlclose(h);
        return rc;
    }
    if (reg->nh == reg->caph) {
        int cap = reg->caph ? 2 * reg->caph : 16;
        void **hs = realloc(reg->handles, (size_t)cap * sizeof *hs);
        if (!hs) { dlclose(h); return TN_ERR_NOMEM; }
        reg->handles = hs;
        reg->caph = cap;
    }
    reg->handles[reg->nh++] = h;
    return 0;
}

int tn_registry_load(tn_registry *reg, tn_context *ctx, const char *path) {
    return load_in(reg, ctx, path, NULL);
}

/* Whether the cache holds a snapshot of path in this core's layout for the entries first.. just
 * loaded from it: two texts a descriptor (an older core's, or none, does not). Counted, not
 * parsed: loading a file must not cost parsing its snapshot. */
static int snapshot_reads(const tn_registry *reg, const char *path, const tn_pcache_key *key, int first) {
    const char *text = tn_pcache_snapshot(reg->cache, path, key);
    if (!text || text[0] != '\x1e') return 0;
    int n = 0;
    for (const char *p = text; (p = strchr(p, '\x1e')) != NULL; p++) n++;
    return n == 2 * (reg->n - first);
}

/* Loads a file whose plugins were listed from the cache, in their place in the registry: a
 * refusal is remembered and logged as the scan would have. */
static void load_listed(tn_registry *reg, const char *file) {
    int at = -1, keyed = 0;
    tn_pcache_key key;
    char *path = strdup(file), *dir = NULL; /* file is an entry's, freed below */
    for (int i = 0; path && i < reg->n; i++) {
        reg_entry *e = &reg->e[i];
        if (e->desc || strcmp(e->file, path) != 0) continue;
        if (at < 0) {
            at = i;
            dir = strdup(e->dir);
            key = e->key;
            keyed = e->keyed;
        }
        drop_entry(reg, i--);
        reg->nlazy--;
    }
    tn_context *ctx = reg->log ? tn_context_clone(reg->log) : tn_context_new(0);
    if (at >= 0 && path && dir && ctx) {
        int before = reg->n;
        int rc = load_in(reg, ctx, path, dir);
        if (rc < 0) tn_log(ctx, TN_LOG_WARN, "%s", tn_errmsg(ctx));
        /* an entry without a snapshot that reads (an older core's) gets one */
        if (rc == 0 && keyed && reg->cache && !snapshot_reads(reg, path, &key, before))
            cache_loaded(reg, path, &key, before);
        /* the new entries back where the listed ones were */
        int added = reg->n - before;
        for (int i = before; i < reg->n; i++) {
            reg->e[i].key = key;
            reg->e[i].keyed = keyed;
        }
        if (added > 0 && at < before) {
            reg_entry tmp[64];
            if (added <= 64) {
                memcpy(tmp, &reg->e[before], (size_t)added * sizeof tmp[0]);
                memmove(&reg->e[at + added], &reg->e[at], (size_t)(before - at) * sizeof tmp[0]);
                memcpy(&reg->e[at], tmp, (size_t)added * sizeof tmp[0]);
            }
        }
    }
    tn_context_free(ctx);
    free(path);
    free(dir);
}

static void load_all_listed(tn_registry *reg) {
    for (int i = 0; reg->nlazy > 0 && i < reg->n; i++)
        if (!reg->e[i].desc) load_listed(reg, reg->e[i].file), i = -1;
}

/* list_cached's work on buf, its copy of the plugin list (cut into words here). */
static int list_words(tn_registry *reg, const char *path, const char *dir, char *buf, const tn_pcache_key *key) {
    int kinds[64], n = 0;
    char *names[64], *save = NULL;
    for (char *tok = strtok_r(buf, " ", &save); tok; tok = strtok_r(NULL, " ", &save)) {
        char *colon = strchr(tok, ':');
        if (!colon || n == 64) return -1;
        *colon = 0;
        kinds[n] = atoi(tok);
        names[n] = colon + 1;
        if (!tn_kind_name(kinds[n]) || !*names[n]) return -1;
        n++;
    }
    if (!n) return -1;
    for (int i = 0; i < n; i++) {
        const reg_entry *dup = find_entry(reg, kinds[i], names[i]);
        if (dup) return strcmp(dup->dir, dir) != 0 ? 0 : -1;
    }
    int first = reg->n;
    for (int i = 0; i < n; i++) {
        if (push_entry(reg, NULL, kinds[i], names[i], path, dir)) {
            while (reg->n > first) drop_entry(reg, reg->n - 1);
            return -1;
        }
        reg->e[reg->n - 1].key = *key;
        reg->e[reg->n - 1].keyed = 1;
    }
    reg->nlazy += n;
    return 1;
}

/* Lists the plugins of path from the cache (not loading it): 1 when listed, 0 when skipped
 * because a plugin of it was found in an earlier folder (first match wins), -1 when the file
 * must be loaded (no entry for this version of it, or a name that an earlier file of the same
 * folder holds, which loading refuses). */
static int list_cached(tn_registry *reg, const char *path, const char *dir, const char *plugins,
                       const tn_pcache_key *key) {
    /* a copy to cut into words, on the heap: this runs at the deepest point of the start, where
     * each 4 KB more of stack is one more page fault (issue 17) */
    char *buf = strdup(plugins);
    int rc = buf ? list_words(reg, path, dir, buf, key) : -1;
    free(buf);
    return rc;
}

/* Enters the plugins just loaded from path (entries first.. of the registry) in the cache, with
 * the snapshot of their descriptors. */
static void cache_loaded(tn_registry *reg, const char *path, const tn_pcache_key *key, int first) {
    char buf[4096];
    size_t len = 0;
    const tn_plugin_desc *descs[64];
    if (reg->n - first > 64) return;
    for (int i = first; i < reg->n; i++) {
        int k = snprintf(buf + len, sizeof buf - len, "%s%d:%s", len ? " " : "", reg->e[i].kind, reg->e[i].name);
        if (k < 0 || (size_t)k >= sizeof buf - len || strpbrk(reg->e[i].name, " :")) return;
        len += (size_t)k;
        descs[i - first] = reg->e[i].desc;
        reg->e[i].key = *key;
        reg->e[i].keyed = 1;
    }
    if (!len) return;
    char *snap = tn_snapshot_write(descs, reg->n - first);
    tn_pcache_put(reg->cache, path, key, buf, snap);
    free(snap);
}

/* Reads a listed entry's descriptor from its file's snapshot (the entry's place among the
 * file's entries is the descriptor's in the snapshot), with its texts if asked; 0 if the entry
 * has one then. */
static int read_snapshot(tn_registry *reg, reg_entry *e, int texts) {
    if (e->snap && (e->snap_texts || !texts)) return 0;
    const char *text = e->keyed ? tn_pcache_snapshot(reg->cache, e->file, &e->key) : NULL;
    int index = 0;
    for (const reg_entry *o = reg->e; o < e; o++) index += !o->desc && strcmp(o->file, e->file) == 0;
    tn_snapshot *s = text ? tn_snapshot_read(text, index, texts) : NULL;
    if (!s) return -1;
    if (reg->nsnaps == reg->capsnaps) {
        int cap = reg->capsnaps ? 2 * reg->capsnaps : 8;
        tn_snapshot **ss = realloc(reg->snaps, (size_t)cap * sizeof *ss);
        if (!ss) {
            tn_snapshot_free(s);
            return -1;
        }
        reg->snaps = ss;
        reg->capsnaps = cap;
    }
    reg->snaps[reg->nsnaps++] = s;
    const tn_plugin_desc *d = tn_snapshot_at(s, 0);
    if (e->kind != (int)d->kind || strcmp(e->name, d->name) != 0) return -1;
    e->snap = d;
    e->snap_init = tn_snapshot_has_init(s, 0);
    e->snap_texts = texts;
    return 0;
}

static const tn_plugin_desc *peek(const tn_registry *reg, int kind, const char *name, int texts) {
    reg_entry *e = (reg_entry *)find_entry(reg, kind, name);
    if (!e) return NULL;
    if (e->desc) return e->desc;
    if (read_snapshot((tn_registry *)reg, e, texts) == 0) return e->snap;
    return tn_registry_find(reg, kind, name);
}

const tn_plugin_desc *tn_registry_peek(const tn_registry *reg, int kind, const char *name) {
    return peek(reg, kind, name, 1);
}

const tn_plugin_desc *tn_registry_peek_data(const tn_registry *reg, int kind, const char *name) {
    return peek(reg, kind, name, 0);
}

int tn_registry_is_snapshot(const tn_registry *reg, const tn_plugin_desc *desc) {
    for (int i = 0; desc && i < reg->nsnaps; i++)
        if (tn_snapshot_at(reg->snaps[i], 0) == desc) return 1;
    return 0;
}

int tn_registry_init_known_ok(const tn_registry *reg, int kind, const char *name, uint64_t state_hash) {
    const reg_entry *e = find_entry(reg, kind, name);
    if (!e) return 0;
    if (e->desc ? !e->desc->init : e->snap && !e->snap_init) return 1;
    return e->keyed && tn_pcache_verdict(reg->cache, e->file, &e->key, e->name, (unsigned long long)state_hash);
}

void tn_registry_note_init_ok(const tn_registry *reg, int kind, const char *name, uint64_t state_hash) {
    const reg_entry *e = find_entry(reg, kind, name);
    if (e && e->keyed) tn_pcache_put_verdict(reg->cache, e->file, &e->key, e->name, (unsigned long long)state_hash);
}

static int cmp_str(const void *a, const void *b) {
    return strcmp(*(char *const *)a, *(char *const *)b);
}

int tn_registry_scan(tn_registry *reg, tn_context *ctx, const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return tn_error(ctx, TN_ERR_IO, "cannot read plugin folder '%s': %s", dir, strerror(errno));
    char **names = NULL;
    int n = 0, cap = 0;
    struct dirent *de;
    while ((de = readdir(d))) {
        size_t l = strlen(de->d_name);
        if (l < 4 || strcmp(de->d_name + l - 3, ".so") != 0) continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 32;
            char **nn = realloc(names, (size_t)cap * sizeof *nn);
            if (!nn) break;
            names = nn;
        }
        names[n++] = strdup(de->d_name);
    }
    closedir(d);
    if (n) qsort(names, (size_t)n, sizeof *names, cmp_str);
    int loaded = 0;
    for (int i = 0; i < n; i++) {
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        free(names[i]);
        int before = reg->n;
        tn_pcache_key key;
        int keyed = reg->cache && path[0] == '/' && tn_pcache_key_of(path, &key) == 0;
        const char *listed = keyed ? tn_pcache_lookup(reg->cache, path, &key) : NULL;
        int lc = listed ? list_cached(reg, path, dir, listed, &key) : -1;
        if (lc >= 0) {
            loaded += reg->n - before;
            continue;
        }
        int rc = load_in(reg, ctx, path, dir);
        if (rc == 0) loaded += reg->n - before;
        if (rc == 0 && keyed) cache_loaded(reg, path, &key, before);
        if (rc < 0) {
            tn_log(ctx, TN_LOG_WARN, "%s", tn_errmsg(ctx));
            tn_error_clear(ctx);
        }
    }
    free(names);
    return loaded;
}

static int is_dir(const char *p) {
    DIR *d = opendir(p);
    if (!d) return 0;
    closedir(d);
    return 1;
}

/* Whether the running program is in the build tree. The path buffers of this and of
 * install_plugin_dir are on the heap, not on the stack of the scans below them (each 4 KB of
 * stack deeper is a page fault more at each start, issue 17). */
static int in_build_tree(void) {
    char *exe = malloc(PATH_MAX), *rb = exe ? realpath(TN_BUILD_BIN_DIR, NULL) : NULL;
    ssize_t k = rb ? readlink("/proc/self/exe", exe, PATH_MAX - 1) : -1;
    size_t lb = rb ? strlen(rb) : 0;
    int in = 0;
    if (k > 0) {
        exe[k] = 0;
        in = strncmp(exe, rb, lb) == 0 && exe[lb] == '/';
    }
    free(rb);
    free(exe);
    return in;
}

/* lib/tentacle/plugins beside the running libtentacle (malloc'ed), or NULL. */
static char *install_plugin_dir(void) {
    static const char sub[] = "/tentacle/plugins";
    char *here = malloc(PATH_MAX + sizeof sub);
    if (here && tn_host_lib_dir(here, PATH_MAX) == 0) return strcat(here, sub);
    free(here);
    return NULL;
}

static int scan_search_path(tn_registry *reg, tn_context *ctx, const char *const *extra, int nextra);

int tn_registry_load_search_path(tn_registry *reg, tn_context *ctx, const char *const *extra, int nextra) {
    if (!reg->log) reg->log = tn_context_clone(ctx);
    tn_pcache_close(reg->cache);
    reg->cache = tn_pcache_open();
    int rc = scan_search_path(reg, ctx, extra, nextra);
    tn_pcache_flush(reg->cache); /* what the scan entered; verdicts are written when it is freed */
    return rc;
}

/* The folders of one search, each scanned once however it is spelt (the same folder given as
 * --plugin-path and found as the build tree's would otherwise offer each file twice). */
typedef struct scanned {
    int n;
    dev_t dev[64];
    ino_t ino[64];
} scanned;

static void scan_once(tn_registry *reg, tn_context *ctx, const char *dir, scanned *seen) {
    struct stat st;
    if (stat(dir, &st) == 0) {
        for (int i = 0; i < seen->n; i++)
            if (seen->dev[i] == st.st_dev && seen->ino[i] == st.st_ino) return;
        if (seen->n < 64) {
            seen->dev[seen->n] = st.st_dev;
            seen->ino[seen->n++] = st.st_ino;
        }
    }
    tn_registry_scan(reg, ctx, dir);
}

static int scan_search_path(tn_registry *reg, tn_context *ctx, const char *const *extra, int nextra) {
    scanned seen;
    seen.n = 0;
    for (int i = 0; i < nextra; i++) {
        if (!is_dir(extra[i]))
            return tn_error(ctx, TN_ERR_IO, "--plugin-path '%s': not a readable folder", extra[i]);
        scan_once(reg, ctx, extra[i], &seen);
    }
    const char *env = getenv("TENTACLE_PLUGIN_PATH");
    if (env && *env) {
        char *copy = strdup(env), *save = NULL;
        for (char *p = strtok_r(copy, ":", &save); p; p = strtok_r(NULL, ":", &save))
            if (is_dir(p)) scan_once(reg, ctx, p, &seen);
            else tn_log(ctx, TN_LOG_WARN, "TENTACLE_PLUGIN_PATH: '%s' is not a readable folder", p);
        free(copy);
    }
    /* The build tree's plugins folder, when the running program is in the build tree. */
    if (in_build_tree() && is_dir(TN_BUILD_PLUGIN_DIR)) scan_once(reg, ctx, TN_BUILD_PLUGIN_DIR, &seen);
    /* The install folder: beside the libtentacle that is running (so that an installed tree
     * can be moved), else where it was configured to go. */
    char *here = install_plugin_dir();
    if (here && is_dir(here)) scan_once(reg, ctx, here, &seen);
    free(here);
    if (is_dir(TN_INSTALL_PLUGIN_DIR)) scan_once(reg, ctx, TN_INSTALL_PLUGIN_DIR, &seen);
    return 0;
}
