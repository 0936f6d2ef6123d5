/* A study's objectives from the model's declared outputs and [study] objectives, and the
 * labels and the hypervolume's unit made from the declared names and units. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <tentacle/host/objectives.h>

#include "output_names.h"
#include "si_units.h"

static int add(tn_context *ctx, tn_objectives *o, const tn_output_desc *outs, int nout, int i,
               double sign) {
    (void)nout;
    for (int j = 0; j < o->n; j++)
        if (o->out[j] == i)
            return tn_error(ctx, TN_ERR_INVALID, "output '%s' is named twice", outs[i].name);
    if (o->n == TN_MAX_OUTPUTS) return tn_error(ctx, TN_ERR_INVALID, "more than %d objectives", TN_MAX_OUTPUTS);
    o->out[o->n] = i;
    o->sign[o->n] = sign;
    o->name[o->n] = outs[i].name;
    o->unit[o->n] = outs[i].unit;
    o->n++;
    return 0;
}

int tn_objectives_resolve(tn_context *ctx, const tn_output_desc *outs, int nout,
                          const char *list, const double *ref, int nref, tn_objectives *o) {
    memset(o, 0, sizeof *o);
    o->outs = outs;
    o->nout = nout;
    char names[512];
    tn_output_names(outs, nout, names, sizeof names);
    int rc = 0;
    if (!list || !*list) {
        for (int i = 0; !rc && i < nout; i++)
            if (outs[i].objective) rc = add(ctx, o, outs, nout, i, outs[i].objective > 0 ? -1.0 : 1.0);
        if (!rc && o->n == 0)
            rc = tn_error(ctx, TN_ERR_INVALID, "the model flags no output as an objective; name them "
                          "in [study] objectives as OUTPUT:max or OUTPUT:min (outputs: %s)", names);
    } else {
        char buf[TN_STR_MAX];
        snprintf(buf, sizeof buf, "%s", list);
        char *save = NULL;
        for (char *tok = strtok_r(buf, " \t,", &save); !rc && tok; tok = strtok_r(NULL, " \t,", &save)) {
            char *colon = strrchr(tok, ':');
            double sign = 0;
            if (colon && strcmp(colon + 1, "max") == 0) sign = -1.0;
            else if (colon && strcmp(colon + 1, "min") == 0) sign = 1.0;
            else {
                rc = tn_error(ctx, TN_ERR_INVALID, "'%s': expected OUTPUT:max or OUTPUT:min "
                              "(outputs: %s)", tok, names);
                break;
            }
            *colon = 0;
            int i = 0;
            while (i < nout && strcmp(outs[i].name, tok) != 0) i++;
            if (i == nout)
                rc = tn_error(ctx, TN_ERR_INVALID, "the model has no output '%s' (outputs: %s)", tok, names);
            else rc = add(ctx, o, outs, nout, i, sign);
        }
        if (!rc && o->n == 0)
            rc = tn_error(ctx, TN_ERR_INVALID, "an empty list of objectives (outputs: %s)", names);
    }
    if (!rc && nref && nref != o->n)
        rc = tn_error(ctx, TN_ERR_INVALID, "[active] hv_reference: expected %d values, one per "
                      "objective, in the objectives' units", o->n);
    for (int j = 0; !rc && j < o->n; j++) o->ref[j] = nref ? o->sign[j] * ref[j] : 0.0;
    return rc;
}

int tn_objectives_find(const tn_objectives *o, const char *name) {
    for (int j = 0; j < o->n; j++)
        if (strcmp(o->name[j], name) == 0) return j;
    return -1;
}

static int unitless(const char *u) { return !u || !*u || strcmp(u, "-") == 0 || strcmp(u, "1") == 0; }

void tn_objectives_hv_unit(const tn_objectives *o, double scale, char *buf, size_t n) {
    /* as one SI unit where the product is one: mN x cm/s / 0.01 is mW */
    tn_si_dim d = { scale > 0 ? -log10(scale) : NAN, 0, 0, 0 };
    int si = scale > 0 && isfinite(d.log10);
    for (int j = 0; si && j < o->n; j++) si = tn_si_parse(o->unit[j], &d);
    if (si && tn_si_name(&d, buf, n)) return;
    size_t len = 0;
    buf[0] = 0;
    if (scale != 1) len += (size_t)snprintf(buf, n, "%g", 1 / scale);
    int any = 0;
    for (int j = 0; j < o->n && len < n; j++) {
        if (unitless(o->unit[j])) continue;
        len += (size_t)snprintf(buf + len, n - len, "%s%s", any ? "*" : len ? " " : "", o->unit[j]);
        any = 1;
    }
    if (!any && len < n) snprintf(buf + len, n - len, "%s", len ? "" : "-");
}

/* The length of name without a trailing "_" + unit-without-punctuation, or strlen(name). */
static size_t stem_len(const char *name, const char *unit) {
    size_t l = strlen(name);
    const char *us = strrchr(name, '_');
    if (!us || unitless(unit) || us == name) return l;
    char squeezed[64];
    size_t k = 0;
    for (const char *p = unit; *p && k + 1 < sizeof squeezed; p++)
        if (isalnum((unsigned char)*p)) squeezed[k++] = *p;
    squeezed[k] = 0;
    return k && strcmp(us + 1, squeezed) == 0 ? (size_t)(us - name) : l;
}

void tn_label_stem(const char *name, const char *unit, char *buf, size_t n) {
    snprintf(buf, n, "%.*s", (int)stem_len(name, unit), name);
}

void tn_label(const char *name, const char *unit, char *buf, size_t n) {
    if (!unit || !*unit) snprintf(buf, n, "%s", name);
    else snprintf(buf, n, "%.*s [%s]", (int)stem_len(name, unit), name, unit);
}
