/* Descriptor snapshots (core/plugin_snapshot.c, compiled into this test): every field of a
 * descriptor reads back as written, NULL and empty strings apart, doubles bit for bit; a string
 * that the format cannot hold gives no snapshot; a cut, garbled or older (JSON) snapshot reads
 * as none. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/model.h>

#include "plugin_snapshot.h"
#include "testutil.h"

static const char *const shapes[] = { "round", "", "flat", NULL };

static const tn_option opts[] = {
    { "alpha", "the alpha", TN_OPT_DOUBLE, 8, "0.1", -0.0, 0.1, NULL, 0, 0, "m" },
    { "beta", NULL, TN_OPT_INT, 16, NULL, -INFINITY, INFINITY, NULL, 0, 0, NULL },
    { "shape", "", TN_OPT_ENUM, 20, "round", 0, 0, shapes, 0, 0, "" },
    { "list", "a list", TN_OPT_DLIST, 24, "1 2", 9007199254740994.0, 1e300, NULL, 1, 7, NULL },
    TN_OPT_END
};

static const tn_design_var design[] = {
    { "l", "m", 0.1, 0.7, "length" },
    { "c", NULL, -1.5, 3.0 / 7.0, NULL },
    { NULL, NULL, 0, 0, NULL }
};

static const double sigma[] = { 0.2, 1e-310 };

static const tn_output_desc outs[] = { { "thrust_mN", "mN", -1 }, { "v", NULL, 1 } };

static tn_model_ops ops_with(const tn_output_desc *o, int n) {
    tn_model_ops m;
    memset(&m, 0, sizeof m);
    m.struct_size = sizeof m;
    m.outputs = o;
    m.n_outputs = n;
    return m;
}

static tn_model_ops mops;

static int fake_init(void *self, tn_context *ctx) { return 0; }

static tn_plugin_desc desc(uint32_t kind, const char *name, const char *version, const char *summary) {
    tn_plugin_desc d;
    memset(&d, 0, sizeof d);
    d.abi_major = TN_ABI_MAJOR;
    d.abi_minor = TN_ABI_MINOR;
    d.struct_size = sizeof d;
    d.kind = kind;
    d.name = name;
    d.version = version;
    d.summary = summary;
    return d;
}

static tn_plugin_desc model(void) {
    tn_plugin_desc d = desc(TN_KIND_MODEL, "fx-model", "1.2.3", "a model; summary");
    mops = ops_with(outs, 2);
    d.options = opts;
    d.state_size = 32;
    d.init = fake_init;
    d.ops = &mops;
    d.design = design;
    d.design_sigma = sigma;
    return d;
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static void str_eq(const char *got, const char *want) {
    if (!want) ck_assert_ptr_null(got);
    else {
        ck_assert_ptr_nonnull(got);
        ck_assert_str_eq(got, want);
    }
}

START_TEST(reads_back_every_field) {
    tn_plugin_desc d = model();
    tn_plugin_desc w = desc(TN_KIND_WAVEFORM, "fx-wave", NULL, NULL);
    const tn_plugin_desc *both[] = { &d, &w };
    char *text = tn_snapshot_write(both, 2);
    ck_assert_ptr_nonnull(text);
    ck_assert_ptr_null(strpbrk(text, "\t\n"));
    for (int texts = 0; texts <= 1; texts++) {
        tn_snapshot *s = tn_snapshot_read(text, 0, texts);
        ck_assert_ptr_nonnull(s);
        ck_assert_int_eq(tn_snapshot_count(s), 1);
        ck_assert_int_eq(tn_snapshot_has_init(s, 0), 1);
        const tn_plugin_desc *r = tn_snapshot_at(s, 0);
        ck_assert_uint_eq(r->abi_major, TN_ABI_MAJOR);
        ck_assert_uint_eq(r->abi_minor, TN_ABI_MINOR);
        ck_assert_uint_eq(r->struct_size, sizeof(tn_plugin_desc));
        ck_assert_uint_eq(r->kind, TN_KIND_MODEL);
        str_eq(r->name, "fx-model");
        str_eq(r->version, "1.2.3");
        str_eq(r->summary, texts ? "a model; summary" : NULL);
        ck_assert_uint_eq(r->state_size, 32);
        ck_assert_ptr_null(r->init);
        for (int i = 0; i < 5; i++) {
            const tn_option *a = &opts[i], *b = &r->options[i];
            str_eq(b->name, a->name);
            if (!a->name) break;
            str_eq(b->help, texts ? a->help : NULL);
            ck_assert_int_eq(b->type, a->type);
            ck_assert_uint_eq(b->offset, a->offset);
            str_eq(b->def, a->def);
            ck_assert_msg(same_bits(b->min, a->min) && same_bits(b->max, a->max), "%s: bounds %a %a", a->name, b->min, b->max);
            for (int k = 0; a->choices && a->choices[k]; k++) str_eq(b->choices[k], a->choices[k]);
            if (a->choices) ck_assert_ptr_null(b->choices[3]);
            else ck_assert_ptr_null(b->choices);
            ck_assert_int_eq(b->min_len, a->min_len);
            ck_assert_int_eq(b->max_len, a->max_len);
            str_eq(b->unit, a->unit);
        }
        for (int i = 0; i < 2; i++) {
            str_eq(r->design[i].name, design[i].name);
            str_eq(r->design[i].unit, design[i].unit);
            str_eq(r->design[i].help, texts ? design[i].help : NULL);
            ck_assert(same_bits(r->design[i].lo, design[i].lo) && same_bits(r->design[i].hi, design[i].hi));
            ck_assert(same_bits(r->design_sigma[i], sigma[i]));
        }
        ck_assert_ptr_null(r->design[2].name);
        const tn_model_ops *m = r->ops;
        ck_assert_int_eq(m->n_outputs, 2);
        str_eq(m->outputs[0].name, "thrust_mN");
        str_eq(m->outputs[0].unit, "mN");
        ck_assert_int_eq(m->outputs[0].objective, -1);
        str_eq(m->outputs[1].unit, NULL);
        ck_assert_int_eq(m->outputs[1].objective, 1);
        tn_snapshot_free(s);
    }
    tn_snapshot *s = tn_snapshot_read(text, 1, 1);
    ck_assert_ptr_nonnull(s);
    const tn_plugin_desc *r = tn_snapshot_at(s, 0);
    str_eq(r->name, "fx-wave");
    str_eq(r->version, NULL);
    str_eq(r->summary, NULL);
    ck_assert_int_eq(tn_snapshot_has_init(s, 0), 0);
    ck_assert_ptr_nonnull(r->options);
    ck_assert_ptr_null(r->options[0].name);
    ck_assert_ptr_null(r->design);
    ck_assert_ptr_null(r->design_sigma);
    ck_assert_ptr_null(r->ops);
    tn_snapshot_free(s);
    ck_assert_ptr_null(tn_snapshot_read(text, 2, 0));
    free(text);
}
END_TEST

START_TEST(refuses_what_it_cannot_hold) {
    const char *bad[] = { "a\ttab", "a\nnewline", "a\x1eRS", "a\x1fUS" };
    for (int i = 0; i < 4; i++) {
        tn_plugin_desc d = model();
        d.summary = bad[i];
        const tn_plugin_desc *one[] = { &d };
        ck_assert_ptr_null(tn_snapshot_write(one, 1));
    }
    static tn_output_desc many[TN_MAX_OUTPUTS + 1];
    tn_model_ops m = ops_with(many, TN_MAX_OUTPUTS + 1);
    tn_plugin_desc d = model();
    d.ops = &m;
    const tn_plugin_desc *one[] = { &d };
    ck_assert_ptr_null(tn_snapshot_write(one, 1));
}
END_TEST

START_TEST(bad_text_reads_as_none) {
    tn_plugin_desc d = model();
    const tn_plugin_desc *one[] = { &d };
    char *text = tn_snapshot_write(one, 1);
    ck_assert_ptr_nonnull(text);
    size_t n = strlen(text), cuts = 0;
    /* every cut inside the data text (but at its end), and every field's first byte replaced, reads
     * as none */
    const char *help = strchr(text + 1, '\x1e');
    ck_assert_ptr_nonnull(help);
    for (size_t k = 1; text + k < help; k++) {
        char *c = strndup(text, k);
        ck_assert_ptr_null(tn_snapshot_read(c, 0, 0));
        free(c);
        cuts++;
        if (text[k - 1] == '\x1f') {
            char *g = strdup(text);
            g[k] = g[k] == '=' ? 'x' : '=';
            tn_snapshot *s = tn_snapshot_read(g, 0, 0);
            /* a number turned into a string, or a string into garbage: none */
            ck_assert_msg(s == NULL, "a garbled field at %zu read", k);
            free(g);
        }
    }
    ck_assert_uint_gt(cuts, 100);
    /* the help text cut short: the data reads, the descriptor with its texts does not */
    char *c = strndup(text, n - 3);
    tn_snapshot *s = tn_snapshot_read(c, 0, 0);
    ck_assert_ptr_nonnull(s);
    tn_snapshot_free(s);
    ck_assert_ptr_null(tn_snapshot_read(c, 0, 1));
    free(c);
    /* an earlier core's JSON snapshot, and garbage */
    ck_assert_ptr_null(tn_snapshot_read("\x1e{\"abi\":[2,2,112],\"kind\":1,\"name\":\"x\"}\x1e{}", 0, 0));
    ck_assert_ptr_null(tn_snapshot_read("garbage", 0, 0));
    ck_assert_ptr_null(tn_snapshot_read("", 0, 0));
    free(text);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("snapshot");
    TCase *tc = tcase_create("snapshot");
    tcase_add_test(tc, reads_back_every_field);
    tcase_add_test(tc, refuses_what_it_cannot_hold);
    tcase_add_test(tc, bad_text_reads_as_none);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
