/* The runtime: plugins, configuration, and the resolved study built from them. */
#define _POSIX_C_SOURCE 200809L
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/runtime.h>

#include "runtime_tables.h"

typedef struct kind_sel {
    const tn_plugin_desc *desc;
    const tn_config_entry *plugin_entry;  /* the "plugin = NAME" line, or NULL for the default */
} kind_sel;

struct tn_runtime {
    tn_registry *reg;
    tn_config *cfg;
    tn_study_opts study;
    tn_active_opts active;
    tn_design_state design;
    tn_option design_table[TN_MAX_DIM + 1];
    tn_space space;
    kind_sel kinds[TN_KIND_LAST + 1];
    int sigma_set;
};

static const char *const kind_default[TN_KIND_LAST + 1] = {
    NULL, "tentacle", "sawtooth", "cvode-bdf", "factorial", "mlp", "nsga2"
};

const tn_registry *tn_runtime_registry(const tn_runtime *rt) { return rt->reg; }
const tn_config *tn_runtime_config(const tn_runtime *rt) { return rt->cfg; }
const tn_space *tn_runtime_space(const tn_runtime *rt) { return &rt->space; }
const tn_study_opts *tn_runtime_study(const tn_runtime *rt) { return &rt->study; }
const tn_active_opts *tn_runtime_active(const tn_runtime *rt) { return &rt->active; }
const tn_plugin_desc *tn_runtime_plugin(const tn_runtime *rt, int kind) { return rt->kinds[kind].desc; }

void tn_runtime_free(tn_runtime *rt) {
    if (!rt) return;
    tn_config_free(rt->cfg);
    tn_registry_free(rt->reg);
    free(rt);
}

/* "WHERE: [section] key = value: " + the context's message. */
static int entry_error(tn_context *ctx, const tn_config_entry *e, int status) {
    char w[600];
    tn_config_where(e, w, sizeof w);
    tn_error_prefix(ctx, "%s: [%s] %s = %s", w, e->section, e->key, e->value);
    return status;
}

/* Sets one configured entry into a table's state with the engine's checks. */
static int apply_entry(tn_context *ctx, const tn_option *table, void *state, const tn_config_entry *e,
                       const char *owner) {
    const tn_option *o = tn_option_find(table, e->key);
    if (!o) {
        const char *near = tn_option_closest(table, e->key);
        if (near) tn_error(ctx, TN_ERR_INVALID, "unknown key for %s (did you mean '%s'?)", owner, near);
        else tn_error(ctx, TN_ERR_INVALID, "unknown key for %s (see `tentacle plugins %s`)", owner, owner);
        return entry_error(ctx, e, TN_ERR_INVALID);
    }
    if (tn_option_parse(ctx, o, state, e->value)) return entry_error(ctx, e, TN_ERR_INVALID);
    return 0;
}

static const char *const core_sections[] = { "study", "design", "active", NULL };

static int check_sections(tn_context *ctx, const tn_config *cfg) {
    const char *known[16];
    int nk = 0;
    for (int i = 0; core_sections[i]; i++) known[nk++] = core_sections[i];
    for (int k = TN_KIND_FIRST; k <= TN_KIND_LAST; k++) known[nk++] = tn_kind_name(k);
    for (int i = 0; i < tn_config_count(cfg); i++) {
        const tn_config_entry *e = tn_config_at(cfg, i);
        int ok = 0;
        for (int j = 0; j < nk; j++) ok |= strcmp(known[j], e->section) == 0;
        if (ok) continue;
        tn_option tab[17];
        memset(tab, 0, sizeof tab);
        for (int j = 0; j < nk; j++) tab[j].name = known[j];
        const char *near = tn_option_closest(tab, e->section);
        char w[600];
        tn_config_where(e, w, sizeof w);
        if (near)
            return tn_error(ctx, TN_ERR_INVALID, "%s: [%s] %s = %s: unknown section [%s] (did you mean [%s]?)",
                            w, e->section, e->key, e->value, e->section, near);
        return tn_error(ctx, TN_ERR_INVALID,
                        "%s: [%s] %s = %s: unknown section [%s] (expected study, design, active, model, waveform, integrator, sampler, surrogate or optimizer)",
                        w, e->section, e->key, e->value, e->section);
    }
    return 0;
}

