/* The runtime: plugins, configuration, and the resolved study built from them. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <tentacle/optimizer.h>
#include <tentacle/host/runtime.h>

#include "runtime_tables.h"

typedef struct kind_sel {
    const tn_plugin_desc *desc;
    const tn_config_entry *plugin_entry;  /* the "plugin = NAME" line, or NULL for the default */
    int snap;                             /* desc is the plugin cache's snapshot (peek_kinds) */
} kind_sel;

struct tn_runtime {
    tn_registry *reg;
    tn_config *cfg;
    tn_study_opts study;
    tn_active_opts active;
    tn_plot_opts plot;
    tn_objectives obj;
    tn_constraints con;
    tn_design_state design;
    tn_option design_table[TN_MAX_DIM + 1];
    tn_space space;
    kind_sel kinds[TN_KIND_LAST + 1];
    int sigma_set;
    unsigned peek_kinds;
};

static const char *const kind_default[TN_KIND_LAST + 1] = {
    NULL, "tentacle", "sawtooth", "cvode-bdf", "factorial", "mlp", "nsga2"
};

const tn_registry *tn_runtime_registry(const tn_runtime *rt) { return rt->reg; }
const tn_config *tn_runtime_config(const tn_runtime *rt) { return rt->cfg; }
const tn_space *tn_runtime_space(const tn_runtime *rt) { return &rt->space; }
const tn_study_opts *tn_runtime_study(const tn_runtime *rt) { return &rt->study; }
const tn_active_opts *tn_runtime_active(const tn_runtime *rt) { return &rt->active; }
const tn_objectives *tn_runtime_objectives(const tn_runtime *rt) { return &rt->obj; }
const tn_constraints *tn_runtime_constraints(const tn_runtime *rt) { return &rt->con; }
const char *tn_runtime_plot_colour(const tn_runtime *rt) { return rt->plot.colour; }
/* Two descriptors of the same plugin (a snapshot and its loaded descriptor compare equal). */
static int same_plugin(const tn_plugin_desc *a, const tn_plugin_desc *b) {
    return a == b || (a && b && a->kind == b->kind && strcmp(a->name, b->name) == 0);
}

/* The kind's selected plugin loaded: its file loaded first when it was chosen from a snapshot.
 * The registry is logically const for its readers (registry.c), and so is the runtime: this
 * changes what is loaded, not what is selected. */
static const tn_plugin_desc *loaded_plugin(const tn_runtime *rt, int kind) {
    kind_sel *ks = (kind_sel *)&rt->kinds[kind];
    if (ks->snap) {
        const tn_plugin_desc *d = tn_registry_find(rt->reg, kind, ks->desc->name);
        if (d) {
            ks->desc = d;
            ks->snap = 0;
        }
    }
    return ks->desc;
}

const tn_plugin_desc *tn_runtime_plugin(const tn_runtime *rt, int kind) { return loaded_plugin(rt, kind); }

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
    char v[128];
    tn_error_prefix(ctx, "%s: [%s] %s = %s", w, e->section, e->key, tn_value_excerpt(e->value, v, sizeof v));
    return status;
}

/* Sets one configured entry into a table's state with the engine's checks. */
static int apply_entry(tn_context *ctx, const tn_option *table, void *state, const tn_config_entry *e,
                       const char *owner) {
    const tn_option *o = tn_option_find(table, e->key);
    if (!o) {
        const char *near = tn_option_closest(table, e->key);
        if (near) tn_error(ctx, TN_ERR_INVALID, "unknown key for %s (did you mean '%s'?)", owner, near);
        else if (strcmp(owner, "study") == 0 || strcmp(owner, "design") == 0 || strcmp(owner, "active") == 0)
            tn_error(ctx, TN_ERR_INVALID, "unknown key for [%s] (`tentacle config` prints its keys)", owner);
        else tn_error(ctx, TN_ERR_INVALID, "unknown key for %s (see `tentacle plugins %s`)", owner, owner);
        return entry_error(ctx, e, TN_ERR_INVALID);
    }
    if (tn_option_parse(ctx, o, state, e->value)) return entry_error(ctx, e, TN_ERR_INVALID);
    return 0;
}

static const char *const core_sections[] = { "study", "design", "active", "plot", NULL };

/* Splits a plugin's own section "KIND.NAME": its kind (0 if the text before the dot names none)
 * and the plugin's name (NULL if there is no dot). */
