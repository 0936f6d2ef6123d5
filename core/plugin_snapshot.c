/* Descriptor snapshots (plugin_snapshot.h), written and read with jansson: a JSON text sequence
 * (RFC 7464: each text after an RS, 0x1e, which JSON escapes inside strings), two texts per
 * descriptor, so that a reader parses only the descriptor it needs, and its help texts only if
 * it needs them: the data, an object
 * {"abi": [MAJOR, MINOR, STRUCT_SIZE], "kind", "name", "version", "state", "init",
 *  "options": [[name, null, type, offset, def, min, max, choices, min_len, max_len, unit]...],
 *  "design": [[name, unit, lo, hi]...], "sigma": [...] or null, "outputs": [[name, unit,
 *  objective]...] (models)}, then the texts, {"summary", "options": [help...], "design":
 *  [help...]}; a string may be null, a double is an integer where that is exact, else a "%a"
 *  string. An option's trailing fields from choices on are left out where they hold their
 *  defaults (null, 0, 0, null), which halves what config parses; the reader takes a row of 7 to
 *  11 fields, and a design row of 4 or 5 (the fifth, null, as an earlier core wrote it). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include <tentacle/model.h>

#include "plugin_snapshot.h"

/* An option row's fields through max, which are always written. */
#define SNAP_OPT_MIN 7
#define SNAP_OPT_MAX 11

typedef struct snap_desc {
    tn_plugin_desc d;
    tn_model_ops mops;
    tn_output_desc out[TN_MAX_OUTPUTS];
    int has_init;
} snap_desc;

struct tn_snapshot {
    snap_desc *s;
    int n;
    void **mem; /* every other allocation, freed with the snapshot */
    int nmem, capmem;
};

/* ---- writing ---- */

static json_t *jstr(const char *s) { return s ? json_string(s) : json_null(); }

/* A double: an integer where that is exact (a JSON integer reads back to the same bits, and
 * parses faster than a string), else its "%a" string. */
static json_t *jdbl(double v) {
    if (v == floor(v) && fabs(v) <= 9007199254740992.0 && !(v == 0 && signbit(v))) return json_integer((json_int_t)v);
    char b[64];
    snprintf(b, sizeof b, "%a", v);
    return json_string(b);
}

/* Appends v to a (stealing it); -1 if v is NULL (a string json_string refused, no memory). */
static int push(json_t *a, json_t *v) { return v ? json_array_append_new(a, v) : -1; }

static int set(json_t *o, const char *k, json_t *v) { return v ? json_object_set_new(o, k, v) : -1; }

static json_t *write_options(const tn_option *t, json_t *helps) {
    json_t *a = json_array();
    for (const tn_option *o = t; a && o && o->name; o++) {
        if (push(helps, jstr(o->help))) {
            json_decref(a);
            return NULL;
        }
        json_t *r = json_array(), *ch = json_null();
        if (o->choices) {
            json_decref(ch);
            ch = json_array();
            for (const char *const *c = o->choices; ch && *c; c++)
                if (push(ch, json_string(*c))) json_decref(ch), ch = NULL;
        }
        int bad = !r || push(r, jstr(o->name)) || push(r, json_null()) || push(r, json_integer(o->type)) ||
                  push(r, json_integer((json_int_t)o->offset)) || push(r, jstr(o->def)) || push(r, jdbl(o->min)) ||
                  push(r, jdbl(o->max)) || push(r, ch) || push(r, json_integer(o->min_len)) ||
                  push(r, json_integer(o->max_len)) || push(r, jstr(o->unit));
        /* the trailing fields that hold their defaults (no choices, lengths 0, no unit) are left out */
        for (size_t k; !bad && (k = json_array_size(r)) > SNAP_OPT_MIN; json_array_remove(r, k - 1)) {
            json_t *last = json_array_get(r, k - 1);
            if (!json_is_null(last) && !(json_is_integer(last) && json_integer_value(last) == 0)) break;
        }
        bad = bad || push(a, r);
        if (bad) {
            json_decref(a);
            return NULL;
        }
    }
    return a;
}

