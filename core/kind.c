/* The plugin kinds: names, the frozen 2.0 sizes of their ops tables and their required ops,
 * and the names a plugin may give its design variables and outputs. */
#include <math.h>
#include <stddef.h>
#include <strings.h>
#include <string.h>

#include <tentacle/integrator.h>
#include <tentacle/model.h>
#include <tentacle/optimizer.h>
#include <tentacle/sampler.h>
#include <tentacle/surrogate.h>
#include <tentacle/waveform.h>

static const char *const kind_names[] = { NULL, "model", "waveform", "integrator", "sampler",
                                          "surrogate", "optimizer" };

const char *tn_kind_name(int kind) {
    return (kind >= TN_KIND_FIRST && kind <= TN_KIND_LAST) ? kind_names[kind] : NULL;
}

int tn_kind_from_name(const char *name) {
    for (int k = TN_KIND_FIRST; k <= TN_KIND_LAST; k++)
        if (strcmp(kind_names[k], name) == 0) return k;
    return 0;
}

size_t tn_kind_ops_min_size(int kind) {
    switch (kind) {
    case TN_KIND_MODEL: return TN_MODEL_OPS_MIN_SIZE;
    case TN_KIND_WAVEFORM: return TN_WAVEFORM_OPS_MIN_SIZE;
    case TN_KIND_INTEGRATOR: return TN_INTEGRATOR_OPS_MIN_SIZE;
    case TN_KIND_SAMPLER: return TN_SAMPLER_OPS_MIN_SIZE;
    case TN_KIND_SURROGATE: return TN_SURROGATE_OPS_MIN_SIZE;
    case TN_KIND_OPTIMIZER: return TN_OPTIMIZER_OPS_MIN_SIZE;
    default: return 0;
    }
}

/* The first required op of a table that is NULL, or NULL if all are there. The table's size
 * has been checked to cover the 2.0 layout, so every required member can be read. */
#define REQUIRE(ops, field) \
    if (!(ops)->field) return #field

static const char *missing_op(int kind, const void *table) {
    switch (kind) {
    case TN_KIND_MODEL: {
        const tn_model_ops *o = table;
        REQUIRE(o, outputs);
        REQUIRE(o, setup);
        REQUIRE(o, initial);
        REQUIRE(o, rhs);
        REQUIRE(o, observe);
        REQUIRE(o, finish);
        return NULL;
    }
    case TN_KIND_WAVEFORM: {
        const tn_waveform_ops *o = table;
        REQUIRE(o, setup);
        REQUIRE(o, eval);
        return NULL;
    }
    case TN_KIND_INTEGRATOR: {
        const tn_integrator_ops *o = table;
        REQUIRE(o, solve);
        return NULL;
    }
    case TN_KIND_SAMPLER: {
        const tn_sampler_ops *o = table;
        REQUIRE(o, count);
        REQUIRE(o, sample);
        return NULL;
    }
    case TN_KIND_SURROGATE: {
        const tn_surrogate_ops *o = table;
        REQUIRE(o, fit);
        REQUIRE(o, predict);
        REQUIRE(o, save);
        REQUIRE(o, load);
        return NULL;
    }
    case TN_KIND_OPTIMIZER: {
        const tn_optimizer_ops *o = table;
        REQUIRE(o, minimize);
        return NULL;
    }
    default: return NULL;
    }
}

/* The columns the core writes beside the plugins' names, in samples.db, samples.csv and
 * sweeps.csv (store.c, report_csv.c): a design variable or output may not take one. */
static const char *const core_columns[] = { "id", "iteration", "config_hash", "x", "status", "message",
                                            "steps", "rhs_evals", "jac_evals", "wall_s", "model",
                                            "waveform", "integrator", "created", "violation",
                                            "optimum", "variable", "value", NULL };

