/* Descriptor snapshots (plugin_snapshot.h), written with stdio (open_memstream) and read with
 * the C library's string and number functions: no JSON parser at start (config parsed 3.7 KB of
 * JSON with jansson in 0.86 M instructions, 44 % of all it did; issue 17). A snapshot is a
 * sequence of texts, each after an RS (0x1e), two per descriptor, so that a reader reads only
 * the descriptor it needs, and its help texts only if it needs them. A text is a list of fields,
 * each after a US (0x1f): a string field is '=' and the string (an empty field: NULL), a number
 * an integer ("%lld"), or for a double that is not an exact integer its "%a" string (strtod
 * reads both back bit for bit). The data text:
 *   abi_major abi_minor struct_size kind name version state_size has_init
 *   n_options, each: name type offset def min max n_choices choice... min_len max_len unit
 *   n_design, each: name unit lo hi
 *   n_sigma (-1: no design_sigma), each value
 *   for a model: n_outputs, each: name unit objective
 * and the texts: summary, then the options' helps and the design variables' helps (as many as
 * the data has). Each text ends with a field ";", so that one cut short (even in its last
 * number) reads as none. A string with an RS, a US, a tab or a newline cannot be kept (the descriptor
 * then has no snapshot, and its file is loaded when it is needed, as without a cache). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/model.h>

#include "plugin_snapshot.h"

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

#define RS '\x1e'
#define US '\x1f'

/* ---- writing ---- */

/* A string field; -1 if the string holds a separator, a tab or a newline. */
static int w_str(FILE *f, const char *v) {
    if (v && strpbrk(v, "\x1e\x1f\t\n")) return -1;
    return fprintf(f, "%c%s%s", US, v ? "=" : "", v ? v : "") < 0 ? -1 : 0;
}

static int w_int(FILE *f, long long v) { return fprintf(f, "%c%lld", US, v) < 0 ? -1 : 0; }

/* A double: an integer where that is exact (shorter, and quicker to read), else "%a". */
static int w_dbl(FILE *f, double v) {
    if (v == floor(v) && fabs(v) <= 9007199254740992.0 && !(v == 0 && signbit(v))) return w_int(f, (long long)v);
    return fprintf(f, "%c%a", US, v) < 0 ? -1 : 0;
}

static int w_options(FILE *f, const tn_option *t) {
    int n = 0;
    while (t && t[n].name) n++;
    int bad = w_int(f, n);
    for (int i = 0; !bad && i < n; i++) {
        const tn_option *o = &t[i];
        int nc = 0;
        while (o->choices && o->choices[nc]) nc++;
        bad = w_str(f, o->name) || w_int(f, o->type) || w_int(f, (long long)o->offset) || w_str(f, o->def) ||
              w_dbl(f, o->min) || w_dbl(f, o->max) || w_int(f, nc);
        for (int k = 0; !bad && k < nc; k++) bad = w_str(f, o->choices[k]);
        bad = bad || w_int(f, o->min_len) || w_int(f, o->max_len) || w_str(f, o->unit);
    }
    return bad;
}

/* The descriptor's two texts. */
static int w_desc(FILE *f, const tn_plugin_desc *d) {
    int nd = 0;
    while (d->design && d->design[nd].name) nd++;
    int bad = fputc(RS, f) == EOF || w_int(f, d->abi_major) || w_int(f, d->abi_minor) || w_int(f, d->struct_size) ||
              w_int(f, d->kind) || w_str(f, d->name) || w_str(f, d->version) || w_int(f, (long long)d->state_size) ||
              w_int(f, d->init != NULL) || w_options(f, d->options) || w_int(f, nd);
    for (int i = 0; !bad && i < nd; i++)
        bad = w_str(f, d->design[i].name) || w_str(f, d->design[i].unit) || w_dbl(f, d->design[i].lo) ||
              w_dbl(f, d->design[i].hi);
    int sigma = TN_HAS_OP(d, design_sigma);
    bad = bad || w_int(f, sigma ? nd : -1);
    for (int i = 0; !bad && sigma && i < nd; i++) bad = w_dbl(f, d->design_sigma[i]);
    if (!bad && d->kind == TN_KIND_MODEL) {
        const tn_model_ops *m = d->ops;
        bad = m->n_outputs < 0 || m->n_outputs > TN_MAX_OUTPUTS || w_int(f, m->n_outputs);
        for (int i = 0; !bad && i < m->n_outputs; i++)
            bad = w_str(f, m->outputs[i].name) || w_str(f, m->outputs[i].unit) || w_int(f, m->outputs[i].objective);
    }
    bad = bad || fprintf(f, "%c;", US) < 0 || fputc(RS, f) == EOF || w_str(f, d->summary);
    for (const tn_option *o = d->options; !bad && o && o->name; o++) bad = w_str(f, o->help);
    for (int i = 0; !bad && i < nd; i++) bad = w_str(f, d->design[i].help);
    return bad || fprintf(f, "%c;", US) < 0;
}