/* The descriptor's data, and its texts into *texts. */
static json_t *write_desc(const tn_plugin_desc *d, json_t **texts) {
    json_t *o = json_object(), *abi = json_array(), *design = json_array(), *sigma = json_null();
    json_t *t = json_object(), *ohelp = json_array(), *dhelp = json_array();
    *texts = NULL;
    int bad = !o || !abi || !design || !t || !ohelp || !dhelp || push(abi, json_integer(d->abi_major)) ||
              push(abi, json_integer(d->abi_minor)) || push(abi, json_integer(d->struct_size));
    int nd = 0;
    for (const tn_design_var *v = d->design; !bad && v && v->name; v++, nd++) {
        json_t *r = json_array();
        bad = !r || push(r, jstr(v->name)) || push(r, jstr(v->unit)) || push(r, jdbl(v->lo)) || push(r, jdbl(v->hi)) ||
              push(design, r) || push(dhelp, jstr(v->help));
    }
    if (!bad && TN_HAS_OP(d, design_sigma)) {
        json_decref(sigma);
        sigma = json_array();
        for (int i = 0; !bad && i < nd; i++) bad = !sigma || push(sigma, jdbl(d->design_sigma[i]));
    }
    bad = bad || set(o, "abi", abi) || set(o, "kind", json_integer(d->kind)) || set(o, "name", jstr(d->name)) ||
          set(o, "version", jstr(d->version)) || set(o, "state", json_integer((json_int_t)d->state_size)) ||
          set(o, "init", json_boolean(d->init != NULL)) || set(o, "options", write_options(d->options, ohelp)) ||
          set(o, "design", design) || set(o, "sigma", sigma) || set(t, "summary", jstr(d->summary)) ||
          set(t, "options", ohelp) || set(t, "design", dhelp);
    abi = design = sigma = NULL; /* owned by o now (or freed by a failed set) */
    if (!bad && d->kind == TN_KIND_MODEL) {
        const tn_model_ops *m = d->ops;
        json_t *out = json_array();
        bad = !out || m->n_outputs < 0 || m->n_outputs > TN_MAX_OUTPUTS;
        for (int i = 0; !bad && i < m->n_outputs; i++) {
            json_t *r = json_array();
            bad = !r || push(r, jstr(m->outputs[i].name)) || push(r, jstr(m->outputs[i].unit)) ||
                  push(r, json_integer(m->outputs[i].objective)) || push(out, r);
        }
        if (set(o, "outputs", out)) bad = 1;
    }
    if (bad) {
        json_decref(o);
        json_decref(t);
        return NULL;
    }
    *texts = t;
    return o;
}

#define RS '\x1e'

char *tn_snapshot_write(const tn_plugin_desc *const *descs, int n) {
    char *all = NULL;
    size_t len = 0;
    for (int i = 0; i < n; i++) {
        json_t *t = NULL, *o = write_desc(descs[i], &t);
        char *text[2] = { o ? json_dumps(o, JSON_COMPACT) : NULL, t ? json_dumps(t, JSON_COMPACT) : NULL };
        json_decref(o);
        json_decref(t);
        for (int k = 0; k < 2; k++) {
            size_t tl = text[k] ? strlen(text[k]) : 0;
            char *grown = text[k] && !strpbrk(text[k], "\t\n\x1e") ? realloc(all, len + tl + 2) : NULL;
            if (!grown) {
                free(text[0]);
                free(text[1]);
                free(all);
                return NULL;
            }
            all = grown;
            all[len++] = RS;
            memcpy(all + len, text[k], tl + 1);
            len += tl;
        }
        free(text[0]);
        free(text[1]);
    }
    return all;
}

/* ---- reading ---- */

static void *keep(tn_snapshot *s, void *p) {
    if (!p) return NULL;
    if (s->nmem == s->capmem) {
        int cap = s->capmem ? 2 * s->capmem : 64;
        void **m = realloc(s->mem, (size_t)cap * sizeof *m);
        if (!m) {
            free(p);
            return NULL;
        }
        s->mem = m;
        s->capmem = cap;
    }
    return s->mem[s->nmem++] = p;
}

/* A string or null into *out (a copy the snapshot owns); -1 if j is neither, or no memory. */
static int rd_str(tn_snapshot *s, json_t *j, const char **out) {
    *out = NULL;
    if (json_is_null(j)) return 0;
    if (!json_is_string(j)) return -1;
    return (*out = keep(s, strdup(json_string_value(j)))) ? 0 : -1;
}

static int rd_dbl(json_t *j, double *out) {
    if (json_is_integer(j)) {
        *out = (double)json_integer_value(j);
        return 0;
    }
    if (!json_is_string(j)) return -1;
    char *end;
    *out = strtod(json_string_value(j), &end);
    return *end ? -1 : 0;
}

