/* tentacle: the surrogate wrapper (surr.h): scaling, fit, predict, model files. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tentacle/host/surr.h"

#include "surr_features.h"

#define SURR_MAX_OUT 64
#define SURR_NAME_MAX 128

struct tn_surr {
    tn_instance *inst;
    const tn_surrogate_ops *ops;
    tn_space space;               /* names point into vname */
    char vname[TN_MAX_DIM][SURR_NAME_MAX];
    int nout;
    char (*oname)[SURR_NAME_MAX]; /* nout names */
    double *ymean, *ysd;          /* nout each; ysd 0: the output was constant in the fit */
    tn_surr_feat feat;            /* the model's features, appended to the inputs; n = 0: none */
};

/* The plugin's inputs per design: the free variables, then the model's features. */
static int n_inputs(const tn_surr *s) { return tn_space_nfree(&s->space) + s->feat.n; }

/* Design x (the space's order) as the plugin's inputs u (n_inputs values). */
static int to_inputs(const tn_surr *s, tn_context *ctx, const double *x, double *u)
{
    tn_space_to_unit(&s->space, x, u);
    return s->feat.n ? tn_surr_feat_eval(&s->feat, ctx, x, u + tn_space_nfree(&s->space)) : 0;
}

/* [active] features = true: attaches the study's model to a new surrogate. */
static int attach_features(tn_surr *s, const tn_runtime *rt, tn_context *ctx)
{
    const tn_active_opts *ao = tn_runtime_active(rt);
    int rc = ao && ao->features ? tn_surr_feat_attach(&s->feat, rt, ctx, NULL, -1) : 0;
    if (rc)
        tn_surr_free(s);
    return rc;
}

/* --- helpers --- */

