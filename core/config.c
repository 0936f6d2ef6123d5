/* The configuration as read: INI through inih, with each entry's file and line. inih's
 * handler does not receive line numbers in Debian's build, so a line-counting reader feeds it. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <ini.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/config.h>

struct tn_config {
    tn_config_entry *e;
    int n, cap;
};

tn_config *tn_config_new(void) { return calloc(1, sizeof(tn_config)); }

static void entry_free(tn_config_entry *e) {
    free(e->section);
    free(e->key);
    free(e->value);
    free(e->file);
}

void tn_config_free(tn_config *cfg) {
    if (!cfg) return;
    for (int i = 0; i < cfg->n; i++) entry_free(&cfg->e[i]);
    free(cfg->e);
    free(cfg);
}

int tn_config_count(const tn_config *cfg) { return cfg->n; }

const tn_config_entry *tn_config_at(const tn_config *cfg, int i) { return &cfg->e[i]; }

static tn_config_entry *find_mut(const tn_config *cfg, const char *section, const char *key) {
    for (int i = cfg->n - 1; i >= 0; i--)
        if (strcmp(cfg->e[i].section, section) == 0 && strcmp(cfg->e[i].key, key) == 0)
            return &cfg->e[i];
    return NULL;
}

const tn_config_entry *tn_config_find(const tn_config *cfg, const char *section, const char *key) {
    return find_mut(cfg, section, key);
}

const char *tn_config_where(const tn_config_entry *e, char *buf, size_t size) {
    if (e->line > 0 && strcmp(e->file, "--set") != 0) snprintf(buf, size, "%s:%d", e->file, e->line);
    else if (strcmp(e->file, "--set") == 0) snprintf(buf, size, "--set #%d", e->line);
    else snprintf(buf, size, "%s", e->file);
    return buf;
}

static int append(tn_config *cfg, const char *section, const char *key, const char *value,
                  const char *file, int line) {
    if (cfg->n == cfg->cap) {
        int cap = cfg->cap ? 2 * cfg->cap : 32;
        tn_config_entry *e = realloc(cfg->e, (size_t)cap * sizeof *e);
        if (!e) return TN_ERR_NOMEM;
        cfg->e = e;
        cfg->cap = cap;
    }
    tn_config_entry *e = &cfg->e[cfg->n];
    e->section = strdup(section);
    e->key = strdup(key);
    e->value = strdup(value);
    e->file = strdup(file);
    e->line = line;
    if (!e->section || !e->key || !e->value || !e->file) {
        entry_free(e);
        return TN_ERR_NOMEM;
    }
    cfg->n++;
    return 0;
}

typedef struct reader {
    tn_config *cfg;
    tn_context *ctx;
    const char *name;
    FILE *f;            /* a file, or */
    const char *text;   /* a string */
    int line;
    int status;         /* first error */
    int first_of_file;  /* entries before this index came from earlier files */
} reader;

static char *read_line(char *str, int num, void *stream) {
    reader *r = stream;
    if (r->status) return NULL;
    char *got = NULL;
    if (r->f) {
        got = fgets(str, num, r->f);
    } else if (r->text && *r->text) {
        int k = 0;
        while (k < num - 1 && r->text[k] && r->text[k] != '\n') k++;
        if (r->text[k] == '\n' && k < num - 1) k++;
        memcpy(str, r->text, (size_t)k);
        str[k] = 0;
        r->text += k;
        got = str;
    }
    if (!got) return NULL;
    r->line++;
    size_t len = strlen(str);
    int at_eof = r->f ? feof(r->f) : !*r->text;
    if ((int)len == num - 1 && str[len - 1] != '\n' && !at_eof) {
        r->status = tn_error(r->ctx, TN_ERR_INVALID, "%s:%d: line too long (at most %d characters)",
                             r->name, r->line, num - 2);
        return NULL;
    }
    return got;
}

static int handle(void *user, const char *section, const char *key, const char *value) {
    reader *r = user;
    if (r->status) return 1;
    if (!section || !*section) {
        r->status = tn_error(r->ctx, TN_ERR_INVALID,
                             "%s:%d: key '%s' is outside any section: expected a [section] line before it",
                             r->name, r->line, key);
        return 1;
    }
    for (int i = r->first_of_file; i < r->cfg->n; i++) {
        tn_config_entry *e = &r->cfg->e[i];
        if (strcmp(e->section, section) == 0 && strcmp(e->key, key) == 0) {
            r->status = tn_error(r->ctx, TN_ERR_INVALID,
                                 "%s:%d: [%s] %s = %s: the key is given twice (first at line %d)",
                                 r->name, r->line, section, key, value ? value : "", e->line);
            return 1;
        }
    }
    int rc = append(r->cfg, section, key, value ? value : "", r->name, r->line);
    if (rc) r->status = tn_error(r->ctx, rc, "out of memory reading %s", r->name);
    return 1;
}

static int parse(reader *r) {
    r->first_of_file = r->cfg->n;
    int rc = ini_parse_stream(read_line, r, handle, r);
    /* inih reports the first syntax error after the whole file: it wins if it comes first. */
    if (r->status && !(rc > 0 && rc < r->line)) return r->status;
    if (rc > 0)
        return tn_error(r->ctx, TN_ERR_INVALID,
                        "%s:%d: syntax error: expected '[section]', 'key = value' or a comment",
                        r->name, rc);
    if (rc < 0) return tn_error(r->ctx, TN_ERR_NOMEM, "out of memory reading %s", r->name);
    return 0;
}

int tn_config_read_file(tn_config *cfg, tn_context *ctx, const char *path) {
    FILE *f = fopen(path, "r");
    if (!f) return tn_error(ctx, TN_ERR_IO, "cannot read configuration '%s': %s", path, strerror(errno));
    reader r = { cfg, ctx, path, f, NULL, 0, 0, 0 };
    int rc = parse(&r);
    if (!rc && ferror(f))
        rc = tn_error(ctx, TN_ERR_IO, "cannot read configuration '%s': %s", path, strerror(errno));
    fclose(f);
    return rc;
}

int tn_config_read_string(tn_config *cfg, tn_context *ctx, const char *name, const char *text) {
    reader r = { cfg, ctx, name, NULL, text, 0, 0, 0 };
    return parse(&r);
}

int tn_config_set(tn_config *cfg, tn_context *ctx, const char *assignment, int index) {
    const char *eq = strchr(assignment, '=');
    const char *dot = strchr(assignment, '.');
    if (!eq || !dot || dot > eq || dot == assignment || eq == dot + 1)
        return tn_error(ctx, TN_ERR_INVALID,
                        "--set #%d '%s': expected section.key=value (for example integrator.rtol=1e-6)",
                        index, assignment);
    char section[256], key[256];
    size_t ls = (size_t)(dot - assignment), lk = (size_t)(eq - dot - 1);
    if (ls >= sizeof section || lk >= sizeof key)
        return tn_error(ctx, TN_ERR_INVALID, "--set #%d '%s': section or key too long", index, assignment);
    memcpy(section, assignment, ls);
    section[ls] = 0;
    memcpy(key, dot + 1, lk);
    key[lk] = 0;
    const char *value = eq + 1;
    while (*value == ' ') value++;
    tn_config_entry *e = find_mut(cfg, section, key);
    if (e) {
        char *v = strdup(value), *f = strdup("--set");
        if (!v || !f) { free(v); free(f); return TN_ERR_NOMEM; }
        free(e->value);
        free(e->file);
        e->value = v;
        e->file = f;
        e->line = index;
        return 0;
    }
    return append(cfg, section, key, value, "--set", index);
}