static int plugin_section(const char *section, const char **name) {
    const char *dot = strchr(section, '.');
    *name = NULL;
    if (!dot) return 0;
    char kname[64];
    size_t n = (size_t)(dot - section);
    if (n >= sizeof kname) return 0;
    memcpy(kname, section, n);
    kname[n] = 0;
    *name = dot + 1;
    return tn_kind_from_name(kname);
}

/* The names of a kind's loaded plugins, ", "-separated, into buf. */
static const char *kind_plugins(const tn_registry *reg, int kind, char *buf, size_t size) {
    size_t len = 0;
    buf[0] = 0;
    for (int i = 0; i < tn_registry_count(reg); i++) {
        const tn_plugin_desc *p = tn_registry_at(reg, i, NULL);
        if ((int)p->kind == kind && len < size)
            len += (size_t)snprintf(buf + len, size - len, "%s%s", len ? ", " : "", p->name);
    }
    if (!len) snprintf(buf, size, "none found");
    return buf;
}

/* A plugin's own section: its kind must be known and the plugin loaded. */
static int check_plugin_section(const tn_runtime *rt, tn_context *ctx, const tn_config_entry *e, int *ok) {
    const char *name;
    int kind = plugin_section(e->section, &name);
    *ok = 0;
    if (!name) return 0;
    if (!kind) {
        tn_error(ctx, TN_ERR_INVALID, "unknown section [%s] (a plugin's own section is [KIND.NAME], KIND one of model, waveform, integrator, sampler, surrogate or optimizer)",
                 e->section);
        return entry_error(ctx, e, TN_ERR_INVALID);
    }
    if (!tn_registry_peek_data(rt->reg, kind, name)) {
        char known[1024];
        tn_error(ctx, TN_ERR_INVALID, "unknown section [%s]: no %s plugin '%s' is loaded (known: %s)", e->section,
                 tn_kind_name(kind), name, kind_plugins(rt->reg, kind, known, sizeof known));
        return entry_error(ctx, e, TN_ERR_INVALID);
    }
    *ok = 1;
    return 0;
}

static int check_sections(const tn_runtime *rt, tn_context *ctx) {
    const tn_config *cfg = rt->cfg;
    const char *known[16];
    int nk = 0;
    for (int i = 0; core_sections[i]; i++) known[nk++] = core_sections[i];
    for (int k = TN_KIND_FIRST; k <= TN_KIND_LAST; k++) known[nk++] = tn_kind_name(k);
    for (int i = 0; i < tn_config_count(cfg); i++) {
        const tn_config_entry *e = tn_config_at(cfg, i);
        int ok = 0;
        for (int j = 0; j < nk; j++) ok |= strcmp(known[j], e->section) == 0;
        if (ok) continue;
        int rc = check_plugin_section(rt, ctx, e, &ok);
        if (rc) return rc;
        if (ok) continue;
        tn_option tab[17];
        memset(tab, 0, sizeof tab);
        for (int j = 0; j < nk; j++) tab[j].name = known[j];
        const char *near = tn_option_closest(tab, e->section);
        char w[600], v[128];
        tn_config_where(e, w, sizeof w);
        tn_value_excerpt(e->value, v, sizeof v);
        if (near)
            return tn_error(ctx, TN_ERR_INVALID, "%s: [%s] %s = %s: unknown section [%s] (did you mean [%s]?)",
                            w, e->section, e->key, v, e->section, near);
        return tn_error(ctx, TN_ERR_INVALID,
                        "%s: [%s] %s = %s: unknown section [%s] (expected study, design, active, plot, model, waveform, integrator, sampler, surrogate or optimizer, or a plugin's own [KIND.NAME])",
                        w, e->section, e->key, v, e->section);
    }
    return 0;
}

/* Whether entry e configures plugin d of the kind: in d's own section [KIND.NAME], or straight
 * under [KIND] (the shorthand for the selected plugin) when d is the selected one. */
static int entry_configures(const tn_config_entry *e, int kind, const tn_plugin_desc *d, int selected) {
    const char *kname = tn_kind_name(kind);
    size_t n = strlen(kname);
    if (strncmp(e->section, kname, n) != 0) return 0;
    if (e->section[n] == 0) return selected && strcmp(e->key, "plugin") != 0;
    return e->section[n] == '.' && strcmp(e->section + n + 1, d->name) == 0;
}