static int is_word(const char *s)
{
    if (!s || !*s || strlen(s) >= SURR_NAME_MAX)
        return 0;
    for (; *s; s++)
        if (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r')
            return 0;
    return 1;
}

static int check_ops(tn_context *ctx, const tn_plugin_desc *desc)
{
    if (!desc || desc->kind != TN_KIND_SURROGATE)
        return tn_error(ctx, TN_ERR_PLUGIN, "'%s' is not a surrogate plugin",
                        desc && desc->name ? desc->name : "(null)");
    const tn_surrogate_ops *ops = desc->ops;
    if (!ops || ops->struct_size < TN_SURROGATE_OPS_MIN_SIZE || !ops->fit || !ops->predict ||
        !ops->save || !ops->load)
        return tn_error(ctx, TN_ERR_PLUGIN,
                        "surrogate plugin '%s' lacks fit, predict, save or load", desc->name);
    return 0;
}

static int set_space(tn_surr *s, tn_context *ctx, const tn_space *space)
{
    if (!space || space->dim < 1 || space->dim > TN_MAX_DIM)
        return tn_error(ctx, TN_ERR_INVALID, "surrogate: a design space of %d variables",
                        space ? space->dim : 0);
    memset(&s->space, 0, sizeof s->space);
    s->space.dim = space->dim;
    s->space.nmodel = space->nmodel;
    for (int d = 0; d < space->dim; d++) {
        const char *nm = space->name[d] ? space->name[d] : "";
        if (!is_word(nm))
            return tn_error(ctx, TN_ERR_INVALID, "surrogate: design variable %d has no usable "
                            "name ('%s')", d, nm);
        if (!(space->hi[d] >= space->lo[d]) || !isfinite(space->lo[d]) ||
            !isfinite(space->hi[d]))
            return tn_error(ctx, TN_ERR_INVALID, "surrogate: design variable %s has bounds "
                            "[%g, %g]", nm, space->lo[d], space->hi[d]);
        snprintf(s->vname[d], SURR_NAME_MAX, "%s", nm);
        s->space.name[d] = s->vname[d];
        s->space.unit[d] = "";
        s->space.lo[d] = space->lo[d];
        s->space.hi[d] = space->hi[d];
    }
    /* The plugin sees the free variables only (tn_space_to_unit). */
    if (tn_space_nfree(&s->space) < 1)
        return tn_error(ctx, TN_ERR_INVALID, "surrogate: every design variable is fixed");
    return 0;
}

static void clear_outputs(tn_surr *s)
{
    free(s->oname);
    free(s->ymean);
    free(s->ysd);
    s->oname = NULL;
    s->ymean = s->ysd = NULL;
    s->nout = 0;
}

static int alloc_outputs(tn_surr *s, tn_context *ctx, int nout)
{
    clear_outputs(s);
    s->oname = calloc((size_t)nout, sizeof *s->oname);
    s->ymean = calloc((size_t)nout, sizeof(double));
    s->ysd = calloc((size_t)nout, sizeof(double));
    if (!s->oname || !s->ymean || !s->ysd) {
        clear_outputs(s);
        return tn_error(ctx, TN_ERR_NOMEM, "surrogate: no memory for %d outputs", nout);
    }
    s->nout = nout;
    return 0;
}

static int make(tn_context *ctx, tn_instance *inst, const tn_space *space, tn_surr **out)
{
    *out = NULL;
    int rc = check_ops(ctx, inst->desc);
    if (rc) {
        tn_instance_free(inst);
        return rc;
    }
    tn_surr *s = calloc(1, sizeof *s);
    if (!s) {
        tn_instance_free(inst);
        return tn_error(ctx, TN_ERR_NOMEM, "surrogate: no memory");
    }
    s->inst = inst;
    s->ops = inst->desc->ops;
    rc = set_space(s, ctx, space);
    if (rc) {
        tn_surr_free(s);
        return rc;
    }
    *out = s;
    return 0;
}

/* --- creation --- */

int tn_surr_new(const tn_runtime *rt, tn_context *ctx, const char *plugin, tn_surr **out)
{
    tn_instance *inst = NULL;
    int rc = plugin ? tn_runtime_instance_named(rt, ctx, TN_KIND_SURROGATE, plugin, NULL, &inst)
                    : tn_runtime_instance(rt, ctx, TN_KIND_SURROGATE, &inst);
    if (rc)
        return rc;
    rc = make(ctx, inst, tn_runtime_space(rt), out);
    if (!rc && (rc = attach_features(*out, rt, ctx)))
        *out = NULL;
    return rc;
}

int tn_surr_new_kv(const tn_runtime *rt, tn_context *ctx, const char *plugin,
                   const char *const *kv, tn_surr **out)
{
    *out = NULL;
    if (!plugin) {
        const tn_plugin_desc *d = tn_runtime_plugin(rt, TN_KIND_SURROGATE);
        if (!d)
            return tn_error(ctx, TN_ERR_PLUGIN, "no [surrogate] plugin is configured");
        plugin = d->name;
    }
    tn_instance *inst = NULL;
    int rc = tn_runtime_instance_named(rt, ctx, TN_KIND_SURROGATE, plugin, kv, &inst);
    if (rc)
        return rc;
    rc = make(ctx, inst, tn_runtime_space(rt), out);
    if (!rc && (rc = attach_features(*out, rt, ctx)))
        *out = NULL;
    return rc;
}

int tn_surr_new_desc(tn_context *ctx, const tn_plugin_desc *desc, const char *const *kv,
                     const tn_space *space, tn_surr **out)
{
    *out = NULL;
    int rc = check_ops(ctx, desc);
    if (rc)
        return rc;
    static const char *const none[] = { NULL };
    tn_instance *inst = NULL;
    rc = tn_instance_create(ctx, desc, kv ? kv : none, &inst);
    if (rc)
        return rc;
    return make(ctx, inst, space, out);
}

void tn_surr_free(tn_surr *s)
{
    if (!s)
        return;
    tn_instance_free(s->inst);
    tn_surr_feat_free(&s->feat);
    clear_outputs(s);
    free(s);
}

const char *tn_surr_plugin_name(const tn_surr *s) { return s->inst->desc->name; }
int tn_surr_dim(const tn_surr *s) { return s->space.dim; }
int tn_surr_nout(const tn_surr *s) { return s->nout; }
const tn_instance *tn_surr_instance(const tn_surr *s) { return s->inst; }

const char *tn_surr_outname(const tn_surr *s, int i)
{
    return (i >= 0 && i < s->nout) ? s->oname[i] : NULL;
}

int tn_surr_output_index(const tn_surr *s, const char *name)
{
    for (int i = 0; i < s->nout; i++)
        if (strcmp(s->oname[i], name) == 0)
            return i;
    return -1;
}

/* --- fit and predict --- */

/* Folds the fit seed into the generator's seed: the fit depends only on seed. */
static tn_rng *fit_rng(uint64_t seed)
{
    uint64_t h = tn_hash_bytes(TN_HASH_INIT, "surrogate", 9);
    h = tn_hash_bytes(h, &seed, sizeof seed);
    return tn_rng_new_seeded((unsigned long)((h ^ (h >> 32)) & 0xffffffffUL));
}

int tn_surr_fit(tn_surr *s, tn_context *ctx, int n, const double *x, const double *y, int nout,
                const char *const *outnames, uint64_t seed, tn_fit_report *report)
{
    const int dim = s->space.dim;
    if (n < 2)
        return tn_error(ctx, TN_ERR_INVALID, "surrogate %s: %d samples, at least 2 are needed",
                        tn_surr_plugin_name(s), n);
    if (nout < 1 || nout > SURR_MAX_OUT)
        return tn_error(ctx, TN_ERR_INVALID, "surrogate %s: %d outputs, expected 1 to %d",
                        tn_surr_plugin_name(s), nout, SURR_MAX_OUT);
    for (int o = 0; o < nout; o++)
        if (outnames && !is_word(outnames[o]))
            return tn_error(ctx, TN_ERR_INVALID, "surrogate: output %d has no usable name", o);
    for (long i = 0; i < (long)n * dim; i++)
        if (!isfinite(x[i]))
            return tn_error(ctx, TN_ERR_NONFINITE, "surrogate %s: input %s of sample %ld is %g",
                            tn_surr_plugin_name(s), s->vname[i % dim], i / dim, x[i]);
    for (long i = 0; i < (long)n * nout; i++)
        if (!isfinite(y[i]))
            return tn_error(ctx, TN_ERR_NONFINITE, "surrogate %s: output %d of sample %ld is %g",
                            tn_surr_plugin_name(s), (int)(i % nout), i / nout, y[i]);
    int rc = alloc_outputs(s, ctx, nout);
    if (rc)
        return rc;
    for (int o = 0; o < nout; o++) {
        if (outnames)
            snprintf(s->oname[o], SURR_NAME_MAX, "%s", outnames[o]);
        else
            snprintf(s->oname[o], SURR_NAME_MAX, "y%d", o);
        double m = 0, q = 0, lo = y[o], hi = y[o];
        for (int i = 0; i < n; i++) {
            m += y[(long)i * nout + o];
            lo = fmin(lo, y[(long)i * nout + o]);
            hi = fmax(hi, y[(long)i * nout + o]);
        }
        if (lo == hi) { /* constant: predicted exactly, whatever the plugin fits to zeros */
            s->ymean[o] = lo;
            s->ysd[o] = 0;
            continue;
        }
        m /= n;
        for (int i = 0; i < n; i++) {
            double e = y[(long)i * nout + o] - m;
            q += e * e;
        }
        double sd = sqrt(q / (n - 1));
        s->ymean[o] = m;
        s->ysd[o] = (sd > 0 && isfinite(sd)) ? sd : 1.0;
    }
    const int nin = n_inputs(s);
    double *u = malloc(sizeof(double) * (size_t)n * (size_t)nin);
    double *ys = malloc(sizeof(double) * (size_t)n * (size_t)nout);
    tn_rng *rng = fit_rng(seed);
    if (!u || !ys || !rng) {
        free(u);
        free(ys);
        if (rng)
            tn_rng_free(rng);
        clear_outputs(s);
        return tn_error(ctx, TN_ERR_NOMEM, "surrogate: no memory for %d samples", n);
    }
    for (int i = 0; i < n && !rc; i++) {
        rc = to_inputs(s, ctx, x + (long)i * dim, u + (long)i * nin);
        for (int o = 0; o < nout; o++)
            ys[(long)i * nout + o] = s->ysd[o] > 0
                                         ? (y[(long)i * nout + o] - s->ymean[o]) / s->ysd[o]
                                         : 0.0;
    }
    tn_fit_report rep;
    memset(&rep, 0, sizeof rep);
    rep.final_val_loss = NAN;
    rep.log_likelihood = NAN;
    if (rc) {
        tn_rng_free(rng);
        free(u);
        free(ys);
        clear_outputs(s);
        return tn_error_prefix(ctx, "surrogate %s: fit", tn_surr_plugin_name(s));
    }
    rc = s->ops->fit(s->inst->state, ctx, n, nin, nout, u, ys, rng, &rep);
    tn_rng_free(rng);
    free(u);
    free(ys);
    if (rc) {
        clear_outputs(s);
        if (!*tn_errmsg(ctx))
            tn_error(ctx, rc < 0 ? rc : TN_ERR_SOLVER, "returned %d (%s) without a message", rc, tn_status_message(rc));
        return tn_error_prefix(ctx, "surrogate %s: fit", tn_surr_plugin_name(s));
    }
    if (report)
        *report = rep;
    return 0;
}

int tn_surr_constant(const tn_surr *s, int o, double *value)
{
    if (!s || o < 0 || o >= s->nout || s->ysd[o] != 0)
        return 0;
    if (value)
        *value = s->ymean[o];
    return 1;
}

#define SURR_CHUNK 16384

int tn_surr_predict(const tn_surr *s, tn_context *ctx, int n, const double *x, double *mean,
                    double *var, double *grad)
{
    const int dim = s->space.dim, nout = s->nout, nfree = tn_space_nfree(&s->space);
    if (nout == 0)
        return tn_error(ctx, TN_ERR_INVALID, "surrogate %s: predict before fit or load",
                        tn_surr_plugin_name(s));
    if (n <= 0)
        return 0;
    if (grad && s->feat.n) /* the features step: no gradient to give */
        return tn_error(ctx, TN_ERR_UNSUPPORTED, "surrogate %s gives no gradients with the model's features "
                        "([active] features = true)", tn_surr_plugin_name(s));
    const int nin = n_inputs(s);
    /* in chunks, so that the scaled inputs stay in cache */
    const int cap = n < SURR_CHUNK ? n : SURR_CHUNK;
    double *u = malloc(sizeof(double) * (size_t)cap * (size_t)nin);
    /* with fixed variables the plugin's gradients (free variables only) go through gf */
    double *gf = grad && nfree < dim ? malloc(sizeof(double) * (size_t)cap * (size_t)nout * (size_t)nfree) : NULL;
    if (!u || (grad && nfree < dim && !gf)) {
        free(u);
        free(gf);
        return tn_error(ctx, TN_ERR_NOMEM, "surrogate: no memory for %d points", cap);
    }
    double inv[TN_MAX_DIM];
    for (int d = 0; d < dim; d++)
        inv[d] = tn_space_fixed(&s->space, d) ? 0.0 : 1.0 / (s->space.hi[d] - s->space.lo[d]);
    int rc = 0, nonfinite = 0;
    for (int start = 0; start < n && !rc; start += cap) {
        const int B = n - start < cap ? n - start : cap;
        for (int i = 0; i < B && !rc; i++)
            rc = to_inputs(s, ctx, x + ((long)start + i) * dim, u + (long)i * nin);
        if (rc)
            break;
        double *bm = mean + (long)start * nout;
        double *bv = var ? var + (long)start * nout : NULL;
        double *bg = grad ? grad + (long)start * nout * dim : NULL;
        rc = s->ops->predict(s->inst->state, ctx, B, u, bm, bv, gf ? gf : bg);
        for (int i = 0; !rc && i < B; i++) {
            for (int o = 0; o < nout; o++) {
                long k = (long)i * nout + o;
                if (s->ysd[o] == 0) { /* a constant output */
                    bm[k] = s->ymean[o];
                    if (bv)
                        bv[k] = 0;
                    if (bg)
                        for (int d = 0; d < dim; d++)
                            bg[k * dim + d] = 0;
                    continue;
                }
                bm[k] = s->ymean[o] + s->ysd[o] * bm[k];
                if (bv)
                    bv[k] *= s->ysd[o] * s->ysd[o];
                if (!isfinite(bm[k]) || (bv && isnan(bv[k]))) { /* a plugin's garbage, never the optimizer's input */
                    rc = tn_error(ctx, TN_ERR_SOLVER, "surrogate %s predicted %s %g for output %d of %d (not a finite figure)",
                                  tn_surr_plugin_name(s), isfinite(bm[k]) ? "the variance" : "the mean",
                                  isfinite(bm[k]) ? bv[k] : bm[k], o + 1, nout);
                    nonfinite = 1;
                    break;
                }
                if (gf) /* zero for a fixed variable */
                    tn_space_expand(&s->space, gf + k * nfree, bg + k * dim);
                if (bg)
                    for (int d = 0; d < dim; d++)
                        bg[k * dim + d] = tn_space_fixed(&s->space, d) ? 0.0 : bg[k * dim + d] * (s->ysd[o] * inv[d]);
            }
        }
    }
    free(gf);
    free(u);
    if (nonfinite)
        return rc; /* named above */
    if (rc && rc != TN_ERR_UNSUPPORTED && !*tn_errmsg(ctx))
        tn_error(ctx, rc < 0 ? rc : TN_ERR_SOLVER, "returned %d (%s) without a message", rc, tn_status_message(rc));
    if (rc)
        return rc == TN_ERR_UNSUPPORTED
                   ? tn_error(ctx, rc, "surrogate %s gives no %s", tn_surr_plugin_name(s),
                              var ? "variances" : "gradients")
                   : tn_error_prefix(ctx, "surrogate %s: predict", tn_surr_plugin_name(s));
    return 0;
}

/* --- model files --- */

static int write_model(const tn_surr *s, tn_context *ctx, FILE *f)
{
    const tn_plugin_desc *desc = s->inst->desc;
    fprintf(f, "%s\nformat %d\nplugin %s %s\ndim %d\n", TN_SURR_MAGIC, TN_SURR_FORMAT,
            desc->name, desc->version ? desc->version : "0", s->space.dim);
    for (int d = 0; d < s->space.dim; d++)
        fprintf(f, "input %s %a %a\n", s->vname[d], s->space.lo[d], s->space.hi[d]);
    if (s->feat.n)
        fprintf(f, "features %s %d\n", tn_surr_feat_model(&s->feat), s->feat.n);
    fprintf(f, "nout %d\n", s->nout);
    for (int o = 0; o < s->nout; o++)
        fprintf(f, "output %s %a %a\n", s->oname[o], s->ymean[o], s->ysd[o]);
    fprintf(f, "payload\n");
    int rc = s->ops->save(s->inst->state, ctx, f);
    if (rc)
        return tn_error_prefix(ctx, "surrogate %s: save", desc->name);
    fprintf(f, "\nend %s\n", TN_SURR_MAGIC);
    return ferror(f) ? tn_error(ctx, TN_ERR_IO, "write error") : 0;
}

int tn_surr_save(const tn_surr *s, tn_context *ctx, const char *path)
{
    if (s->nout == 0)
        return tn_error(ctx, TN_ERR_INVALID, "surrogate %s: save before fit",
                        tn_surr_plugin_name(s));
    size_t len = strlen(path);
    char *tmp = malloc(len + 16);
    if (!tmp)
        return tn_error(ctx, TN_ERR_NOMEM, "no memory");
    snprintf(tmp, len + 16, "%s.tmpXXXXXX", path);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        int e = errno;
        free(tmp);
        return tn_error(ctx, TN_ERR_IO, "%s: cannot create a temporary file: %s", path,
                        strerror(e));
    }
    (void)fchmod(fd, 0644);
    FILE *f = fdopen(fd, "w");
    if (!f) {
        close(fd);
        unlink(tmp);
        free(tmp);
        return tn_error(ctx, TN_ERR_IO, "%s: cannot open the temporary file", path);
    }
    int rc = write_model(s, ctx, f);
    if (fflush(f) != 0 || fsync(fileno(f)) != 0)
        rc = rc ? rc : tn_error(ctx, TN_ERR_IO, "write error: %s", strerror(errno));
    if (fclose(f) != 0 && !rc)
        rc = tn_error(ctx, TN_ERR_IO, "write error: %s", strerror(errno));
    if (!rc && rename(tmp, path) != 0)
        rc = tn_error(ctx, TN_ERR_IO, "cannot rename the temporary file: %s", strerror(errno));
    if (rc) {
        unlink(tmp);
        free(tmp);
        return tn_error_prefix(ctx, "%s", path);
    }
    free(tmp);
    return 0;
}