static int rd_int(json_t *j, long long lo, long long hi, long long *out) {
    if (!json_is_integer(j)) return -1;
    *out = json_integer_value(j);
    return *out < lo || *out > hi ? -1 : 0;
}

static int rd_options(tn_snapshot *s, json_t *a, const tn_option **out) {
    *out = NULL;
    if (!json_is_array(a)) return -1;
    size_t n = json_array_size(a);
    tn_option *t = keep(s, calloc(n + 1, sizeof *t));
    if (!t) return -1;
    for (size_t i = 0; i < n; i++) {
        json_t *r = json_array_get(a, i), *ch;
        tn_option *o = &t[i];
        long long type, off, minl = 0, maxl = 0;
        size_t nf = json_array_size(r);
        if (!json_is_array(r) || nf < SNAP_OPT_MIN || nf > SNAP_OPT_MAX || rd_str(s, json_array_get(r, 0), &o->name) || !o->name ||
            rd_str(s, json_array_get(r, 1), &o->help) || rd_int(json_array_get(r, 2), 0, 1000, &type) ||
            rd_int(json_array_get(r, 3), 0, 1LL << 40, &off) || rd_str(s, json_array_get(r, 4), &o->def) ||
            rd_dbl(json_array_get(r, 5), &o->min) || rd_dbl(json_array_get(r, 6), &o->max) ||
            (nf > 8 && rd_int(json_array_get(r, 8), -(1LL << 30), 1LL << 30, &minl)) ||
            (nf > 9 && rd_int(json_array_get(r, 9), -(1LL << 30), 1LL << 30, &maxl)) ||
            (nf > 10 && rd_str(s, json_array_get(r, 10), &o->unit)))
            return -1;
        o->type = (tn_opt_type)type;
        o->offset = (size_t)off;
        o->min_len = (int)minl;
        o->max_len = (int)maxl;
        ch = nf > 7 ? json_array_get(r, 7) : NULL;
        if (json_is_array(ch)) {
            size_t nc = json_array_size(ch);
            const char **c = keep(s, calloc(nc + 1, sizeof *c));
            if (!c) return -1;
            for (size_t k = 0; k < nc; k++)
                if (rd_str(s, json_array_get(ch, k), &c[k]) || !c[k]) return -1;
            o->choices = c;
        } else if (ch && !json_is_null(ch)) {
            return -1;
        }
    }
    *out = t;
    return 0;
}

static int rd_desc(tn_snapshot *s, json_t *o, snap_desc *sd) {
    tn_plugin_desc *d = &sd->d;
    json_t *abi = json_object_get(o, "abi"), *design = json_object_get(o, "design"), *sigma = json_object_get(o, "sigma");
    long long v[3], kind, state;
    if (!json_is_object(o) || !json_is_array(abi) || json_array_size(abi) != 3 || !json_is_array(design) ||
        !json_is_boolean(json_object_get(o, "init")))
        return -1;
    for (int i = 0; i < 3; i++)
        if (rd_int(json_array_get(abi, (size_t)i), 0, 0xffffffffLL, &v[i])) return -1;
    if (rd_int(json_object_get(o, "kind"), TN_KIND_FIRST, TN_KIND_LAST, &kind) ||
        rd_int(json_object_get(o, "state"), 0, 1LL << 40, &state) || rd_str(s, json_object_get(o, "name"), &d->name) ||
        !d->name || rd_str(s, json_object_get(o, "version"), &d->version) ||
        rd_options(s, json_object_get(o, "options"), &d->options))
        return -1;
    d->abi_major = (uint32_t)v[0];
    d->abi_minor = (uint32_t)v[1];
    d->struct_size = (uint32_t)v[2];
    d->kind = (uint32_t)kind;
    d->state_size = (size_t)state;
    sd->has_init = json_is_true(json_object_get(o, "init"));
    size_t nd = json_array_size(design);
    if (nd) {
        tn_design_var *dv = keep(s, calloc(nd + 1, sizeof *dv));
        if (!dv) return -1;
        for (size_t i = 0; i < nd; i++) {
            json_t *r = json_array_get(design, i);
            size_t nf = json_array_size(r);
            if (!json_is_array(r) || nf < 4 || nf > 5 || rd_str(s, json_array_get(r, 0), &dv[i].name) ||
                !dv[i].name || rd_str(s, json_array_get(r, 1), &dv[i].unit) || rd_dbl(json_array_get(r, 2), &dv[i].lo) ||
                rd_dbl(json_array_get(r, 3), &dv[i].hi) || (nf > 4 && rd_str(s, json_array_get(r, 4), &dv[i].help)))
                return -1;
        }
        d->design = dv;
    }
    if (json_is_array(sigma)) {
        if (json_array_size(sigma) != nd) return -1;
        double *sg = keep(s, calloc(nd + 1, sizeof *sg));
        if (!sg) return -1;
        for (size_t i = 0; i < nd; i++)
            if (rd_dbl(json_array_get(sigma, i), &sg[i])) return -1;
        d->design_sigma = sg;
    } else if (!json_is_null(sigma)) {
        return -1;
    }
    if (d->kind == TN_KIND_MODEL) {
        json_t *out = json_object_get(o, "outputs");
        if (!json_is_array(out) || json_array_size(out) > TN_MAX_OUTPUTS) return -1;
        sd->mops.struct_size = sizeof sd->mops;
        sd->mops.n_outputs = (int)json_array_size(out);
        sd->mops.outputs = sd->out;
        for (int i = 0; i < sd->mops.n_outputs; i++) {
            json_t *r = json_array_get(out, (size_t)i);
            long long objective;
            if (!json_is_array(r) || json_array_size(r) != 3 || rd_str(s, json_array_get(r, 0), &sd->out[i].name) ||
                rd_str(s, json_array_get(r, 1), &sd->out[i].unit) || rd_int(json_array_get(r, 2), -1000, 1000, &objective))
                return -1;
            sd->out[i].objective = (int)objective;
        }
        d->ops = &sd->mops;
    }
    return 0;
}