/* Every plugin's own section is checked against that plugin's option table whether or not the
 * plugin is selected; "plugin =" belongs in [KIND]; a key given both in the selected plugin's
 * section and under [KIND] in files is ambiguous (--set overrides either). */
static int check_plugin_sections(const tn_runtime *rt, tn_context *ctx) {
    for (int i = 0; i < tn_config_count(rt->cfg); i++) {
        const tn_config_entry *e = tn_config_at(rt->cfg, i);
        const char *name;
        int kind = plugin_section(e->section, &name);
        if (!kind || !name) continue;
        const tn_plugin_desc *d = tn_registry_peek_data(rt->reg, kind, name);
        if (strcmp(e->key, "plugin") == 0) {
            tn_error(ctx, TN_ERR_INVALID, "the plugin is selected in [%s], not in its own section", tn_kind_name(kind));
            return entry_error(ctx, e, TN_ERR_INVALID);
        }
        tn_instance *in;
        int rc = tn_instance_new(ctx, d, &in);
        if (rc) return rc;
        rc = apply_entry(ctx, d->options, in->state, e, d->name);
        tn_instance_free(in);
        if (rc) return rc;
        if (!same_plugin(d, rt->kinds[kind].desc) || strcmp(e->file, "--set") == 0) continue;
        const tn_config_entry *s = tn_config_find(rt->cfg, tn_kind_name(kind), e->key);
        if (s && strcmp(s->file, "--set") != 0) {
            char w[600];
            tn_error(ctx, TN_ERR_INVALID, "also given as [%s] %s at %s: give it once, in [%s]", tn_kind_name(kind), e->key,
                     tn_config_where(s, w, sizeof w), e->section);
            return entry_error(ctx, e, TN_ERR_INVALID);
        }
    }
    return 0;
}