/* The major part of a version string ("1" of "1.2.3"), compared. */
static int same_major(const char *a, const char *b)
{
    size_t la = strcspn(a, "."), lb = strcspn(b, ".");
    return la == lb && strncmp(a, b, la) == 0;
}

typedef struct load_src {
    const tn_runtime *rt;     /* or NULL */
    const tn_registry *reg;
    const char *plugin;       /* the expected plugin, or NULL */
} load_src;

static int read_model(const load_src *src, tn_context *ctx, FILE *f, tn_surr **out)
{
    char line[256];
    if (!fgets(line, sizeof line, f))
        return tn_error(ctx, TN_ERR_IO, "empty file, not a surrogate model");
    line[strcspn(line, "\r\n")] = 0;
    if (strcmp(line, TN_SURR_MAGIC) != 0)
        return tn_error(ctx, TN_ERR_IO, "not a surrogate model (its first line is not '%s')",
                        TN_SURR_MAGIC);
    int format = 0;
    int rc = tn_surr_read_int(f, ctx, "format", &format);
    if (rc)
        return rc;
    if (format != TN_SURR_FORMAT)
        return tn_error(ctx, TN_ERR_VERSION, "surrogate model format %d, this build reads "
                        "format %d; fit the surrogate again", format, TN_SURR_FORMAT);
    char name[SURR_NAME_MAX], version[SURR_NAME_MAX];
    rc = tn_surr_read_word(f, ctx, "plugin", name, sizeof name);
    if (rc)
        return rc;
    if (fscanf(f, "%127s", version) != 1)
        return tn_error(ctx, TN_ERR_IO, "truncated: no plugin version");
    if (src->plugin && strcmp(src->plugin, name) != 0)
        return tn_error(ctx, TN_ERR_PLUGIN, "a model of the '%s' surrogate, not '%s'", name,
                        src->plugin);
    const tn_plugin_desc *desc = tn_registry_find(src->reg, TN_KIND_SURROGATE, name);
    if (!desc)
        return tn_error(ctx, TN_ERR_PLUGIN, "needs the surrogate plugin '%s', which is not "
                        "loaded", name);
    const char *have = desc->version ? desc->version : "0";
    if (!same_major(have, version))
        return tn_error(ctx, TN_ERR_VERSION, "written by %s %s, this is %s %s", name, version,
                        name, have);
    tn_space space;
    memset(&space, 0, sizeof space);
    char vname[TN_MAX_DIM][SURR_NAME_MAX];
    rc = tn_surr_read_int(f, ctx, "dim", &space.dim);
    if (rc)
        return rc;
    if (space.dim < 1 || space.dim > TN_MAX_DIM)
        return tn_error(ctx, TN_ERR_IO, "dim %d is out of range", space.dim);
    for (int d = 0; d < space.dim; d++) {
        rc = tn_surr_read_word(f, ctx, "input", vname[d], SURR_NAME_MAX);
        if (rc)
            return rc;
        if (fscanf(f, "%lf %lf", &space.lo[d], &space.hi[d]) != 2)
            return tn_error(ctx, TN_ERR_IO, "truncated: the bounds of input %s", vname[d]);
        space.name[d] = vname[d];
    }
    if (src->rt) {
        const tn_space *rs = tn_runtime_space(src->rt);
        int ok = rs->dim == space.dim;
        for (int d = 0; ok && d < space.dim; d++)
            ok = rs->name[d] && strcmp(rs->name[d], vname[d]) == 0;
        if (!ok)
            return tn_error(ctx, TN_ERR_INVALID, "the model's %d design variables (%s, ...) "
                            "are not the study's %d", space.dim, vname[0], rs->dim);
        space.nmodel = rs->nmodel;
    }
    char fmodel[SURR_NAME_MAX] = "", tag[16] = "";
    int nfeat = 0, nout = 0;
    if (fscanf(f, "%15s", tag) != 1)
        return tn_error(ctx, TN_ERR_IO, "truncated: no nout line");
    if (strcmp(tag, "features") == 0) { /* the model's features: the study's model computes them */
        if (fscanf(f, "%127s %d", fmodel, &nfeat) != 2 || nfeat < 1 || nfeat > TN_MAX_FEATURES)
            return tn_error(ctx, TN_ERR_IO, "the features line is not 'features MODEL N' with N in [1, %d]",
                            TN_MAX_FEATURES);
        if (!src->rt)
            return tn_error(ctx, TN_ERR_INVALID, "fitted with the features of the model '%s': it needs the study's "
                            "configuration to predict", fmodel);
        if (fscanf(f, "%15s", tag) != 1)
            return tn_error(ctx, TN_ERR_IO, "truncated: no nout line");
    }
    if (strcmp(tag, "nout") != 0 || fscanf(f, "%d", &nout) != 1)
        return tn_error(ctx, TN_ERR_IO, "expected 'nout N', read '%s'", tag);
    if (nout < 1 || nout > SURR_MAX_OUT)
        return tn_error(ctx, TN_ERR_IO, "nout %d is out of range", nout);

    tn_instance *inst = NULL;
    if (src->rt) {
        rc = tn_runtime_instance_named(src->rt, ctx, TN_KIND_SURROGATE, name, NULL, &inst);
    } else {
        static const char *const none[] = { NULL };
        rc = tn_instance_create(ctx, desc, none, &inst);
    }
    if (rc)
        return rc;
    tn_surr *s = NULL;
    rc = make(ctx, inst, &space, &s);
    if (rc)
        return rc;
    rc = nfeat ? tn_surr_feat_attach(&s->feat, src->rt, ctx, fmodel, nfeat) : 0;
    if (!rc)
        rc = alloc_outputs(s, ctx, nout);
    for (int o = 0; !rc && o < nout; o++) {
        rc = tn_surr_read_word(f, ctx, "output", s->oname[o], SURR_NAME_MAX);
        if (!rc && fscanf(f, "%lf %lf", &s->ymean[o], &s->ysd[o]) != 2)
            rc = tn_error(ctx, TN_ERR_IO, "truncated: the scaling of output %s", s->oname[o]);
        if (!rc && (!isfinite(s->ymean[o]) || !(s->ysd[o] >= 0) || !isfinite(s->ysd[o])))
            rc = tn_error(ctx, TN_ERR_IO, "output %s has the scaling %g, %g", s->oname[o],
                          s->ymean[o], s->ysd[o]);
    }
    if (!rc) {
        char word[64];
        if (fscanf(f, "%63s", word) != 1 || strcmp(word, "payload") != 0)
            rc = tn_error(ctx, TN_ERR_IO, "truncated: no payload");
    }
    if (!rc) {
        rc = s->ops->load(s->inst->state, ctx, f);
        if (rc)
            tn_error_prefix(ctx, "%s payload", name);
    }
    if (!rc && TN_HAS_OP(s->ops, dims) && s->ops->dims) { /* the payload against the header */
        int din = -1, dout = -1, nin = n_inputs(s);
        if (s->ops->dims(s->inst->state, &din, &dout) != 0 || din != nin || dout != s->nout)
            rc = tn_error(ctx, TN_ERR_IO, "the %s payload's model takes %d inputs and gives %d outputs; "
                          "the header declares %d free inputs and %d outputs", name, din, dout, nin, s->nout);
    }
    if (!rc) {
        char w1[64], w2[64];
        if (fscanf(f, "%63s %63s", w1, w2) != 2 || strcmp(w1, "end") != 0 ||
            strcmp(w2, TN_SURR_MAGIC) != 0)
            rc = tn_error(ctx, TN_ERR_IO, "truncated: no end line after the %s payload", name);
    }
    if (rc) {
        tn_surr_free(s);
        return rc;
    }
    *out = s;
    return 0;
}