/* The rules a plugin's own name shares with its variables' and outputs' (a digit may start it). */
static const char *word_fault(const char *name) {
    size_t n = strlen(name);
    if (n == 0) return "is empty";
    if (n > TN_NAME_MAX) return "is longer than " TN_NAME_MAX_TEXT " bytes";
    if (name[0] == '-') return "starts with '-'";
    for (const unsigned char *c = (const unsigned char *)name; *c; c++)
        if (!(*c >= 0x80 || (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
              *c == '_' || *c == '-'))
            return "has a character other than a letter, a digit, '_' or '-'";
    return NULL;
}

const char *tn_name_fault(const char *name) {
    const char *why = word_fault(name);
    if (why) return why;
    if (name[0] >= '0' && name[0] <= '9') return "starts with a digit";
    for (int i = 0; core_columns[i]; i++)
        if (strcasecmp(name, core_columns[i]) == 0) return "is one of the core's own columns (in any case)";
    return NULL;
}

/* Design variables and outputs: names tn_name_fault accepts, none twice (any case: SQLite's
 * column names ignore it), units without control characters, finite bounds lo <= hi. */
static int check_names(tn_context *ctx, const tn_plugin_desc *d, const char *kname) {
    const char *names[64];
    int n = 0;
    for (const tn_design_var *v = d->design; v && v->name; v++) {
        const char *why = tn_name_fault(v->name);
        if (why)
            return tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' has a design variable named '%s', which %s",
                            kname, d->name, v->name, why);
        if (v->unit && strpbrk(v->unit, "\n\r\t"))
            return tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' has a control character in the unit of design variable '%s'",
                            kname, d->name, v->name);
        if (!isfinite(v->lo) || !isfinite(v->hi) || v->lo > v->hi)
            return tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' has the default bounds [%g, %g] for design variable '%s' (expected finite, lo <= hi)",
                            kname, d->name, v->lo, v->hi, v->name);
        if (n < 64) names[n++] = v->name;
    }
    int ndesign = n;
    if (d->kind == TN_KIND_MODEL) {
        const tn_model_ops *o = d->ops;
        for (int i = 0; i < o->n_outputs; i++) {
            const tn_output_desc *out = &o->outputs[i];
            const char *why = tn_name_fault(out->name);
            if (why)
                return tn_error(ctx, TN_ERR_PLUGIN, "model plugin '%s' has an output named '%s', which %s",
                                d->name, out->name, why);
            if (out->unit && strpbrk(out->unit, "\n\r\t"))
                return tn_error(ctx, TN_ERR_PLUGIN, "model plugin '%s' has a control character in the unit of output '%s'",
                                d->name, out->name);
            if (n < 64) names[n++] = out->name;
        }
    }
    for (int i = 1; i < n; i++)
        for (int j = 0; j < i; j++)
            if (strcasecmp(names[i], names[j]) == 0)
                return tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' names %s '%s' and %s '%s' alike (names must differ in more than case)",
                                kname, d->name, j < ndesign ? "design variable" : "output", names[j],
                                i < ndesign ? "design variable" : "output", names[i]);
    return 0;
}

int tn_kind_check_ops(tn_context *ctx, const tn_plugin_desc *d) {
    const char *kname = tn_kind_name((int)d->kind);
    if (!kname)
        return tn_error(ctx, TN_ERR_PLUGIN, "unknown plugin kind %u (known: model, waveform, integrator, sampler, surrogate, optimizer)",
                        d->kind);
    const char *why = d->name ? word_fault(d->name) : "is missing";
    if (why) /* it is written as `plugin = NAME` and in [KIND.NAME] sections */
        return tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s': its name %s", kname, d->name ? d->name : "", why);
    for (const tn_option *o = d->options; o && o->name; o++) { /* keys of [KIND] and [KIND.NAME] */
        why = strcmp(o->name, "plugin") == 0 ? "is the key that selects the plugin" : word_fault(o->name);
        if (why) return tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' has an option named '%s', which %s", kname, d->name, o->name, why);
    }
    if (!d->ops) return tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' has no ops table", kname, d->name);
    size_t ops_size = *(const size_t *)d->ops, need = tn_kind_ops_min_size((int)d->kind);
    if (ops_size < need)
        return tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' has an ops table of %zu bytes, smaller than the %zu bytes of ABI %d.0",
                        kname, d->name, ops_size, need, TN_ABI_MAJOR);
    const char *op = missing_op((int)d->kind, d->ops);
    if (op)
        return tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' has no required op '%s' (NULL in its ops table)",
                        kname, d->name, op);
    if (d->kind == TN_KIND_MODEL) {
        const tn_model_ops *o = d->ops;
        if (o->n_outputs < 1 || o->n_outputs > TN_MAX_OUTPUTS)
            return tn_error(ctx, TN_ERR_PLUGIN, "model plugin '%s' has n_outputs = %d, outside [1, %d]",
                            d->name, o->n_outputs, TN_MAX_OUTPUTS);
        for (int i = 0; i < o->n_outputs; i++)
            if (!o->outputs[i].name || !*o->outputs[i].name)
                return tn_error(ctx, TN_ERR_PLUGIN, "model plugin '%s' has no name for output %d", d->name, i);
        if (!o->series != !o->series_columns)
            return tn_error(ctx, TN_ERR_PLUGIN, "model plugin '%s' has %s without %s (give both or neither)",
                            d->name, o->series ? "series" : "series_columns",
                            o->series ? "series_columns" : "series");
    }
    return check_names(ctx, d, kname);
}