/* The help texts into a descriptor read without them. */
static int rd_texts(tn_snapshot *s, json_t *t, snap_desc *sd) {
    tn_plugin_desc *d = &sd->d;
    json_t *oh = json_object_get(t, "options"), *dh = json_object_get(t, "design");
    size_t no = 0, nd = 0;
    while (d->options && d->options[no].name) no++;
    while (d->design && d->design[nd].name) nd++;
    if (!json_is_object(t) || !json_is_array(oh) || json_array_size(oh) != no || !json_is_array(dh) ||
        json_array_size(dh) != nd || rd_str(s, json_object_get(t, "summary"), &d->summary))
        return -1;
    for (size_t i = 0; i < no; i++)
        if (rd_str(s, json_array_get(oh, i), &((tn_option *)d->options)[i].help)) return -1;
    for (size_t i = 0; i < nd; i++)
        if (rd_str(s, json_array_get(dh, i), &((tn_design_var *)d->design)[i].help)) return -1;
    return 0;
}

/* The k-th text of the sequence, parsed, or NULL. */
static json_t *text_at(const char *seq, int k) {
    const char *p = seq;
    for (int i = 0; p && *p == RS && i < k; i++) p = strchr(p + 1, RS);
    if (!p || *p != RS) return NULL;
    const char *end = strchr(p + 1, RS);
    return json_loadb(p + 1, end ? (size_t)(end - p - 1) : strlen(p + 1), 0, NULL);
}

tn_snapshot *tn_snapshot_read(const char *text, int index, int texts) {
    json_t *o = text_at(text, 2 * index), *t = texts ? text_at(text, 2 * index + 1) : NULL;
    tn_snapshot *s = calloc(1, sizeof *s);
    int bad = !s || !o || (texts && !t) || !(s->s = calloc(1, sizeof *s->s)) || rd_desc(s, o, &s->s[0]) ||
              (texts && rd_texts(s, t, &s->s[0]));
    json_decref(o);
    json_decref(t);
    if (bad) {
        tn_snapshot_free(s);
        return NULL;
    }
    s->n = 1;
    return s;
}

int tn_snapshot_count(const tn_snapshot *s) { return s->n; }

const tn_plugin_desc *tn_snapshot_at(const tn_snapshot *s, int i) { return &s->s[i].d; }

int tn_snapshot_has_init(const tn_snapshot *s, int i) { return s->s[i].has_init; }

void tn_snapshot_free(tn_snapshot *s) {
    if (!s) return;
    for (int i = 0; i < s->nmem; i++) free(s->mem[i]);
    free(s->mem);
    free(s->s);
    free(s);
}
