/* The configuration as read: INI through inih, with each entry's file and line. inih's
 * handler does not receive line numbers in Debian's build, so a line-counting reader feeds it. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <ini.h>
#include "json_lazy.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/config.h>
#include <tentacle/host/fileguard.h>
#include <tentacle/options.h>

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
    json_t *seen;       /* "section\x1fkey" -> line, this file's keys (a hash table) */
} reader;

/* A section line with something after its ']' other than a comment: "[model] junk". */
static int section_junk(const char *line) {
    while (*line == ' ' || *line == '\t') line++;
    if (*line != '[') return 0;
    const char *e = strchr(line, ']');
    if (!e) return 0;
    for (e++; *e == ' ' || *e == '\t' || *e == '\r'; e++) {}
    return *e && *e != '\n' && *e != ';' && *e != '#';
}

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
    if (tn_interrupted()) {
        r->status = tn_error(r->ctx, TN_ERR_INTERRUPTED, "%s:%d: interrupted while reading the configuration", r->name, r->line);
        return NULL;
    }
    /* inih reports a syntax error only after the whole file: stop at the first one instead. */
    char c0 = str[0];
    if (c0 != ' ' && c0 != '\t' && c0 != '\r' && c0 != '\n' && c0 != 0 && c0 != '[' && c0 != ';' && c0 != '#' &&
        !strpbrk(str, "=:") && !(r->line == 1 && (unsigned char)c0 == 0xEF)) {
        r->status = tn_error(r->ctx, TN_ERR_INVALID, "%s:%d: syntax error: expected '[section]', 'key = value' or a comment",
                             r->name, r->line);
        return NULL;
    }
    if (section_junk(str)) {
        r->status = tn_error(r->ctx, TN_ERR_INVALID, "%s:%d: text after the section's ']': expected '[section]' alone on its line",
                             r->name, r->line);
        return NULL;
    }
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
    if (!value) {
        r->status = tn_error(r->ctx, TN_ERR_INVALID, "%s:%d: [%s] '%s' has no '=': expected 'key = value'", r->name,
                             r->line, section, key);
        return 1;
    }
    char id[600];
    snprintf(id, sizeof id, "%s\x1f%s", section, key);
    json_t *first = json_object_get(r->seen, id);
    if (first) {
        r->status = tn_error(r->ctx, TN_ERR_INVALID, "%s:%d: [%s] %s = %.200s%s: the key is given twice (first at line %d)",
                             r->name, r->line, section, key, value, strlen(value) > 200 ? "..." : "",
                             (int)json_integer_value(first));
        return 1;
    }
    if (json_object_set_new(r->seen, id, json_integer(r->line)) != 0) {
        r->status = tn_error(r->ctx, TN_ERR_NOMEM, "out of memory reading %s", r->name);
        return 1;
    }
    int rc = append(r->cfg, section, key, value ? value : "", r->name, r->line);
    if (rc) r->status = tn_error(r->ctx, rc, "out of memory reading %s", r->name);
    return 1;
}

static int parse(reader *r) {
    r->first_of_file = r->cfg->n;
    r->seen = json_object();
    if (!r->seen) return tn_error(r->ctx, TN_ERR_NOMEM, "out of memory reading %s", r->name);
    int rc = ini_parse_stream(read_line, r, handle, r);
    json_decref(r->seen);
    r->seen = NULL;
    /* inih reports the first syntax error after the whole file: it wins if it comes first. */
    if (r->status && !(rc > 0 && rc < r->line)) return r->status;
    if (rc > 0)
        return tn_error(r->ctx, TN_ERR_INVALID,
                        "%s:%d: syntax error: expected '[section]', 'key = value' or a comment",
                        r->name, rc);
    if (rc < 0) return tn_error(r->ctx, TN_ERR_NOMEM, "out of memory reading %s", r->name);
    return 0;
}

/* The line (1-based) of text[at]. */
static int line_of(const char *text, size_t at) {
    int line = 1;
    for (size_t i = 0; i < at; i++) line += text[i] == '\n';
    return line;
}

