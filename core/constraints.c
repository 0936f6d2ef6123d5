/* A study's constraints from the model's declared outputs and [study] constraints, and the
 * violation of a design's outputs under them. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/constraints.h>
#include <tentacle/options.h>

#include "output_names.h"

/* One entry OUTPUT<=VALUE / OUTPUT>=VALUE into c. */
static int parse_one(tn_context *ctx, const tn_output_desc *outs, int nout, const char *tok, tn_constraints *c) {
    const char *le = strstr(tok, "<="), *ge = strstr(tok, ">=");
    const char *op = le && (!ge || le < ge) ? le : ge;
    if (!op || op == tok)
        return tn_error(ctx, TN_ERR_INVALID, "'%s': expected OUTPUT<=VALUE or OUTPUT>=VALUE", tok);
    size_t nl = (size_t)(op - tok);
    const char *vs = op + 2;
    double v = 0;
    const char *why = tn_parse_double(vs, &v); /* the option engine's number rule: decimal, finite */
    if (why && !strcmp(why, "not a number"))
        return tn_error(ctx, TN_ERR_INVALID, "'%s': the bound '%s' is not a number (expected OUTPUT%.2sVALUE)", tok, vs, op);
    if (why && !strcmp(why, "not finite")) return tn_error(ctx, TN_ERR_INVALID, "'%s': the bound %s is not finite", tok, vs);
    if (why) return tn_error(ctx, TN_ERR_INVALID, "'%s': the bound %s is %s", tok, vs, why);
    int i = 0;
    while (i < nout && !(strlen(outs[i].name) == nl && strncmp(outs[i].name, tok, nl) == 0)) i++;
    if (i == nout) {
        char names[512];
        tn_output_names(outs, nout, names, sizeof names);
        return tn_error(ctx, TN_ERR_INVALID, "'%s': the model has no output '%.*s' (outputs: %s)", tok, (int)nl, tok, names);
    }
    int upper = op[0] == '<';
    for (int j = 0; j < c->n; j++)
        if (c->out[j] == i && c->upper[j] == upper)
            return tn_error(ctx, TN_ERR_INVALID, "'%s': output '%s' is bounded with %s twice", tok, outs[i].name, upper ? "<=" : ">=");
    if (c->n == TN_MAX_OUTPUTS) return tn_error(ctx, TN_ERR_INVALID, "'%s': more than %d constraints", tok, TN_MAX_OUTPUTS);
    c->out[c->n] = i;
    c->upper[c->n] = upper;
    c->value[c->n] = v;
    c->name[c->n] = outs[i].name;
    c->unit[c->n] = outs[i].unit;
    c->n++;
    return 0;
}

int tn_constraints_resolve(tn_context *ctx, const tn_output_desc *outs, int nout, const char *list, tn_constraints *c) {
    memset(c, 0, sizeof *c);
    if (!list || !*list) return 0;
    char buf[TN_STR_MAX];
    snprintf(buf, sizeof buf, "%s", list);
    char *save = NULL;
    int rc = 0;
    for (char *tok = strtok_r(buf, " \t,", &save); !rc && tok; tok = strtok_r(NULL, " \t,", &save))
        rc = parse_one(ctx, outs, nout, tok, c);
    return rc;
}

void tn_constraints_g(const tn_constraints *c, const double *y, double *g) {
    for (int j = 0; j < c->n; j++) {
        double v = y[c->out[j]];
        g[j] = !isfinite(v) ? NAN : c->upper[j] ? v - c->value[j] : c->value[j] - v;
    }
}

double tn_constraints_sum(int n, const double *g) {
    double s = 0;
    for (int j = 0; j < n; j++) {
        if (isnan(g[j])) return INFINITY;
        if (g[j] > 0) s += g[j];
    }
    return s;
}

double tn_constraints_violation(const tn_constraints *c, const double *y) {
    double g[TN_MAX_OUTPUTS];
    tn_constraints_g(c, y, g);
    return tn_constraints_sum(c->n, g);
}

void tn_constraints_format(const tn_constraints *c, char *buf, size_t n) {
    size_t len = 0;
    buf[0] = 0;
    for (int j = 0; j < c->n && len < n; j++)
        len += (size_t)snprintf(buf + len, n - len, "%s%s%s%.10g", j ? " " : "", c->name[j], c->upper[j] ? "<=" : ">=", c->value[j]);
}