static int choose_plugins(tn_runtime *rt, tn_context *ctx) {
    for (int k = TN_KIND_FIRST; k <= TN_KIND_LAST; k++) {
        const char *kname = tn_kind_name(k);
        const tn_config_entry *e = tn_config_find(rt->cfg, kname, "plugin");
        const char *name = e ? e->value : kind_default[k];
        const tn_plugin_desc *d = tn_registry_find(rt->reg, k, name);
        if (!d) {
            char known[1024] = "";
            size_t len = 0;
            for (int i = 0; i < tn_registry_count(rt->reg); i++) {
                const tn_plugin_desc *p = tn_registry_at(rt->reg, i, NULL);
                if ((int)p->kind == k && len < sizeof known)
                    len += (size_t)snprintf(known + len, sizeof known - len, "%s%s", len ? ", " : "", p->name);
            }
            const char *why = tn_registry_refusal(rt->reg, k, name);
            if (why) {
                tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' is unavailable: %s", kname, name, why);
                return e ? entry_error(ctx, e, TN_ERR_PLUGIN) : TN_ERR_PLUGIN;
            }
            if (e) {
                tn_error(ctx, TN_ERR_INVALID, "unknown %s plugin '%s' (known: %s)", kname, name, len ? known : "none found");
                return entry_error(ctx, e, TN_ERR_INVALID);
            }
            return tn_error(ctx, TN_ERR_PLUGIN,
                            "the default %s plugin '%s' was not found in the plugin search path (known: %s); use --plugin-path or TENTACLE_PLUGIN_PATH",
                            kname, name, len ? known : "none found");
        }
        rt->kinds[k].desc = d;
        rt->kinds[k].plugin_entry = e;
    }
    return 0;
}

/* The design variables of the model and the waveform, their option table and bounds. */
static int build_space(tn_runtime *rt, tn_context *ctx) {
    tn_space *s = &rt->space;
    memset(s, 0, sizeof *s);
    const int owners[2] = { TN_KIND_MODEL, TN_KIND_WAVEFORM };
    for (int o = 0; o < 2; o++) {
        const tn_plugin_desc *d = rt->kinds[owners[o]].desc;
        for (const tn_design_var *v = d->design; v && v->name; v++) {
            if (s->dim == TN_MAX_DIM)
                return tn_error(ctx, TN_ERR_PLUGIN, "more than %d design variables", TN_MAX_DIM);
            if (tn_space_index(s, v->name) >= 0)
                return tn_error(ctx, TN_ERR_PLUGIN, "design variable '%s' is declared twice (by the model and by the waveform '%s')",
                                v->name, d->name);
            int i = s->dim++;
            s->name[i] = v->name;
            s->unit[i] = v->unit ? v->unit : "";
            char lo[40], hi[40];
            tn_format_double(lo, sizeof lo, v->lo);
            tn_format_double(hi, sizeof hi, v->hi);
            snprintf(rt->design.def[i], sizeof rt->design.def[i], "%s %s", lo, hi);
            tn_option *opt = &rt->design_table[i];
            memset(opt, 0, sizeof *opt);
            opt->name = v->name;
            opt->help = v->help ? v->help : "bounds of a design variable";
            opt->type = TN_OPT_DLIST;
            opt->offset = offsetof(tn_design_state, bounds) + (size_t)i * sizeof(tn_dlist);
            opt->def = rt->design.def[i];
            opt->min = -INFINITY;
            opt->max = INFINITY;
            opt->min_len = opt->max_len = 2;
            opt->unit = v->unit;
        }
        if (o == 0) s->nmodel = s->dim;
    }
    memset(&rt->design_table[s->dim], 0, sizeof(tn_option));
    int rc = tn_options_defaults(ctx, rt->design_table, &rt->design);
    if (rc) return rc;
    for (int i = 0; i < tn_config_count(rt->cfg); i++) {
        const tn_config_entry *e = tn_config_at(rt->cfg, i);
        if (strcmp(e->section, "design") != 0) continue;
        if ((rc = apply_entry(ctx, rt->design_table, &rt->design, e, "design"))) return rc;
        const tn_dlist *b = &rt->design.bounds[tn_space_index(s, e->key)];
        if (!(b->v[0] < b->v[1])) {
            tn_error(ctx, TN_ERR_INVALID, "expected two bounds, the lower below the upper");
            return entry_error(ctx, e, TN_ERR_INVALID);
        }
    }
    for (int i = 0; i < s->dim; i++) {
        s->lo[i] = rt->design.bounds[i].v[0];
        s->hi[i] = rt->design.bounds[i].v[1];
    }
    return 0;
}