static int choose_plugins(tn_runtime *rt, tn_context *ctx) {
    for (int k = TN_KIND_FIRST; k <= TN_KIND_LAST; k++) {
        const char *kname = tn_kind_name(k);
        const tn_config_entry *e = tn_config_find(rt->cfg, kname, "plugin");
        const char *name = e ? e->value : kind_default[k];
        int peek = (rt->peek_kinds >> k) & 1u;
        const tn_plugin_desc *d = peek ? tn_registry_peek_data(rt->reg, k, name) : tn_registry_find(rt->reg, k, name);
        if (!d) {
            char known[1024];
            kind_plugins(rt->reg, k, known, sizeof known);
            const char *why = tn_registry_refusal(rt->reg, k, name);
            if (why) {
                tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' is unavailable: %s", kname, name, why);
                return e ? entry_error(ctx, e, TN_ERR_PLUGIN) : TN_ERR_PLUGIN;
            }
            if (e) {
                tn_error(ctx, TN_ERR_INVALID, "unknown %s plugin '%s' (known: %s)", kname, name, known);
                return entry_error(ctx, e, TN_ERR_INVALID);
            }
            return tn_error(ctx, TN_ERR_PLUGIN,
                            "the default %s plugin '%s' was not found in the plugin search path (known: %s); use --plugin-path or TENTACLE_PLUGIN_PATH",
                            kname, name, known);
        }
        rt->kinds[k].desc = d;
        rt->kinds[k].plugin_entry = e;
        rt->kinds[k].snap = peek && tn_registry_is_snapshot(rt->reg, d);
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
        const double *sigma = TN_HAS_OP(d, design_sigma) ? d->design_sigma : NULL;
        for (const tn_design_var *v = d->design; v && v->name; v++) {
            if (s->dim == TN_MAX_DIM)
                return tn_error(ctx, TN_ERR_PLUGIN, "more than %d design variables", TN_MAX_DIM);
            for (int j = 0; j < s->dim; j++)
                if (strcasecmp(s->name[j], v->name) == 0)
                    return tn_error(ctx, TN_ERR_PLUGIN, "design variable '%s' is declared twice (by the model and by the waveform '%s')",
                                    v->name, d->name);
            if (o == 1) {
                const tn_model_ops *mo = rt->kinds[TN_KIND_MODEL].desc->ops;
                for (int j = 0; j < mo->n_outputs; j++)
                    if (strcasecmp(mo->outputs[j].name, v->name) == 0)
                        return tn_error(ctx, TN_ERR_PLUGIN, "design variable '%s' of the waveform '%s' and output '%s' of the model '%s' are named alike (names must differ in more than case)",
                                        v->name, d->name, mo->outputs[j].name, rt->kinds[TN_KIND_MODEL].desc->name);
            }
            int i = s->dim++;
            s->name[i] = v->name;
            s->unit[i] = v->unit ? v->unit : "";
            s->sigma0[i] = sigma ? sigma[v - d->design] : 0;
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
            opt->min_len = 1;
            opt->max_len = 2;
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
        if (b->n == 2 && !(b->v[0] < b->v[1])) {
            tn_error(ctx, TN_ERR_INVALID, "expected two bounds, the lower below the upper (or one value, to fix the variable)");
            return entry_error(ctx, e, TN_ERR_INVALID);
        }
    }
    /* One value fixes a variable: lo = hi, out of the free box (tn_space_nfree). */
    for (int i = 0; i < s->dim; i++) {
        const tn_dlist *b = &rt->design.bounds[i];
        s->lo[i] = b->v[0];
        s->hi[i] = b->n == 2 ? b->v[1] : b->v[0];
    }
    if (s->dim && tn_space_nfree(s) == 0) {
        const tn_config_entry *e = tn_config_find(rt->cfg, "design", s->name[s->dim - 1]);
        tn_error(ctx, TN_ERR_INVALID, "every design variable is fixed: leave at least one free (two bounds)");
        return e ? entry_error(ctx, e, TN_ERR_INVALID) : TN_ERR_INVALID;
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
    if (!e) { /* the plugins' own defaults (design_sigma), else a tenth of the range */
        sg->n = s->dim;
        for (int i = 0; i < s->dim; i++) sg->v[i] = s->sigma0[i] > 0 ? s->sigma0[i] : 0.1 * (s->hi[i] - s->lo[i]);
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

/* The objectives from the model's outputs, [study] objectives and [active] hv_reference; an
 * error names the entry's file and line. */
static int resolve_objectives(tn_runtime *rt, tn_context *ctx) {
    const tn_model_ops *mo = rt->kinds[TN_KIND_MODEL].desc->ops;
    const tn_config_entry *oe = tn_config_find(rt->cfg, "study", "objectives");
    if (oe && strspn(rt->study.objectives, " \t,") == strlen(rt->study.objectives))
        return entry_error(ctx, oe, tn_objectives_resolve(ctx, mo->outputs, mo->n_outputs, ",", NULL, 0, &rt->obj));
    int rc = tn_objectives_resolve(ctx, mo->outputs, mo->n_outputs, rt->study.objectives, rt->active.hv_reference.v,
                                   rt->active.hv_reference.n, &rt->obj);
    if (!rc && rt->plot.colour[0]) {
        int i = 0;
        while (i < mo->n_outputs && strcmp(mo->outputs[i].name, rt->plot.colour) != 0) i++;
        if (i == mo->n_outputs) {
            char names[512] = "";
            size_t len = 0;
            for (int k = 0; k < mo->n_outputs; k++)
                len += (size_t)snprintf(names + len, sizeof names - len, "%s%s", k ? ", " : "", mo->outputs[k].name);
            rc = tn_error(ctx, TN_ERR_INVALID, "the model has no output '%s' (outputs: %s)", rt->plot.colour, names);
            const tn_config_entry *e = tn_config_find(rt->cfg, "plot", "colour");
            return e ? entry_error(ctx, e, rc) : rc;
        }
    }
    if (!rc) return 0;
    const tn_config_entry *e = tn_config_find(rt->cfg, "study", "objectives");
    if (strstr(tn_errmsg(ctx), "hv_reference")) e = tn_config_find(rt->cfg, "active", "hv_reference");
    if (e) return entry_error(ctx, e, rc);
    return tn_error_prefix(ctx, "[study] objectives"), rc;
}

/* The constraints from the model's outputs and [study] constraints; an error names the entry. */
static int resolve_constraints(tn_runtime *rt, tn_context *ctx) {
    const tn_model_ops *mo = rt->kinds[TN_KIND_MODEL].desc->ops;
    int rc = tn_constraints_resolve(ctx, mo->outputs, mo->n_outputs, rt->study.constraints, &rt->con);
    if (!rc) return 0;
    const tn_config_entry *e = tn_config_find(rt->cfg, "study", "constraints");
    if (e) return entry_error(ctx, e, rc);
    return tn_error_prefix(ctx, "[study] constraints"), rc;
}

/* [active] features = true needs a model with the features op (ABI 2.3); the model's file is
 * loaded for it if the kind was opened from a snapshot. */
static int check_features(tn_runtime *rt, tn_context *ctx) {
    if (!rt->active.features) return 0;
    const tn_plugin_desc *d = tn_runtime_plugin(rt, TN_KIND_MODEL);
    const tn_model_ops *mo = d ? d->ops : NULL;
    if (mo && TN_HAS_OP(mo, features)) return 0;
    int rc = tn_error(ctx, TN_ERR_INVALID, "the model '%s' declares no features (it has no 'features' op, ABI 2.3); "
                      "expected features = false", d && d->name ? d->name : "?");
    const tn_config_entry *e = tn_config_find(rt->cfg, "active", "features");
    return e ? entry_error(ctx, e, rc) : rc;
}

/* With constraints, the optimizer must say it honours them (ABI 2.2 constraints op): one built
 * before 2.2, or one without the op, would ignore them silently, so it is refused. */
static int check_constrained_optimizer(const tn_runtime *rt, tn_context *ctx, const tn_instance *in) {
    if (rt->con.n == 0) return 0;
    const tn_optimizer_ops *oo = in->ops;
    const tn_plugin_desc *d = in->desc;
    tn_problem shape = { tn_space_nfree(&rt->space), rt->obj.n, rt->space.lo, rt->space.hi, NULL, NULL, -1, NULL,
                         rt->con.n, NULL };
    int rc;
    if (!TN_HAS_OP(oo, constraints))
        rc = tn_error(ctx, TN_ERR_INVALID, "the optimizer '%s' (built for plugin ABI %u.%u) does not handle constraints "
                      "(it has no 'constraints' op, ABI 2.2) and would ignore them; choose an optimizer that does, or no "
                      "constraints", d->name, (unsigned)d->abi_major, (unsigned)d->abi_minor);
    else if ((rc = oo->constraints(in->state, ctx, &shape)))
        tn_error_prefix(ctx, "[optimizer]");
    if (!rc) return 0;
    const tn_config_entry *e = tn_config_find(rt->cfg, "study", "constraints");
    return e ? entry_error(ctx, e, rc) : (tn_error_prefix(ctx, "[study] constraints"), rc);
}

/* A plugin's state with its defaults and its configuration (see entry_configures), then the kv
 * overrides; not initialised. */
static int configured_state(const tn_runtime *rt, tn_context *ctx, int kind, const tn_plugin_desc *d,
                            int selected, const char *const *kv, tn_instance **out) {
    tn_instance *in;
    int rc = tn_instance_new(ctx, d, &in);
    if (rc) return rc;
    for (int i = 0; i < tn_config_count(rt->cfg); i++) {
        const tn_config_entry *e = tn_config_at(rt->cfg, i);
        if (!entry_configures(e, kind, d, selected)) continue;
        if ((rc = apply_entry(ctx, d->options, in->state, e, d->name))) {
            tn_instance_free(in);
            return rc;
        }
    }
    for (int i = 0; kv && kv[i] && kv[i + 1]; i += 2)
        if ((rc = tn_instance_set(ctx, in, kv[i], kv[i + 1]))) {
            tn_error_prefix(ctx, "[%s] %s", tn_kind_name(kind), d->name);
            tn_instance_free(in);
            return rc;
        }
    *out = in;
    return 0;
}

/* Whether msg names option key as "KEY = ..." with KEY a whole word. */
static int names_key(const char *msg, const char *key) {
    size_t n = strlen(key);
    for (const char *p = strstr(msg, key); p; p = strstr(p + 1, key)) {
        int word_start = p == msg || !(isalnum((unsigned char)p[-1]) || p[-1] == '_');
        if (word_start && strncmp(p + n, " = ", 3) == 0) return 1;
    }
    return 0;
}

/* The configuration entry an init error of plugin d is about: the one that set last (the
 * --set when it overrode the file) the first of d's options the message names as "KEY = ...";
 * NULL when it names none that was configured, or the caller's kv overrides set it. */
static const tn_config_entry *init_error_entry(const tn_runtime *rt, int kind, const tn_plugin_desc *d,
                                               int selected, const char *const *kv, const char *msg) {
    for (const tn_option *o = d->options; o && o->name; o++) {
        if (!names_key(msg, o->name)) continue;
        for (int i = 0; kv && kv[i] && kv[i + 1]; i += 2)
            if (strcmp(kv[i], o->name) == 0) return NULL;
        const tn_config_entry *last = NULL;
        for (int i = 0; i < tn_config_count(rt->cfg); i++) {
            const tn_config_entry *e = tn_config_at(rt->cfg, i);
            if (entry_configures(e, kind, d, selected) && strcmp(e->key, o->name) == 0) last = e;
        }
        if (last) return last;
    }
    return NULL;
}

/* Prefixes an init error of plugin d that names none of its configured options with where its
 * option values came from: the places that configured it ("x.ini:4, --set #2: [model.NAME]"),
 * or its defaults ("[model] NAME at its defaults"), not where the plugin was chosen (which
 * check-plugin itself does). */
static void init_error_origin(const tn_runtime *rt, tn_context *ctx, int kind, const tn_plugin_desc *d,
                              int selected, const char *const *kv) {
    const char *kname = tn_kind_name(kind);
    if (kv && kv[0]) {
        tn_error_prefix(ctx, "[%s] %s", kname, d->name);
        return;
    }
    char where[1024] = "", w[600];
    size_t len = 0;
    for (int i = 0; i < tn_config_count(rt->cfg) && len + 1 < sizeof where; i++) {
        const tn_config_entry *e = tn_config_at(rt->cfg, i);
        if (!entry_configures(e, kind, d, selected)) continue;
        int k = snprintf(where + len, sizeof where - len, "%s%s", len ? ", " : "", tn_config_where(e, w, sizeof w));
        if (k < 0) break;
        len += (size_t)k;
    }
    if (len) tn_error_prefix(ctx, "%s: [%s.%s]", where, kname, d->name);
    else tn_error_prefix(ctx, "[%s] %s at its defaults", kname, d->name);
}

static int make_instance(const tn_runtime *rt, tn_context *ctx, int kind, const tn_plugin_desc *d,
                         int selected, const char *const *kv, tn_instance **out) {
    tn_instance *in;
    int rc = configured_state(rt, ctx, kind, d, selected, kv, &in);
    if (rc) return rc;
    if ((rc = tn_instance_init(ctx, in))) {
        const tn_config_entry *ke = init_error_entry(rt, kind, d, selected, kv, tn_errmsg(ctx));
        if (ke) entry_error(ctx, ke, rc);
        else init_error_origin(rt, ctx, kind, d, selected, kv);
        tn_instance_free(in);
        return rc;
    }
    *out = in;
    return 0;
}

int tn_runtime_instance(const tn_runtime *rt, tn_context *ctx, int kind, tn_instance **out) {
    const tn_plugin_desc *d = loaded_plugin(rt, kind);
    if (rt->kinds[kind].snap) {
        const char *why = tn_registry_refusal(rt->reg, kind, d->name);
        *out = NULL;
        return tn_error(ctx, TN_ERR_PLUGIN, "%s plugin '%s' is unavailable: %s", tn_kind_name(kind), d->name,
                        why ? why : "its file could not be loaded again");
    }
    return make_instance(rt, ctx, kind, d, 1, NULL, out);
}

/* The check of tn_runtime_open for a kind of peek_kinds: the selected plugin's configured state,
 * and its init's verdict on it from the plugin cache; without one, the plugin is loaded and
 * initialised, and an accepting verdict recorded. */
static int check_peeked(const tn_runtime *rt, tn_context *ctx, int kind) {
    const tn_plugin_desc *d = rt->kinds[kind].desc;
    tn_instance *in = NULL;
    int rc = configured_state(rt, ctx, kind, d, 1, NULL, &in);
    if (rc) return rc;
    uint64_t h = tn_hash_bytes(TN_HASH_INIT, in->state, d->state_size);
    tn_instance_free(in);
    if (tn_registry_init_known_ok(rt->reg, kind, d->name, h)) return 0;
    in = NULL;
    rc = tn_runtime_instance(rt, ctx, kind, &in);
    tn_instance_free(in);
    if (!rc) tn_registry_note_init_ok(rt->reg, kind, d->name, h);
    return rc;
}

int tn_runtime_instance_named(const tn_runtime *rt, tn_context *ctx, int kind, const char *name,
                              const char *const *kv, tn_instance **out) {
    const tn_plugin_desc *d = tn_registry_find(rt->reg, kind, name);
    if (!d) return tn_error(ctx, TN_ERR_PLUGIN, "no %s plugin named '%s' is loaded", tn_kind_name(kind), name);
    return make_instance(rt, ctx, kind, d, same_plugin(d, rt->kinds[kind].desc), kv, out);
}

int tn_runtime_open(tn_context *ctx, const tn_runtime_args *args, tn_runtime **out) {
    return tn_runtime_open_lazy(ctx, args, 0, out);
}

int tn_runtime_open_lazy(tn_context *ctx, const tn_runtime_args *args, unsigned peek_kinds, tn_runtime **out) {
    *out = NULL;
    tn_runtime *rt = calloc(1, sizeof *rt);
    if (!rt) return tn_error(ctx, TN_ERR_NOMEM, "out of memory");
    rt->reg = tn_registry_new();
    rt->cfg = tn_config_new();
    int rc = (!rt->reg || !rt->cfg) ? tn_error(ctx, TN_ERR_NOMEM, "out of memory") : 0;
    rt->peek_kinds = peek_kinds;
    if (!rc) rc = tn_registry_load_search_path(rt->reg, ctx, args->plugin_paths, args->npaths);
    if (!rc && args->config_file) rc = tn_config_read_file(rt->cfg, ctx, args->config_file);
    for (int i = 0; !rc && i < args->nsets; i++) rc = tn_config_set(rt->cfg, ctx, args->sets[i], i + 1);
    if (!rc) rc = check_sections(rt, ctx);
    if (!rc) rc = choose_plugins(rt, ctx);
    if (!rc) rc = check_plugin_sections(rt, ctx);
    if (!rc) rc = apply_core(rt, ctx, "study", tn_study_table, &rt->study);
    if (!rc) rc = build_space(rt, ctx);
    if (!rc) rc = apply_core(rt, ctx, "active", tn_active_table, &rt->active);
    if (!rc) rc = resolve_sigma(rt, ctx);
    if (!rc) rc = apply_core(rt, ctx, "plot", tn_plot_table, &rt->plot);
    if (!rc) rc = resolve_objectives(rt, ctx);
    if (!rc) rc = resolve_constraints(rt, ctx);
    if (!rc) rc = check_features(rt, ctx);
    /* Every kind's options are checked now, so that a study fails before it starts. */
    for (int k = TN_KIND_FIRST; !rc && k <= TN_KIND_LAST; k++) {
        tn_instance *in = NULL;
        if ((rt->peek_kinds >> k) & 1u && !(k == TN_KIND_OPTIMIZER && rt->con.n)) {
            rc = check_peeked(rt, ctx, k);
            continue;
        }
        rc = tn_runtime_instance(rt, ctx, k, &in);
        if (!rc && k == TN_KIND_OPTIMIZER) rc = check_constrained_optimizer(rt, ctx, in);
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
        /* An empty list with no default is "not set"; written empty it would not read back. */
        if (!buf[0] && o->type == TN_OPT_DLIST && (!o->def || !o->def[0])) fprintf(out, "; %s = (not set)\n", o->name);
        else fprintf(out, "%s = %s\n", o->name, buf);
    }
}

/* [KIND.NAME] and a plugin's resolved options; nothing for a plugin without options. */
static void write_plugin(const tn_runtime *rt, FILE *out, int kind, const tn_plugin_desc *d) {
    if (!d->options || !d->options->name) return;
    fprintf(out, "\n[%s.%s]\n", tn_kind_name(kind), d->name);
    tn_context *c = tn_context_new(0);
    tn_instance *in = NULL;
    if (c && configured_state(rt, c, kind, d, same_plugin(d, rt->kinds[kind].desc), NULL, &in) == 0)
        write_table(out, d->options, in->state);
    tn_instance_free(in);
    tn_context_free(c);
}

static int write_ini(const tn_runtime *rt, FILE *out, int all) {
    fprintf(out, "# tentacle %s: the resolved configuration\n", TN_VERSION);
    /* the resolved objectives and reference point, so that the file reads back to them */
    tn_study_opts so = rt->study;
    tn_active_opts ao = rt->active;
    size_t len = 0;
    so.objectives[0] = 0;
    ao.hv_reference.n = rt->obj.n;
    for (int j = 0; j < rt->obj.n; j++) {
        len += (size_t)snprintf(so.objectives + len, sizeof so.objectives - len, "%s%s:%s", j ? " " : "", rt->obj.name[j],
                                rt->obj.sign[j] < 0 ? "max" : "min");
        if (len >= sizeof so.objectives) len = sizeof so.objectives - 1;
        ao.hv_reference.v[j] = rt->obj.sign[j] * rt->obj.ref[j] + 0.0;
    }
    fprintf(out, "\n[study]\n");
    write_table(out, tn_study_table, &so);
    fprintf(out, "\n[design]\n");
    write_table(out, rt->design_table, &rt->design);
    fprintf(out, "\n[active]\n");
    write_table(out, tn_active_table, &ao);
    fprintf(out, "\n[plot]\n");
    write_table(out, tn_plot_table, &rt->plot);
    for (int k = TN_KIND_FIRST; k <= TN_KIND_LAST; k++) {
        const tn_plugin_desc *sel = rt->kinds[k].desc;
        fprintf(out, "\n[%s]\nplugin = %s\n", tn_kind_name(k), sel->name);
        write_plugin(rt, out, k, sel);
        for (int i = 0; all && i < tn_registry_count(rt->reg); i++) {
            const tn_plugin_desc *d = tn_registry_at(rt->reg, i, NULL);
            if ((int)d->kind == k && !same_plugin(d, sel)) write_plugin(rt, out, k, d);
        }
    }
    return ferror(out) ? TN_ERR_IO : 0;
}

int tn_runtime_write_ini(const tn_runtime *rt, FILE *out) { return write_ini(rt, out, 0); }

int tn_runtime_write_ini_all(const tn_runtime *rt, FILE *out) { return write_ini(rt, out, 1); }

uint64_t tn_runtime_sim_hash(const tn_runtime *rt) {
    uint64_t h = TN_HASH_INIT;
    for (int i = 0; i < rt->space.dim; i++) h = tn_hash_bytes(h, rt->space.name[i], strlen(rt->space.name[i]) + 1);
    static const int kinds[] = { TN_KIND_MODEL, TN_KIND_WAVEFORM, TN_KIND_INTEGRATOR };
    char buf[4096];
    for (int j = 0; j < 3; j++) {
        const tn_plugin_desc *d = loaded_plugin(rt, kinds[j]);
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
    if (strcmp(section, "plot") == 0) return tn_plot_table;
    return NULL;
}

const tn_option *tn_runtime_design_table(const tn_runtime *rt) { return rt->design_table; }

/* The one mapping between the full design vector (every variable, the store's and the tables'
 * order) and the free one (the variables not fixed by a single value in [design]: the sampler's,
 * surrogate's and optimizer's box). A variable is fixed when its two bounds are equal. */

int tn_space_fixed(const tn_space *s, int i) { return s->lo[i] == s->hi[i]; }

int tn_space_nfree(const tn_space *s) {
    int n = 0;
    for (int i = 0; i < s->dim; i++) n += !tn_space_fixed(s, i);
    return n;
}

void tn_space_from_unit(const tn_space *s, const double *u, double *x) {
    /* Exact at both ends: u = 0 gives lo and u = 1 gives hi, bit for bit. From the last variable
     * down, so that u and x may be the same array (free j <= full i). */
    int j = tn_space_nfree(s);
    for (int i = s->dim - 1; i >= 0; i--)
        x[i] = tn_space_fixed(s, i) ? s->lo[i] : (j--, s->lo[i] * (1.0 - u[j]) + s->hi[i] * u[j]);
}

void tn_space_to_unit(const tn_space *s, const double *x, double *u) {
    for (int i = 0, j = 0; i < s->dim; i++)
        if (!tn_space_fixed(s, i)) u[j++] = (x[i] - s->lo[i]) / (s->hi[i] - s->lo[i]);
}

void tn_space_expand(const tn_space *s, const double *z, double *x) {
    int j = tn_space_nfree(s);
    for (int i = s->dim - 1; i >= 0; i--) x[i] = tn_space_fixed(s, i) ? s->lo[i] : z[--j];
}

void tn_space_reduce(const tn_space *s, const double *x, double *z) {
    for (int i = 0, j = 0; i < s->dim; i++)
        if (!tn_space_fixed(s, i)) z[j++] = x[i];
}

int tn_space_index(const tn_space *s, const char *name) {
    for (int i = 0; i < s->dim; i++)
        if (strcmp(s->name[i], name) == 0) return i;
    return -1;
}