static int load_file(const load_src *src, tn_context *ctx, const char *path, tn_surr **out)
{
    *out = NULL;
    FILE *f = fopen(path, "r");
    if (!f)
        return tn_error(ctx, TN_ERR_IO, "%s: cannot open the surrogate model: %s", path,
                        strerror(errno));
    int rc = read_model(src, ctx, f, out);
    fclose(f);
    if (rc)
        return tn_error_prefix(ctx, "%s", path);
    return 0;
}

int tn_surr_load(const tn_runtime *rt, tn_context *ctx, const char *path, tn_surr **out)
{
    load_src src = { rt, tn_runtime_registry(rt), NULL };
    return load_file(&src, ctx, path, out);
}

int tn_surr_load_registry(const tn_registry *reg, tn_context *ctx, const char *path,
                          const char *plugin, tn_surr **out)
{
    load_src src = { NULL, reg, plugin };
    return load_file(&src, ctx, path, out);
}

int tn_surr_warm_start(const tn_surr *s)
{
    const tn_plugin_desc *desc = s->inst->desc;
    const tn_option *o = tn_option_find(desc->options, "warm_start");
    char buf[16];
    return o && o->type == TN_OPT_BOOL && tn_option_format(o, s->inst->state, buf, sizeof buf) > 0 &&
           strcmp(buf, "true") == 0;
}