static int apply_core(tn_runtime *rt, tn_context *ctx, const char *section, const tn_option *table, void *state) {
    int rc = tn_options_defaults(ctx, table, state);
    for (int i = 0; !rc && i < tn_config_count(rt->cfg); i++) {
        const tn_config_entry *e = tn_config_at(rt->cfg, i);
        if (strcmp(e->section, section) == 0) rc = apply_entry(ctx, table, state, e, section);
    }
    return rc;
}

/* The paper's perturbations for its variables; a tenth of the range for any other. */
static int resolve_sigma(tn_runtime *rt, tn_context *ctx) {
    tn_dlist *sg = &rt->active.sigma;
    const tn_space *s = &rt->space;
    const tn_config_entry *e = tn_config_find(rt->cfg, "active", "sigma");
    if (!e) {
        static const char *const names[] = { "l", "c", "f", "A" };
        static const double paper[] = { 0.2, 0.2, 0.4, 10 };
        sg->n = s->dim;
        for (int i = 0; i < s->dim; i++) {
            sg->v[i] = 0.1 * (s->hi[i] - s->lo[i]);
            for (int j = 0; j < 4; j++)
                if (strcmp(s->name[i], names[j]) == 0) sg->v[i] = paper[j];
        }
        return 0;
    }
    if (sg->n != s->dim) {
        char list[512] = "";
        size_t len = 0;
        for (int i = 0; i < s->dim; i++) len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", i ? " " : "", s->name[i]);
        tn_error(ctx, TN_ERR_INVALID, "expected %d standard deviations, one per design variable (%s)", s->dim, list);
        return entry_error(ctx, e, TN_ERR_INVALID);
    }
    return 0;
}

static int make_instance(const tn_runtime *rt, tn_context *ctx, int kind, const tn_plugin_desc *d,
                         int configured, const char *const *kv, tn_instance **out) {
    tn_instance *in;
    int rc = tn_instance_new(ctx, d, &in);
    if (rc) return rc;
    const char *kname = tn_kind_name(kind);
    char owner[300];
    snprintf(owner, sizeof owner, "%s", d->name);
    for (int i = 0; configured && i < tn_config_count(rt->cfg); i++) {
        const tn_config_entry *e = tn_config_at(rt->cfg, i);
        if (strcmp(e->section, kname) != 0 || strcmp(e->key, "plugin") == 0) continue;
        if ((rc = apply_entry(ctx, d->options, in->state, e, owner))) {
            tn_instance_free(in);
            return rc;
        }
    }
    for (int i = 0; kv && kv[i] && kv[i + 1]; i += 2)
        if ((rc = tn_instance_set(ctx, in, kv[i], kv[i + 1]))) {
            tn_error_prefix(ctx, "[%s] %s", kname, d->name);
            tn_instance_free(in);
            return rc;
        }
    if ((rc = tn_instance_init(ctx, in))) {
        const tn_config_entry *pe = rt->kinds[kind].plugin_entry;
        char w[600];
        if (pe) tn_error_prefix(ctx, "%s: [%s]", tn_config_where(pe, w, sizeof w), kname);
        else tn_error_prefix(ctx, "[%s]", kname);
        tn_instance_free(in);
        return rc;
    }
    *out = in;
    return 0;
}

int tn_runtime_instance(const tn_runtime *rt, tn_context *ctx, int kind, tn_instance **out) {
    return make_instance(rt, ctx, kind, rt->kinds[kind].desc, 1, NULL, out);
}

int tn_runtime_instance_named(const tn_runtime *rt, tn_context *ctx, int kind, const char *name,
                              const char *const *kv, tn_instance **out) {
    const tn_plugin_desc *d = tn_registry_find(rt->reg, kind, name);
    if (!d) return tn_error(ctx, TN_ERR_PLUGIN, "no %s plugin named '%s' is loaded", tn_kind_name(kind), name);
    return make_instance(rt, ctx, kind, d, d == rt->kinds[kind].desc, kv, out);
}