int tn_config_read_file(tn_config *cfg, tn_context *ctx, const char *path) {
    size_t len;
    int rc;
    char *text = tn_file_read(ctx, path, TN_MAX_CONFIG_BYTES, &len, &rc);
    if (!text && rc == TN_ERR_IO)
        return tn_error(ctx, rc, "cannot read configuration '%s': %s", path, strerror(errno));
    if (!text) {
        char why[1200];
        snprintf(why, sizeof why, "%s", tn_errmsg(ctx));
        return tn_error(ctx, rc, "configuration %s", why);
    }
    const char *nul = memchr(text, 0, len);
    if (strspn(text, " \t\r\n") == len) {
        rc = tn_error(ctx, TN_ERR_INVALID, "%s:1: the file is empty: expected '[section]' and 'key = value' lines", path);
    } else if (nul) {
        rc = tn_error(ctx, TN_ERR_INVALID, "%s:%d: a NUL byte: a configuration is text", path,
                      line_of(text, (size_t)(nul - text)));
    } else {
        reader r = { cfg, ctx, path, NULL, text, 0, 0, 0, NULL };
        rc = parse(&r);
    }
    free(text);
    return rc;
}

int tn_config_read_string(tn_config *cfg, tn_context *ctx, const char *name, const char *text) {
    reader r = { cfg, ctx, name, NULL, text, 0, 0, 0, NULL };
    return parse(&r);
}

static int set_value(tn_config *cfg, const char *section, const char *key, const char *value, int index);

/* The dot that ends the section of "section.key=value": the last one before '=', so that a
 * plugin's own section ("surrogate.mlp.hidden=8") keeps its dot; NULL if none. */
static const char *section_dot(const char *assignment, const char *eq) {
    const char *dot = NULL;
    for (const char *p = assignment; *p && (!eq || p < eq); p++)
        if (*p == '.') dot = p;
    return dot;
}

int tn_config_set(tn_config *cfg, tn_context *ctx, const char *assignment, int index) {
    const char *eq = strchr(assignment, '=');
    const char *dot = section_dot(assignment, eq);
    char quoted[TN_EXCERPT_CHARS + 64];
    tn_value_excerpt(assignment, quoted, sizeof quoted); /* a long one is cut, not the message */
    if (!eq || !dot || dot > eq || dot == assignment || eq == dot + 1)
        return tn_error(ctx, TN_ERR_INVALID,
                        "--set #%d '%s': expected section.key=value (for example integrator.rtol=1e-6)",
                        index, quoted);
    char section[256], key[256];
    size_t ls = (size_t)(dot - assignment), lk = (size_t)(eq - dot - 1);
    if (ls >= sizeof section || lk >= sizeof key)
        return tn_error(ctx, TN_ERR_INVALID, "--set #%d '%s': section or key too long", index, quoted);
    memcpy(section, assignment, ls);
    section[ls] = 0;
    memcpy(key, dot + 1, lk);
    key[lk] = 0;
    for (const char *c = assignment; *c; c++)
        if ((unsigned char)*c < 0x20 || *c == 0x7f)
            return tn_error(ctx, TN_ERR_INVALID,
                            "--set #%d [%s] %s: the value holds a control character (code %d at offset %d): values are one line of text",
                            index, section, key, (unsigned char)*c, (int)(c - assignment));
    /* Blanks around the value are dropped, as in a file. */
    const char *value = eq + 1;
    while (*value == ' ' || *value == '\t') value++;
    char *trimmed = strdup(value);
    if (!trimmed) return TN_ERR_NOMEM;
    size_t tl = strlen(trimmed);
    while (tl && (trimmed[tl - 1] == ' ' || trimmed[tl - 1] == '\t')) trimmed[--tl] = 0;
    int rc = set_value(cfg, section, key, trimmed, index);
    free(trimmed);
    return rc;
}

static int set_value(tn_config *cfg, const char *section, const char *key, const char *value, int index) {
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