int tn_surr_model_text(const tn_surr *s, tn_context *ctx, char **text)
{
    *text = NULL;
    if (s->nout == 0)
        return tn_error(ctx, TN_ERR_INVALID, "surrogate %s: save before fit",
                        tn_surr_plugin_name(s));
    size_t len = 0;
    FILE *f = open_memstream(text, &len);
    if (!f)
        return tn_error(ctx, TN_ERR_NOMEM, "no memory for the surrogate's model");
    int rc = write_model(s, ctx, f);
    if (fclose(f) != 0 && !rc)
        rc = tn_error(ctx, TN_ERR_NOMEM, "no memory for the surrogate's model");
    if (rc) {
        free(*text);
        *text = NULL;
    }
    return rc;
}

int tn_surr_load_text(const tn_runtime *rt, tn_context *ctx, const char *text, const char *what,
                      tn_surr **out)
{
    *out = NULL;
    FILE *f = fmemopen((void *)text, strlen(text), "r");
    if (!f)
        return tn_error(ctx, TN_ERR_NOMEM, "%s: no memory to read the surrogate's model", what);
    load_src src = { rt, tn_runtime_registry(rt), NULL };
    int rc = read_model(&src, ctx, f, out);
    fclose(f);
    return rc ? tn_error_prefix(ctx, "%s", what) : 0;
}