int tn_runtime_open(tn_context *ctx, const tn_runtime_args *args, tn_runtime **out) {
    *out = NULL;
    tn_runtime *rt = calloc(1, sizeof *rt);
    if (!rt) return tn_error(ctx, TN_ERR_NOMEM, "out of memory");
    rt->reg = tn_registry_new();
    rt->cfg = tn_config_new();
    int rc = (!rt->reg || !rt->cfg) ? tn_error(ctx, TN_ERR_NOMEM, "out of memory") : 0;
    if (!rc) rc = tn_registry_load_search_path(rt->reg, ctx, args->plugin_paths, args->npaths);
    if (!rc && args->config_file) rc = tn_config_read_file(rt->cfg, ctx, args->config_file);
    for (int i = 0; !rc && i < args->nsets; i++) rc = tn_config_set(rt->cfg, ctx, args->sets[i], i + 1);
    if (!rc) rc = check_sections(ctx, rt->cfg);
    if (!rc) rc = choose_plugins(rt, ctx);
    if (!rc) rc = apply_core(rt, ctx, "study", tn_study_table, &rt->study);
    if (!rc) rc = build_space(rt, ctx);
    if (!rc) rc = apply_core(rt, ctx, "active", tn_active_table, &rt->active);
    if (!rc) rc = resolve_sigma(rt, ctx);
    /* Every kind's options are checked now, so that a study fails before it starts. */
    for (int k = TN_KIND_FIRST; !rc && k <= TN_KIND_LAST; k++) {
        tn_instance *in = NULL;
        rc = tn_runtime_instance(rt, ctx, k, &in);
        tn_instance_free(in);
    }
    if (rc) {
        tn_runtime_free(rt);
        return rc;
    }
    *out = rt;
    return 0;
}

static void write_table(FILE *out, const tn_option *table, const void *state) {
    char buf[4096];
    for (const tn_option *o = table; o && o->name; o++) {
        tn_option_format(o, state, buf, sizeof buf);
        fprintf(out, "%s = %s\n", o->name, buf);
    }
}

int tn_runtime_write_ini(const tn_runtime *rt, FILE *out) {
    fprintf(out, "# tentacle %s: the resolved configuration\n", TN_VERSION);
    fprintf(out, "\n[study]\n");
    write_table(out, tn_study_table, &rt->study);
    fprintf(out, "\n[design]\n");
    write_table(out, rt->design_table, &rt->design);
    fprintf(out, "\n[active]\n");
    write_table(out, tn_active_table, &rt->active);
    for (int k = TN_KIND_FIRST; k <= TN_KIND_LAST; k++) {
        const tn_plugin_desc *d = rt->kinds[k].desc;
        fprintf(out, "\n[%s]\nplugin = %s\n", tn_kind_name(k), d->name);
        tn_context *c = tn_context_new(0);
        tn_instance *in = NULL;
        if (c && make_instance(rt, c, k, d, 1, NULL, &in) == 0) write_table(out, d->options, in->state);
        tn_instance_free(in);
        tn_context_free(c);
    }
    return ferror(out) ? TN_ERR_IO : 0;
}

uint64_t tn_runtime_sim_hash(const tn_runtime *rt) {
    uint64_t h = TN_HASH_INIT;
    for (int i = 0; i < rt->space.dim; i++) h = tn_hash_bytes(h, rt->space.name[i], strlen(rt->space.name[i]) + 1);
    static const int kinds[] = { TN_KIND_MODEL, TN_KIND_WAVEFORM, TN_KIND_INTEGRATOR };
    char buf[4096];
    for (int j = 0; j < 3; j++) {
        const tn_plugin_desc *d = rt->kinds[kinds[j]].desc;
        h = tn_hash_bytes(h, d->name, strlen(d->name) + 1);
        tn_context *c = tn_context_new(0);
        tn_instance *in = NULL;
        if (c && make_instance(rt, c, kinds[j], d, 1, NULL, &in) == 0)
            for (const tn_option *o = d->options; o && o->name; o++) {
                int n = tn_option_format(o, in->state, buf, sizeof buf);
                h = tn_hash_bytes(h, o->name, strlen(o->name) + 1);
                h = tn_hash_bytes(h, buf, (size_t)n + 1);
            }
        tn_instance_free(in);
        tn_context_free(c);
    }
    return h;
}

const tn_option *tn_runtime_core_table(const char *section) {
    if (strcmp(section, "study") == 0) return tn_study_table;
    if (strcmp(section, "active") == 0) return tn_active_table;
    return NULL;
}

const tn_option *tn_runtime_design_table(const tn_runtime *rt) { return rt->design_table; }

void tn_space_from_unit(const tn_space *s, const double *u, double *x) {
    /* Exact at both ends: u = 0 gives lo and u = 1 gives hi, bit for bit. */
    for (int i = 0; i < s->dim; i++) x[i] = s->lo[i] * (1.0 - u[i]) + s->hi[i] * u[i];
}

void tn_space_to_unit(const tn_space *s, const double *x, double *u) {
    for (int i = 0; i < s->dim; i++) u[i] = (x[i] - s->lo[i]) / (s->hi[i] - s->lo[i]);
}

int tn_space_index(const tn_space *s, const char *name) {
    for (int i = 0; i < s->dim; i++)
        if (strcmp(s->name[i], name) == 0) return i;
    return -1;
}