char *tn_snapshot_write(const tn_plugin_desc *const *descs, int n) {
    char *all = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&all, &len);
    if (!f) return NULL;
    int bad = 0;
    for (int i = 0; !bad && i < n; i++) bad = w_desc(f, descs[i]);
    if (fclose(f) != 0 || bad || !all) {
        free(all);
        return NULL;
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

/* A cursor over one text's fields: [p, end), p at a US or at end. */
typedef struct rd {
    const char *p, *end;
    int bad;
} rd;

/* The next field, [*f, return value); NULL (and r->bad) if there is none. */
static const char *field(rd *r, const char **f) {
    if (r->bad || r->p >= r->end || *r->p != US) {
        r->bad = 1;
        return NULL;
    }
    *f = r->p + 1;
    const char *e = memchr(*f, US, (size_t)(r->end - *f));
    r->p = e ? e : r->end;
    return r->p;
}

/* A string field into *out (a copy the snapshot owns; an empty field: NULL). */
static void rd_str(tn_snapshot *s, rd *r, const char **out) {
    const char *f, *e = field(r, &f);
    *out = NULL;
    if (!e || f == e) return;
    if (*f != '=') {
        r->bad = 1;
        return;
    }
    size_t n = (size_t)(e - f - 1);
    char *c = keep(s, malloc(n + 1));
    if (!c) {
        r->bad = 1;
        return;
    }
    memcpy(c, f + 1, n);
    c[n] = 0;
    *out = c;
}

/* A string field that must not be NULL. */
static void rd_name(tn_snapshot *s, rd *r, const char **out) {
    rd_str(s, r, out);
    if (!*out) r->bad = 1;
}

/* An integer field in [lo, hi]. */
static long long rd_int(rd *r, long long lo, long long hi) {
    const char *f, *e = field(r, &f);
    if (!e || f == e || !(*f == '-' || (*f >= '0' && *f <= '9'))) {
        r->bad = 1;
        return 0;
    }
    char *end;
    errno = 0;
    long long v = strtoll(f, &end, 10);
    if (end != e || errno || v < lo || v > hi) r->bad = 1;
    return r->bad ? 0 : v;
}

/* A double field: an integer or a "%a" string (strtod reads both, and inf and nan). */
static double rd_dbl(rd *r) {
    const char *f, *e = field(r, &f);
    if (!e || f == e || *f == ' ') {
        r->bad = 1;
        return 0;
    }
    char *end;
    double v = strtod(f, &end);
    if (end != e) r->bad = 1;
    return v;
}

/* The text's last field, ";", and nothing after it: 0, or -1. */
static int rd_end(rd *r) {
    const char *f, *e = field(r, &f);
    return e && e - f == 1 && *f == ';' && r->p == r->end && !r->bad ? 0 : -1;
}

static void rd_options(tn_snapshot *s, rd *r, const tn_option **out) {
    int n = (int)rd_int(r, 0, 100000);
    tn_option *t = r->bad ? NULL : keep(s, calloc((size_t)n + 1, sizeof *t));
    if (!t) {
        r->bad = 1;
        return;
    }
    for (int i = 0; !r->bad && i < n; i++) {
        tn_option *o = &t[i];
        rd_name(s, r, &o->name);
        o->type = (tn_opt_type)rd_int(r, 0, 1000);
        o->offset = (size_t)rd_int(r, 0, 1LL << 40);
        rd_str(s, r, &o->def);
        o->min = rd_dbl(r);
        o->max = rd_dbl(r);
        int nc = (int)rd_int(r, 0, 100000);
        if (nc > 0 && !r->bad) {
            const char **c = keep(s, calloc((size_t)nc + 1, sizeof *c));
            if (!c) r->bad = 1;
            for (int k = 0; !r->bad && k < nc; k++) rd_name(s, r, &c[k]);
            o->choices = c;
        }
        o->min_len = (int)rd_int(r, -(1LL << 30), 1LL << 30);
        o->max_len = (int)rd_int(r, -(1LL << 30), 1LL << 30);
        rd_str(s, r, &o->unit);
    }
    *out = t;
}

static int rd_desc(tn_snapshot *s, rd *r, snap_desc *sd) {
    tn_plugin_desc *d = &sd->d;
    d->abi_major = (uint32_t)rd_int(r, 0, 0xffffffffLL);
    d->abi_minor = (uint32_t)rd_int(r, 0, 0xffffffffLL);
    d->struct_size = (uint32_t)rd_int(r, 0, 0xffffffffLL);
    d->kind = (uint32_t)rd_int(r, TN_KIND_FIRST, TN_KIND_LAST);
    rd_name(s, r, &d->name);
    rd_str(s, r, &d->version);
    d->state_size = (size_t)rd_int(r, 0, 1LL << 40);
    sd->has_init = (int)rd_int(r, 0, 1);
    rd_options(s, r, &d->options);
    int nd = (int)rd_int(r, 0, 100000);
    if (nd > 0 && !r->bad) {
        tn_design_var *dv = keep(s, calloc((size_t)nd + 1, sizeof *dv));
        if (!dv) return -1;
        for (int i = 0; !r->bad && i < nd; i++) {
            rd_name(s, r, &dv[i].name);
            rd_str(s, r, &dv[i].unit);
            dv[i].lo = rd_dbl(r);
            dv[i].hi = rd_dbl(r);
        }
        d->design = dv;
    }
    int ns = (int)rd_int(r, -1, 100000);
    if (!r->bad && ns >= 0) {
        double *sg = ns == nd ? keep(s, calloc((size_t)nd + 1, sizeof *sg)) : NULL;
        if (!sg) return -1;
        for (int i = 0; !r->bad && i < nd; i++) sg[i] = rd_dbl(r);
        d->design_sigma = sg;
    }
    if (!r->bad && d->kind == TN_KIND_MODEL) {
        sd->mops.struct_size = sizeof sd->mops;
        sd->mops.n_outputs = (int)rd_int(r, 0, TN_MAX_OUTPUTS);
        sd->mops.outputs = sd->out;
        for (int i = 0; !r->bad && i < sd->mops.n_outputs; i++) {
            rd_str(s, r, &sd->out[i].name);
            rd_str(s, r, &sd->out[i].unit);
            sd->out[i].objective = (int)rd_int(r, -1000, 1000);
        }
        d->ops = &sd->mops;
    }
    return rd_end(r);
}

/* The help texts into a descriptor read without them. */
static int rd_texts(tn_snapshot *s, rd *r, snap_desc *sd) {
    tn_plugin_desc *d = &sd->d;
    rd_str(s, r, &d->summary);
    for (tn_option *o = (tn_option *)d->options; !r->bad && o && o->name; o++) rd_str(s, r, &o->help);
    for (tn_design_var *v = (tn_design_var *)d->design; !r->bad && v && v->name; v++) rd_str(s, r, &v->help);
    return rd_end(r);
}

/* The k-th text of the sequence as a cursor; bad if there is none. */
static rd text_at(const char *seq, int k) {
    rd r = { NULL, NULL, 1 };
    const char *p = seq;
    for (int i = 0; p && *p == RS && i < k; i++) p = strchr(p + 1, RS);
    if (!p || *p != RS) return r;
    const char *end = strchr(p + 1, RS);
    r.p = p + 1;
    r.end = end ? end : p + 1 + strlen(p + 1);
    r.bad = 0;
    return r;
}

tn_snapshot *tn_snapshot_read(const char *text, int index, int texts) {
    rd o = text_at(text, 2 * index), t = texts ? text_at(text, 2 * index + 1) : o;
    tn_snapshot *s = calloc(1, sizeof *s);
    int bad = !s || o.bad || t.bad || !(s->s = calloc(1, sizeof *s->s)) || rd_desc(s, &o, &s->s[0]) ||
              (texts && rd_texts(s, &t, &s->s[0]));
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
